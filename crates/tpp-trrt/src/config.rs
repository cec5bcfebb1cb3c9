//! [`Config`]: every tunable of the planners, with units and documented defaults (`crate::defaults`).
//!
//! Build one with [`Config::for_space`] (or [`Config::for_world`]), which derives the map-dependent values
//! (step size from the extent, as OMPL's `SelfConfig`; the free area behind the RRT* ball), then adjust fields.
//! Planners check it with [`Config::validate`] when they are built.

use tpp_geom::{Bounds, CostSpace, ObstacleSet, Real, Space, World};

use crate::defaults;

/// How RRT* picks the near set of a new vertex (for choose-parent and rewiring) and of tree-to-tree links.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NeighbourRule {
    /// Every vertex within `r(n) = min(eta, gamma * (ln(n+1) / (n+1))^(1/2))` with
    /// `gamma = rf * (2 (1 + 1/d) mu(X_free) / zeta_d)^(1/d) = rf * sqrt(3 mu / pi)` in the plane
    /// (Karaman and Frazzoli's RRT* ball, capped by the step size).
    #[default]
    Radius,
    /// The `k(n) = ceil(k_rrt * ln(n+1))` nearest vertices with `k_rrt = rf * 2^(d+1) e (1 + 1/d) = rf * 12 e`,
    /// dropping those farther than `eta` (OMPL's k-nearest RRT*).
    KNearest,
}

/// The transition test of T-RRT in the form of Devaurs et al. (ICRA 2013), `ALGORITHMS.md` section 1b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitionConfig {
    /// Initial temperature `T_init` in state-cost units (1/m^2), by default also the lowest. Default
    /// [`defaults::INIT_TEMPERATURE`]. `+inf` accepts every extension (plain RRT*).
    pub init_temperature: Real,
    /// The temperature floor `T_min` (1/m^2): `None` (the default) floors `T` at `init_temperature`, as
    /// libmove3d's T-RRT* does (`ALGORITHMS.md` section 1b); `Some(t)` with `0 < t <= init_temperature` lets
    /// cooling go down to `t` (the paper states no floor; `docs/PERFORMANCE.md` measures both).
    pub min_temperature: Option<Real>,
    /// Highest temperature `T_max` (1/m^2), >= `init_temperature` (ignored when that is `+inf`). Default [`defaults::MAX_TEMPERATURE`].
    pub max_temperature: Real,
    /// A rejection multiplies `T` by `2^temperature_rate` (>= 0). Default [`defaults::TEMPERATURE_RATE`].
    pub temperature_rate: Real,
    /// An accepted uphill step of `dc` divides `T` by `2^(dc / (cost_range_factor * range))`, where `range`
    /// is the spread of state costs in the tree (at least 1). > 0. Default [`defaults::COST_RANGE_FACTOR`].
    pub cost_range_factor: Real,
    /// Extensions to a state cost above this are always rejected (1/m^2, > 0, may be `+inf`, the default).
    pub cost_threshold: Real,
}

impl Default for TransitionConfig {
    fn default() -> Self {
        Self {
            init_temperature: defaults::INIT_TEMPERATURE,
            min_temperature: None,
            max_temperature: defaults::MAX_TEMPERATURE,
            temperature_rate: defaults::TEMPERATURE_RATE,
            cost_range_factor: defaults::COST_RANGE_FACTOR,
            cost_threshold: Real::INFINITY,
        }
    }
}

/// Post-processing of extracted paths (see [`crate::path`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathConfig {
    /// Cost-based shortcutting tries segments over at most this many path vertices (>= 2). Default
    /// [`defaults::SHORTCUT_WINDOW`].
    pub shortcut_window: usize,
    /// Passes of vertex relaxation after shortcutting (0 turns it off). Default [`defaults::RELAX_ROUNDS`].
    pub relax_rounds: usize,
    /// First trial displacement of a vertex in relaxation, metres (> 0).
    pub relax_initial_step: Real,
    /// Smallest trial displacement in relaxation, metres (> 0, <= `relax_initial_step`). Default
    /// [`defaults::RELAX_MIN_STEP`].
    pub relax_min_step: Real,
    /// A pair's path is post-processed again only when its search cost dropped by at least this fraction
    /// (in [0, 1)) since the last time, so anytime callers do not redo the work for every small rewire.
    /// Default [`defaults::REOPTIMIZE_GAIN`].
    pub reoptimize_gain: Real,
}

/// Every tunable of the planners; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Steering step `eta`, metres (> 0): the longest edge growth makes, and the cap of the RRT* radius.
    /// [`Config::for_space`] sets [`defaults::STEP_FRACTION`] times the larger side of the bounds.
    pub step_size: Real,
    /// RRT* rewire factor `rf` (> 0). Default [`defaults::REWIRE_FACTOR`].
    pub rewire_factor: Real,
    /// Near-set rule of choose-parent, rewiring and links. Default [`NeighbourRule::Radius`].
    pub neighbours: NeighbourRule,
    /// Area of the free space `mu(X_free)`, square metres (> 0), behind the RRT* ball constant.
    /// [`Config::for_space`] estimates it on a lattice.
    pub free_area: Real,
    /// Probability in [0, 1] that a tree samples another tree's root instead of a uniform point. Default
    /// [`defaults::LANDMARK_BIAS`].
    pub landmark_bias: Real,
    /// Probability in [0, 1] that a tree draws its sample by the bridge test (narrow passages), with
    /// `landmark_bias + bridge_bias <= 1`. Default [`defaults::BRIDGE_BIAS`].
    pub bridge_bias: Real,
    /// Share in [0, 1] of a tree's samples that are neither another root nor a bridge-test sample which fall
    /// near its own root (uniform in the square of half-side [`crate::MultiTree::local_reach`] around it, cut
    /// to the map) instead of anywhere: with many landmarks the task plan uses the pairs of near neighbours,
    /// whose paths need trees dense around the landmarks, not spread over the whole map. Default
    /// [`defaults::LOCAL_BIAS`].
    pub local_bias: Real,
    /// The reach of local samples is [`defaults::LOCAL_REACH_FACTOR`] times the distance from the root to its
    /// `local_neighbours`-th nearest other root (>= 1); with no more other roots than that, local samples
    /// are uniform over the map. Default [`defaults::LOCAL_NEIGHBOURS`].
    pub local_neighbours: usize,
    /// Spread of the bridge test's second point, metres (> 0). [`Config::for_space`] sets
    /// [`defaults::BRIDGE_SIGMA_RADII`] robot radii, at most the step size.
    pub bridge_sigma: Real,
    /// Point pairs one bridge-test sample tries (>= 1) before it falls back to a uniform sample. Default
    /// [`defaults::BRIDGE_TRIES`].
    pub bridge_tries: usize,
    /// Extensions toward bridge-test samples skip the transition test (see
    /// [`crate::extend::Extender::extend_with`]). Default [`defaults::BRIDGE_SKIPS_TRANSITION`].
    pub bridge_skips_transition: bool,
    /// Probability in [0, 1] that a tree with a guide (a grid route from its root to another component's
    /// tree, for trees outside the largest component; see [`crate::MultiTree::guide`]) samples along it,
    /// as a narrow-passage sample ([`Config::bridge_skips_transition`] applies). Default
    /// [`defaults::GUIDE_BIAS`].
    pub guide_bias: Real,
    /// Extra turns per round-robin cycle of each tree outside the largest component of found pairs (see
    /// [`crate::MultiTree`]). Default [`defaults::ISOLATED_TURNS`].
    pub isolated_turns: usize,
    /// Links between trees are kept while below this factor (>= 1) times the pair's best cost. Default
    /// [`defaults::LINK_KEEP_FACTOR`].
    pub link_keep_factor: Real,
    /// At most this many links (>= 1), the cheapest, are kept per landmark pair. Default
    /// [`defaults::LINKS_PER_PAIR`].
    pub links_per_pair: usize,
    /// The transition test.
    pub transition: TransitionConfig,
    /// Path post-processing.
    pub path: PathConfig,
}

/// A [`Config`] field out of range, or a planner set up on roots that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A numeric field outside its range.
    #[error("config field `{field}` is {value}: it must be {allowed}")]
    OutOfRange {
        /// The field's name.
        field: &'static str,
        /// Its value, printed.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A tree root (a landmark, a start or a goal) is not free in the space.
    #[error("root {index} at [{x}, {y}] is not free (clearance {clearance}): every root must be free")]
    RootNotFree {
        /// Position of the root in the list given to the planner.
        index: usize,
        /// Its x coordinate.
        x: Real,
        /// Its y coordinate.
        y: Real,
        /// Its clearance in the space.
        clearance: Real,
    },
}

fn check(field: &'static str, value: Real, ok: bool, allowed: &'static str) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            field,
            value: format!("{value}"),
            allowed,
        })
    }
}

impl TransitionConfig {
    /// Checks every field against its documented range (field names as in [`Config`]).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let t = self;
        let pos = "a finite number > 0";
        check(
            "transition.init_temperature",
            t.init_temperature,
            t.init_temperature > 0.0,
            "> 0 (may be +inf)",
        )?;
        if let Some(floor) = t.min_temperature {
            check(
                "transition.min_temperature",
                floor,
                floor > 0.0 && floor <= t.init_temperature,
                "> 0 and <= transition.init_temperature",
            )?;
        }
        check(
            "transition.max_temperature",
            t.max_temperature,
            t.max_temperature >= t.init_temperature || t.init_temperature == Real::INFINITY,
            ">= transition.init_temperature",
        )?;
        check(
            "transition.temperature_rate",
            t.temperature_rate,
            t.temperature_rate.is_finite() && t.temperature_rate >= 0.0,
            "a finite number >= 0",
        )?;
        check(
            "transition.cost_range_factor",
            t.cost_range_factor,
            t.cost_range_factor.is_finite() && t.cost_range_factor > 0.0,
            pos,
        )?;
        check(
            "transition.cost_threshold",
            t.cost_threshold,
            t.cost_threshold > 0.0,
            "> 0 (may be +inf)",
        )?;
        Ok(())
    }
}

impl PathConfig {
    /// Checks every field against its documented range (field names as in [`Config`]).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let p = self;
        let pos = "a finite number > 0";
        check(
            "path.shortcut_window",
            p.shortcut_window as Real,
            p.shortcut_window >= 2,
            "an integer >= 2",
        )?;
        check(
            "path.relax_initial_step",
            p.relax_initial_step,
            p.relax_initial_step.is_finite() && p.relax_initial_step > 0.0,
            pos,
        )?;
        check(
            "path.relax_min_step",
            p.relax_min_step,
            p.relax_min_step > 0.0 && p.relax_min_step <= p.relax_initial_step,
            "> 0 and <= path.relax_initial_step",
        )?;
        check(
            "path.reoptimize_gain",
            p.reoptimize_gain,
            (0.0..1.0).contains(&p.reoptimize_gain),
            "in [0, 1)",
        )?;
        Ok(())
    }
}

impl Config {
    /// The defaults for `space`: step size from its extent, free area estimated on a lattice of clearances.
    pub fn for_space(space: &impl CostSpace) -> Self {
        let bounds = space.bounds();
        let step_size = defaults::STEP_FRACTION * bounds.max_extent();
        Self {
            step_size,
            rewire_factor: defaults::REWIRE_FACTOR,
            neighbours: NeighbourRule::Radius,
            free_area: estimate_free_area(space),
            landmark_bias: defaults::LANDMARK_BIAS,
            bridge_bias: defaults::BRIDGE_BIAS,
            local_bias: defaults::LOCAL_BIAS,
            local_neighbours: defaults::LOCAL_NEIGHBOURS,
            bridge_sigma: (defaults::BRIDGE_SIGMA_RADII * space.robot_radius()).min(step_size),
            bridge_tries: defaults::BRIDGE_TRIES,
            bridge_skips_transition: defaults::BRIDGE_SKIPS_TRANSITION,
            guide_bias: defaults::GUIDE_BIAS,
            isolated_turns: defaults::ISOLATED_TURNS,
            link_keep_factor: defaults::LINK_KEEP_FACTOR,
            links_per_pair: defaults::LINKS_PER_PAIR,
            transition: TransitionConfig::default(),
            path: PathConfig {
                shortcut_window: defaults::SHORTCUT_WINDOW,
                relax_rounds: defaults::RELAX_ROUNDS,
                relax_initial_step: defaults::RELAX_INITIAL_STEP_FRACTION * step_size,
                relax_min_step: defaults::RELAX_MIN_STEP.min(defaults::RELAX_INITIAL_STEP_FRACTION * step_size),
                reoptimize_gain: defaults::REOPTIMIZE_GAIN,
            },
        }
    }

    /// [`Config::for_space`] on the known obstacles of `world`.
    pub fn for_world(world: &World) -> Self {
        Self::for_space(&Space::from_world(world, ObstacleSet::Known))
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_growth()?;
        self.transition.validate()?;
        self.path.validate()
    }

    /// The growth fields: step, rewire factor, free area, sampling biases and link limits.
    fn validate_growth(&self) -> Result<(), ConfigError> {
        let pos = "a finite number > 0";
        check(
            "step_size",
            self.step_size,
            self.step_size.is_finite() && self.step_size > 0.0,
            pos,
        )?;
        check(
            "rewire_factor",
            self.rewire_factor,
            self.rewire_factor.is_finite() && self.rewire_factor > 0.0,
            pos,
        )?;
        check(
            "free_area",
            self.free_area,
            self.free_area.is_finite() && self.free_area > 0.0,
            pos,
        )?;
        check(
            "landmark_bias",
            self.landmark_bias,
            (0.0..=1.0).contains(&self.landmark_bias),
            "in [0, 1]",
        )?;
        check(
            "bridge_bias",
            self.bridge_bias,
            (0.0..=1.0).contains(&self.bridge_bias) && self.landmark_bias + self.bridge_bias <= 1.0,
            "in [0, 1] with landmark_bias + bridge_bias <= 1",
        )?;
        check(
            "local_bias",
            self.local_bias,
            (0.0..=1.0).contains(&self.local_bias),
            "in [0, 1]",
        )?;
        check(
            "guide_bias",
            self.guide_bias,
            (0.0..=1.0).contains(&self.guide_bias),
            "in [0, 1]",
        )?;
        check(
            "local_neighbours",
            self.local_neighbours as Real,
            self.local_neighbours >= 1,
            "an integer >= 1",
        )?;
        check(
            "bridge_sigma",
            self.bridge_sigma,
            self.bridge_sigma.is_finite() && self.bridge_sigma > 0.0,
            pos,
        )?;
        check(
            "bridge_tries",
            self.bridge_tries as Real,
            self.bridge_tries >= 1,
            "an integer >= 1",
        )?;
        check(
            "link_keep_factor",
            self.link_keep_factor,
            self.link_keep_factor.is_finite() && self.link_keep_factor >= 1.0,
            "a finite number >= 1",
        )?;
        check(
            "links_per_pair",
            self.links_per_pair as Real,
            self.links_per_pair >= 1,
            "an integer >= 1",
        )?;
        Ok(())
    }

    /// The RRT* ball constant `gamma = rf * sqrt(3 mu(X_free) / pi)` in metres.
    pub fn gamma(&self) -> Real {
        self.rewire_factor * (3.0 * self.free_area / std::f64::consts::PI).sqrt()
    }

    /// The near-set radius for a tree of `n` vertices: `min(eta, gamma * sqrt(ln(n+1) / (n+1)))`, metres.
    pub fn rewire_radius(&self, n: usize) -> Real {
        let m = (n + 1) as Real;
        self.step_size.min(self.gamma() * (m.ln() / m).sqrt())
    }

    /// The near-set size for a tree of `n` vertices under [`NeighbourRule::KNearest`]:
    /// `ceil(rf * 12 e * ln(n+1))`.
    pub fn rewire_k(&self, n: usize) -> usize {
        let k_rrt = self.rewire_factor * 12.0 * std::f64::consts::E;
        (k_rrt * ((n + 1) as Real).ln()).ceil().max(1.0) as usize
    }
}

/// The recommended clearance-field spacing for `bounds`: `max_extent / 400`, at least 5 cm (0.25 m on a
/// 100 m map; the field's error bound is `spacing / sqrt(2)`).
pub fn field_spacing(bounds: &Bounds) -> Real {
    (bounds.max_extent() / defaults::FIELD_CELLS_PER_SIDE).max(defaults::FIELD_MIN_SPACING)
}

/// The free area of `space`, estimated as the share of free cell centres on a 64 x 64 lattice times the area
/// of the bounds (at least one lattice cell, so the estimate is never 0).
pub fn estimate_free_area(space: &impl CostSpace) -> Real {
    let b = space.bounds();
    let n = defaults::FREE_AREA_LATTICE;
    let mut free = 0usize;
    for j in 0..n {
        for i in 0..n {
            let q = tpp_geom::point(
                b.min.x + (i as Real + 0.5) / n as Real * b.width(),
                b.min.y + (j as Real + 0.5) / n as Real * b.height(),
            );
            if space.clearance(q) > 0.0 {
                free += 1;
            }
        }
    }
    b.area() * free.max(1) as Real / (n * n) as Real
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, CostParams, Shape};

    fn space() -> Space {
        let mut s = Space::new(
            Bounds::new(point(0.0, 0.0), point(100.0, 50.0)),
            0.5,
            CostParams::default(),
        );
        s.add_obstacle(&Shape::Rect {
            min: point(0.0, 0.0),
            max: point(50.0, 50.0),
        });
        s
    }

    #[test]
    fn for_space_derives_step_and_free_area() {
        let c = Config::for_space(&space());
        assert_eq!(c.step_size, 3.0);
        // Half the map is an obstacle; the other half loses a 0.5 m margin along its walls.
        assert!(c.free_area > 2000.0 && c.free_area < 2500.0, "{}", c.free_area);
        c.validate().unwrap();
    }

    #[test]
    fn radius_is_capped_by_the_step_and_shrinks() {
        let c = Config::for_space(&space());
        assert_eq!(c.rewire_radius(1), c.step_size);
        assert!(c.rewire_radius(1_000_000) < c.step_size);
        assert!(c.rewire_radius(2_000_000) < c.rewire_radius(1_000_000));
        assert_eq!(c.rewire_k(0), 1);
        assert!(c.rewire_k(1000) > c.rewire_k(100));
    }

    #[test]
    fn validate_names_the_field() {
        let mut c = Config::for_space(&space());
        c.landmark_bias = 1.5;
        let e = c.validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "config field `landmark_bias` is 1.5: it must be in [0, 1]"
        );
        let mut c = Config::for_space(&space());
        c.bridge_bias = 0.96;
        assert!(matches!(
            c.validate(),
            Err(ConfigError::OutOfRange {
                field: "bridge_bias",
                ..
            })
        ));
        c.bridge_bias = 0.9;
        c.validate().unwrap();
        c.local_bias = 1.01;
        assert!(matches!(
            c.validate(),
            Err(ConfigError::OutOfRange {
                field: "local_bias",
                ..
            })
        ));
        c.local_bias = 1.0;
        c.local_neighbours = 0;
        assert!(matches!(
            c.validate(),
            Err(ConfigError::OutOfRange {
                field: "local_neighbours",
                ..
            })
        ));
        c.local_neighbours = 1;
        c.validate().unwrap();
        c.bridge_sigma = 0.0;
        assert!(matches!(
            c.validate(),
            Err(ConfigError::OutOfRange {
                field: "bridge_sigma",
                ..
            })
        ));
        let mut c = Config::for_space(&space());
        c.step_size = Real::NAN;
        assert!(matches!(
            c.validate(),
            Err(ConfigError::OutOfRange { field: "step_size", .. })
        ));
        let mut c = Config::for_space(&space());
        c.transition.max_temperature = 0.5 * c.transition.init_temperature;
        assert!(c.validate().is_err());
    }
}
