//! SVG drawings of worlds, plans and executed paths, with no dependency beyond the standard library.
//!
//! An [`SvgScene`] maps a rectangle of the world (metres, y up) onto a canvas (pixels, y down, so north is
//! up) and holds named [`Layer`]s drawn in order of their `z` (see [`z`]; equal `z` in creation order).
//! Shapes are given in world coordinates; stroke widths, marker radii and font sizes in pixels, so a drawing
//! reads the same at any world size. The scene adds a title, a legend of [`LegendEntry`]s and a scale bar
//! below the map. `SvgScene::to_string()` (through `Display`) writes the document; every piece of text goes
//! through [`escape`].
//!
//! [`render_world`] draws a world; [`plan::draw_moves`] overlays the moves of a plan. Later overlays
//! (executed paths, events) add their own layer:
//!
//! ```
//! use tpp_geom::{point, Bounds};
//! use tpp_supervisor::svg::{z, Color, MarkerStyle, SvgScene, Style};
//!
//! let mut scene = SvgScene::new(Bounds::new(point(0.0, 0.0), point(20.0, 10.0)), 400.0);
//! let red = Style::stroke(Color::rgb(200, 30, 30), 2.0).with_arrow();
//! scene.layer("executed", z::PATHS).polyline(&[point(1.0, 1.0), point(10.0, 8.0), point(19.0, 1.0)], &red);
//! scene.layer("executed", z::PATHS).marker(point(10.0, 8.0), Some("turn <here>"), &MarkerStyle::landmark());
//! let svg = scene.to_string();
//! assert!(svg.starts_with("<?xml") && svg.contains("turn &lt;here&gt;"));
//! ```

pub mod plan;
pub mod run;
mod scene;
mod style;
mod text;
pub mod world;

pub use scene::{Layer, SvgScene};
pub use style::{Color, LegendEntry, MarkerStyle, Style, Swatch, TextStyle};
pub use text::{escape, nice_length, num};
pub use world::{render_world, RenderOptions};

/// Drawing order of the standard layers: lower first.
pub mod z {
    /// The clearance-cost heat map.
    pub const HEATMAP: i32 = 0;
    /// The bounds.
    pub const BOUNDS: i32 = 10;
    /// Obstacles, known and unknown.
    pub const OBSTACLES: i32 = 20;
    /// Planned and executed paths.
    pub const PATHS: i32 = 30;
    /// Landmarks and their labels.
    pub const LANDMARKS: i32 = 40;
    /// Annotations over everything (ordering badges, events).
    pub const ANNOTATIONS: i32 = 50;
}
