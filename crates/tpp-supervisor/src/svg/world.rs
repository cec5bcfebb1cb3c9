//! Drawing a [`World`]: bounds, known and unknown obstacles, landmarks, and optionally a heat map of the
//! clearance cost `c = 1 / delta^2` of the robot's map.
//!
//! Known obstacles are grey; unknown ones (found only by the sensor) blue, translucent, with a dashed
//! outline, class `obstacle-unknown`. Landmarks are red dots labelled with their names; the mission's
//! start (and goal) is a larger orange dot with a bold label. The heat map samples the exact clearance of
//! the known obstacles at the centre of each cell of a coarse grid and colours `log10(c)` from pale (cheap)
//! to dark (dear); cells where the robot does not fit take the darkest colour. It lies under the obstacles.

use tpp_geom::cost::state_cost_from_clearance;
use tpp_geom::{point, ObstacleSet, Real, Shape, Space, World};

use super::{z, Color, MarkerStyle, Style, SvgScene, Swatch};

/// What [`render_world`] draws.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Width of the map in pixels (default 800).
    pub width_px: Real,
    /// Draw the heat map of the clearance cost (default false).
    pub heatmap: bool,
    /// Heat-map cells along the longer side of the bounds (default 120; clamped to [1, 1000]).
    pub heatmap_cells: u32,
    /// Draw the world's name above the map (default true).
    pub title: bool,
    /// Draw the legend (default true).
    pub legend: bool,
    /// Draw the scale bar (default true).
    pub scale_bar: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width_px: 800.0,
            heatmap: false,
            heatmap_cells: 120,
            title: true,
            legend: true,
            scale_bar: true,
        }
    }
}

/// Grey of known obstacles.
pub const KNOWN_FILL: Color = Color::rgb(158, 158, 158);
/// Outline of known obstacles.
pub const KNOWN_STROKE: Color = Color::rgb(97, 97, 97);
/// Blue of unknown obstacles.
pub const UNKNOWN_FILL: Color = Color::rgb(33, 150, 243);
/// Outline of unknown obstacles.
pub const UNKNOWN_STROKE: Color = Color::rgb(13, 71, 161);

/// The heat-map ramp, cheap to dear.
pub const HEAT_RAMP: [Color; 5] = [
    Color::rgb(255, 255, 229),
    Color::rgb(254, 227, 145),
    Color::rgb(254, 153, 41),
    Color::rgb(204, 76, 2),
    Color::rgb(102, 37, 6),
];

/// Heat-map colours are quantised to this many levels (so runs of equal colour merge into one rectangle).
const HEAT_LEVELS: Real = 48.0;
/// Costs at or above `1 / HEAT_DELTA_MIN^2` take the darkest colour.
const HEAT_DELTA_MIN: Real = 0.1;

/// The style of known obstacles (class `obstacle-known`).
pub fn known_style() -> Style {
    Style::fill(KNOWN_FILL)
        .with_stroke(KNOWN_STROKE, 1.0)
        .with_class("obstacle obstacle-known")
}

/// The style of unknown obstacles (class `obstacle-unknown`): blue, translucent, dashed outline.
pub fn unknown_style() -> Style {
    Style::fill(UNKNOWN_FILL)
        .with_fill_opacity(0.45)
        .with_stroke(UNKNOWN_STROKE, 1.5)
        .dashed(4.0, 3.0)
        .with_class("obstacle obstacle-unknown")
}

/// Draws `world` as options say, into layers `heatmap`, `bounds`, `obstacles` and `landmarks` at the
/// standard depths of [`z`].
pub fn render_world(world: &World, options: &RenderOptions) -> SvgScene {
    let mut scene = SvgScene::new(world.bounds, options.width_px);
    if options.title {
        scene.set_title(&world.name);
    }
    scene.set_scale_bar(options.scale_bar);
    if options.heatmap {
        draw_heatmap(&mut scene, world, options.heatmap_cells.clamp(1, 1000));
    }
    scene.layer("bounds", z::BOUNDS).rect(
        world.bounds.min,
        world.bounds.max,
        &Style::stroke(Color::BLACK, 2.0).with_class("bounds"),
    );
    let (known, unknown) = (known_style(), unknown_style());
    let layer = scene.layer("obstacles", z::OBSTACLES);
    // Known obstacles first, so the unknown ones (drawn translucent) stay visible where they overlap.
    for obstacle in world.known_obstacles().chain(world.unknown_obstacles()) {
        let style = if obstacle.known { &known } else { &unknown };
        match &obstacle.shape {
            Shape::Rect { min, max } => layer.rect(*min, *max, style),
            Shape::Circle { center, radius } => layer.circle(*center, *radius, style),
            Shape::Polygon { points } => layer.polygon(points, style),
        };
    }
    let start = world.mission.start;
    let goal = world.mission.goal;
    let layer = scene.layer("landmarks", z::LANDMARKS);
    for id in world.landmark_ids() {
        let landmark = world.landmark(id);
        let style = if id == start || Some(id) == goal {
            MarkerStyle::base()
        } else {
            MarkerStyle::landmark()
        };
        layer.marker(landmark.at, Some(&landmark.name), &style);
    }
    if options.legend {
        add_world_legend(&mut scene, world, options.heatmap);
    }
    scene
}

fn add_world_legend(scene: &mut SvgScene, world: &World, heatmap: bool) {
    if world.known_obstacles().next().is_some() {
        scene.add_legend(Swatch::Area(known_style()), "known obstacle");
    }
    if world.unknown_obstacles().next().is_some() {
        scene.add_legend(Swatch::Area(unknown_style()), "unknown obstacle");
    }
    let start_is_goal = world.mission.goal == Some(world.mission.start);
    scene.add_legend(
        Swatch::Dot(MarkerStyle::base()),
        if start_is_goal {
            "base (start and goal)"
        } else {
            "start / goal"
        },
    );
    if world.landmarks.len() > 1 {
        scene.add_legend(Swatch::Dot(MarkerStyle::landmark()), "landmark");
    }
    if heatmap {
        scene.add_legend(Swatch::Ramp(HEAT_RAMP.to_vec()), "cost 1/\u{3b4}\u{b2} (log scale)");
    }
}

/// The heat-map colour at `t` in [0, 1] along [`HEAT_RAMP`].
pub fn heat_color(t: Real) -> Color {
    let t = if t.is_nan() { 1.0 } else { t.clamp(0.0, 1.0) };
    let last = (HEAT_RAMP.len() - 1) as Real;
    let pos = t * last;
    let i = (pos.floor() as usize).min(HEAT_RAMP.len() - 2);
    HEAT_RAMP[i].mix(HEAT_RAMP[i + 1], pos - i as Real)
}

fn draw_heatmap(scene: &mut SvgScene, world: &World, cells: u32) {
    let space = Space::from_world(world, ObstacleSet::Known);
    let b = world.bounds;
    let h = b.max_extent() / Real::from(cells);
    let nx = (b.width() / h).ceil().max(1.0) as usize;
    let ny = (b.height() / h).ceil().max(1.0) as usize;
    let mut costs = vec![Real::INFINITY; nx * ny];
    for iy in 0..ny {
        for ix in 0..nx {
            let q = point(b.min.x + (ix as Real + 0.5) * h, b.min.y + (iy as Real + 0.5) * h);
            costs[iy * nx + ix] = state_cost_from_clearance(space.clearance(q));
        }
    }
    let low = costs
        .iter()
        .copied()
        .filter(|c| c.is_finite())
        .fold(Real::INFINITY, Real::min);
    let high = state_cost_from_clearance(HEAT_DELTA_MIN);
    let (log_lo, log_hi) = (low.log10(), high.log10());
    let level = |c: Real| -> u32 {
        if !c.is_finite() || !low.is_finite() || log_hi <= log_lo {
            return HEAT_LEVELS as u32;
        }
        (((c.log10() - log_lo) / (log_hi - log_lo)).clamp(0.0, 1.0) * HEAT_LEVELS).round() as u32
    };
    let layer = scene.layer("heatmap", z::HEATMAP);
    layer.set_crisp_edges(true);
    for iy in 0..ny {
        let mut ix = 0;
        while ix < nx {
            let lv = level(costs[iy * nx + ix]);
            let mut end = ix + 1;
            while end < nx && level(costs[iy * nx + end]) == lv {
                end += 1;
            }
            let min = point(b.min.x + ix as Real * h, b.min.y + iy as Real * h);
            let max = point(
                (b.min.x + end as Real * h).min(b.max.x),
                (b.min.y + (iy + 1) as Real * h).min(b.max.y),
            );
            let style = Style::fill(heat_color(Real::from(lv) / HEAT_LEVELS)).with_class("heat");
            layer.rect(min, max, &style);
            ix = end;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_ramp_ends() {
        assert_eq!(heat_color(0.0), HEAT_RAMP[0]);
        assert_eq!(heat_color(1.0), HEAT_RAMP[4]);
        assert_eq!(heat_color(Real::NAN), HEAT_RAMP[4]);
        assert_eq!(heat_color(0.25), HEAT_RAMP[1]);
    }
}
