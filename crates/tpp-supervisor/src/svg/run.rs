//! Overlaying a simulated run, as the paper's Fig. 5 shows one: the initial plan (dashed), the path the robot
//! actually drove (solid, arrowed), the unknown obstacles the laser discovered (outlined), and where the
//! dynamic events happened: local corrections (`L1`, `L2`, ... in orange), global re-plans (`G1`, ... in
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::svg::{render_world, RenderOptions};
    use tpp_geom::point;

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
            },
        );
        let svg = scene.to_string();
        assert!(svg.contains("class=\"planned\"") && svg.contains("class=\"executed\""));
        assert!(svg.contains(">L1+G1<") || (svg.contains(">L1<") && svg.contains(">G1<")));
        assert!(svg.contains("obstacle-discovered"));
        assert!(svg.contains("obstacle-unknown"));
    }
}
