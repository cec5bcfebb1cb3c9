//! Decoding the map image: PGM/PPM (binary `P5`/`P6` and ASCII `P2`/`P3`, any maxval, comments in the
//! header) and PNG (gray, gray + alpha, RGB, RGBA, palette; 8 or 16 bits, low bit depths expanded).
//!
//! The format is recognised from the file's first bytes, not its name. Samples are kept as integers with
//! their maximum (`maxval` of a PNM, 255 or 65535 for PNG) so the pixel rules can scale them to the
//! 0..255 range ROS works in.

use std::path::Path;

use super::RosMapError;

/// The most pixels a map image may have (10^8, a 10 000 x 10 000 map), checked from the header before
/// any allocation (the same constant as [`crate::io::limits::MAX_PIXELS`]).
pub use crate::io::limits::MAX_PIXELS;

/// The most bytes a decoded PNG may take (512 MiB: a 10^8-pixel gray + alpha map at 16 bits is 400 MB).
pub const MAX_PNG_BYTES: usize = 512 << 20;

/// A decoded image, rows from the top as in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Samples per pixel: 1 (gray), 2 (gray + alpha), 3 (RGB) or 4 (RGBA).
    pub channels: usize,
    /// The value of a full-intensity sample (and of an opaque alpha).
    pub max: u16,
    /// `width * height * channels` samples, row-major from the top-left pixel.
    pub samples: Vec<u16>,
}

impl Image {
    /// True when the last channel is alpha (2 or 4 channels).
    pub fn has_alpha(&self) -> bool {
        self.channels == 2 || self.channels == 4
    }

    /// The samples of pixel (`column`, `row`), row 0 at the top.
    pub fn pixel(&self, column: usize, row: usize) -> &[u16] {
        let start = (row * self.width + column) * self.channels;
        &self.samples[start..start + self.channels]
    }
}

/// The size and sample format of an image, known from its header before any pixel is decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Header {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Samples per pixel: 1 (gray), 2 (gray + alpha), 3 (RGB) or 4 (RGBA).
    pub channels: usize,
    /// The value of a full-intensity sample (and of an opaque alpha).
    pub max: u16,
}

impl Header {
    /// True when the last channel is alpha (2 or 4 channels).
    pub fn has_alpha(&self) -> bool {
        self.channels == 2 || self.channels == 4
    }
}

/// Decodes the image `bytes` read from `file`.
pub fn decode(bytes: &[u8], file: &Path) -> Result<Image, RosMapError> {
    let mut samples = Vec::new();
    let header = decode_rows(bytes, file, &mut |h, _, row| {
        if samples.is_empty() {
            samples.reserve_exact(h.width * h.height * h.channels);
        }
        samples.extend_from_slice(row);
    })?;
    Ok(Image {
        width: header.width,
        height: header.height,
        channels: header.channels,
        max: header.max,
        samples,
    })
}

/// Decodes the image `bytes` read from `file` one row at a time: `on_row(header, r, samples)` gets
/// row `r` (0 at the top) as `width * channels` samples, rows in order. Nothing of the size of the
/// image is allocated here beyond what the PNG decoder needs for one frame, so a caller that turns
/// each row into cells at once needs one byte per pixel (issue 14: a 10^8-pixel RGBA map took 1.2 GB
/// as a whole image of 16-bit samples). On an error some rows may have been given already.
pub fn decode_rows(
    bytes: &[u8],
    file: &Path,
    on_row: &mut dyn FnMut(&Header, usize, &[u16]),
) -> Result<Header, RosMapError> {
    let bad = |reason: String| RosMapError::Image {
        file: file.to_path_buf(),
        reason,
    };
    match bytes {
        [0x89, b'P', b'N', b'G', ..] => decode_png(bytes, file, on_row),
        [b'P', kind @ (b'2' | b'3' | b'5' | b'6'), ..] => decode_pnm(bytes, *kind, file, on_row),
        [b'P', kind @ (b'1' | b'4' | b'7'), ..] => Err(bad(format!(
            "P{} images are not supported; use a PGM (P2 or P5), PPM (P3 or P6) or PNG image",
            *kind as char
        ))),
        [] => Err(bad("the file is empty; expected a PGM, PPM or PNG image".into())),
        _ => Err(bad("not a PGM, PPM or PNG image (unrecognised first bytes)".into())),
    }
}

fn check_size(width: usize, height: usize, file: &Path) -> Result<usize, RosMapError> {
    if width == 0 || height == 0 {
        return Err(RosMapError::Image {
            file: file.to_path_buf(),
            reason: format!("the image is {width} x {height} pixels; it must not be empty"),
        });
    }
    match width.checked_mul(height) {
        Some(n) if n <= MAX_PIXELS => Ok(n),
        _ => Err(RosMapError::TooLarge {
            file: file.to_path_buf(),
            what: format!("the image is {width} x {height} pixels, more than the limit of {MAX_PIXELS} pixels"),
        }),
    }
}

/// Header and data tokens of a PNM file: whitespace-separated, `#` comments to the end of the line.
struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Tokens<'a> {
    fn skip_space_and_comments(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if b == b'#' {
                while self.bytes.get(self.pos).is_some_and(|&c| c != b'\n' && c != b'\r') {
                    self.pos += 1;
                }
            } else if b.is_ascii_whitespace() {
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// The next unsigned decimal number, or `None` at the end or on a non-digit.
    fn number(&mut self) -> Option<u64> {
        self.skip_space_and_comments();
        let start = self.pos;
        while self.bytes.get(self.pos).is_some_and(u8::is_ascii_digit) {
            self.pos += 1;
        }
        if start == self.pos {
            return None;
        }
        // Digits only, so parsing fails only on overflow.
        std::str::from_utf8(&self.bytes[start..self.pos]).ok()?.parse().ok()
    }
}

fn decode_pnm(
    bytes: &[u8],
    kind: u8,
    file: &Path,
    on_row: &mut dyn FnMut(&Header, usize, &[u16]),
) -> Result<Header, RosMapError> {
    let bad = |reason: &str| RosMapError::Image {
        file: file.to_path_buf(),
        reason: reason.to_string(),
    };
    let mut t = Tokens { bytes, pos: 2 };
    let width = t.number().ok_or_else(|| bad("the PNM header has no valid width"))?;
    let height = t.number().ok_or_else(|| bad("the PNM header has no valid height"))?;
    let maxval = t.number().ok_or_else(|| bad("the PNM header has no valid maxval"))?;
    if !(1..=65535).contains(&maxval) {
        return Err(bad(&format!("the PNM maxval is {maxval}; it must be in [1, 65535]")));
    }
    let (width, height) = (
        usize::try_from(width).unwrap_or(usize::MAX),
        usize::try_from(height).unwrap_or(usize::MAX),
    );
    let pixels = check_size(width, height, file)?;
    let channels = if kind == b'3' || kind == b'6' { 3 } else { 1 };
    let header = Header {
        width,
        height,
        channels,
        max: maxval as u16,
    };
    let (count, row_len) = (pixels * channels, width * channels);
    let mut row: Vec<u16> = Vec::with_capacity(row_len);
    let mut next_sample = pnm_samples(t, kind, maxval, count, file)?;
    for r in 0..height {
        row.clear();
        for k in r * row_len..(r + 1) * row_len {
            let v = next_sample(k)?;
            if v > header.max {
                return Err(bad(&format!("sample {k} is {v}, above the maxval {maxval}")));
            }
            row.push(v);
        }
        on_row(&header, r, &row);
    }
    Ok(header)
}

/// Reads sample `k` of a PNM body (binary for kinds 5 and 6, ASCII otherwise) after the header that `t`
/// has read; checks first that the file can hold `count` samples.
fn pnm_samples<'a>(
    mut t: Tokens<'a>,
    kind: u8,
    maxval: u64,
    count: usize,
    file: &'a Path,
) -> Result<SampleReader<'a>, RosMapError> {
    let bad = |reason: &str| RosMapError::Image {
        file: file.to_path_buf(),
        reason: reason.to_string(),
    };
    Ok(if kind == b'5' || kind == b'6' {
        // Exactly one whitespace byte separates the header from the binary samples.
        if !t.bytes.get(t.pos).is_some_and(u8::is_ascii_whitespace) {
            return Err(bad(
                "the PNM header does not end in a whitespace byte before the pixels",
            ));
        }
        let data = &t.bytes[t.pos + 1..];
        let wide = maxval > 255;
        let need = count * if wide { 2 } else { 1 };
        if data.len() < need {
            return Err(bad(&format!(
                "the pixel data is truncated: {need} bytes expected, {} found",
                data.len()
            )));
        }
        if wide {
            Box::new(move |k| Ok(u16::from_be_bytes([data[2 * k], data[2 * k + 1]])))
        } else {
            Box::new(move |k| Ok(u16::from(data[k])))
        }
    } else {
        // Every ASCII sample takes at least two bytes (a digit and a separator): a header that promises
        // more samples than the file can hold is truncated, and is rejected before any allocation.
        let rest = t.bytes.len() - t.pos;
        if count > rest / 2 + 1 {
            return Err(bad(&format!(
                "the ASCII pixel data is truncated: {count} samples expected in {rest} bytes"
            )));
        }
        Box::new(move |k| match t.number() {
            Some(v) => Ok(v.min(u64::from(u16::MAX)) as u16),
            None => Err(RosMapError::Image {
                file: file.to_path_buf(),
                reason: format!("the ASCII pixel data ends or breaks after {k} of {count} samples"),
            }),
        })
    })
}

/// Reads one sample of an image body by its index, or says why it cannot.
type SampleReader<'a> = Box<dyn FnMut(usize) -> Result<u16, RosMapError> + 'a>;

fn decode_png(
    bytes: &[u8],
    file: &Path,
    on_row: &mut dyn FnMut(&Header, usize, &[u16]),
) -> Result<Header, RosMapError> {
    let bad = |reason: String| RosMapError::Image {
        file: file.to_path_buf(),
        reason,
    };
    let png_err = |e: png::DecodingError| bad(format!("invalid png: {}", super::lowercase_first(&e.to_string())));
    let limits = png::Limits { bytes: MAX_PNG_BYTES };
    let mut decoder = png::Decoder::new_with_limits(bytes, limits);
    // Palettes become RGB(A), tRNS becomes alpha, 1/2/4-bit gray is scaled to 8 bits.
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(png_err)?;
    let (width, height) = {
        let info = reader.info();
        (info.width as usize, info.height as usize)
    };
    check_size(width, height, file)?;
    let (color, depth) = reader.output_color_type();
    let channels = match color {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err(bad("the palette of the png could not be expanded".into())),
    };
    let size = reader.output_buffer_size();
    if size > MAX_PNG_BYTES {
        return Err(RosMapError::TooLarge {
            file: file.to_path_buf(),
            what: format!("the decoded png needs {size} bytes, more than the {MAX_PNG_BYTES} allowed"),
        });
    }
    let wide = depth == png::BitDepth::Sixteen;
    let header = Header {
        width,
        height,
        channels,
        max: if wide { u16::MAX } else { 255 },
    };
    let mut buf = vec![0u8; size];
    let frame = reader.next_frame(&mut buf).map_err(png_err)?;
    let row_len = width * channels * if wide { 2 } else { 1 };
    let mut samples = Vec::with_capacity(width * channels);
    let mut rows = 0;
    // `line_size` is positive for a non-empty image; `max(1)` keeps `chunks` from panicking regardless.
    for row in buf.chunks(frame.line_size.max(1)).take(height) {
        let row = row
            .get(..row_len)
            .ok_or_else(|| bad("a png row is shorter than the image width".into()))?;
        samples.clear();
        if wide {
            samples.extend(row.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])));
        } else {
            samples.extend(row.iter().map(|&b| u16::from(b)));
        }
        on_row(&header, rows, &samples);
        rows += 1;
    }
    if rows != height {
        return Err(bad("the png has fewer rows than its height".into()));
    }
    Ok(header)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_pgm_with_comments_and_maxval() {
        let text = b"P2\n# made by hand\n3 2 # width height\n15\n0 15 7\n# mid-data comment\n15 0 3\n";
        let img = decode(text, Path::new("m.pgm")).unwrap();
        assert_eq!((img.width, img.height, img.channels, img.max), (3, 2, 1, 15));
        assert_eq!(img.samples, vec![0, 15, 7, 15, 0, 3]);
        assert_eq!(img.pixel(2, 1), &[3]);
    }

    #[test]
    fn binary_pgm_8_and_16_bit() {
        let mut bytes = b"P5 2 1 255\n".to_vec();
        bytes.extend([0u8, 254]);
        let img = decode(&bytes, Path::new("m.pgm")).unwrap();
        assert_eq!(img.samples, vec![0, 254]);
        let mut wide = b"P5\n2 1\n1000\n".to_vec();
        wide.extend([0x03, 0xE8, 0x00, 0x01]);
        let img = decode(&wide, Path::new("m.pgm")).unwrap();
        assert_eq!((img.max, img.samples.clone()), (1000, vec![1000, 1]));
    }

    #[test]
    fn broken_pnm_is_an_error_not_a_panic() {
        for bytes in [
            &b"P5 2 2 255\n\x00"[..],
            b"P5 2 2",
            b"P2 2 2 255 1 2 3",
            b"P5 0 2 255\n",
            b"P5 99999999999 99999999999 255\n",
            b"P2 1 1 7 9",
            b"P5 1 1 70000\n\x00\x00",
            b"GIF89a",
            b"",
        ] {
            assert!(decode(bytes, Path::new("x")).is_err(), "{bytes:?}");
        }
    }
}
