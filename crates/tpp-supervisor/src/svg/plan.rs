//! Overlaying the moves of a plan: each move's path as an arrowed polyline in its own colour, with its
//! position in the sequence in a badge at the middle of the path.

use tpp_geom::{Point, Real};

use super::{z, Color, MarkerStyle, Style, SvgScene, Swatch, TextStyle};

/// One move of a plan: where it goes and the polyline it follows.
#[derive(Clone, Debug, PartialEq)]
pub struct MovePath {
    /// The landmark it leaves.
    pub from: String,
    /// The landmark it reaches.
    pub to: String,
    /// The robot centres it passes, from `from` to `to`.
    pub path: Vec<Point>,
}

/// Colours cycled through by consecutive moves.
pub const MOVE_COLORS: [Color; 8] = [
    Color::rgb(46, 125, 50),
    Color::rgb(123, 31, 162),
    Color::rgb(0, 131, 143),
    Color::rgb(230, 81, 0),
    Color::rgb(40, 53, 147),
    Color::rgb(173, 20, 87),
    Color::rgb(85, 139, 47),
    Color::rgb(78, 52, 46),
];

/// The point halfway along a polyline (by length); the first point of a polyline of length 0.
pub fn midpoint(path: &[Point]) -> Option<Point> {
    let first = *path.first()?;
    let total: Real = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let mut left = 0.5 * total;
    for w in path.windows(2) {
        let len = (w[1] - w[0]).norm();
        if len > 0.0 && left <= len {
            return Some(w[0] + (w[1] - w[0]) * (left / len));
        }
        left -= len;
    }
    Some(first)
}

/// Draws `moves` in order into layer `layer` (paths) and `{layer}-order` (badges numbered from 1), and adds
/// a legend line `legend` when given.
pub fn draw_moves(scene: &mut SvgScene, moves: &[MovePath], layer: &str, legend: Option<&str>) {
    for (i, m) in moves.iter().enumerate() {
        let color = MOVE_COLORS[i % MOVE_COLORS.len()];
        let style = Style::stroke(color, 2.5).with_arrow().with_class("move");
        scene.layer(layer, z::PATHS).polyline(&m.path, &style);
        if let Some(mid) = midpoint(&m.path) {
            let badge = MarkerStyle {
                radius: 8.0,
                dot: Style::fill(Color::WHITE).with_stroke(color, 2.0),
                font_size: 10.0,
                bold: true,
                label_color: color,
                class: Some("move-order".to_string()),
            };
            let number = (i + 1).to_string();
            let badges = scene.layer(&format!("{layer}-order"), z::ANNOTATIONS);
            badges.marker(mid, None, &badge);
            let text = TextStyle {
                font_size: 10.0,
                color,
                bold: true,
                anchor: "middle",
            };
            badges.text(mid, &number, &text, (0.0, 3.5));
        }
    }
    if let (Some(label), false) = (legend, moves.is_empty()) {
        scene.add_legend(Swatch::Line(Style::stroke(MOVE_COLORS[0], 2.5)), label);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds};

    #[test]
    fn midpoint_by_length() {
        let p = [point(0.0, 0.0), point(2.0, 0.0), point(2.0, 6.0)];
        assert_eq!(midpoint(&p), Some(point(2.0, 2.0)));
        assert_eq!(midpoint(&[point(1.0, 1.0)]), Some(point(1.0, 1.0)));
        assert_eq!(midpoint(&[point(1.0, 1.0), point(1.0, 1.0)]), Some(point(1.0, 1.0)));
        assert_eq!(midpoint(&[]), None);
    }

    #[test]
    fn moves_are_numbered_in_order() {
        let mut scene = SvgScene::new(Bounds::new(point(0.0, 0.0), point(10.0, 10.0)), 200.0);
        let moves = [
            MovePath {
                from: "a".into(),
                to: "b".into(),
                path: vec![point(1.0, 1.0), point(9.0, 1.0)],
            },
            MovePath {
                from: "b".into(),
                to: "a".into(),
                path: vec![point(9.0, 1.0), point(9.0, 9.0), point(1.0, 1.0)],
            },
        ];
        draw_moves(&mut scene, &moves, "plan", Some("plan"));
        let svg = scene.to_string();
        assert_eq!(svg.matches("class=\"move\"").count(), 2);
        let one = svg.find(">1</text>").expect("badge 1");
        let two = svg.find(">2</text>").expect("badge 2");
        assert!(one < two);
        assert!(svg.contains("marker-end=\"url(#arrow-2e7d32)\""));
        assert_eq!(scene.legend().len(), 1);
    }
}
