//! [`RrtxConfig`]: the two tunables of the repair, with units and defaults.

use tpp_geom::Real;

use crate::defaults;
use crate::error::DynamicError;

/// Tunables of [`crate::Rrtx`]; see the crate docs for how they shape the neighbour graph.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RrtxConfig {
    /// Neighbour radius `r`, metres (finite, > 0): every pair of vertices within `r` is a neighbour edge,
    /// besides the tree edges and links the repair state starts from (RRT^X's `N0` lists). Fixed for the
    /// life of the state (RRT^X shrinks it as the tree grows; a repair never adds vertices, so a fixed
    /// radius keeps the graph, and with it the meaning of "consistent", the same across repairs).
    pub radius: Real,
    /// Change threshold `epsilon`, cost units (finite, >= 0). Default [`defaults::EPSILON`] (exact).
    pub epsilon: Real,
    /// Evaluate every neighbour edge's cost when it joins the graph (RRT^X's way: a repair then evaluates
    /// only the edges an obstacle changed), instead of on first use (cheaper to build, slower to repair).
    /// Default [`defaults::EAGER_COSTS`].
    pub eager_costs: bool,
}

impl RrtxConfig {
    /// A configuration with neighbour radius `radius` and the other fields at their defaults.
    pub fn new(radius: Real) -> Self {
        Self {
            radius,
            epsilon: defaults::EPSILON,
            eager_costs: defaults::EAGER_COSTS,
        }
    }

    /// The radius RRT* itself uses for a tree of `vertices` vertices under `trrt` (its rewiring ball,
    /// [`tpp_trrt::Config::rewire_radius`]), so the neighbour graph has `O(log n)` edges per vertex, as in
    /// RRT^X.
    pub fn for_tree(trrt: &tpp_trrt::Config, vertices: usize) -> Self {
        Self::new(trrt.rewire_radius(vertices))
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), DynamicError> {
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(DynamicError::Config {
                field: "radius",
                value: self.radius,
                allowed: "a finite number > 0",
            });
        }
        if !(self.epsilon.is_finite() && self.epsilon >= 0.0) {
            return Err(DynamicError::Config {
                field: "epsilon",
                value: self.epsilon,
                allowed: "a finite number >= 0",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_the_field() {
        RrtxConfig::new(1.0).validate().unwrap();
        let e = RrtxConfig::new(0.0).validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "config field `radius` is 0: it must be a finite number > 0"
        );
        let c = RrtxConfig {
            epsilon: -1.0,
            ..RrtxConfig::new(1.0)
        };
        assert!(matches!(
            c.validate(),
            Err(DynamicError::Config { field: "epsilon", .. })
        ));
        let c = RrtxConfig::new(Real::NAN);
        assert!(c.validate().is_err());
    }
}
