//! Helpers the tidy tests share: the workspace root and the files under a folder.

use std::path::{Path, PathBuf};

/// The workspace root (the folder that holds `xtask/`).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

/// Every file under `dir` ending in `ext`, skipping `target` and `.git` folders, in a sorted order.
pub fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "target" && n != ".git") {
                files(&path, ext, out);
            }
        } else if path.extension().is_some_and(|e| e == ext) {
            out.push(path);
        }
    }
}

/// The workspace's Rust sources: every `.rs` file under `crates/` and `xtask/`.
pub fn sources(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    files(&root.join("crates"), "rs", &mut out);
    files(&root.join("xtask"), "rs", &mut out);
    files(&root.join("python").join("src"), "rs", &mut out);
    out
}

/// The workspace's documents: the `.md` files under `docs/` and `fixtures/`, and the root's `README.md`.
pub fn documents(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    files(&root.join("docs"), "md", &mut out);
    files(&root.join("fixtures"), "md", &mut out);
    out.push(root.join("README.md"));
    out
}
