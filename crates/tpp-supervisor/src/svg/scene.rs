//! [`SvgScene`] and its [`Layer`]s: world-to-canvas mapping, drawing order, title, legend, scale bar, and
//! writing the document.

use std::collections::BTreeSet;
use std::fmt::{self, Write as _};

use tpp_geom::{Bounds, Point, Real};

use super::style::{Color, LegendEntry, MarkerStyle, Style, Swatch, TextStyle};
use super::text::{escape, ident, num};

mod legend;

/// One drawable item, in world coordinates.
#[derive(Clone, Debug, PartialEq)]
enum Element {
    Polyline {
        points: Vec<Point>,
        style: Style,
    },
    Polygon {
        points: Vec<Point>,
        style: Style,
    },
    Rect {
        min: Point,
        max: Point,
        style: Style,
    },
    Circle {
        center: Point,
        radius: Real,
        style: Style,
    },
    Marker {
        at: Point,
        label: Option<String>,
        style: MarkerStyle,
    },
    Text {
        at: Point,
        text: String,
        style: TextStyle,
        offset: (Real, Real),
    },
}

/// A named group of elements; see [`SvgScene::layer`].
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    name: String,
    z: i32,
    crisp: bool,
    elements: Vec<Element>,
}

impl Layer {
    /// The layer's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of elements drawn in it.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// True when nothing is drawn in it.
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// Asks renderers not to anti-alias the edges of this layer's shapes (for tiles such as a heat map, whose
    /// seams would otherwise show).
    pub fn set_crisp_edges(&mut self, crisp: bool) -> &mut Self {
        self.crisp = crisp;
        self
    }

    /// An open polyline through `points` (world coordinates); fewer than two points draw nothing.
    pub fn polyline(&mut self, points: &[Point], style: &Style) -> &mut Self {
        if points.len() >= 2 {
            self.elements.push(Element::Polyline {
                points: points.to_vec(),
                style: style.clone(),
            });
        }
        self
    }

    /// A closed polygon; fewer than three points draw nothing.
    pub fn polygon(&mut self, points: &[Point], style: &Style) -> &mut Self {
        if points.len() >= 3 {
            self.elements.push(Element::Polygon {
                points: points.to_vec(),
                style: style.clone(),
            });
        }
        self
    }

    /// An axis-aligned rectangle between two corners.
    pub fn rect(&mut self, min: Point, max: Point, style: &Style) -> &mut Self {
        self.elements.push(Element::Rect {
            min,
            max,
            style: style.clone(),
        });
        self
    }

    /// A circle of `radius` metres.
    pub fn circle(&mut self, center: Point, radius: Real, style: &Style) -> &mut Self {
        self.elements.push(Element::Circle {
            center,
            radius,
            style: style.clone(),
        });
        self
    }

    /// A dot at `at` with an optional label beside it.
    pub fn marker(&mut self, at: Point, label: Option<&str>, style: &MarkerStyle) -> &mut Self {
        self.elements.push(Element::Marker {
            at,
            label: label.map(str::to_string),
            style: style.clone(),
        });
        self
    }

    /// Text anchored at `at`, moved by `offset_px` (pixels, y down).
    pub fn text(&mut self, at: Point, text: &str, style: &TextStyle, offset_px: (Real, Real)) -> &mut Self {
        self.elements.push(Element::Text {
            at,
            text: text.to_string(),
            style: style.clone(),
            offset: offset_px,
        });
        self
    }
}

/// Margin around the map, in pixels.
const MARGIN: Real = 16.0;
/// Height of the title band.
const TITLE_HEIGHT: Real = 24.0;
/// Height of one legend row.
const ROW_HEIGHT: Real = 20.0;

/// A drawing of a rectangle of the world; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct SvgScene {
    view: Bounds,
    scale: Real,
    title: Option<String>,
    layers: Vec<Layer>,
    legend: Vec<LegendEntry>,
    scale_bar: bool,
}

impl SvgScene {
    /// A scene of the world rectangle `view`, drawn `width_px` pixels wide (the height follows the aspect).
    /// A degenerate view is widened to at least 1 m on each side; a width that is not a finite number of at
    /// least 50 pixels becomes 800.
    pub fn new(view: Bounds, width_px: Real) -> Self {
        let mut view = view;
        if view.width().is_nan() || view.width() < 1.0 {
            view.max.x = view.min.x + 1.0;
        }
        if view.height().is_nan() || view.height() < 1.0 {
            view.max.y = view.min.y + 1.0;
        }
        let width_px = if width_px.is_finite() && width_px >= 50.0 {
            width_px
        } else {
            800.0
        };
        Self {
            view,
            scale: width_px / view.width(),
            title: None,
            layers: Vec::new(),
            legend: Vec::new(),
            scale_bar: true,
        }
    }

    /// The world rectangle drawn.
    pub fn view(&self) -> Bounds {
        self.view
    }

    /// Pixels per metre.
    pub fn scale(&self) -> Real {
        self.scale
    }

    /// Sets the title drawn above the map.
    pub fn set_title(&mut self, title: &str) {
        self.title = Some(title.to_string());
    }

    /// Shows or hides the scale bar (shown by default).
    pub fn set_scale_bar(&mut self, shown: bool) {
        self.scale_bar = shown;
    }

    /// Adds a legend line, unless one with the same label is there already.
    pub fn add_legend(&mut self, swatch: Swatch, label: &str) {
        if self.legend.iter().all(|e| e.label != label) {
            self.legend.push(LegendEntry {
                swatch,
                label: label.to_string(),
            });
        }
    }

    /// The legend lines in order.
    pub fn legend(&self) -> &[LegendEntry] {
        &self.legend
    }

    /// The layer named `name`, created at depth `z` if it does not exist (an existing layer keeps its depth).
    pub fn layer(&mut self, name: &str, z: i32) -> &mut Layer {
        let i = match self.layers.iter().position(|l| l.name == name) {
            Some(i) => i,
            None => {
                self.layers.push(Layer {
                    name: name.to_string(),
                    z,
                    crisp: false,
                    elements: Vec::new(),
                });
                self.layers.len() - 1
            }
        };
        &mut self.layers[i]
    }

    /// The layers in drawing order.
    pub fn layers(&self) -> Vec<&Layer> {
        let mut layers: Vec<&Layer> = self.layers.iter().collect();
        layers.sort_by_key(|l| l.z); // stable: equal depths keep creation order
        layers
    }

    /// Canvas x of world x.
    fn px(&self, x: Real) -> Real {
        MARGIN + (x - self.view.min.x) * self.scale
    }

    /// Canvas y of world y (flipped: north up).
    fn py(&self, y: Real) -> Real {
        self.top() + (self.view.max.y - y) * self.scale
    }

    fn top(&self) -> Real {
        MARGIN + if self.title.is_some() { TITLE_HEIGHT } else { 0.0 }
    }

    fn map_width(&self) -> Real {
        self.view.width() * self.scale
    }

    fn map_height(&self) -> Real {
        self.view.height() * self.scale
    }

    fn points_attr(&self, points: &[Point]) -> String {
        let mut s = String::new();
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            let _ = write!(s, "{},{}", num(self.px(p.x)), num(self.py(p.y)));
        }
        s
    }

    fn arrow_colors(&self) -> BTreeSet<Color> {
        let mut colors = BTreeSet::new();
        for layer in &self.layers {
            for e in &layer.elements {
                if let Element::Polyline { style, .. } = e {
                    if let (true, Some(c)) = (style.arrow, style.stroke) {
                        colors.insert(c);
                    }
                }
            }
        }
        colors
    }

    fn write_element(&self, out: &mut String, e: &Element) {
        match e {
            Element::Polyline { points, style } => {
                let _ = write!(out, r#"<polyline points="{}""#, self.points_attr(points));
                style.write_attrs(out);
                out.push_str(r#" stroke-linejoin="round" stroke-linecap="round""#);
                if let (true, Some(c)) = (style.arrow, style.stroke) {
                    let _ = write!(out, r#" marker-end="url(#{})""#, arrow_id(c));
                }
                out.push_str("/>\n");
            }
            Element::Polygon { points, style } => {
                let _ = write!(out, r#"<polygon points="{}""#, self.points_attr(points));
                style.write_attrs(out);
                out.push_str("/>\n");
            }
            Element::Rect { min, max, style } => {
                let (x0, x1) = (self.px(min.x.min(max.x)), self.px(min.x.max(max.x)));
                let (y0, y1) = (self.py(min.y.max(max.y)), self.py(min.y.min(max.y)));
                let _ = write!(
                    out,
                    r#"<rect x="{}" y="{}" width="{}" height="{}""#,
                    num(x0),
                    num(y0),
                    num(x1 - x0),
                    num(y1 - y0)
                );
                style.write_attrs(out);
                out.push_str("/>\n");
            }
            Element::Circle { center, radius, style } => {
                let _ = write!(
                    out,
                    r#"<circle cx="{}" cy="{}" r="{}""#,
                    num(self.px(center.x)),
                    num(self.py(center.y)),
                    num(radius.abs() * self.scale)
                );
                style.write_attrs(out);
                out.push_str("/>\n");
            }
            Element::Marker { at, label, style } => self.write_marker(out, *at, label.as_deref(), style),
            Element::Text {
                at,
                text,
                style,
                offset,
            } => {
                write_text(
                    out,
                    self.px(at.x) + offset.0,
                    self.py(at.y) + offset.1,
                    text,
                    style,
                    None,
                );
            }
        }
    }

    fn write_marker(&self, out: &mut String, at: Point, label: Option<&str>, style: &MarkerStyle) {
        let (x, y) = (self.px(at.x), self.py(at.y));
        out.push_str("<g");
        if let Some(class) = &style.class {
            let _ = write!(out, r#" class="{}""#, escape(class));
        }
        out.push_str(">\n");
        let _ = write!(
            out,
            r#"<circle cx="{}" cy="{}" r="{}""#,
            num(x),
            num(y),
            num(style.radius)
        );
        style.dot.write_attrs(out);
        out.push_str("/>\n");
        if let Some(label) = label {
            // Up and to the right of the dot, unless that runs off the canvas: then to the left, or below.
            let d = style.radius + 3.0;
            let width = 0.6 * style.font_size * label.chars().count() as Real;
            let right_edge = 2.0 * MARGIN + self.map_width();
            let (lx, anchor) = if x + d + width > right_edge && x - d - width >= 0.0 {
                (x - d, "end")
            } else {
                (x + d, "start")
            };
            let ly = if y - d - style.font_size < 0.0 {
                y + d + style.font_size
            } else {
                y - d
            };
            let text = TextStyle {
                font_size: style.font_size,
                color: style.label_color,
                bold: style.bold,
                anchor,
            };
            write_text(out, lx, ly, label, &text, Some(Color::WHITE));
        }
        out.push_str("</g>\n");
    }
}

impl fmt::Display for SvgScene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut body = String::new();
        let map_w = self.map_width();
        if let Some(title) = &self.title {
            let style = TextStyle {
                font_size: 15.0,
                bold: true,
                anchor: "start",
                ..TextStyle::default()
            };
            write_text(&mut body, MARGIN, MARGIN + 15.0, title, &style, None);
        }
        for layer in self.layers() {
            let crisp = if layer.crisp {
                r#" shape-rendering="crispEdges""#
            } else {
                ""
            };
            let _ = writeln!(body, r#"<g id="layer-{}" class="layer"{crisp}>"#, ident(&layer.name));
            for e in &layer.elements {
                self.write_element(&mut body, e);
            }
            body.push_str("</g>\n");
        }
        let bottom = self.write_legend(&mut body);
        let width = map_w + 2.0 * MARGIN;
        let height = bottom + MARGIN * 0.5;
        writeln!(f, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
        writeln!(
            f,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#,
            w = num(width),
            h = num(height)
        )?;
        if let Some(title) = &self.title {
            writeln!(f, "<title>{}</title>", escape(title))?;
        }
        let arrows = self.arrow_colors();
        if !arrows.is_empty() {
            writeln!(f, "<defs>")?;
            for c in arrows {
                writeln!(
                    f,
                    r#"<marker id="{}" viewBox="0 0 10 10" refX="8" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="{c}"/></marker>"#,
                    arrow_id(c)
                )?;
            }
            writeln!(f, "</defs>")?;
        }
        writeln!(
            f,
            r#"<rect x="0" y="0" width="{}" height="{}" fill="{}"/>"#,
            num(width),
            num(height),
            Color::WHITE
        )?;
        f.write_str(&body)?;
        writeln!(f, "</svg>")
    }
}

fn arrow_id(c: Color) -> String {
    format!("arrow-{:02x}{:02x}{:02x}", c.r, c.g, c.b)
}

/// Writes a `<text>` element at canvas (x, y); `halo` draws a light outline behind the glyphs.
fn write_text(out: &mut String, x: Real, y: Real, text: &str, style: &TextStyle, halo: Option<Color>) {
    let _ = write!(
        out,
        r#"<text x="{}" y="{}" font-size="{}" fill="{}" text-anchor="{}""#,
        num(x),
        num(y),
        num(style.font_size),
        style.color,
        style.anchor
    );
    if style.bold {
        out.push_str(r#" font-weight="bold""#);
    }
    if let Some(h) = halo {
        let _ = write!(out, r#" stroke="{h}" stroke-width="3" paint-order="stroke""#);
    }
    let _ = writeln!(out, ">{}</text>", escape(text));
}

#[cfg(test)]
mod tests {
    use super::super::z;
    use super::*;
    use tpp_geom::point;

    #[test]
    fn y_is_flipped_and_layers_draw_in_depth_order() {
        let mut scene = SvgScene::new(Bounds::new(point(0.0, 0.0), point(10.0, 10.0)), 100.0);
        assert_eq!(scene.scale(), 10.0);
        // North (y = 10) is at the top of the map, south at the bottom.
        assert_eq!(scene.py(10.0), MARGIN);
        assert_eq!(scene.py(0.0), MARGIN + 100.0);
        scene
            .layer("top", z::ANNOTATIONS)
            .circle(point(5.0, 5.0), 1.0, &Style::fill(Color::BLACK));
        scene
            .layer("bottom", z::HEATMAP)
            .rect(point(0.0, 0.0), point(1.0, 1.0), &Style::fill(Color::WHITE));
        scene.layer("top", z::HEATMAP); // an existing layer keeps its depth
        let names: Vec<&str> = scene.layers().iter().map(|l| l.name()).collect();
        assert_eq!(names, ["bottom", "top"]);
        let svg = scene.to_string();
        assert!(svg.find("layer-bottom").unwrap() < svg.find("layer-top").unwrap());
        // The rect from y 0..1 lands at canvas y 106..116.
        assert!(
            svg.contains(r##"<rect x="16" y="106" width="10" height="10" fill="#ffffff""##),
            "{svg}"
        );
    }

    #[test]
    fn arrows_get_one_definition_per_colour() {
        let mut scene = SvgScene::new(Bounds::new(point(0.0, 0.0), point(10.0, 10.0)), 200.0);
        let red = Style::stroke(Color::rgb(255, 0, 0), 2.0).with_arrow();
        let layer = scene.layer("p", z::PATHS);
        layer.polyline(&[point(1.0, 1.0), point(2.0, 2.0)], &red);
        layer.polyline(&[point(1.0, 1.0), point(3.0, 2.0)], &red);
        layer.polyline(&[point(1.0, 1.0)], &red); // too short: nothing drawn
        assert_eq!(scene.layer("p", 0).len(), 2);
        let svg = scene.to_string();
        assert_eq!(svg.matches("<marker id=\"arrow-ff0000\"").count(), 1);
        assert_eq!(svg.matches("marker-end=\"url(#arrow-ff0000)\"").count(), 2);
    }

    #[test]
    fn legend_wraps_and_deduplicates() {
        let mut scene = SvgScene::new(Bounds::new(point(0.0, 0.0), point(10.0, 10.0)), 200.0);
        for i in 0..6 {
            scene.add_legend(Swatch::Area(Style::fill(Color::BLACK)), &format!("entry number {i}"));
        }
        scene.add_legend(Swatch::Area(Style::fill(Color::WHITE)), "entry number 0");
        assert_eq!(scene.legend().len(), 6);
        let svg = scene.to_string();
        assert_eq!(svg.matches("entry number").count(), 6);
        let height: Real = svg
            .split("height=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            height > 200.0 + 3.0 * ROW_HEIGHT,
            "legend rows wrap below the map: {height}"
        );
    }
}
