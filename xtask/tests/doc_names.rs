//! Tidy check of the names documents give (the citation check's sibling, `citations.rs`): in the `.md` files
//! under `docs/` and `fixtures/` and the root's `README.md`,
//!
//! - every path in a code span (`shape.rs`, `tree/validate.rs`, `bnb/`) must exist: in `ARCHITECTURE.md`
//!   under the crate whose section names it (`### crates/tpp-geom`), elsewhere anywhere in the repository,
//!   as written from the root or as the tail of a path;
//! - every item in a code span (`Rrtx::apply_toward`, `CostMatrix`, `tpp_geom::seal`: a `::` path, or a word
//!   of two or more capitalised parts) must be defined in the workspace's Rust sources, each part of it
//!   (a `fn`, type, trait, `const`, `mod`, variant or field of that name), unless it names something outside
//!   the workspace (`EXTERNAL`);
//! - every command (`da-tpp SUB --flag`, `cargo xtask SUB --flag`, `cargo run -p CRATE --example NAME`, in a
//!   code span or a fenced block) must name a subcommand and flags that its `--help` lists, and an example
//!   that exists. `da-tpp`'s help is rendered by clap from `tpp_supervisor::cli::Cli`, the text `da-tpp --help`
//!   prints; `cargo xtask`'s comes from running the xtask binary.
//!
//! No network: it reads files and runs `xtask --help` as a local process; it starts no networked node, so it
//! needs no network namespace (the ROS 2 names it accepts are only words in documents).

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use clap::CommandFactory;
use common::{documents, files, root, sources};

/// Names outside the workspace's Rust that documents cite as items or parts of items (OMPL's namespace, the
/// ROS messages and their DDS type names, Nav2's controller, the seeded generator of `rand_chacha`, Rust's
/// own, Python's and the Python package's own classes).
const EXTERNAL: [&str; 19] = [
    "ompl",
    "LaserScan",
    "ChaCha8Rng",
    "f64",
    "INFINITY",
    "NaN",
    "std",
    "BTreeMap",
    "RegulatedPurePursuitController",
    "pkg",
    "msg",
    "dds_",
    "Name_",
    "std_msgs",
    "String_",
    "KeyboardInterrupt",
    "InternalError",
    "TaskResult",
    "BadInput",
];

/// `da-tpp` subcommands built only with a cargo feature (`ros2`): the help this test renders, without the
/// feature, does not list them.
const FEATURE_SUBCOMMANDS: [&str; 2] = ["ros2", "sim-robot"];

/// Path prefixes of files that commands write at run time, never in the repository.
const WRITTEN: [&str; 3] = ["target/", "out/", "./"];

fn is_ident(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Every name the Rust sources define: what follows `fn`, `struct`, `enum`, `trait`, `type`, `const`,
/// `static`, `mod` or `macro_rules!`, and the first word of a line when `,`, `(`, `{` or `:` follows it (a
/// variant or a field).
fn definitions(sources: &[PathBuf]) -> BTreeSet<String> {
    const KEYWORDS: [&str; 9] = [
        "fn",
        "struct",
        "enum",
        "trait",
        "type",
        "const",
        "static",
        "mod",
        "macro_rules!",
    ];
    let mut out = BTreeSet::new();
    for path in sources {
        let text = std::fs::read_to_string(path).expect("readable source");
        for line in text.lines() {
            let words: Vec<&str> = line
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '!'))
                .filter(|w| !w.is_empty())
                .collect();
            for pair in words.windows(2) {
                if KEYWORDS.contains(&pair[0]) && is_ident(pair[1]) {
                    out.insert(pair[1].to_owned());
                }
            }
            let mut rest = line.trim_start();
            for vis in ["pub(crate) ", "pub(super) ", "pub "] {
                rest = rest.strip_prefix(vis).unwrap_or(rest);
            }
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            let after = rest[name.len()..].trim_start();
            if is_ident(&name) && after.starts_with([',', '(', '{', ':']) && !after.starts_with("::") {
                out.insert(name);
            }
        }
    }
    out
}

/// The library names of the workspace's crates (`tpp_geom` for `crates/tpp-geom`), the first part of a path.
fn crate_names(root: &Path) -> Vec<String> {
    let entries = std::fs::read_dir(root.join("crates")).expect("crates/ is readable");
    entries
        .filter_map(Result::ok)
        .filter(|e| e.path().join("Cargo.toml").is_file())
        .map(|e| e.file_name().to_string_lossy().replace('-', "_"))
        .collect()
}

/// A code span of a document, with the `###` heading it sits under and its line number.
struct Span {
    heading: String,
    line: usize,
    text: String,
}

/// The inline code spans outside fenced blocks, and the lines of the fenced blocks.
fn spans(markdown: &str) -> (Vec<Span>, Vec<(usize, String)>) {
    let (mut inline, mut fenced) = (Vec::new(), Vec::new());
    let (mut heading, mut in_fence) = (String::new(), false);
    for (i, line) in markdown.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            in_fence = !in_fence;
            continue;
        }
        if in_fence {
            fenced.push((i + 1, line.to_owned()));
            continue;
        }
        if line.starts_with('#') {
            heading = line.to_owned();
        }
        let parts: Vec<&str> = line.split('`').collect();
        for text in parts.iter().skip(1).step_by(2).take((parts.len() - 1) / 2) {
            inline.push(Span {
                heading: heading.clone(),
                line: i + 1,
                text: (*text).to_owned(),
            });
        }
    }
    (inline, fenced)
}

/// The parts of an item named by `text`, when it names one.
fn item_parts(text: &str) -> Option<Vec<&str>> {
    let text = text.strip_suffix("()").unwrap_or(text);
    if text.contains("::") {
        let parts: Vec<&str> = text.split("::").collect();
        return parts.iter().all(|p| is_ident(p)).then_some(parts);
    }
    let capitals = text.chars().filter(char::is_ascii_uppercase).count();
    let camel = is_ident(text) && text.starts_with(|c: char| c.is_ascii_uppercase()) && !text.contains('_');
    (camel && capitals >= 2 && text.chars().any(|c| c.is_ascii_lowercase())).then(|| vec![text])
}

/// True when `text` is a path a document means to exist: a source file, or a folder with a `/` in it.
fn is_path(text: &str) -> bool {
    let chars_ok = text
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/'));
    let sourcey = [".rs", ".js", ".css", ".sh", ".py"].iter().any(|e| text.ends_with(e));
    let folder = text.ends_with('/') && text.len() > 1;
    chars_ok && (sourcey || folder) && !text.starts_with(['-', '/']) && !WRITTEN.iter().any(|w| text.starts_with(w))
}

/// Every file and folder of the repository, relative to the root, folders ending in `/`.
fn tree(dir: &Path, root: &Path, out: &mut BTreeSet<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.filter_map(Result::ok) {
        let path = entry.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_owned();
        if name == "target" || name == ".git" {
            continue;
        }
        let rel = path
            .strip_prefix(root)
            .expect("under root")
            .to_string_lossy()
            .into_owned();
        if path.is_dir() {
            out.insert(format!("{rel}/"));
            tree(&path, root, out);
        } else {
            out.insert(rel);
        }
    }
}

/// True when `path` exists under `scope` (a folder relative to the root, `""` for the whole repository), as
/// written from the root or from the scope, or as the tail of a path there.
fn exists(all: &BTreeSet<String>, scope: &str, path: &str) -> bool {
    all.contains(path)
        || all
            .iter()
            .any(|p| p.starts_with(scope) && (p[scope.len()..] == *path || p.ends_with(&format!("/{path}"))))
}

/// The folder a heading of `ARCHITECTURE.md` scopes paths to (`### \`crates/tpp-geom\`` gives
/// `crates/tpp-geom/`), `""` for any other heading.
fn scope_of(doc: &str, heading: &str) -> String {
    let crate_dir = heading.strip_prefix("### `").and_then(|h| h.strip_suffix('`'));
    match crate_dir {
        Some(dir) if doc.ends_with("ARCHITECTURE.md") => format!("{dir}/"),
        _ => String::new(),
    }
}

/// The help texts commands are checked against, rendered or run once each.
struct Helps {
    xtask: BTreeMap<String, Option<String>>,
}

impl Helps {
    /// The help of `da-tpp SUB` (of `da-tpp` itself for `None`), `None` when there is no such subcommand.
    fn da_tpp(sub: Option<&str>) -> Option<String> {
        let mut cli = tpp_supervisor::cli::Cli::command();
        let cmd = match sub {
            None => &mut cli,
            Some(s) => cli.find_subcommand_mut(s)?,
        };
        Some(cmd.render_long_help().to_string())
    }

    /// The help of `cargo xtask SUB`, `None` when there is no such subcommand.
    fn xtask(&mut self, sub: &str) -> Option<String> {
        self.xtask
            .entry(sub.to_owned())
            .or_insert_with(|| {
                let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
                    .args([sub, "--help"])
                    .output()
                    .expect("the xtask binary runs");
                out.status
                    .success()
                    .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
            })
            .clone()
    }
}

/// The flags a command line passes (`--seed`, `-o`; `--flag=value` gives `--flag`).
fn flags<'a>(words: &[&'a str]) -> Vec<&'a str> {
    words
        .iter()
        .map(|w| w.trim_matches(|c| matches!(c, '[' | ']' | '(' | ')' | ',' | '\\')))
        .map(|w| w.split('=').next().unwrap_or(w))
        .filter(|w| {
            let name = w.trim_start_matches('-');
            w.starts_with('-') && w.len() - name.len() <= 2 && name.starts_with(|c: char| c.is_ascii_alphabetic())
        })
        .filter(|w| {
            w[w.len() - w.trim_start_matches('-').len()..]
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-')
        })
        .collect()
}

/// True when `help` lists `flag` (as a word: `--seed` is not found in `--seeds`).
fn lists(help: &str, flag: &str) -> bool {
    help.match_indices(flag).any(|(at, _)| {
        let after = help[at + flag.len()..].chars().next();
        let before = help[..at].chars().next_back();
        !after.is_some_and(|c| c.is_ascii_alphanumeric() || c == '-')
            && !before.is_some_and(|c| c == '-' || c.is_ascii_alphanumeric())
    })
}

/// The problems of one command line (already split at `&&`, `;` and comments).
fn check_command(line: &str, helps: &mut Helps, root: &Path) -> Vec<String> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let at = |w: &str| words.iter().position(|x| *x == w);
    let mut out = Vec::new();
    let sub_of = |from: usize| {
        words
            .get(from)
            .filter(|w| w.starts_with(|c: char| c.is_ascii_lowercase()))
            .copied()
    };
    if words.first() == Some(&"da-tpp") || (words.starts_with(&["cargo", "run"]) && at("da-tpp").is_some()) {
        let start = if words[0] == "da-tpp" {
            1
        } else {
            at("--").map_or(words.len(), |i| i + 1)
        };
        let sub = sub_of(start);
        if sub.is_some_and(|s| FEATURE_SUBCOMMANDS.contains(&s)) {
            return out;
        }
        match Helps::da_tpp(sub) {
            None => out.push(format!("`da-tpp {}` is not a subcommand", sub.unwrap_or_default())),
            Some(help) => {
                let rest = &words[start + usize::from(sub.is_some())..];
                for f in flags(rest).into_iter().filter(|f| !lists(&help, f)) {
                    out.push(format!(
                        "`da-tpp {}` has no flag {f} (its --help does not list it)",
                        sub.unwrap_or_default()
                    ));
                }
            }
        }
    } else if words.starts_with(&["cargo", "xtask"]) {
        let Some(sub) = sub_of(2) else { return out };
        match helps.xtask(sub) {
            None => out.push(format!("`cargo xtask {sub}` is not a subcommand")),
            Some(help) => {
                for f in flags(&words[3..]).into_iter().filter(|f| !lists(&help, f)) {
                    out.push(format!(
                        "`cargo xtask {sub}` has no flag {f} (its --help does not list it)"
                    ));
                }
            }
        }
    } else if let (Some(p), Some(e)) = (at("-p"), at("--example")) {
        let (Some(krate), Some(name)) = (words.get(p + 1), words.get(e + 1)) else {
            return out;
        };
        if !root.join(format!("crates/{krate}/examples/{name}.rs")).is_file() {
            out.push(format!("`{krate}` has no example {name}"));
        }
    }
    out
}

/// The command lines of a fenced line or a code span: split at `&&` and `;`, the comment dropped.
fn command_lines(text: &str) -> Vec<String> {
    let text = text.split(" #").next().unwrap_or(text);
    let text = text.trim_start().trim_start_matches("$ ");
    text.split("&&")
        .flat_map(|p| p.split(';'))
        .map(|p| p.trim().to_owned())
        .collect()
}

fn check_document(
    doc: &str,
    markdown: &str,
    defs: &BTreeSet<String>,
    all: &BTreeSet<String>,
    helps: &mut Helps,
) -> Vec<String> {
    let root = root();
    let mut out = Vec::new();
    let (inline, fenced) = spans(markdown);
    for span in &inline {
        let at = format!("{doc}:{}", span.line);
        if is_path(&span.text) {
            let scope = scope_of(doc, &span.heading);
            if !exists(all, &scope, &span.text) {
                out.push(format!(
                    "{at}: names `{}`, which is not under {}",
                    span.text,
                    if scope.is_empty() { "the repository" } else { &scope }
                ));
            }
        } else if let Some(parts) = item_parts(&span.text) {
            for part in parts.iter().filter(|p| !defs.contains(**p) && !EXTERNAL.contains(p)) {
                out.push(format!(
                    "{at}: names `{}`, and no Rust source defines `{part}`",
                    span.text
                ));
            }
        }
    }
    let commands = inline
        .iter()
        .map(|s| (s.line, s.text.clone()))
        .chain(fenced)
        .flat_map(|(line, text)| command_lines(&text).into_iter().map(move |c| (line, c)));
    for (line, command) in commands {
        out.extend(
            check_command(&command, helps, &root)
                .into_iter()
                .map(|p| format!("{doc}:{line}: {p}")),
        );
    }
    out
}

#[test]
fn every_name_a_document_gives_exists() {
    let root = root();
    let mut defs = definitions(&sources(&root));
    defs.extend(crate_names(&root));
    let mut all = BTreeSet::new();
    tree(&root, &root, &mut all);
    let docs = documents(&root);
    let mut helps = Helps { xtask: BTreeMap::new() };
    let mut problems = Vec::new();
    for path in &docs {
        let doc = path.strip_prefix(&root).unwrap_or(path).display().to_string();
        let text = std::fs::read_to_string(path).expect("readable document");
        problems.extend(check_document(&doc, &text, &defs, &all, &mut helps));
    }
    assert!(problems.is_empty(), "names that do not exist:\n{}", problems.join("\n"));
}

#[test]
fn the_checker_catches_missing_paths_items_flags_and_subcommands() {
    let root = root();
    let mut sources = Vec::new();
    files(&root.join("crates/tpp-geom/src"), "rs", &mut sources);
    let defs = definitions(&sources);
    assert!(defs.contains("Space") && defs.contains("influence_region") && defs.contains("Rect"));
    let mut all = BTreeSet::new();
    tree(&root, &root, &mut all);
    let mut helps = Helps { xtask: BTreeMap::new() };
    let doc = "### `crates/tpp-geom`\n`shape.rs`, `nowhere.rs`, `io/ros/`, `no/such/`, `Space::influence_region`, \
               `Space::no_such_fn`, `NoSuchType`, `world`\n\n\
               ```sh\nda-tpp plan w.toml --seed 1 --no-such-flag  # a comment --not-a-flag\n\
               da-tpp fly w.toml && cargo xtask bench --quick --seeds 3 --no-such\n\
               cargo run -p tpp-geom --example ros_map_queries\ncargo run -p tpp-geom --example nothing\n```\n";
    let found = check_document("docs/ARCHITECTURE.md", doc, &defs, &all, &mut helps);
    let has = |s: &str| found.iter().any(|p| p.contains(s));
    assert!(has("`nowhere.rs`, which is not under crates/tpp-geom/"), "{found:#?}");
    assert!(has("`no/such/`"), "{found:#?}");
    assert!(has("defines `no_such_fn`"), "{found:#?}");
    assert!(has("defines `NoSuchType`"), "{found:#?}");
    assert!(has("`da-tpp plan` has no flag --no-such-flag"), "{found:#?}");
    assert!(has("`da-tpp fly` is not a subcommand"), "{found:#?}");
    assert!(has("`cargo xtask bench` has no flag --no-such"), "{found:#?}");
    assert!(has("no example nothing"), "{found:#?}");
    assert_eq!(found.len(), 8, "{found:#?}");
    // A path another crate holds is not under this crate's section.
    let other = check_document(
        "docs/ARCHITECTURE.md",
        "### `crates/tpp-geom`\n`multi/relink.rs`\n",
        &defs,
        &all,
        &mut helps,
    );
    assert_eq!(other.len(), 1, "{other:?}");
    assert!(check_document("docs/ALGORITHMS.md", "`multi/relink.rs`\n", &defs, &all, &mut helps).is_empty());
}
