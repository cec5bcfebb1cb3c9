//! `simulate --html FILE`: one self-contained page that replays the run on a canvas (`CONTRACTS.md`
//! section 7). The script and style are `replay.js` and `replay.css` beside this file, included whole; the
//! data is one JSON block in the page. Nothing is fetched: the page opens from `file://` with no network.
//!
//! The data block holds the world (bounds, every obstacle with its `known` flag, landmarks and tasks), the
//! driven path and events of the trace as they are, the map changes and paths followed, and the scans
//! decimated for size: at most one every [`HTML_SCAN_PERIOD_S`] simulated seconds and
//! [`HTML_SCAN_BEAMS`] beams, ranges in centimetres.

use serde_json::{json, Value};
use tpp_geom::{Point, Real, Shape};

use super::Replay;

/// The page's style sheet.
const CSS: &str = include_str!("replay.css");
/// The page's script.
const JS: &str = include_str!("replay.js");

/// At most one scan per this many simulated seconds goes into the page.
pub const HTML_SCAN_PERIOD_S: Real = 1.0;
/// At most this many beams per scan go into the page.
pub const HTML_SCAN_BEAMS: usize = 90;

/// The page of a replay.
pub fn html_page(replay: &Replay<'_>) -> String {
    let data = page_data(replay).to_string().replace('<', "\\u003c");
    let title = escape(&replay.world.name);
    let mut page = String::with_capacity(data.len() + CSS.len() + JS.len() + 4096);
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n");
    page.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    page.push_str(&format!(
        "<title>da-tpp replay: {title}</title>\n<style>\n{CSS}</style></head>\n"
    ));
    page.push_str(&body_markup(&title));
    page.push_str("<script type=\"application/json\" id=\"replay-data\">");
    page.push_str(&data);
    page.push_str("</script>\n<script>\n");
    page.push_str(JS);
    page.push_str("</script>\n</body></html>\n");
    page
}

fn body_markup(title: &str) -> String {
    format!(
        r#"<body>
<header><b>{title}</b>
<button id="play" title="play / pause (space)">&#9654;</button>
<label>speed <select id="speed"><option>0.5</option><option selected>1</option><option>2</option><option>5</option><option>10</option><option>30</option></select>&times;</label>
<span id="clock">t = 0.0 s</span>
<output id="robot" data-t="0" data-x="0" data-y="0"></output>
<output id="events" data-count="0"></output>
</header>
<main><canvas id="map"></canvas>
<aside id="legend"></aside>
<div id="detail"></div></main>
<footer><div id="timeline"><div id="marks"></div>
<input id="scrub" type="range" min="0" max="1" step="0.01" value="0" aria-label="time"></div>
<div id="tip"></div></footer>
"#
    )
}

/// Three decimals of a metre and of a second are what the page draws; the driven path keeps six.
fn r3(v: Real) -> Value {
    json!((v * 1000.0).round() / 1000.0)
}

fn r6(v: Real) -> Value {
    json!((v * 1e6).round() / 1e6)
}

fn xy(p: Point) -> Value {
    json!([r3(p.x), r3(p.y)])
}

fn shape_data(shape: &Shape) -> Value {
    match shape {
        Shape::Rect { min, max } => json!({"r": [r3(min.x), r3(min.y), r3(max.x), r3(max.y)]}),
        Shape::Circle { center, radius } => json!({"c": [r3(center.x), r3(center.y), r3(*radius)]}),
        Shape::Polygon { points } => json!({"p": points.iter().map(|&p| xy(p)).collect::<Vec<_>>()}),
    }
}

fn page_data(replay: &Replay<'_>) -> Value {
    let world = replay.world;
    let b = world.bounds;
    let obstacles: Vec<Value> = world
        .obstacles
        .iter()
        .map(|o| json!({"k": o.known, "s": shape_data(&o.shape)}))
        .collect();
    let landmarks: Vec<Value> = world
        .landmarks
        .iter()
        .map(|l| json!({"n": l.name, "x": r3(l.at.x), "y": r3(l.at.y), "tasks": l.tasks}))
        .collect();
    let rect = |r: &super::Rect| json!([r3(r.min.x), r3(r.min.y), r3(r.max.x), r3(r.max.y)]);
    let map: Vec<Value> = replay
        .map_changes
        .iter()
        .map(|c| {
            json!({"t": r6(c.t), "o": c.obstacles,
                   "a": c.added.iter().map(rect).collect::<Vec<_>>(),
                   "r": c.removed.iter().map(rect).collect::<Vec<_>>()})
        })
        .collect();
    let plans: Vec<Value> = replay
        .plans
        .iter()
        .map(|p| json!({"t": r6(p.t), "p": p.path.iter().map(|&q| xy(q)).collect::<Vec<_>>()}))
        .collect();
    json!({
        "world": {
            "name": world.name, "bounds": [b.min.x, b.min.y, b.max.x, b.max.y],
            "radius": world.robot.radius, "range": world.robot.sensor_range,
            "obstacles": obstacles, "landmarks": landmarks,
            "start": world.landmark(world.mission.start).name,
            "goal": world.mission.goal.map(|g| world.landmark(g).name.clone()),
        },
        "path": flat_path(&replay.trace.executed_path),
        "events": replay.trace.events,
        "map": map,
        "plans": plans,
        "scans": scan_data(replay),
        "end": replay.end_time(),
        "summary": {
            "completed": replay.trace.completed, "collisions": replay.trace.collisions,
            "executed_cost": replay.trace.executed_cost, "executed_length": replay.trace.executed_length,
            "tasks_done": replay.trace.tasks_done, "tasks_total": replay.trace.tasks_total,
        },
    })
}

/// Largest distance, metres, between a driven-path point left out of the page and the robot's position
/// that linear interpolation between the points kept gives at its time.
pub const PATH_TOLERANCE_M: Real = 1e-7;
/// A run of left-out points is at most this long, so the check stays linear in the path.
const PATH_MAX_RUN: usize = 256;

/// The driven path `[t, x, y]` as one flat list `t0, x0, y0, t1, ...`, without the points that lie
/// (within [`PATH_TOLERANCE_M`], at their own time) on the straight motion between their kept
/// neighbours: the robot drives straight at constant speed for most of a mission, so most of the
/// trace's points are such, and the page parses far fewer numbers (first frame, issue 15). The first
/// and last points are always kept; positions interpolated from the page differ from those interpolated
/// from the trace by at most the tolerance.
pub fn flat_path(path: &[Vec<Real>]) -> Vec<Real> {
    let mut kept: Vec<usize> = Vec::new();
    let mut anchor = 0;
    for k in 1..path.len() {
        let next = k + 1;
        let droppable = next < path.len()
            && k - anchor < PATH_MAX_RUN
            && (anchor + 1..=k).all(|m| on_motion(&path[anchor], &path[next], &path[m]));
        if !droppable {
            kept.push(anchor);
            anchor = k;
        }
    }
    if !path.is_empty() {
        kept.push(anchor);
    }
    kept.iter().flat_map(|&k| path[k][..3].iter().copied()).collect()
}

/// True when `p` is within [`PATH_TOLERANCE_M`] of where the straight motion from `a` to `b` is at
/// `p`'s time (times in order, `a` before `b`).
fn on_motion(a: &[Real], b: &[Real], p: &[Real]) -> bool {
    let span = b[0] - a[0];
    if span.is_nan() || span <= 0.0 || p[0] < a[0] || p[0] > b[0] {
        return false;
    }
    let s = (p[0] - a[0]) / span;
    let (x, y) = (a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]));
    (x - p[1]).hypot(y - p[2]) <= PATH_TOLERANCE_M
}

/// Standard base64 (RFC 4648, with padding) of `bytes`.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (k, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[((n >> shift) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decimated scans: `{t, x, y, a0, da, r}` with `r` the kept beams' ranges in centimetres (-1: no hit)
/// as base64 of little-endian 16-bit integers, which the page decodes only for the scan it draws.
fn scan_data(replay: &Replay<'_>) -> Vec<Value> {
    let mut out = Vec::new();
    let mut next = Real::NEG_INFINITY;
    for s in &replay.scans {
        if s.t + 1e-9 < next {
            continue;
        }
        next = s.t + HTML_SCAN_PERIOD_S;
        let step = s.ranges.len().div_ceil(HTML_SCAN_BEAMS).max(1);
        let ranges: Vec<u8> = s
            .ranges
            .iter()
            .step_by(step)
            .flat_map(|&r| {
                let cm = if r.is_finite() {
                    (f64::from(r) * 100.0).round().clamp(0.0, f64::from(i16::MAX)) as i16
                } else {
                    -1
                };
                cm.to_le_bytes()
            })
            .collect();
        out.push(json!({"t": r6(s.t), "x": r3(s.origin.x), "y": r3(s.origin.y),
            "a0": s.angle_min, "da": s.angle_increment * step as Real, "r": base64(&ranges)}));
    }
    out
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(&[0xff, 0xfe, 0x00]), "//4A");
    }

    /// Linear interpolation of a flat `t, x, y` path at `t`.
    fn at(flat: &[Real], t: Real) -> (Real, Real) {
        let k = flat
            .chunks(3)
            .position(|p| p[0] > t)
            .unwrap_or(flat.len() / 3)
            .clamp(1, flat.len() / 3 - 1);
        let (a, b) = (&flat[3 * (k - 1)..3 * k], &flat[3 * k..3 * k + 3]);
        let s = ((t - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0);
        (a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]))
    }

    #[test]
    fn the_flat_path_keeps_every_position_within_the_tolerance() {
        // Straight at 1 m/s, a hold, a turn, an arc: ticks of 0.1 s.
        let mut path = Vec::new();
        for k in 0..=100 {
            path.push(vec![k as Real * 0.1, k as Real * 0.1, 0.0]);
        }
        for k in 1..=10 {
            path.push(vec![10.0 + k as Real * 0.1, 10.0, 0.0]);
        }
        for k in 1..=200 {
            let a = k as Real * 0.01;
            path.push(vec![11.0 + k as Real * 0.1, 10.0 + a.sin(), 1.0 - a.cos()]);
        }
        let flat = flat_path(&path);
        let kept = flat.len() / 3;
        // The straight run and the hold shrink to their ends; every arc point is off the chords by more
        // than the tolerance (sagitta 5e-5 m) and stays.
        assert!((200..=205).contains(&kept), "{kept} of {}", path.len());
        assert_eq!(&flat[..3], &path[0][..]);
        assert_eq!(&flat[flat.len() - 3..], &path[path.len() - 1][..]);
        for p in &path {
            let (x, y) = at(&flat, p[0]);
            assert!((x - p[1]).hypot(y - p[2]) <= 2.0 * PATH_TOLERANCE_M, "at t = {}", p[0]);
        }
        assert!(flat_path(&[]).is_empty());
        assert_eq!(flat_path(&[vec![0.0, 1.0, 2.0]]), vec![0.0, 1.0, 2.0]);
    }

    #[test]
    fn names_are_escaped_and_scripts_cannot_end_early() {
        assert_eq!(escape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
        let v = json!({"n": "</script><b>"}).to_string().replace('<', "\\u003c");
        assert!(!v.contains("</script>"));
        let back: Value = serde_json::from_str(&v).unwrap();
        assert_eq!(back["n"], "</script><b>");
    }
}
