//! Where a view goes: checked before the run (a folder, a missing or read-only folder, the world file
//! itself are refused) and written whole or not at all (a temporary file beside it, renamed over it).
//!
//! Kept behind these two calls so that a shared atomic writer can replace them.

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Why an output path cannot take a view: one sentence naming the path.
pub fn check_output(path: &Path, world: &Path, what: &str) -> Result<(), String> {
    let shown = path.display();
    if path.is_dir() {
        return Err(format!("the {what} output {shown} is a folder, not a file"));
    }
    if let (Ok(a), Ok(b)) = (path.canonicalize(), world.canonicalize()) {
        if a == b {
            return Err(format!("the {what} output {shown} is the world file itself"));
        }
    }
    let parent = parent_of(path);
    if !parent.is_dir() {
        return Err(format!(
            "the {what} output {shown} cannot be written: its folder {} does not exist",
            parent.display()
        ));
    }
    if let Ok(meta) = std::fs::metadata(path) {
        if meta.permissions().readonly() {
            return Err(format!("the {what} output {shown} is not writable"));
        }
    }
    // A probe file tells whether the folder takes new files (permissions alone miss read-only mounts).
    let probe = temp_path(path, "probe");
    match std::fs::File::create(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(format!("the {what} output {shown} is not writable: {e}")),
    }
}

/// Writes `bytes` to `path` whole: into a temporary file beside it, then renamed over it.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_path(path, "tmp");
    let result = std::fs::File::create(&tmp).and_then(|mut f| {
        f.write_all(bytes)?;
        f.sync_all()
    });
    match result.and_then(|()| std::fs::rename(&tmp, path)) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn temp_path(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    parent_of(path).join(format!(".{name}.{}.{tag}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_missing_folders_and_the_world_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let world = dir.path().join("w.toml");
        std::fs::write(&world, "x").unwrap();
        assert!(check_output(dir.path(), &world, "HTML")
            .unwrap_err()
            .contains("is a folder"));
        assert!(check_output(&world, &world, "HTML").unwrap_err().contains("world file"));
        let missing = dir.path().join("no/such/out.html");
        assert!(check_output(&missing, &world, "HTML")
            .unwrap_err()
            .contains("does not exist"));
        let fine = dir.path().join("out.html");
        check_output(&fine, &world, "HTML").unwrap();
        write_atomic(&fine, b"hello").unwrap();
        assert_eq!(std::fs::read(&fine).unwrap(), b"hello");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }
}
