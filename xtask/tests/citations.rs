//! Tidy check of citations: every `NAME.md` a source comment or a document cites must exist in the repository,
//! and every section it names (`ALGORITHMS.md` section 4c, `CONTRACTS.md section 2`, `ALGORITHMS.md` 4d,
//! `ALGORITHMS.md §7`) must be a numbered heading of that file; every "pitfall N" must be item N of
//! `docs/ALGORITHMS.md` section 8. Comments are read from the `.rs` files under `crates/` and `xtask/`
//! (line, doc and inner doc comments, joined so a citation may break across lines); documents are the `.md`
//! files under `docs/`, `fixtures/` and the root.

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use common::{documents, root, sources};

/// Files that cargo xtask writes at run time: cited by name, never in the repository (so is anything cited
/// under `target/`, where every bench writes its results).
const GENERATED: [&str; 3] = ["REPORT.md", "realtime.md", "views.md"];

/// The comment text of a Rust source, one comment line after another, joined by spaces.
fn comments(source: &str) -> String {
    let mut text = String::new();
    for line in source.lines() {
        let Some(at) = line.find("//") else { continue };
        if line[..at].matches('"').count() % 2 == 1 {
            continue; // `//` inside a string literal
        }
        let comment = line[at..].trim_start_matches('/').trim_start_matches('!');
        text.push_str(comment);
        text.push(' ');
    }
    text
}

/// The numbered sections of a Markdown file (`## 4. ...` gives "4", `### 4c. ...` gives "4c") and the numbered
/// items of its section 8 (the pitfalls of `ALGORITHMS.md`).
#[derive(Default)]
struct Outline {
    sections: BTreeSet<String>,
    items_of_8: BTreeSet<u32>,
}

fn outline(markdown: &str) -> Outline {
    let mut out = Outline::default();
    let mut in_8 = false;
    for line in markdown.lines() {
        if line.starts_with('#') {
            let title = line.trim_start_matches('#').trim();
            let id: String = title.chars().take_while(|c| c.is_ascii_alphanumeric()).collect();
            let numbered = id.starts_with(|c: char| c.is_ascii_digit());
            if numbered {
                out.sections.insert(id.clone());
            }
            if line.starts_with("## ") {
                in_8 = numbered && id == "8";
            }
        } else if in_8 {
            let digits: String = line.chars().take_while(|c| c.is_ascii_digit()).collect();
            if !digits.is_empty() && line[digits.len()..].starts_with(". ") {
                out.items_of_8.insert(digits.parse().expect("digits"));
            }
        }
    }
    out
}

/// A citation found in a text: the cited file name as written and the section, if one is named.
#[derive(Debug, PartialEq)]
struct Citation {
    file: String,
    section: Option<String>,
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/')
}

/// A section id (`4`, `4c`) at the start of `rest`, when a non-alphanumeric character (or the end) follows it.
fn section_id(rest: &str) -> Option<String> {
    let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
    if digits.is_empty() {
        return None;
    }
    let mut id = digits;
    let mut tail = rest[id.len()..].chars();
    let next = tail.next();
    if let Some(c) = next.filter(|c| c.is_ascii_lowercase()) {
        if tail.next().is_some_and(|c| c.is_ascii_alphanumeric()) {
            return None;
        }
        id.push(c);
    } else if next.is_some_and(|c| c.is_ascii_alphanumeric()) {
        return None;
    }
    Some(id)
}

/// Every `NAME.md` citation in `text`, with the section that follows it (`section N`, `§N`, or for
/// `ALGORITHMS.md` a bare `N`).
fn citations(text: &str) -> Vec<Citation> {
    let mut found = Vec::new();
    for (at, _) in text.match_indices(".md") {
        let after = &text[at + 3..];
        if after.starts_with(|c: char| c.is_ascii_alphanumeric()) {
            continue;
        }
        let start = text[..at].rfind(|c: char| !is_name_char(c)).map_or(0, |i| i + 1);
        let file = &text[start..at + 3];
        if file.len() <= 3 || file.contains("://") || text[..start].ends_with("://") {
            continue;
        }
        let rest = after.trim_start_matches('`').trim_start();
        let section = if let Some(r) = rest.strip_prefix("section ").or_else(|| rest.strip_prefix("§")) {
            section_id(r.trim_start())
        } else if file.ends_with("ALGORITHMS.md") {
            section_id(rest)
        } else {
            None
        };
        found.push(Citation {
            file: file.to_owned(),
            section,
        });
    }
    found
}

/// The pitfall numbers cited in `text` ("pitfall 7", "pitfalls 1 and 2", "pitfalls 3, 4").
fn pitfalls(text: &str) -> Vec<u32> {
    let mut found = Vec::new();
    for (at, word) in text.match_indices("pitfall") {
        let mut rest = text[at + word.len()..]
            .strip_prefix('s')
            .unwrap_or(&text[at + word.len()..]);
        loop {
            rest = rest.trim_start();
            let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
            if digits.is_empty() {
                break;
            }
            found.push(digits.parse().expect("digits"));
            rest = &rest[digits.len()..];
            let sep = rest.trim_start();
            if let Some(r) = sep.strip_prefix("and ").or_else(|| sep.strip_prefix(',')) {
                rest = r;
            } else {
                break;
            }
        }
    }
    found
}

/// Where a cited name lives: as written from the root, else in `docs/` or at the root by its file name.
fn resolve(root: &Path, file: &str) -> Option<PathBuf> {
    let name = Path::new(file).file_name()?;
    [root.join(file), root.join("docs").join(name), root.join(name)]
        .into_iter()
        .find(|p| p.is_file())
}

/// The broken citations of `text` (from `origin`), as readable sentences.
fn problems(root: &Path, origin: &str, text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for c in citations(text) {
        let base = Path::new(&c.file)
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        if GENERATED.contains(&base) || c.file.starts_with("target/") {
            continue;
        }
        let Some(path) = resolve(root, &c.file) else {
            out.push(format!("{origin}: cites {}, which is not in the repository", c.file));
            continue;
        };
        if let Some(section) = &c.section {
            let doc = std::fs::read_to_string(&path).unwrap_or_default();
            if !outline(&doc).sections.contains(section) {
                out.push(format!(
                    "{origin}: cites {} section {section}, which has no such heading",
                    c.file
                ));
            }
        }
    }
    let cited = pitfalls(text);
    if !cited.is_empty() {
        let doc = std::fs::read_to_string(root.join("docs/ALGORITHMS.md")).unwrap_or_default();
        let items = outline(&doc).items_of_8;
        for n in cited.into_iter().filter(|n| !items.contains(n)) {
            out.push(format!(
                "{origin}: cites pitfall {n}, which docs/ALGORITHMS.md section 8 does not list"
            ));
        }
    }
    out
}

#[test]
fn every_cited_file_and_section_exists() {
    let root = root();
    let sources = sources(&root);
    let mut docs = documents(&root);
    docs.push(root.join("LICENSE"));
    assert!(
        sources.len() > 50,
        "found only {} sources under {}",
        sources.len(),
        root.display()
    );
    let mut all = Vec::new();
    // This file cites broken names on purpose, to test the checker.
    let own = root.join("xtask/tests/citations.rs");
    for path in sources.iter().chain(&docs).filter(|p| **p != own) {
        let text = std::fs::read_to_string(path).expect("readable");
        let text = if path.extension().is_some_and(|e| e == "rs") {
            comments(&text)
        } else {
            text.lines().collect::<Vec<_>>().join(" ")
        };
        let origin = path.strip_prefix(&root).unwrap_or(path).display().to_string();
        all.extend(problems(&root, &origin, &text));
    }
    assert!(all.is_empty(), "broken citations:\n{}", all.join("\n"));
}

#[test]
fn the_checker_finds_the_forms_in_use_and_catches_broken_ones() {
    let text = comments(
        "//! as `ALGORITHMS.md` section 4c says, and `ALGORITHMS.md` 4d, CONTRACTS.md section 2,\n\
         /// `ALGORITHMS.md`\n/// section 9 and `NOWHERE.md` and `ALGORITHMS.md §77z`; pitfalls 1 and 99, pitfall 7.\n\
         let s = \"// not.md section 5\";",
    );
    let found: Vec<(String, Option<String>)> = citations(&text).into_iter().map(|c| (c.file, c.section)).collect();
    let want = |f: &str, s: Option<&str>| (f.to_owned(), s.map(str::to_owned));
    assert_eq!(
        found,
        vec![
            want("ALGORITHMS.md", Some("4c")),
            want("ALGORITHMS.md", Some("4d")),
            want("CONTRACTS.md", Some("2")),
            want("ALGORITHMS.md", Some("9")),
            want("NOWHERE.md", None),
            want("ALGORITHMS.md", Some("77z")),
        ]
    );
    assert_eq!(pitfalls(&text), vec![1, 99, 7]);
    let broken = problems(&root(), "fake.rs", &text);
    assert!(
        broken.iter().any(|p| p.contains("NOWHERE.md, which is not")),
        "{broken:?}"
    );
    assert!(broken.iter().any(|p| p.contains("pitfall 99")), "{broken:?}");
    assert!(broken.iter().any(|p| p.contains("section 77z")), "{broken:?}");
    assert_eq!(broken.len(), 3, "{broken:?}");
    let bad_section = problems(&root(), "fake.rs", "`CONTRACTS.md` section 42 ");
    assert_eq!(bad_section.len(), 1, "{bad_section:?}");
}
