//! From the raw schema to a checked [`World`]: every rule of `CONTRACTS.md` section 1.
//!
//! The checks run in file order (name, bounds, robot, cost, planner, obstacles, occupancy maps,
//! landmarks, mission) and stop at the first failure; the landmark freeness check, which needs every
//! obstacle, runs last.

use std::collections::BTreeMap;
use std::path::Path;

use toml::Spanned;

use crate::ids::LandmarkId;
use crate::io::errors::{nearest_name, LineIndex, WorldError};
use crate::io::limits;
use crate::io::ros::{self, Semantics};
use crate::io::schema::*;
use crate::math::{point, Point, Real};
use crate::shape::{check_polygon, PolygonDefect, Shape};
use crate::world::{Bounds, CostParams, Landmark, Mission, Obstacle, ObstacleSource, PlannerParams, World};

mod free;
mod motion;
mod robot;

type Result<T> = std::result::Result<T, WorldError>;

/// The largest magnitude of a coordinate or size, in metres (`CONTRACTS.md` section 1).
pub const MAX_MAGNITUDE: Real = 1e6;

/// Checks `raw` and builds the world. `origin` is the world file (for the default name and for
/// resolving occupancy map paths).
pub(crate) fn check(raw: &RawWorld, origin: &Path, lines: &LineIndex<'_>) -> Result<World> {
    let c = Checker { lines };
    let name = c.name(raw, origin)?;
    let given_bounds = raw.bounds.as_ref().map(|b| c.bounds(b)).transpose()?;
    let robot = c.robot(&raw.robot)?;
    let cost = c.cost(raw)?;
    let planner = c.planner(&raw.planner)?;
    c.counts(raw)?;
    let mut obstacles = raw
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| c.obstacle(i, o))
        .collect::<Result<Vec<_>>>()?;
    let mut map_extent: Option<Bounds> = None;
    for (k, occ) in raw.occupancy.iter().enumerate() {
        let room = limits::MAX_OBSTACLES.saturating_sub(obstacles.len());
        let (shapes, extent) = c.occupancy(k, occ, origin, room)?;
        let known = occ.get_ref().known;
        obstacles.extend(
            shapes
                .into_iter()
                .map(|shape| Obstacle::fixed(shape, known, ObstacleSource::Occupancy(k))),
        );
        map_extent = Some(match map_extent {
            None => extent,
            Some(b) => Bounds::new(
                point(b.min.x.min(extent.min.x), b.min.y.min(extent.min.y)),
                point(b.max.x.max(extent.max.x), b.max.y.max(extent.max.y)),
            ),
        });
    }
    let bounds = match (given_bounds, map_extent) {
        (Some(b), _) => b,
        (None, Some(extent)) => extent,
        (None, None) => {
            return Err(WorldError::MissingField {
                at: lines.file(),
                field: "bounds".into(),
                note: "required unless an [[occupancy]] map gives the extent".into(),
            })
        }
    };
    c.resolution_floor(raw, &cost, &bounds)?;
    c.routes_inside(raw, &obstacles, &bounds)?;
    let landmarks = c.landmarks(raw, &bounds)?;
    let mission = c.mission(&raw.mission, &landmarks)?;
    let world = World {
        name,
        bounds,
        robot,
        cost,
        planner,
        obstacles,
        landmarks,
        mission,
    };
    c.landmarks_free(raw, &world)?;
    Ok(world)
}

struct Checker<'a> {
    lines: &'a LineIndex<'a>,
}

impl Checker<'_> {
    fn name(&self, raw: &RawWorld, origin: &Path) -> Result<String> {
        match &raw.name {
            Some(n) => self.non_empty(n, "name"),
            None => Ok(origin
                .file_stem()
                .map_or_else(|| "world".to_string(), |s| s.to_string_lossy().into_owned())),
        }
    }

    fn bounds(&self, b: &Spanned<RawBounds>) -> Result<Bounds> {
        let min = self.coords(&b.get_ref().min, "bounds.min")?;
        let max = self.coords(&b.get_ref().max, "bounds.max")?;
        self.non_empty_box(b.span(), "bounds", min, max)?;
        Ok(Bounds::new(min, max))
    }

    fn cost(&self, raw: &RawWorld) -> Result<CostParams> {
        let c = &raw.cost;
        let d = CostParams::default();
        let w_a = self.non_negative(&c.w_a, "cost.w_a", d.w_a)?;
        let w_b = self.non_negative(&c.w_b, "cost.w_b", d.w_b)?;
        let resolution = self.positive(&c.resolution, "cost.resolution", d.resolution)?;
        if w_a == 0.0 && w_b == 0.0 {
            let span = raw.cost_span.clone().unwrap_or(0..0);
            return Err(WorldError::ZeroWeights {
                at: self.lines.span(&span),
            });
        }
        Ok(CostParams { w_a, w_b, resolution })
    }

    fn planner(&self, p: &RawPlanner) -> Result<PlannerParams> {
        let d = PlannerParams::default();
        let seed = match &p.seed {
            None => d.seed,
            Some(w) => match w.get_ref().value.and_then(|v| u64::try_from(v).ok()) {
                Some(v) => v,
                None => {
                    return Err(self.out_of_range(
                        w.span(),
                        "planner.seed",
                        "a whole number in [0, 18446744073709551615]",
                        &w.get_ref().literal,
                    ))
                }
            },
        };
        Ok(PlannerParams {
            seed,
            eta_a: self.fraction(&p.eta_a, "planner.eta_a", d.eta_a)?,
            eta_d: self.fraction(&p.eta_d, "planner.eta_d", d.eta_d)?,
        })
    }

    fn obstacle(&self, i: usize, o: &Spanned<RawObstacle>) -> Result<Obstacle> {
        let path = format!("obstacles[{i}]");
        let shape = match &o.get_ref().shape {
            RawShape::Rect { min, max } => {
                let lo = self.coords(min, &format!("{path}.min"))?;
                let hi = self.coords(max, &format!("{path}.max"))?;
                self.non_empty_box(o.span(), &path, lo, hi)?;
                Shape::Rect { min: lo, max: hi }
            }
            RawShape::Circle { center, radius } => {
                let center = self.coords(center, &format!("{path}.center"))?;
                let radius = self.positive(&Some(radius.clone()), &format!("{path}.radius"), 0.0)?;
                Shape::Circle { center, radius }
            }
            RawShape::Polygon { points } => {
                let pts = points
                    .get_ref()
                    .iter()
                    .enumerate()
                    .map(|(k, p)| self.coords(p, &format!("{path}.points[{k}]")))
                    .collect::<Result<Vec<Point>>>()?;
                check_polygon(&pts).map_err(|defect| WorldError::BadPolygon {
                    at: self.lines.span(&points.span()),
                    field: format!("{path}.points"),
                    defect: describe_defect(&defect, pts.len()),
                })?;
                Shape::Polygon { points: pts }
            }
        };
        Ok(Obstacle {
            shape,
            known: o.get_ref().known,
            source: ObstacleSource::Listed(i),
            present: self.present(o.get_ref(), &path)?,
            route: self.route(o.get_ref(), &path)?,
        })
    }

    /// The counts that the limits bound, checked before any of them is processed.
    fn counts(&self, raw: &RawWorld) -> Result<()> {
        let too_many = |span: Option<std::ops::Range<usize>>, what: &str, count: usize, limit: usize| {
            if count <= limit {
                return Ok(());
            }
            Err(WorldError::TooMany {
                at: span.map_or_else(|| self.lines.file(), |s| self.lines.span(&s)),
                what: what.into(),
                count,
                limit,
            })
        };
        let first_obstacle = raw.obstacles.first().map(|o| o.span());
        too_many(
            first_obstacle,
            "the number of obstacles",
            raw.obstacles.len(),
            limits::MAX_OBSTACLES,
        )?;
        for (i, o) in raw.obstacles.iter().enumerate() {
            if let RawShape::Polygon { points } = &o.get_ref().shape {
                let what = format!("the number of points of obstacles[{i}]");
                let n = points.get_ref().len();
                too_many(Some(points.span()), &what, n, limits::MAX_POLYGON_VERTICES)?;
            }
        }
        let span = raw.landmarks_span.clone();
        too_many(
            span.clone(),
            "the number of landmarks",
            raw.landmarks.len(),
            limits::MAX_LANDMARKS,
        )?;
        let tasks = raw.landmarks.iter().map(|l| l.get_ref().tasks.len()).sum();
        too_many(span, "the number of tasks", tasks, limits::MAX_TASKS)
    }

    /// `cost.resolution` at least [`limits::min_resolution`] of the bounds' diagonal, so that the eq. (1)
    /// integral of any path inside the bounds takes a bounded number of samples.
    fn resolution_floor(&self, raw: &RawWorld, cost: &CostParams, bounds: &Bounds) -> Result<()> {
        let diagonal = bounds.width().hypot(bounds.height());
        let floor = limits::min_resolution(diagonal);
        if cost.resolution >= floor {
            return Ok(());
        }
        let (span, found) = match &raw.cost.resolution {
            Some(n) => (n.span(), n.get_ref().literal.clone()),
            None => (
                raw.cost_span.clone().unwrap_or(0..0),
                crate::io::errors::fmt_num(cost.resolution),
            ),
        };
        let allowed = format!(
            "at least {} m (the limit: 1e-6 m and the bounds' diagonal / 10^7)",
            crate::io::errors::fmt_num(floor)
        );
        Err(self.out_of_range(span, "cost.resolution", &allowed, &found))
    }

    /// Loads the `k`-th occupancy map: its obstacle shapes (at most `room`) and its extent.
    fn occupancy(
        &self,
        k: usize,
        occ: &Spanned<RawOccupancy>,
        origin: &Path,
        room: usize,
    ) -> Result<(Vec<Shape>, Bounds)> {
        let o = occ.get_ref();
        let semantics = match &o.semantics {
            None => Semantics::default(),
            Some(s) => Semantics::from_name(s.get_ref()).ok_or_else(|| WorldError::BadChoice {
                at: self.lines.span(&s.span()),
                field: format!("occupancy[{k}].semantics"),
                found: s.get_ref().clone(),
                allowed: Semantics::NAMES,
                suggestion: nearest_name(s.get_ref(), Semantics::NAMES.iter().copied()),
            })?,
        };
        let at = self.lines.span(&o.map.span());
        if o.map.get_ref().trim().is_empty() {
            return Err(WorldError::EmptyName {
                at,
                field: format!("occupancy[{k}].map"),
            });
        }
        let dir = origin.parent().unwrap_or(Path::new(""));
        let yaml = dir.join(o.map.get_ref());
        let wrap = |source| WorldError::Occupancy {
            at: at.clone(),
            index: k,
            source: Box::new(source),
        };
        let grid = ros::load_map(&yaml, semantics).map_err(wrap)?;
        let extent = grid.extent();
        let too_far = [extent.min.x, extent.min.y, extent.max.x, extent.max.y]
            .iter()
            .any(|v| v.abs() > MAX_MAGNITUDE);
        if too_far {
            return Err(wrap(ros::RosMapError::TooLarge {
                file: yaml.clone(),
                what: format!(
                    "the map extent {} reaches beyond 1e6 m from the origin",
                    crate::io::errors::fmt_bounds(&extent)
                ),
            }));
        }
        let shapes = grid.obstacle_shapes_at_most(room).map_err(|made| {
            wrap(ros::RosMapError::TooLarge {
                file: yaml.clone(),
                what: format!(
                    "its occupied cells make more than {made} rectangle obstacles, beyond the limit of {} \
                     obstacles in a world (a checkerboard-like map cannot be merged)",
                    limits::MAX_OBSTACLES
                ),
            })
        })?;
        Ok((shapes, extent))
    }

    fn landmarks(&self, raw: &RawWorld, bounds: &Bounds) -> Result<Vec<Landmark>> {
        if raw.landmarks.is_empty() {
            let at = raw
                .landmarks_span
                .as_ref()
                .map_or_else(|| self.lines.file(), |s| self.lines.span(s));
            return Err(WorldError::NoLandmarks { at });
        }
        let mut first_index: BTreeMap<&str, usize> = BTreeMap::new();
        let mut out = Vec::with_capacity(raw.landmarks.len());
        for (i, l) in raw.landmarks.iter().enumerate() {
            let l = l.get_ref();
            let name = self.non_empty(&l.name, &format!("landmarks[{i}].name"))?;
            if let Some(&first) = first_index.get(name.as_str()) {
                return Err(WorldError::DuplicateLandmark {
                    at: self.lines.span(&l.name.span()),
                    name,
                    first,
                    index: i,
                });
            }
            first_index.insert(l.name.get_ref(), i);
            let at = self.coords(&l.at, &format!("landmarks[{i}].at"))?;
            if !bounds.contains(at) {
                return Err(WorldError::LandmarkOutside {
                    at: self.lines.span(&l.at.span()),
                    index: i,
                    name,
                    point: at,
                    bounds: *bounds,
                });
            }
            let mut tasks: Vec<String> = Vec::with_capacity(l.tasks.len());
            // A set beside the list: a landmark may hold up to 10^6 tasks, and `contains` on the list
            // made this loop quadratic.
            let mut seen: std::collections::BTreeSet<&str> = std::collections::BTreeSet::new();
            for (t, task) in l.tasks.iter().enumerate() {
                let field = format!("landmarks[{i}].tasks[{t}]");
                let task_name = self.non_empty(task, &field)?;
                if !seen.insert(task.get_ref().as_str()) {
                    return Err(WorldError::DuplicateTask {
                        at: self.lines.span(&task.span()),
                        field,
                        task: task_name,
                        landmark: name,
                    });
                }
                tasks.push(task_name);
            }
            out.push(Landmark { name, at, tasks });
        }
        Ok(out)
    }

    fn mission(&self, m: &Spanned<RawMission>, landmarks: &[Landmark]) -> Result<Mission> {
        let find = |s: &Spanned<String>, field: &str| -> Result<LandmarkId> {
            match landmarks.iter().position(|l| &l.name == s.get_ref()) {
                Some(i) => Ok(LandmarkId::from_index(i)),
                None => Err(WorldError::UnknownLandmark {
                    at: self.lines.span(&s.span()),
                    field: field.to_string(),
                    name: s.get_ref().clone(),
                    suggestion: nearest_name(s.get_ref(), landmarks.iter().map(|l| l.name.as_str())).map(String::from),
                }),
            }
        };
        let m = m.get_ref();
        let start = find(&m.start, "mission.start")?;
        let goal = m.goal.as_ref().map(|g| find(g, "mission.goal")).transpose()?;
        let start_heading = m
            .start_heading
            .as_ref()
            .map(|h| self.finite(h, "mission.start_heading"))
            .transpose()?;
        Ok(Mission {
            start,
            goal,
            start_heading,
        })
    }

    /// Every landmark must be free against every obstacle (known and unknown) and the walls
    /// ([`free::first_blocked`]).
    fn landmarks_free(&self, raw: &RawWorld, world: &World) -> Result<()> {
        let Some(b) = free::first_blocked(world) else {
            return Ok(());
        };
        let l = &world.landmarks[b.landmark];
        let blocker = match b.obstacle {
            Some(k) => describe_obstacle(&world.obstacles[k], raw),
            None => crate::io::errors::WALL.to_string(),
        };
        Err(WorldError::LandmarkNotFree {
            at: self.lines.span(&raw.landmarks[b.landmark].get_ref().at.span()),
            index: b.landmark,
            name: l.name.clone(),
            point: l.at,
            blocker,
            distance: b.distance,
            radius: world.robot.radius,
        })
    }

    // ---- Values --------------------------------------------------------------------------------------

    fn finite(&self, n: &Spanned<Num>, field: &str) -> Result<Real> {
        let v = n.get_ref().value;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(WorldError::NotFinite {
                at: self.lines.span(&n.span()),
                field: field.into(),
                literal: n.get_ref().literal.clone(),
            })
        }
    }

    /// A finite number of magnitude at most [`MAX_MAGNITUDE`].
    fn bounded(&self, n: &Spanned<Num>, field: &str) -> Result<Real> {
        let v = self.finite(n, field)?;
        if v.abs() > MAX_MAGNITUDE {
            return Err(self.out_of_range(n.span(), field, "within 1e6 in magnitude", &n.get_ref().literal));
        }
        Ok(v)
    }

    fn coords(&self, p: &Spanned<RawPoint>, field: &str) -> Result<Point> {
        let p = p.get_ref();
        Ok(point(
            self.bounded(&p.x, &format!("{field}[0]"))?,
            self.bounded(&p.y, &format!("{field}[1]"))?,
        ))
    }

    fn positive(&self, n: &Option<Spanned<Num>>, field: &str, default: Real) -> Result<Real> {
        let Some(n) = n else { return Ok(default) };
        let v = self.bounded(n, field)?;
        if v <= 0.0 {
            return Err(self.out_of_range(n.span(), field, "> 0", &n.get_ref().literal));
        }
        Ok(v)
    }

    fn non_negative(&self, n: &Option<Spanned<Num>>, field: &str, default: Real) -> Result<Real> {
        let Some(n) = n else { return Ok(default) };
        let v = self.finite(n, field)?;
        if v < 0.0 {
            return Err(self.out_of_range(n.span(), field, ">= 0", &n.get_ref().literal));
        }
        // -0.0 is a zero weight; store it as +0.0 so that it writes and compares as 0.
        Ok(v + 0.0)
    }

    fn fraction(&self, n: &Option<Spanned<Num>>, field: &str, default: Real) -> Result<Real> {
        let Some(n) = n else { return Ok(default) };
        let v = self.finite(n, field)?;
        if !(0.0..1.0).contains(&v) {
            return Err(self.out_of_range(n.span(), field, "in [0, 1)", &n.get_ref().literal));
        }
        Ok(v + 0.0)
    }

    fn non_empty(&self, s: &Spanned<String>, field: &str) -> Result<String> {
        if s.get_ref().trim().is_empty() {
            Err(WorldError::EmptyName {
                at: self.lines.span(&s.span()),
                field: field.into(),
            })
        } else {
            Ok(s.get_ref().clone())
        }
    }

    fn non_empty_box(&self, span: std::ops::Range<usize>, field: &str, min: Point, max: Point) -> Result<()> {
        let axis = if min.x >= max.x {
            'x'
        } else if min.y >= max.y {
            'y'
        } else {
            return Ok(());
        };
        Err(WorldError::EmptyBox {
            at: self.lines.span(&span),
            field: field.into(),
            axis,
            min,
            max,
        })
    }

    fn out_of_range(&self, span: std::ops::Range<usize>, field: &str, allowed: &str, found: &str) -> WorldError {
        WorldError::OutOfRange {
            at: self.lines.span(&span),
            field: field.into(),
            allowed: allowed.into(),
            found: found.into(),
        }
    }
}

fn describe_defect(defect: &PolygonDefect, n: usize) -> String {
    match defect {
        PolygonDefect::TooFewPoints => format!("it has {n} points and needs at least 3"),
        PolygonDefect::RepeatedPoint(i) => format!("points {i} and {} coincide", (i + 1) % n.max(1)),
        PolygonDefect::SelfIntersecting(i, j) => {
            format!(
                "edge {i} (points {i} to {}) meets edge {j} (points {j} to {})",
                (i + 1) % n,
                (j + 1) % n
            )
        }
        PolygonDefect::ZeroArea => "its points enclose no area".to_string(),
    }
}

/// How messages name an obstacle of the world.
fn describe_obstacle(o: &Obstacle, raw: &RawWorld) -> String {
    let kind = match o.shape {
        Shape::Rect { .. } => "rect",
        Shape::Circle { .. } => "circle",
        Shape::Polygon { .. } => "polygon",
    };
    let known = if o.known { "" } else { ", unknown" };
    match &o.source {
        ObstacleSource::Listed(i) => format!("obstacles[{i}] ({kind}{known})"),
        ObstacleSource::Occupancy(k) => {
            let map = raw
                .occupancy
                .get(*k)
                .map_or_else(String::new, |m| format!(" (\"{}\")", m.get_ref().map.get_ref()));
            format!("an occupied cell of occupancy[{k}]{map}")
        }
        ObstacleSource::Generated => format!("a generated {kind}{known}"),
    }
}
