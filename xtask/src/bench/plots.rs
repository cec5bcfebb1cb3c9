//! Small SVG charts for the report, with no plotting crate: grouped bars with IQR whiskers (the paper's
//! Fig. 3) and a step line of cost against time with markers (Fig. 4).

use std::fmt::Write as _;

const W: f64 = 720.0;
const H: f64 = 420.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;
const COLOURS: [&str; 4] = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a"];

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A value axis: linear or log10, mapped to the plot's pixel rows.
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Axis {
    fn new(values: impl Iterator<Item = f64>, log: bool) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            (lo, hi) = (1.0, 10.0);
        }
        if log {
            lo = 10f64.powf(lo.log10().floor());
            hi = 10f64.powf(hi.log10().ceil().max(lo.log10() + 1.0));
        } else {
            let pad = ((hi - lo) * 0.1).max(hi.abs() * 0.05).max(1e-9);
            lo = (lo - pad).max(0.0);
            hi += pad;
        }
        Self { lo, hi, log }
    }

    fn y(&self, v: f64) -> f64 {
        let t = if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        TOP + (1.0 - t.clamp(0.0, 1.0)) * (H - TOP - BOTTOM)
    }

    fn ticks(&self) -> Vec<f64> {
        if self.log {
            let (a, b) = (self.lo.log10().round() as i32, self.hi.log10().round() as i32);
            (a..=b).map(|e| 10f64.powi(e)).collect()
        } else {
            let step = nice_step((self.hi - self.lo) / 5.0);
            let first = (self.lo / step).ceil() as i64;
            let last = (self.hi / step).floor() as i64;
            (first..=last).map(|k| k as f64 * step).collect()
        }
    }
}

/// The 1, 2 or 5 times a power of ten nearest to `raw` (a tick step that reads well).
fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m <= 1.5 {
        1.0
    } else if m <= 3.0 {
        2.0
    } else if m <= 7.0 {
        5.0
    } else {
        10.0
    }
}

/// A tick label: whole numbers without decimals, small ones with the few decimals they need.
fn tick_label(t: f64) -> String {
    if t != 0.0 && (t.abs() >= 1e6 || t.abs() < 1e-3) {
        format!("{t:.0e}")
    } else if t.fract() == 0.0 {
        format!("{t:.0}")
    } else {
        format!("{t:.3}").trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

fn frame(out: &mut String, title: &str, y_label: &str, axis: &Axis) {
    let _ = write!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(out, r##"<rect width="{W}" height="{H}" fill="#ffffff"/>"##);
    let _ = write!(
        out,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        W / 2.0,
        escape(title)
    );
    let _ = write!(
        out,
        r#"<text transform="translate(16,{}) rotate(-90)" text-anchor="middle">{}</text>"#,
        (TOP + H - BOTTOM) / 2.0,
        escape(y_label)
    );
    for t in axis.ticks() {
        let y = axis.y(t);
        let _ = write!(
            out,
            r##"<line x1="{LEFT}" x2="{}" y1="{y:.1}" y2="{y:.1}" stroke="#dddddd"/>"##,
            W - RIGHT
        );
        let label = tick_label(t);
        let _ = write!(
            out,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
            LEFT - 6.0,
            y + 4.0,
            label
        );
    }
    let _ = write!(
        out,
        r##"<line x1="{LEFT}" x2="{LEFT}" y1="{TOP}" y2="{}" stroke="#333333"/>"##,
        H - BOTTOM
    );
    let _ = write!(
        out,
        r##"<line x1="{LEFT}" x2="{}" y1="{}" y2="{}" stroke="#333333"/>"##,
        W - RIGHT,
        H - BOTTOM,
        H - BOTTOM
    );
}

/// One bar: median with IQR whiskers, or `None` when the group has no value for this series.
pub type Bar = Option<(f64, f64, f64)>;

/// Grouped bar chart: one group per label on the x axis, one bar per series in each group.
pub fn grouped_bars(
    title: &str,
    y_label: &str,
    groups: &[String],
    series: &[(String, Vec<Bar>)],
    log_y: bool,
) -> String {
    let axis = Axis::new(
        series
            .iter()
            .flat_map(|(_, bars)| bars.iter().flatten().flat_map(|(m, a, b)| [*m, *a, *b])),
        log_y,
    );
    let mut out = String::new();
    frame(&mut out, title, y_label, &axis);
    let plot_w = W - LEFT - RIGHT;
    let group_w = plot_w / groups.len().max(1) as f64;
    let bar_w = group_w * 0.8 / series.len().max(1) as f64;
    let base = if log_y { axis.lo } else { axis.lo.max(0.0) };
    for (g, label) in groups.iter().enumerate() {
        let gx = LEFT + g as f64 * group_w;
        let _ = write!(
            out,
            r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
            gx + group_w / 2.0,
            H - BOTTOM + 18.0,
            escape(label)
        );
        for (s, (_, bars)) in series.iter().enumerate() {
            let Some(Some((m, a, b))) = bars.get(g) else { continue };
            let x = gx + group_w * 0.1 + s as f64 * bar_w;
            let colour = COLOURS[s % COLOURS.len()];
            let (y0, ym) = (axis.y(base), axis.y(*m));
            let _ = write!(
                out,
                r#"<rect x="{x:.1}" y="{ym:.1}" width="{:.1}" height="{:.1}" fill="{colour}" opacity="0.85"/>"#,
                bar_w * 0.9,
                (y0 - ym).max(0.0)
            );
            let cx = x + bar_w * 0.45;
            let _ = write!(
                out,
                r##"<line x1="{cx:.1}" x2="{cx:.1}" y1="{:.1}" y2="{:.1}" stroke="#000000"/>"##,
                axis.y(*a),
                axis.y(*b)
            );
        }
    }
    legend(&mut out, series.iter().map(|(n, _)| n.as_str()));
    out.push_str("</svg>\n");
    out
}

fn legend<'a>(out: &mut String, names: impl Iterator<Item = &'a str>) {
    for (s, name) in names.enumerate() {
        let x = LEFT + 10.0 + s as f64 * 150.0;
        let y = H - 18.0;
        let _ = write!(
            out,
            r#"<rect x="{x}" y="{}" width="12" height="12" fill="{}"/>"#,
            y - 10.0,
            COLOURS[s % COLOURS.len()]
        );
        let _ = write!(out, r#"<text x="{}" y="{y}">{}</text>"#, x + 16.0, escape(name));
    }
}

/// Step line of (time, cost) with vertical markers at `marks` (for example where the task order changed).
pub fn step_line(title: &str, x_label: &str, y_label: &str, points: &[(f64, f64)], marks: &[f64]) -> String {
    let axis = Axis::new(points.iter().map(|p| p.1), false);
    let mut out = String::new();
    frame(&mut out, title, y_label, &axis);
    let t_max = points.iter().map(|p| p.0).fold(0.0, f64::max).max(1e-9);
    let x = |t: f64| LEFT + t / t_max * (W - LEFT - RIGHT);
    for k in 0..=5 {
        let t = t_max * k as f64 / 5.0;
        let _ = write!(
            out,
            r#"<text x="{:.1}" y="{}" text-anchor="middle">{:.2}</text>"#,
            x(t),
            H - BOTTOM + 18.0,
            t
        );
    }
    let _ = write!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        (LEFT + W - RIGHT) / 2.0,
        H - BOTTOM + 36.0,
        escape(x_label)
    );
    for m in marks {
        let _ = write!(
            out,
            r##"<line x1="{:.1}" x2="{:.1}" y1="{TOP}" y2="{}" stroke="#d95f02" stroke-dasharray="4 3"/>"##,
            x(*m),
            x(*m),
            H - BOTTOM
        );
    }
    let mut d = String::new();
    for (k, (t, c)) in points.iter().enumerate() {
        if k == 0 {
            let _ = write!(d, "M{:.1},{:.1}", x(*t), axis.y(*c));
        } else {
            let _ = write!(d, " H{:.1} V{:.1}", x(*t), axis.y(*c));
        }
    }
    let _ = write!(
        out,
        r##"<path d="{d}" fill="none" stroke="#1b9e77" stroke-width="2"/>"##
    );
    legend(&mut out, ["total plan cost"].into_iter());
    let _ = write!(
        out,
        r##"<text x="{}" y="{}" fill="#d95f02">dashed: task order changed</text>"##,
        LEFT + 200.0,
        H - 8.0
    );
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers() {
        assert_eq!(nice_step(0.37), 0.5);
        assert_eq!(nice_step(1700.0), 2000.0);
        assert_eq!(nice_step(1.0), 1.0);
        let axis = Axis {
            lo: 364.1,
            hi: 480.7,
            log: false,
        };
        assert_eq!(axis.ticks(), vec![380.0, 400.0, 420.0, 440.0, 460.0, 480.0]);
        assert_eq!(tick_label(12500.0), "12500");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(0.0001), "1e-4");
    }

    #[test]
    fn charts_are_well_formed_svg() {
        let bars = grouped_bars(
            "time",
            "s",
            &["50".into(), "100".into()],
            &[
                ("a".into(), vec![Some((1.0, 0.5, 2.0)), None]),
                ("b<c".into(), vec![Some((0.1, 0.05, 0.2)), Some((3.0, 2.0, 4.0))]),
            ],
            true,
        );
        assert!(bars.starts_with("<svg") && bars.trim_end().ends_with("</svg>"));
        assert!(bars.contains("b&lt;c"));
        assert_eq!(
            bars.matches("<rect").count(),
            1 + 3 + 2,
            "background, three bars, two legend boxes"
        );
        let line = step_line("anytime", "t", "cost", &[(0.0, 10.0), (1.0, 9.0), (2.0, 7.5)], &[2.0]);
        assert!(line.contains("stroke-dasharray") && line.contains(" H"));
    }
}
