//! The checks of moving and transient obstacles (`present`, `route`, `speed`; `CONTRACTS.md` section 1).

use super::{Checker, Result};
use crate::io::errors::WorldError;
use crate::io::schema::{RawObstacle, RawWorld};
use crate::math::Point;
use crate::world::{Bounds, Obstacle, Presence, Route};

impl Checker<'_> {
    /// `present = [t0]` or `[t0, t1]`: finite, t0 >= 0, t0 < t1.
    pub(super) fn present(&self, o: &RawObstacle, path: &str) -> Result<Option<Presence>> {
        let Some(p) = &o.present else { return Ok(None) };
        let field = format!("{path}.present");
        let bad = |reason: String| WorldError::BadMotion {
            at: self.lines.span(&p.span()),
            field: field.clone(),
            reason,
        };
        let times = p.get_ref();
        if times.is_empty() || times.len() > 2 {
            return Err(bad(format!(
                "must be [t0] or [t0, t1] (one or two times), found {} values",
                times.len()
            )));
        }
        let from = self.finite(&times[0], &format!("{field}[0]"))?;
        if from < 0.0 {
            return Err(self.out_of_range(
                times[0].span(),
                &format!("{field}[0]"),
                ">= 0",
                &times[0].get_ref().literal,
            ));
        }
        let until = match times.get(1) {
            None => None,
            Some(t1) => {
                let until = self.finite(t1, &format!("{field}[1]"))?;
                if until <= from {
                    return Err(bad(format!(
                        "must end after it starts (t0 < t1), found [{}, {}]",
                        times[0].get_ref().literal,
                        t1.get_ref().literal
                    )));
                }
                Some(until)
            }
        };
        Ok(Some(Presence {
            from: from + 0.0,
            until,
        }))
    }

    /// `route` and `speed`: both or neither, only on unknown obstacles, >= 2 points, speed > 0. That the points
    /// lie inside the bounds is checked once the bounds are known ([`Checker::routes_inside`]).
    pub(super) fn route(&self, o: &RawObstacle, path: &str) -> Result<Option<Route>> {
        let (route, speed) = match (&o.route, &o.speed) {
            (None, None) => return Ok(None),
            (None, Some(s)) => {
                return Err(WorldError::BadMotion {
                    at: self.lines.span(&s.span()),
                    field: format!("{path}.speed"),
                    reason: "is given without a route; a speed belongs to a moving obstacle with route = [[x, y], ...]"
                        .into(),
                })
            }
            (Some(r), None) => {
                return Err(WorldError::MissingField {
                    at: self.lines.span(&r.span()),
                    field: format!("{path}.speed"),
                    note: "required with route".into(),
                })
            }
            (Some(r), Some(s)) => (r, s),
        };
        if o.known {
            let span = o.known_span.clone().unwrap_or_else(|| route.span());
            return Err(WorldError::BadMotion {
                at: self.lines.span(&span),
                field: format!("{path}.route"),
                reason: "is given on a known obstacle; only obstacles with known = false may move".into(),
            });
        }
        let pts = route
            .get_ref()
            .iter()
            .enumerate()
            .map(|(k, p)| self.coords(p, &format!("{path}.route[{k}]")))
            .collect::<Result<Vec<Point>>>()?;
        if pts.len() < 2 {
            return Err(WorldError::BadMotion {
                at: self.lines.span(&route.span()),
                field: format!("{path}.route"),
                reason: format!("must have at least 2 points, found {}", pts.len()),
            });
        }
        let speed = self.positive(&Some(speed.clone()), &format!("{path}.speed"), 0.0)?;
        Ok(Some(Route { points: pts, speed }))
    }

    /// Every route point of every listed obstacle lies inside the bounds.
    pub(super) fn routes_inside(&self, raw: &RawWorld, obstacles: &[Obstacle], bounds: &Bounds) -> Result<()> {
        for (i, (o, r)) in obstacles.iter().zip(&raw.obstacles).enumerate() {
            let (Some(route), Some(raw_route)) = (&o.route, &r.get_ref().route) else {
                continue;
            };
            if let Some(k) = route.points.iter().position(|p| !bounds.contains(*p)) {
                return Err(WorldError::BadMotion {
                    at: self.lines.span(&raw_route.get_ref()[k].span()),
                    field: format!("obstacles[{i}].route[{k}]"),
                    reason: format!(
                        "{} is outside the bounds {}",
                        crate::io::errors::fmt_point(route.points[k]),
                        crate::io::errors::fmt_bounds(bounds)
                    ),
                });
            }
        }
        Ok(())
    }
}
