//! The band under the map: the scale bar and the legend.

use std::fmt::Write as _;

use tpp_geom::Real;

use super::{write_text, SvgScene, MARGIN, ROW_HEIGHT};
use crate::svg::style::{Swatch, TextStyle};
use crate::svg::text::{nice_length, num};

impl SvgScene {
    /// Writes the scale bar and the legend rows under the map; returns the canvas y of their bottom.
    pub(super) fn write_legend(&self, out: &mut String) -> Real {
        let mut x = MARGIN;
        let mut y = self.top() + self.map_height() + 14.0;
        let right = MARGIN + self.map_width();
        if self.scale_bar {
            x = self.write_scale_bar(out, x, y) + 24.0;
        }
        if self.legend.is_empty() {
            return y + ROW_HEIGHT;
        }
        out.push_str("<g id=\"legend\">\n");
        let text = TextStyle {
            anchor: "start",
            ..TextStyle::default()
        };
        for entry in &self.legend {
            let width = 28.0 + 0.6 * text.font_size * entry.label.chars().count() as Real + 16.0;
            if x + width > right && x > MARGIN {
                x = MARGIN;
                y += ROW_HEIGHT;
            }
            self.write_swatch(out, &entry.swatch, x, y);
            write_text(out, x + 28.0, y + 4.0, &entry.label, &text, None);
            x += width;
        }
        out.push_str("</g>\n");
        y + ROW_HEIGHT
    }

    fn write_swatch(&self, out: &mut String, swatch: &Swatch, x: Real, y: Real) {
        match swatch {
            Swatch::Area(style) => {
                let _ = write!(
                    out,
                    r#"<rect x="{}" y="{}" width="22" height="12""#,
                    num(x),
                    num(y - 6.0)
                );
                style.write_attrs(out);
                out.push_str("/>\n");
            }
            Swatch::Line(style) => {
                let _ = write!(
                    out,
                    r#"<line x1="{}" y1="{}" x2="{}" y2="{}""#,
                    num(x),
                    num(y),
                    num(x + 22.0),
                    num(y)
                );
                let mut line = style.clone();
                line.fill = None;
                line.write_attrs(out);
                out.push_str("/>\n");
            }
            Swatch::Dot(style) => {
                let _ = write!(
                    out,
                    r#"<circle cx="{}" cy="{}" r="{}""#,
                    num(x + 11.0),
                    num(y),
                    num(style.radius)
                );
                style.dot.write_attrs(out);
                out.push_str("/>\n");
            }
            Swatch::Ramp(colors) => {
                let n = colors.len().max(1) as Real;
                for (i, c) in colors.iter().enumerate() {
                    let _ = write!(
                        out,
                        r#"<rect x="{}" y="{}" width="{}" height="12" fill="{c}"/>"#,
                        num(x + 22.0 * i as Real / n),
                        num(y - 6.0),
                        num(22.0 / n + 0.05)
                    );
                    out.push('\n');
                }
            }
        }
    }

    /// Draws the scale bar starting at canvas `x`, centred on canvas `y`; returns where it ends.
    fn write_scale_bar(&self, out: &mut String, x: Real, y: Real) -> Real {
        let metres = nice_length(self.view.width() / 5.0);
        let w = metres * self.scale;
        out.push_str("<g id=\"scale-bar\" stroke=\"#000000\" stroke-width=\"2\">\n");
        let _ = writeln!(
            out,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
            num(x),
            num(y),
            num(x + w),
            num(y)
        );
        for tick in [x, x + w] {
            let _ = writeln!(
                out,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                num(tick),
                num(y - 5.0),
                num(tick),
                num(y + 5.0)
            );
        }
        out.push_str("</g>\n");
        let label = format!("{} m", num(metres));
        let text = TextStyle {
            anchor: "start",
            ..TextStyle::default()
        };
        write_text(out, x + w + 6.0, y + 4.0, &label, &text, None);
        x + w + 6.0 + 0.6 * text.font_size * label.len() as Real
    }
}
