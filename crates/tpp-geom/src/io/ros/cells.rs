//! From pixels to occupancy values (`-1` unknown, `0` free, `1..=100` occupied to some degree), exactly as
//! ROS map_server does it, in the three variants of [`Semantics`].
//!
//! ROS 1 (`map_server/src/image_loader.cpp`, noetic), the default:
//! - gray = the mean of the colour channels; in trinary mode an alpha channel is averaged in too;
//! - with `negate`, gray = 255 - gray; then `p = (255 - gray) / 255`;
//! - trinary: `p > occupied_thresh` is 100, `p < free_thresh` is 0, anything else -1;
//! - scale: the same ends; a fully transparent pixel (alpha 0) is -1; in between
//!   `1 + 98 (p - free) / (occ - free)`, truncated;
//! - raw: the gray value itself, truncated, wrapping through `int8` above 127.
//!
//! Nav2 (`nav2_map_server/src/map_io.cpp` before the April 2025 rewrite): the mean is over red, green
//! and blue (a gray pixel counts three times), plus alpha in trinary mode; `p = gray / 255`, or
//! `1 - gray / 255` without `negate`; the same strict comparisons; scale mode makes every pixel with
//! alpha below full -1 and writes `rint(100 (p - free) / (occ - free))`; raw mode ignores `negate` and
//! writes `round(gray)` when it is in 0..=100, else -1.
//!
//! Nav2 from April 2025 (PR #5071): comparisons become inclusive (`>=` occupied, `<=` free, free wins
//! when both hold) and alpha below full is unknown in trinary mode too. That loader converts colour to
//! gray with GraphicsMagick's weighting; here colour pixels are averaged as in the older loaders (gray
//! images, the usual case, are exact).
//!
//! Notes on the alpha channel: GraphicsMagick's `alphaQuantum()` is an opacity (0 = opaque), so the
//! `MaxRGB - alphaQuantum()` that Nav2 averages in is the ordinary alpha, as in ROS 1. ROS 1 also reads
//! the last byte of an RGB pixel without alpha as "alpha" (the blue channel, a bug); here an image
//! without an alpha channel is opaque in every variant. 16-bit and non-255-maxval images are scaled to
//! 0..255 first (`gray = 255 * sample / max`, in floating point).

use super::image::{Header, Image};
use super::{MapMetadata, MapMode, Semantics};

/// The occupancy value of the pixel with samples `px` (gray, gray + alpha, RGB or RGBA, with `max` the
/// full intensity; `has_alpha` says whether the last sample is alpha) under `meta`'s mode, negate and
/// thresholds and the rules of `semantics`.
///
/// ```
/// use std::path::PathBuf;
/// use tpp_geom::io::ros::{cells::cell_value, MapMetadata, MapMode, Semantics};
///
/// let meta = MapMetadata {
///     image: PathBuf::from("map.pgm"),
///     resolution: 0.05,
///     origin: [0.0, 0.0, 0.0],
///     negate: false,
///     occupied_thresh: 0.65,
///     free_thresh: 0.196,
///     mode: MapMode::Trinary,
/// };
/// // The map saver's three grays: occupied, free, unknown.
/// assert_eq!(cell_value(&[0], 255, false, &meta, Semantics::Ros1), 100);
/// assert_eq!(cell_value(&[254], 255, false, &meta, Semantics::Ros1), 0);
/// assert_eq!(cell_value(&[205], 255, false, &meta, Semantics::Ros1), -1);
/// ```
pub fn cell_value(px: &[u16], max: u16, has_alpha: bool, meta: &MapMetadata, semantics: Semantics) -> i8 {
    // Multiply first: exact whenever the scaled value is a whole number (every 8-bit image, and 16-bit
    // samples that are multiples of 257).
    let s = |k: usize| f64::from(px[k]) * 255.0 / f64::from(max);
    let colour_channels = if has_alpha { px.len() - 1 } else { px.len() };
    let alpha = if has_alpha { s(px.len() - 1) } else { 255.0 };
    match semantics {
        Semantics::Ros1 => ros1(px.len(), colour_channels, &s, alpha, meta),
        Semantics::Nav2 | Semantics::Nav2Inclusive => nav2(colour_channels, &s, alpha, has_alpha, meta, semantics),
    }
}

fn ros1(n: usize, colour_channels: usize, s: &impl Fn(usize) -> f64, alpha: f64, meta: &MapMetadata) -> i8 {
    let avg_channels = if meta.mode == MapMode::Trinary {
        n
    } else {
        colour_channels
    };
    let sum: f64 = (0..avg_channels).map(s).sum();
    let mut avg = sum / avg_channels as f64;
    if meta.negate {
        avg = 255.0 - avg;
    }
    if meta.mode == MapMode::Raw {
        // C++ assigns the double to an int (truncation), then stores it in an int8 (wrapping).
        return (avg as i64).rem_euclid(256) as u8 as i8;
    }
    let p = (255.0 - avg) / 255.0;
    if p > meta.occupied_thresh {
        100
    } else if p < meta.free_thresh {
        0
    } else if meta.mode == MapMode::Trinary || alpha < 1.0 {
        -1
    } else {
        let ratio = (p - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
        (1.0 + 98.0 * ratio) as i8
    }
}

fn nav2(
    colour_channels: usize,
    s: &impl Fn(usize) -> f64,
    alpha: f64,
    has_alpha: bool,
    meta: &MapMetadata,
    semantics: Semantics,
) -> i8 {
    // GraphicsMagick gives a gray pixel as three equal channels.
    let colours: Vec<f64> = if colour_channels == 1 {
        vec![s(0); 3]
    } else {
        (0..colour_channels).map(s).collect()
    };
    let inclusive = semantics == Semantics::Nav2Inclusive;
    let mut sum: f64 = colours.iter().sum();
    let mut count = colours.len() as f64;
    if meta.mode == MapMode::Trinary && has_alpha && !inclusive {
        sum += alpha;
        count += 1.0;
    }
    let shade = sum / count / 255.0;
    if meta.mode == MapMode::Raw {
        let v = (shade * 255.0).round();
        return if (0.0..=100.0).contains(&v) { v as i8 } else { -1 };
    }
    let p = if meta.negate { shade } else { 1.0 - shade };
    let transparent = alpha < 255.0;
    if inclusive {
        if transparent {
            return -1;
        }
        if p <= meta.free_thresh {
            return 0;
        }
        if p >= meta.occupied_thresh {
            return 100;
        }
    } else {
        if meta.mode == MapMode::Scale && transparent {
            return -1;
        }
        if meta.occupied_thresh < p {
            return 100;
        }
        if p < meta.free_thresh {
            return 0;
        }
    }
    match meta.mode {
        MapMode::Scale => {
            let ratio = (p - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
            (ratio * 100.0).round_ties_even() as i8
        }
        _ => -1,
    }
}

/// The occupancy values of every cell, row 0 at the bottom (ROS's row flip: cell `(i, j)` is pixel
/// column `i`, row `height - 1 - j`).
pub(crate) fn cell_values(image: &Image, meta: &MapMetadata, semantics: Semantics) -> Vec<i8> {
    let mut cells = Vec::with_capacity(image.width * image.height);
    for j in 0..image.height {
        let row = image.height - 1 - j;
        for i in 0..image.width {
            cells.push(cell_value(
                image.pixel(i, row),
                image.max,
                image.has_alpha(),
                meta,
                semantics,
            ));
        }
    }
    cells
}

/// Writes the occupancy values of image row `r` (0 at the top; `samples` as
/// [`super::image::decode_rows`] gives them) into `cells`, the grid's values row-major from the bottom
/// row, with the same row flip as [`cell_values`].
pub(crate) fn fill_row(
    cells: &mut [i8],
    header: &Header,
    r: usize,
    samples: &[u16],
    meta: &MapMetadata,
    semantics: Semantics,
) {
    let j = header.height - 1 - r;
    let out = &mut cells[j * header.width..(j + 1) * header.width];
    // Maps are runs of a few grays: a pixel equal to the one before has its value (10^8 pixels of a
    // large map otherwise spend most of the load in `cell_value`).
    let mut last: Option<(&[u16], i8)> = None;
    for (cell, px) in out.iter_mut().zip(samples.chunks_exact(header.channels)) {
        let value = match last {
            Some((prev, v)) if prev == px => v,
            _ => cell_value(px, header.max, header.has_alpha(), meta, semantics),
        };
        last = Some((px, value));
        *cell = value;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn meta(mode: MapMode, negate: bool) -> MapMetadata {
        MapMetadata {
            image: PathBuf::from("m.pgm"),
            resolution: 0.05,
            origin: [0.0, 0.0, 0.0],
            negate,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode,
        }
    }

    #[test]
    fn saver_values_in_trinary_under_every_semantics() {
        for sem in [Semantics::Ros1, Semantics::Nav2, Semantics::Nav2Inclusive] {
            let m = meta(MapMode::Trinary, false);
            assert_eq!(cell_value(&[0], 255, false, &m, sem), 100, "{sem:?}");
            assert_eq!(cell_value(&[254], 255, false, &m, sem), 0, "{sem:?}");
            // 205 gives p = 0.19608, just above 0.196: unknown under both comparison rules.
            assert_eq!(cell_value(&[205], 255, false, &m, sem), -1, "{sem:?}");
        }
    }

    #[test]
    fn thresholds_strict_in_ros1_inclusive_in_nav2_2025() {
        // p exactly 0.6 with gray 102: strict `>` says unknown, inclusive `>=` says occupied.
        let mut m = meta(MapMode::Trinary, false);
        m.occupied_thresh = 0.6;
        assert_eq!(cell_value(&[102], 255, false, &m, Semantics::Ros1), -1);
        assert_eq!(cell_value(&[102], 255, false, &m, Semantics::Nav2), -1);
        assert_eq!(cell_value(&[102], 255, false, &m, Semantics::Nav2Inclusive), 100);
    }

    #[test]
    fn negate_swaps_meaning() {
        let m = meta(MapMode::Trinary, true);
        assert_eq!(cell_value(&[255], 255, false, &m, Semantics::Ros1), 100);
        assert_eq!(cell_value(&[0], 255, false, &m, Semantics::Ros1), 0);
        assert_eq!(cell_value(&[255], 255, false, &m, Semantics::Nav2), 100);
    }

    #[test]
    fn scale_mode_in_between_values() {
        let m = meta(MapMode::Scale, false);
        // gray 128: p = 0.49804; ratio = (p - 0.196) / 0.454 = 0.6653.
        assert_eq!(cell_value(&[128], 255, false, &m, Semantics::Ros1), 66);
        assert_eq!(cell_value(&[128], 255, false, &m, Semantics::Nav2), 67);
        // Transparency: ROS 1 only alpha 0, Nav2 anything below 255.
        assert_eq!(cell_value(&[128, 0], 255, true, &m, Semantics::Ros1), -1);
        assert_eq!(cell_value(&[128, 200], 255, true, &m, Semantics::Ros1), 66);
        assert_eq!(cell_value(&[128, 200], 255, true, &m, Semantics::Nav2), -1);
    }

    #[test]
    fn trinary_averages_alpha_in() {
        let m = meta(MapMode::Trinary, false);
        // Opaque black gray+alpha: ROS 1 averages (0 + 255) / 2 -> p = 0.5, unknown.
        assert_eq!(cell_value(&[0, 255], 255, true, &m, Semantics::Ros1), -1);
        // Nav2 averages (0 + 0 + 0 + 255) / 4 -> p = 0.75, occupied.
        assert_eq!(cell_value(&[0, 255], 255, true, &m, Semantics::Nav2), 100);
        // Nav2 2025: no averaging; opaque black is occupied, translucent is unknown.
        assert_eq!(cell_value(&[0, 255], 255, true, &m, Semantics::Nav2Inclusive), 100);
        assert_eq!(cell_value(&[0, 254], 255, true, &m, Semantics::Nav2Inclusive), -1);
    }

    #[test]
    fn raw_mode() {
        let m = meta(MapMode::Raw, false);
        assert_eq!(cell_value(&[0], 255, false, &m, Semantics::Ros1), 0);
        assert_eq!(cell_value(&[100], 255, false, &m, Semantics::Ros1), 100);
        assert_eq!(cell_value(&[255], 255, false, &m, Semantics::Ros1), -1);
        assert_eq!(cell_value(&[200], 255, false, &m, Semantics::Ros1), -56);
        assert_eq!(cell_value(&[200], 255, false, &m, Semantics::Nav2), -1);
        let neg = meta(MapMode::Raw, true);
        assert_eq!(cell_value(&[255], 255, false, &neg, Semantics::Ros1), 0);
        assert_eq!(cell_value(&[255], 255, false, &neg, Semantics::Nav2), -1);
    }

    #[test]
    fn maxval_is_normalised() {
        let m = meta(MapMode::Trinary, false);
        assert_eq!(cell_value(&[15], 15, false, &m, Semantics::Ros1), 0);
        assert_eq!(cell_value(&[0], 15, false, &m, Semantics::Ros1), 100);
        assert_eq!(cell_value(&[65535], 65535, false, &m, Semantics::Ros1), 0);
    }
}
