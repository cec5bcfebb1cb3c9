//! Paint: colours, shape and line styles, marker and text styles, legend swatches.

use std::fmt::{self, Write as _};

use tpp_geom::Real;

use super::text::{escape, num};

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Color {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
}

impl Color {
    /// Black.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    /// White.
    pub const WHITE: Color = Color::rgb(255, 255, 255);

    /// A colour from its components.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b }
    }

    /// The colour a fraction `t` (clamped to [0, 1]) of the way from `self` to `other`.
    pub fn mix(self, other: Color, t: Real) -> Color {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let lerp = |a: u8, b: u8| (Real::from(a) + (Real::from(b) - Real::from(a)) * t).round() as u8;
        Color::rgb(lerp(self.r, other.r), lerp(self.g, other.g), lerp(self.b, other.b))
    }
}

impl fmt::Display for Color {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// How a shape or line is painted. Widths and dashes in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Fill colour; `None` for no fill.
    pub fill: Option<Color>,
    /// Fill opacity in [0, 1].
    pub fill_opacity: Real,
    /// Stroke colour; `None` for no outline.
    pub stroke: Option<Color>,
    /// Stroke width in pixels.
    pub stroke_width: Real,
    /// Dash and gap lengths in pixels; `None` for a solid line.
    pub dash: Option<(Real, Real)>,
    /// An arrowhead at the end of polylines.
    pub arrow: bool,
    /// CSS class names, for overlays and tests (for example `obstacle-unknown`).
    pub class: Option<String>,
}

impl Style {
    /// A filled shape with no outline.
    pub fn fill(color: Color) -> Self {
        Self {
            fill: Some(color),
            fill_opacity: 1.0,
            stroke: None,
            stroke_width: 0.0,
            dash: None,
            arrow: false,
            class: None,
        }
    }

    /// A line (or outline) with no fill.
    pub fn stroke(color: Color, width_px: Real) -> Self {
        Self {
            fill: None,
            fill_opacity: 1.0,
            stroke: Some(color),
            stroke_width: width_px,
            dash: None,
            arrow: false,
            class: None,
        }
    }

    /// Adds an outline.
    pub fn with_stroke(mut self, color: Color, width_px: Real) -> Self {
        self.stroke = Some(color);
        self.stroke_width = width_px;
        self
    }

    /// Sets the fill opacity.
    pub fn with_fill_opacity(mut self, opacity: Real) -> Self {
        self.fill_opacity = opacity;
        self
    }

    /// Dashes the stroke.
    pub fn dashed(mut self, dash_px: Real, gap_px: Real) -> Self {
        self.dash = Some((dash_px, gap_px));
        self
    }

    /// Ends polylines with an arrowhead in the stroke colour.
    pub fn with_arrow(mut self) -> Self {
        self.arrow = true;
        self
    }

    /// Sets the CSS class names.
    pub fn with_class(mut self, class: &str) -> Self {
        self.class = Some(class.to_string());
        self
    }
}

/// How a point marker (a dot with a label) is painted. Sizes in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerStyle {
    /// Dot radius.
    pub radius: Real,
    /// Dot fill and outline.
    pub dot: Style,
    /// Label font size.
    pub font_size: Real,
    /// Bold label.
    pub bold: bool,
    /// Label colour.
    pub label_color: Color,
    /// CSS class names of the marker group.
    pub class: Option<String>,
}

impl MarkerStyle {
    /// The style of an ordinary landmark: a red dot.
    pub fn landmark() -> Self {
        Self {
            radius: 4.0,
            dot: Style::fill(Color::rgb(211, 47, 47)).with_stroke(Color::WHITE, 1.0),
            font_size: 11.0,
            bold: false,
            label_color: Color::rgb(33, 33, 33),
            class: Some("landmark".to_string()),
        }
    }

    /// The style of the mission's base: a larger orange dot with a black ring and a bold label.
    pub fn base() -> Self {
        Self {
            radius: 6.5,
            dot: Style::fill(Color::rgb(255, 152, 0)).with_stroke(Color::BLACK, 2.0),
            font_size: 12.0,
            bold: true,
            label_color: Color::BLACK,
            class: Some("landmark base".to_string()),
        }
    }
}

/// How free text is painted.
#[derive(Clone, Debug, PartialEq)]
pub struct TextStyle {
    /// Font size in pixels.
    pub font_size: Real,
    /// Colour.
    pub color: Color,
    /// Bold.
    pub bold: bool,
    /// Horizontal anchor: `start`, `middle` or `end`.
    pub anchor: &'static str,
}

impl Default for TextStyle {
    fn default() -> Self {
        Self {
            font_size: 11.0,
            color: Color::BLACK,
            bold: false,
            anchor: "middle",
        }
    }
}

/// A swatch of the legend.
#[derive(Clone, Debug, PartialEq)]
pub enum Swatch {
    /// A filled box in this style.
    Area(Style),
    /// A short line in this style.
    Line(Style),
    /// A marker dot.
    Dot(MarkerStyle),
    /// A colour ramp, low to high.
    Ramp(Vec<Color>),
}

/// One line of the legend: a swatch and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// The swatch.
    pub swatch: Swatch,
    /// The label.
    pub label: String,
}

impl Style {
    /// Writes the style as SVG presentation attributes (each with a leading space).
    pub(super) fn write_attrs(&self, out: &mut String) {
        match self.fill {
            Some(c) => {
                let _ = write!(out, r#" fill="{c}""#);
                if self.fill_opacity < 1.0 {
                    let _ = write!(out, r#" fill-opacity="{}""#, num(self.fill_opacity.max(0.0)));
                }
            }
            None => out.push_str(r#" fill="none""#),
        }
        if let Some(c) = self.stroke {
            let _ = write!(out, r#" stroke="{c}" stroke-width="{}""#, num(self.stroke_width));
            if let Some((d, g)) = self.dash {
                let _ = write!(out, r#" stroke-dasharray="{} {}""#, num(d), num(g));
            }
        }
        if let Some(class) = &self.class {
            let _ = write!(out, r#" class="{}""#, escape(class));
        }
    }
}
