//! Overlaying a simulated run, as the paper's Fig. 5 shows one: the initial plan (dashed), the path the robot
//! actually drove (solid, arrowed), the unknown obstacles the laser discovered (outlined), the sensed cells
//! as the robot knew them at the end (dark, filled), where the moving obstacles went (dotted purple tracks,
//! a ring where each was when the run ended), and where the dynamic events happened: local corrections (`L1`, `L2`, ... in orange), global re-plans (`G1`, ... in
//! red), and obstacle detections (small blue dots at the robot's position).
//!
//! The world underneath comes from [`super::render_world`], which already draws the unknown obstacles in
//! their own colour (blue).

use tpp_geom::{Point, Shape, World};

use super::plan::MovePath;
use super::{z, Color, MarkerStyle, Style, SvgScene, Swatch};
use crate::sim::trace::{Event, EventKind};

/// Colour of the initial plan.
pub const PLANNED_COLOR: Color = Color::rgb(67, 160, 71);
/// Colour of the driven path.
pub const EXECUTED_COLOR: Color = Color::rgb(183, 28, 28);
/// Colour of local corrections.
pub const LOCAL_COLOR: Color = Color::rgb(239, 108, 0);
/// Colour of global re-plans.
pub const GLOBAL_COLOR: Color = Color::rgb(198, 40, 40);
/// Colour of obstacle detections and of discovered obstacles' outlines.
pub const DETECTED_COLOR: Color = Color::rgb(13, 71, 161);
/// Colour of the sensed cells on the robot's map at the end.
pub const SENSED_COLOR: Color = Color::rgb(38, 50, 56);
/// Colour of the moving obstacles' tracks.
pub const MOVER_COLOR: Color = Color::rgb(123, 31, 162);

/// What a run drawing shows.
#[derive(Clone, Copy, Debug)]
pub struct RunOverlay<'a> {
    /// The moves of the initial plan.
    pub planned: &'a [MovePath],
    /// The driven path.
    pub executed: &'a [Point],
    /// The run's events (those with a position are marked).
    pub events: &'a [Event],
    /// Indices of the discovered obstacles in `world.obstacles`.
    pub discovered: &'a [usize],
    /// The sensed cells (merged rectangles) on the robot's map at the end of the run.
    pub sensed: &'a [Shape],
    /// Per moving obstacle, the pieces of its track over the run (a piece ends where it left the world).
    pub movers: &'a [Vec<Vec<Point>>],
}

fn event_marker(color: Color, radius: f64, class: &str) -> MarkerStyle {
    MarkerStyle {
        radius,
        dot: Style::fill(color).with_stroke(Color::WHITE, 1.0),
        font_size: 11.0,
        bold: true,
        label_color: color,
        class: Some(class.to_string()),
    }
}

/// Draws `run` over `scene` (a drawing of `world`), with legend lines for what it shows.
pub fn draw_run(scene: &mut SvgScene, world: &World, run: &RunOverlay<'_>) {
    let outline = Style::stroke(DETECTED_COLOR, 2.5).with_class("obstacle-discovered");
    let layer = scene.layer("discovered", z::OBSTACLES + 1);
    for &k in run.discovered {
        let Some(o) = world.obstacles.get(k) else {
            continue;
        };
        match &o.shape {
            Shape::Rect { min, max } => layer.rect(*min, *max, &outline),
            Shape::Circle { center, radius } => layer.circle(*center, *radius, &outline),
            Shape::Polygon { points } => layer.polygon(points, &outline),
        };
    }
    draw_perception(scene, run);
    let planned = Style::stroke(PLANNED_COLOR, 2.0).dashed(6.0, 4.0).with_class("planned");
    for m in run.planned {
        scene.layer("planned", z::PATHS).polyline(&m.path, &planned);
    }
    let executed = Style::stroke(EXECUTED_COLOR, 2.5).with_arrow().with_class("executed");
    if run.executed.len() >= 2 {
        scene.layer("executed", z::PATHS + 1).polyline(run.executed, &executed);
    }
    let local = event_marker(LOCAL_COLOR, 5.0, "event local-correction");
    let global = event_marker(GLOBAL_COLOR, 6.5, "event global-replan");
    let detected = event_marker(DETECTED_COLOR, 3.0, "event obstacle-detected");
    let marked = |kind: EventKind| {
        run.events
            .iter()
            .filter(move |e| e.kind == kind)
            .filter_map(|e| e.position.map(|[x, y]| tpp_geom::point(x, y)))
    };
    let globals: Vec<Point> = marked(EventKind::GlobalReplan).collect();
    let locals: Vec<Point> = marked(EventKind::LocalCorrection).collect();
    let detections: Vec<Point> = marked(EventKind::ObstacleDetected).collect();
    // Global re-plans first, so the smaller local-correction dots stay visible on top of them; a local
    // correction that led to a global re-plan at the same spot is named in the re-plan's label.
    let layer = scene.layer("events", z::ANNOTATIONS);
    for (k, &at) in globals.iter().enumerate() {
        let label = match locals.iter().rposition(|&l| l == at) {
            Some(i) => format!("L{}+G{}", i + 1, k + 1),
            None => format!("G{}", k + 1),
        };
        layer.marker(at, Some(&label), &global);
    }
    for (i, &at) in locals.iter().enumerate() {
        let label = format!("L{}", i + 1);
        let shown = if globals.contains(&at) {
            None
        } else {
            Some(label.as_str())
        };
        layer.marker(at, shown, &local);
    }
    for &at in &detections {
        layer.marker(at, None, &detected);
    }
    if !run.planned.is_empty() {
        scene.add_legend(Swatch::Line(planned), "initial plan");
    }
    if run.executed.len() >= 2 {
        scene.add_legend(Swatch::Line(executed), "driven path");
    }
    if !run.discovered.is_empty() {
        scene.add_legend(Swatch::Area(outline), "unknown obstacle, discovered");
    }
    if !detections.is_empty() {
        scene.add_legend(Swatch::Dot(detected), "obstacle detected (robot position)");
    }
    if !locals.is_empty() {
        scene.add_legend(Swatch::Dot(local), "local correction (L)");
    }
    if !globals.is_empty() {
        scene.add_legend(Swatch::Dot(global), "global re-plan (G)");
    }
}

/// Draws the sensed cells at the end and the movers' tracks (each piece dotted, a ring at its last point),
/// with their legend lines.
fn draw_perception(scene: &mut SvgScene, run: &RunOverlay<'_>) {
    let sensed = Style::fill(SENSED_COLOR)
        .with_fill_opacity(0.85)
        .with_class("sensed-cell");
    let layer = scene.layer("sensed", z::OBSTACLES + 2);
    layer.set_crisp_edges(true);
    for shape in run.sensed {
        if let Shape::Rect { min, max } = shape {
            layer.rect(*min, *max, &sensed);
        }
    }
    let track = Style::stroke(MOVER_COLOR, 2.0)
        .dashed(2.0, 3.0)
        .with_class("mover-track");
    let ring = MarkerStyle {
        radius: 4.0,
        dot: Style::fill(Color::WHITE).with_stroke(MOVER_COLOR, 2.0),
        font_size: 10.0,
        bold: false,
        label_color: MOVER_COLOR,
        class: Some("mover-end".to_string()),
    };
    let layer = scene.layer("movers", z::PATHS - 1);
    for pieces in run.movers {
        for piece in pieces {
            if piece.len() >= 2 {
                layer.polyline(piece, &track);
            }
        }
        if let Some(&end) = pieces.last().and_then(|p| p.last()) {
            layer.marker(end, None, &ring);
        }
    }
    if !run.sensed.is_empty() {
        scene.add_legend(Swatch::Area(sensed), "sensed cells at the end");
    }
    if run.movers.iter().any(|m| !m.is_empty()) {
        scene.add_legend(Swatch::Line(track), "moving obstacle's track");
    }
}

/// Where each moving obstacle of `world` went from time 0 to `until`, sampled every `step` seconds: per mover,
/// the pieces of its track while it was present.
pub fn mover_tracks(world: &World, until: f64, step: f64) -> Vec<Vec<Vec<Point>>> {
    let truth = tpp_geom::TrueWorld::new(world);
    let mut tracks: Vec<Vec<Vec<Point>>> = vec![Vec::new(); truth.mover_count()];
    let mut open = vec![false; truth.mover_count()];
    let samples = (until.max(0.0) / step.max(1e-3)).ceil() as usize;
    for k in 0..=samples {
        let t = (k as f64 * step).min(until.max(0.0));
        for (m, at) in truth.mover_positions(t).into_iter().enumerate() {
            match at {
                Some(p) if open[m] => tracks[m].last_mut().expect("an open piece").push(p),
                Some(p) => {
                    tracks[m].push(vec![p]);
                    open[m] = true;
                }
                None => open[m] = false,
            }
        }
    }
    tracks
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::svg::{render_world, RenderOptions};
    use tpp_geom::point;

    #[test]
    fn mover_tracks_follow_the_route_and_break_while_absent() {
        let world = tpp_geom::parse_world(
            "[bounds]\nmin = [0, 0]\nmax = [20, 10]\n[[obstacles]]\nshape = \"circle\"\ncenter = [2, 2]\nradius = 0.5\nknown = false\nroute = [[2, 2], [12, 2]]\nspeed = 1.0\npresent = [0, 4]\n[[landmarks]]\nname = \"a\"\nat = [2, 8]\n[mission]\nstart = \"a\"\n",
            std::path::Path::new("m.toml"),
        )
        .unwrap();
        let tracks = mover_tracks(&world, 6.0, 1.0);
        assert_eq!(tracks.len(), 1);
        assert_eq!(tracks[0].len(), 1, "one piece: present from 0 until 4");
        let piece = &tracks[0][0];
        assert_eq!(piece.first(), Some(&point(2.0, 2.0)));
        assert!((piece.last().unwrap().x - 5.0).abs() < 1e-9, "{piece:?}");
    }

    #[test]
    fn draws_paths_events_and_discoveries() {
        let world = tpp_geom::parse_world(
            r#"
            [bounds]
            min = [0.0, 0.0]
            max = [20.0, 10.0]
            [[obstacles]]
            shape = "circle"
            center = [10.0, 5.0]
            radius = 1.0
            known = false
            [[landmarks]]
            name = "base"
            at = [2.0, 5.0]
            [mission]
            start = "base"
            "#,
            std::path::Path::new("run.toml"),
        )
        .unwrap();
        let mut scene = render_world(&world, &RenderOptions::default());
        let planned = [MovePath {
            from: "base".into(),
            to: "base".into(),
            path: vec![point(2.0, 5.0), point(18.0, 5.0)],
        }];
        let executed = [point(2.0, 5.0), point(10.0, 8.0), point(18.0, 5.0)];
        let events = [
            Event::new(1.0, EventKind::ObstacleDetected).at_position(point(2.0, 5.0)),
            Event::new(1.0, EventKind::LocalCorrection).at_position(point(2.0, 5.0)),
            Event::new(2.0, EventKind::GlobalReplan).at_position(point(6.0, 6.0)),
            Event::new(3.0, EventKind::ActionDone),
        ];
        draw_run(
            &mut scene,
            &world,
            &RunOverlay {
                planned: &planned,
                executed: &executed,
                events: &events,
                discovered: &[0],
                sensed: &[Shape::Rect {
                    min: point(9.0, 4.0),
                    max: point(9.2, 4.6),
                }],
                movers: &[vec![vec![point(3.0, 2.0), point(6.0, 2.0)]]],
            },
        );
        let svg = scene.to_string();
        assert!(svg.contains("sensed-cell") && svg.contains("mover-track") && svg.contains("mover-end"));
        assert!(svg.contains("class=\"planned\"") && svg.contains("class=\"executed\""));
        assert!(svg.contains(">L1+G1<") || (svg.contains(">L1<") && svg.contains(">G1<")));
        assert!(svg.contains("obstacle-discovered"));
        assert!(svg.contains("obstacle-unknown"));
    }
}
