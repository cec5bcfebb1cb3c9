//! Output files: never one of the inputs, never half-written.
//!
//! - [`register_input`] records (device, inode) of every file a command reads (the world file is
//!   registered by [`super::load::load_world_arg`]); [`write_atomic`] refuses to write over any of
//!   them, whatever the spelling of the path (`./w.toml`, a symlink, a hard link).
//! - [`check_outputs`] makes the same check, and refuses a directory or a folder that cannot be written
//!   to, before the work starts, so that a command fails at once rather than after planning.
//! - [`write_atomic`] writes to a temporary file in the same folder and renames it into place when it is
//!   complete, inside [`crate::interrupt::critical`]: a crash or a Ctrl-C never leaves half a file. The
//!   file gets the mode a plain create gives (0666 less the umask for a new file, 0644 under the usual
//!   umask; an existing file keeps its mode), not the temporary file's private 0600.

use std::io::Write;
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::CliError;

/// Every input file read so far, with its (device, inode) when it was registered.
static INPUTS: Mutex<Vec<(PathBuf, (u64, u64))>> = Mutex::new(Vec::new());

fn identity(path: &Path) -> Option<(u64, u64)> {
    // `metadata` follows symlinks: the identity of the file the path finally names.
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

fn inputs() -> std::sync::MutexGuard<'static, Vec<(PathBuf, (u64, u64))>> {
    INPUTS.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// True when `id` is the identity of a registered input that still exists (an inode number is reused
/// once its file is deleted).
fn is_input(id: (u64, u64)) -> bool {
    inputs()
        .iter()
        .any(|(p, known)| *known == id && identity(p) == Some(id))
}

/// Records `path` as an input of this run: no output may be written over it.
pub fn register_input(path: &Path) {
    if let Some(id) = identity(path) {
        let mut list = inputs();
        if !list.iter().any(|(_, known)| *known == id) {
            list.push((path.to_path_buf(), id));
        }
    }
}

/// True when `path` is `-` (stdout).
fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// The folder an output file goes to (`.` for a bare file name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Refuses (bad input, exit 2) an output that names the same file as an input (by device and inode, so
/// `./w.toml` and a link to it count), two outputs that are one file, a directory, or a file in a folder
/// that does not exist or cannot be written to. `inputs` are registered as by [`register_input`]; `-`
/// (stdout) is always allowed as an output.
///
/// # Errors
/// The first offending output, in one sentence.
pub fn check_outputs(inputs: &[&Path], outputs: &[&Path]) -> Result<(), CliError> {
    for input in inputs {
        register_input(input);
    }
    let mut seen: Vec<(u64, u64)> = Vec::new();
    for out in outputs.iter().filter(|p| !is_stdout(p)) {
        check_one(out)?;
        if let Some(id) = identity(out) {
            if seen.contains(&id) {
                return Err(CliError::bad_input(format!(
                    "{} is given as two outputs; give each output its own file",
                    out.display()
                )));
            }
            seen.push(id);
        }
    }
    Ok(())
}

fn check_one(out: &Path) -> Result<(), CliError> {
    let shown = out.display();
    if let Ok(meta) = std::fs::metadata(out) {
        if meta.is_dir() {
            return Err(CliError::bad_input(format!(
                "the output {shown} is a directory; give a file name"
            )));
        }
        if is_input((meta.dev(), meta.ino())) {
            return Err(CliError::bad_input(format!(
                "the output {shown} is the same file as an input; give another file name"
            )));
        }
        if !meta.is_file() {
            return Err(CliError::bad_input(format!(
                "the output {shown} is not a regular file; give a file name"
            )));
        }
    }
    let dir = folder_of(out);
    match std::fs::metadata(&dir) {
        Ok(m) if m.is_dir() => {}
        _ => {
            return Err(CliError::bad_input(format!(
                "cannot write {shown}: the folder {} does not exist",
                dir.display()
            )))
        }
    }
    // Whether the folder takes a new file is known only by trying (permissions, read-only mounts).
    tempfile::Builder::new()
        .prefix(".da-tpp-check-")
        .tempfile_in(&dir)
        .map(drop)
        .map_err(|e| {
            CliError::bad_input(format!(
                "cannot write {shown}: the folder {} does not take new files ({})",
                dir.display(),
                super::common::lowercase_first(&e.to_string())
            ))
        })
}

/// Writes `bytes` to `path` (`-` for stdout) whole or not at all: to a temporary file in the same folder,
/// renamed over `path` when complete. `path` must pass [`check_outputs`] against the inputs registered
/// so far (bad input otherwise).
///
/// # Errors
/// Bad input (exit 2) for a forbidden output, a failure (exit 1) naming the file when it cannot be
/// written.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    if is_stdout(path) {
        let _whole = crate::interrupt::critical();
        let mut out = std::io::stdout().lock();
        return out
            .write_all(bytes)
            .and_then(|()| out.flush())
            .map_err(|e| CliError::failure(format!("cannot write to stdout: {e}")));
    }
    check_outputs(&[], &[path])?;
    let fail = |e: std::io::Error| {
        CliError::failure(format!(
            "cannot write {}: {}",
            path.display(),
            super::common::lowercase_first(&e.to_string())
        ))
    };
    let _whole = crate::interrupt::critical();
    // The mode a plain create gives: an existing file keeps its own; a new one gets 0666 less the umask
    // (the temporary file is opened with 0666, which open(2) masks), not tempfile's private 0600.
    let kept = std::fs::metadata(path)
        .ok()
        .filter(std::fs::Metadata::is_file)
        .map(|m| m.permissions());
    let mut tmp = tempfile::Builder::new()
        .prefix(".da-tpp-")
        .suffix(".tmp")
        .permissions(std::fs::Permissions::from_mode(NEW_FILE_MODE))
        .tempfile_in(folder_of(path))
        .map_err(fail)?;
    if let Some(mode) = kept {
        tmp.as_file().set_permissions(mode).map_err(fail)?;
    }
    tmp.write_all(bytes).and_then(|()| tmp.flush()).map_err(fail)?;
    tmp.persist(path).map_err(|e| fail(e.error))?;
    Ok(())
}

/// The mode a new output file is opened with, before the umask: what `File::create` uses.
const NEW_FILE_MODE: u32 = 0o666;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_input_is_never_overwritten_whatever_its_spelling() {
        let dir = tempfile::tempdir().unwrap();
        let world = dir.path().join("w.toml");
        std::fs::write(&world, "original").unwrap();
        register_input(&world);
        let alias = dir.path().join(".").join("w.toml");
        let e = write_atomic(&alias, b"svg").unwrap_err();
        assert_eq!(e.code, 2);
        assert!(e.message.contains("same file as an input"), "{}", e.message);
        std::fs::hard_link(&world, dir.path().join("link.toml")).unwrap();
        assert!(write_atomic(&dir.path().join("link.toml"), b"svg").is_err());
        assert_eq!(std::fs::read_to_string(&world).unwrap(), "original");
    }

    /// The process umask, read without changing it (Linux's `/proc/self/status`).
    fn umask() -> u32 {
        let status = std::fs::read_to_string("/proc/self/status").unwrap();
        let line = status.lines().find(|l| l.starts_with("Umask:")).unwrap();
        u32::from_str_radix(line["Umask:".len()..].trim(), 8).unwrap()
    }

    #[test]
    fn outputs_get_the_mode_of_a_plain_create() {
        let dir = tempfile::tempdir().unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let plain = dir.path().join("plain.html");
        std::fs::File::create(&plain).unwrap();
        let out = dir.path().join("run.html");
        write_atomic(&out, b"<html/>").unwrap();
        assert_eq!(mode(&out), 0o666 & !umask());
        assert_eq!(mode(&out), mode(&plain), "the mode File::create gives");
        // An existing output keeps its mode, as a plain create (which truncates) keeps it.
        std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&out, b"<html></html>").unwrap();
        assert_eq!(mode(&out), 0o640);
        assert_eq!(std::fs::read(&out).unwrap(), b"<html></html>");
    }

    #[test]
    fn outputs_are_written_whole_and_directories_refused() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("plan.svg");
        write_atomic(&out, b"<svg/>").unwrap();
        write_atomic(&out, b"<svg></svg>").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"<svg></svg>");
        let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(leftovers, 1, "no temporary file is left behind");
        let e = check_outputs(&[], &[dir.path()]).unwrap_err();
        assert!(e.message.contains("is a directory"), "{}", e.message);
        let e = check_outputs(&[], &[&dir.path().join("no/such/plan.svg")]).unwrap_err();
        assert!(e.message.contains("does not exist"), "{}", e.message);
        let e = check_outputs(&[], &[&out, &dir.path().join("./plan.svg")]).unwrap_err();
        assert!(e.message.contains("two outputs"), "{}", e.message);
    }
}
