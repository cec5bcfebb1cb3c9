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
        "path": replay.trace.executed_path,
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

/// Decimated scans: `{t, x, y, a0, da, r}` with `r` the kept beams' ranges in centimetres (-1: no hit).
fn scan_data(replay: &Replay<'_>) -> Vec<Value> {
    let mut out = Vec::new();
    let mut next = Real::NEG_INFINITY;
    for s in &replay.scans {
        if s.t + 1e-9 < next {
            continue;
        }
        next = s.t + HTML_SCAN_PERIOD_S;
        let step = s.ranges.len().div_ceil(HTML_SCAN_BEAMS).max(1);
        let ranges: Vec<i64> = s
            .ranges
            .iter()
            .step_by(step)
            .map(|&r| {
                if r.is_finite() {
                    (f64::from(r) * 100.0).round() as i64
                } else {
                    -1
                }
            })
            .collect();
        out.push(json!({"t": r6(s.t), "x": r3(s.origin.x), "y": r3(s.origin.y),
            "a0": s.angle_min, "da": s.angle_increment * step as Real, "r": ranges}));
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
    fn names_are_escaped_and_scripts_cannot_end_early() {
        assert_eq!(escape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
        let v = json!({"n": "</script><b>"}).to_string().replace('<', "\\u003c");
        assert!(!v.contains("</script>"));
        let back: Value = serde_json::from_str(&v).unwrap();
        assert_eq!(back["n"], "</script><b>");
    }
}
