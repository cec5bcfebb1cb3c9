//! The numeric limits of `CONTRACTS.md` section 1, in one place, and the one way this crate reads a file.
//!
//! Every limit is checked before the work it bounds: file sizes before reading, image dimensions from
//! the header before decoding, the obstacle count of a map while its cells are merged, nesting depth of
//! a map YAML before it is parsed. Exceeding one is an error whose message names the limit.

use std::io::Read;
use std::path::Path;

use crate::math::Real;

/// The largest world file or map file (YAML or image) read: 256 MiB.
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// The most pixels an occupancy image may have (10^8).
pub const MAX_PIXELS: usize = 100_000_000;
/// The most obstacles a world may hold once its occupancy maps are converted (10^6).
pub const MAX_OBSTACLES: usize = 1_000_000;
/// The most vertices of one polygon obstacle (10^6).
pub const MAX_POLYGON_VERTICES: usize = 1_000_000;
/// The most landmarks of a world (10,000).
pub const MAX_LANDMARKS: usize = 10_000;
/// The most tasks of a world, over all landmarks (10^6).
pub const MAX_TASKS: usize = 1_000_000;
/// The largest `robot.sensor_rays` (100,000).
pub const MAX_SENSOR_RAYS: u32 = 100_000;
/// The largest `robot.scan_rate`, in scans per second (100).
pub const MAX_SCAN_RATE: Real = 100.0;
/// The smallest `cost.resolution`, in metres (1e-6).
pub const MIN_RESOLUTION: Real = 1e-6;
/// `cost.resolution` must also be at least the bounds' diagonal divided by this (10^7).
pub const MAX_SAMPLES_PER_DIAGONAL: Real = 1e7;
/// The deepest nesting of flow collections (`[`, `{`) in a map YAML (a ROS map needs 1).
pub const MAX_YAML_DEPTH: usize = 32;

/// The smallest `cost.resolution` allowed for a world whose bounds have diagonal `diagonal` metres.
pub fn min_resolution(diagonal: Real) -> Real {
    MIN_RESOLUTION.max(diagonal / MAX_SAMPLES_PER_DIAGONAL)
}

/// Reads the whole file at `path`, which must be a regular file of at most [`MAX_FILE_BYTES`].
///
/// The kind and size are checked with `stat` before the file is opened, so a FIFO, a directory or a
/// device such as `/dev/zero` is refused at once and never blocks; the read itself stops one byte past
/// the limit, so a file that grows while it is read is refused too. The error's text says what is
/// wrong in words ("it is a FIFO, not a regular file").
pub fn read_file(path: &Path) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    let kind = meta.file_type();
    if !kind.is_file() {
        return Err(std::io::Error::other(format!(
            "it is {}, not a regular file",
            describe_kind(&kind)
        )));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_big(meta.len()));
    }
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

fn too_big(len: u64) -> std::io::Error {
    std::io::Error::other(format!(
        "it has {len} bytes, more than the limit of {MAX_FILE_BYTES} bytes (256 MiB)"
    ))
}

fn describe_kind(kind: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_dir() {
        "a directory"
    } else if kind.is_fifo() {
        "a FIFO"
    } else if kind.is_char_device() {
        "a character device"
    } else if kind.is_block_device() {
        "a block device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

/// The deepest nesting of flow collections in YAML `text` (brackets inside quotes and comments do not
/// count), stopping as soon as it passes `limit`. Linear in the text.
pub fn yaml_flow_depth(text: &str, limit: usize) -> usize {
    let (mut depth, mut deepest) = (0usize, 0usize);
    let mut quote: Option<u8> = None;
    let mut comment = false;
    let mut prev = b'\n';
    for &b in text.as_bytes() {
        match (quote, comment) {
            (_, true) => comment = b != b'\n',
            (Some(q), _) => {
                if b == q {
                    quote = None;
                }
            }
            (None, false) => match b {
                b'"' | b'\'' => quote = Some(b),
                b'#' if prev.is_ascii_whitespace() => comment = true,
                b'[' | b'{' => {
                    depth += 1;
                    deepest = deepest.max(depth);
                    if deepest > limit {
                        return deepest;
                    }
                }
                b']' | b'}' => depth = depth.saturating_sub(1),
                _ => {}
            },
        }
        prev = b;
    }
    deepest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_files_are_refused_at_once() {
        let e = read_file(Path::new("/dev/zero")).unwrap_err();
        assert_eq!(e.to_string(), "it is a character device, not a regular file");
        let dir = tempfile::tempdir().unwrap();
        let e = read_file(dir.path()).unwrap_err();
        assert_eq!(e.to_string(), "it is a directory, not a regular file");
        let f = dir.path().join("w.toml");
        std::fs::write(&f, "x").unwrap();
        assert_eq!(read_file(&f).unwrap(), b"x");
    }

    #[test]
    fn flow_depth_ignores_quotes_and_comments() {
        assert_eq!(yaml_flow_depth("origin: [0, 0, 0]\n", 32), 1);
        assert_eq!(yaml_flow_depth("a: \"[[[\" # [[[[\nb: [[1]]\n", 32), 2);
        assert_eq!(yaml_flow_depth(&"[".repeat(100_000), 32), 33);
    }

    #[test]
    fn resolution_floor_grows_with_the_world() {
        assert_eq!(min_resolution(1.0), 1e-6);
        assert_eq!(min_resolution(1e3 * 2f64.sqrt()), 1e3 * 2f64.sqrt() / 1e7);
    }
}
