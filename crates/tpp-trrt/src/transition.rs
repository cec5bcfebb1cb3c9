//! The transition test of T-RRT (Jaillet, Cortés and Siméon 2010) in the deterministic form of Devaurs,
//! Siméon and Cortés (ICRA 2013) that T-RRT* and BiTRRT use (`ALGORITHMS.md` section 1b).
//!
//! An extension from a vertex of state cost `c_i` to a new state of cost `c_j` is
//!
//! - rejected when `c_j` exceeds the hard ceiling `cost_threshold`;
//! - accepted when it goes downhill or flat, `c_j <= c_i`;
//! - otherwise accepted iff `exp(-(c_j - c_i) / T) > 1/2`, i.e. `c_j - c_i < T ln 2`.
//!
//! The temperature adapts: an accepted uphill step cools it, `T <- T / 2^((c_j - c_i) / (f * range))` with
//! `range = max(1, c_max - c_min)` the spread of state costs in the tree (M3D's rule), and a rejection heats
//! it, `T <- T * 2^rate`. `T` lives in log space, clamped to `[T_min, T_max]`, so it can neither underflow to 0
//! nor overflow to infinity (pitfalls 1 and 2 of `ALGORITHMS.md` section 8). The floor `T_min` is `T_init` by
//! default, as in M3D; the paper states none. [`TransitionConfig::min_temperature`] lowers it, so the floor's
//! effect can be measured (`docs/PERFORMANCE.md`, "Temperature floor").
//! The test applies in the growth direction, parent to child (pitfall 10).

use tpp_geom::Real;

use crate::config::TransitionConfig;

/// The state of one tree's transition test: temperature and state-cost range.
#[derive(Clone, Debug)]
pub struct TransitionTest {
    config: TransitionConfig,
    /// `log2 T`, within `[log2 T_min, log2 T_max]`.
    log2_t: Real,
    /// `log2 T_init`; `+inf` turns the test off.
    log2_init: Real,
    log2_min: Real,
    log2_max: Real,
    cost_min: Real,
    cost_max: Real,
    accepted_uphill: u64,
    rejected: u64,
}

impl TransitionTest {
    /// A test at temperature `T_init` whose cost range starts from the root's state cost.
    pub fn new(config: &TransitionConfig, root_state_cost: Real) -> Self {
        let log2_init = config.init_temperature.log2();
        let log2_min = config
            .min_temperature
            .map_or(log2_init, |floor| floor.log2().min(log2_init));
        let mut t = Self {
            config: *config,
            log2_t: log2_init,
            log2_init,
            log2_min,
            log2_max: config.max_temperature.log2().max(log2_init),
            cost_min: Real::INFINITY,
            cost_max: Real::NEG_INFINITY,
            accepted_uphill: 0,
            rejected: 0,
        };
        t.record(root_state_cost);
        t
    }

    /// The current temperature (1/m^2); finite and within `[T_min, T_max]` unless `T_init` is `+inf`.
    pub fn temperature(&self) -> Real {
        self.log2_t.exp2()
    }

    /// Uphill extensions accepted so far.
    pub fn accepted_uphill(&self) -> u64 {
        self.accepted_uphill
    }

    /// Extensions rejected so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Widens the state-cost range with the cost of a vertex added to the tree (finite costs only).
    pub fn record(&mut self, state_cost: Real) {
        if state_cost.is_finite() {
            self.cost_min = self.cost_min.min(state_cost);
            self.cost_max = self.cost_max.max(state_cost);
        }
    }

    /// The transition test of an extension from state cost `c_parent` to `c_child`, adapting the temperature;
    /// see the module docs.
    pub fn transition_test(&mut self, c_parent: Real, c_child: Real) -> bool {
        if c_child.is_nan() || c_child > self.config.cost_threshold {
            self.rejected += 1;
            return false;
        }
        if c_child <= c_parent {
            return true;
        }
        if self.log2_init == Real::INFINITY {
            // T_init = +inf: every extension passes (plain RRT*).
            return true;
        }
        let dc = c_child - c_parent;
        let t = self.temperature();
        if dc < t * std::f64::consts::LN_2 {
            let range = if self.cost_max >= self.cost_min {
                (self.cost_max - self.cost_min).max(1.0)
            } else {
                1.0
            };
            let cool = dc / (self.config.cost_range_factor * range);
            self.log2_t = (self.log2_t - cool).clamp(self.log2_min, self.log2_max);
            self.accepted_uphill += 1;
            true
        } else {
            self.log2_t = (self.log2_t + self.config.temperature_rate).clamp(self.log2_min, self.log2_max);
            self.rejected += 1;
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downhill_always_passes_and_uphill_heats_until_it_passes() {
        let config = TransitionConfig {
            init_temperature: 1e-3,
            temperature_rate: 1.0,
            ..TransitionConfig::default()
        };
        let mut t = TransitionTest::new(&config, 0.5);
        assert!(t.transition_test(1.0, 0.2));
        assert_eq!(t.temperature(), 1e-3);
        // dc = 1: needs T ln 2 > 1, T > 1.4427; from 1e-3 doubling each failure that takes 11 failures.
        let mut failures = 0;
        while !t.transition_test(1.0, 2.0) {
            failures += 1;
            assert!(failures < 100);
        }
        assert_eq!(failures, 11);
        assert_eq!(t.rejected(), 11);
        assert_eq!(t.accepted_uphill(), 1);
        // The success cooled it, never below T_init.
        assert!(t.temperature() < 2048.0 * 1e-3 && t.temperature() >= 1e-3);
    }

    #[test]
    fn temperature_stays_clamped_and_finite() {
        let config = TransitionConfig {
            init_temperature: 1e-6,
            min_temperature: None,
            max_temperature: 1e3,
            temperature_rate: 5.0,
            cost_range_factor: 1e-300,
            cost_threshold: Real::INFINITY,
        };
        let mut t = TransitionTest::new(&config, 0.0);
        for _ in 0..1000 {
            t.transition_test(0.0, 1e300);
        }
        assert!(t.temperature() <= 1e3 * (1.0 + 1e-12) && t.temperature().is_finite());
        // A huge cooling step (dc / tiny factor = 1e300 halvings) lands on T_init, not on 0.
        t.record(1.0);
        assert!(t.transition_test(0.0, 1.0));
        assert!((t.temperature() - 1e-6).abs() < 1e-18);
        assert!(!t.transition_test(0.0, Real::NAN));
    }

    #[test]
    fn ceiling_rejects_and_infinite_temperature_accepts() {
        let config = TransitionConfig {
            cost_threshold: 2.0,
            ..TransitionConfig::default()
        };
        let mut t = TransitionTest::new(&config, 0.0);
        assert!(!t.transition_test(3.0, 2.5));
        let config = TransitionConfig {
            init_temperature: Real::INFINITY,
            max_temperature: Real::INFINITY,
            ..config
        };
        let mut t = TransitionTest::new(&config, 0.0);
        assert!(t.transition_test(0.0, 1.9));
        assert!(t.temperature().is_infinite());
    }

    #[test]
    fn a_lower_floor_lets_cooling_go_below_the_initial_temperature() {
        let floored = TransitionConfig::default();
        let unfloored = TransitionConfig {
            min_temperature: Some(1e-9),
            ..floored
        };
        let (mut a, mut b) = (TransitionTest::new(&floored, 0.0), TransitionTest::new(&unfloored, 0.0));
        // A climb of 0.5 passes at T = 1 (0.5 < ln 2) and cools by 0.5 / (0.1 * range 1) = 5 halvings.
        assert!(a.transition_test(0.0, 0.5));
        assert!(b.transition_test(0.0, 0.5));
        assert_eq!(a.temperature(), floored.init_temperature);
        assert_eq!(b.temperature(), 1.0 / 32.0);
        // Now the same climb fails where the floored tree still passes it.
        assert!(a.transition_test(0.0, 0.5));
        assert!(!b.transition_test(0.0, 0.5));
    }
}
