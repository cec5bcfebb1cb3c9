//! Property tests of the planners on random rectangle-and-disc maps (`ALGORITHMS.md` section 9): after every
//! step of the multi-tree, every tree invariant holds against the search space (one parent per non-root
//! vertex, mutual parent and children lists, no cycles, cost = parent's + edge's within 1e-9 relative, every
//! attached edge valid with its stored cost equal to the space's), every link is valid, best pair costs never
//! rise from one step to the next, a pair's search cost equals its recomputed tree path cost, edges are no
//! longer than the step, and temperatures stay in range. At the end the reported paths run between the
//! landmarks, are valid in the exact space and carry their exact cost, and never get dearer.

use proptest::prelude::*;
use rand::SeedableRng;
use tpp_geom::cost::path_cost_with;
use tpp_geom::{point, Bounds, CostParams, CostSpace, Point, Real, Shape, Space};
use tpp_trrt::path::{optimize_path, shortcut};
use tpp_trrt::Planner;
use tpp_trrt::{ChaCha8Rng, Config, LandmarkId, MultiTree, NeighbourRule, Tree};

#[derive(Clone, Debug)]
struct Scenario {
    obstacles: Vec<Shape>,
    landmarks: Vec<Point>,
    seed: u64,
    steps: usize,
    field: bool,
    k_nearest: bool,
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (1.0..17.0, 1.0..17.0, 0.5..5.0, 0.5..5.0).prop_map(|(x, y, w, h)| Shape::Rect {
            min: point(x, y),
            max: point(x + w, y + h)
        }),
        (2.0..18.0, 2.0..18.0, 0.3..2.5).prop_map(|(x, y, r)| Shape::Circle {
            center: point(x, y),
            radius: r
        }),
    ]
}

fn scenario() -> impl Strategy<Value = Scenario> {
    (
        prop::collection::vec(shape(), 0..6),
        prop::collection::vec((0.5..19.5, 0.5..19.5), 2..5),
        any::<u64>(),
        40usize..160,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(obstacles, pts, seed, steps, field, k_nearest)| Scenario {
            obstacles,
            landmarks: pts.into_iter().map(|(x, y)| point(x, y)).collect(),
            seed,
            steps,
            field,
            k_nearest,
        })
}

fn space_of(s: &Scenario) -> Space {
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
        0.3,
        CostParams::default(),
    );
    for o in &s.obstacles {
        space.add_obstacle(o);
    }
    if s.field {
        space.build_field(0.2);
    }
    space
}

fn rel_eq(a: Real, b: Real) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn check_edges(tree: &Tree, eta: Real) -> Result<(), TestCaseError> {
    for v in tree.ids() {
        if let Some(p) = tree.parent(v) {
            let len = (tree.point(v) - tree.point(p)).norm();
            prop_assert!(len <= eta * (1.0 + 1e-12), "edge of length {} > step {}", len, eta);
        }
    }
    Ok(())
}

fn run(s: &Scenario, search: &impl CostSpace, exact: &Space) -> Result<(), TestCaseError> {
    let landmarks: Vec<Point> = s
        .landmarks
        .iter()
        .copied()
        .filter(|&q| exact.clearance(q) > 0.05)
        .collect();
    prop_assume!(landmarks.len() >= 2);
    let mut config = Config::for_space(search);
    config.step_size = 2.0;
    if s.k_nearest {
        config.neighbours = NeighbourRule::KNearest;
    }
    let mut planner = MultiTree::new(config, &landmarks, search).expect("free landmarks");
    let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
    let mut previous: Vec<Option<Real>> = planner.best_costs().iter().map(|c| c.cost).collect();
    for _ in 0..s.steps {
        planner.step(search, &mut rng);
        let costs: Vec<Option<Real>> = planner.best_costs().iter().map(|c| c.cost).collect();
        prop_assert_eq!(planner.validate(search), Ok(()));
        for (before, now) in previous.iter().zip(&costs) {
            match (before, now) {
                (Some(b), Some(n)) => prop_assert!(n <= b, "a pair cost rose from {} to {}", b, n),
                (Some(b), None) => prop_assert!(false, "a pair with cost {} lost it", b),
                _ => {}
            }
        }
        previous = costs;
    }
    for i in 0..landmarks.len() {
        let tree = planner.tree(LandmarkId::from_index(i));
        check_edges(tree, config.step_size)?;
        let t = planner.growing_tree(LandmarkId::from_index(i)).transition.temperature();
        prop_assert!(t.is_finite() && t >= config.transition.init_temperature * (1.0 - 1e-12));
    }
    check_reported_paths(&mut planner, &landmarks, search, exact, &config, &mut rng)
}

/// The reported paths after 40 more iterations: they keep their ends, score what they report, never get dearer
/// and never vanish; post-processing a tree path keeps it valid and never raises its cost.
fn check_reported_paths(
    planner: &mut MultiTree,
    landmarks: &[Point],
    search: &impl CostSpace,
    exact: &Space,
    config: &Config,
    rng: &mut ChaCha8Rng,
) -> Result<(), TestCaseError> {
    let params = search.cost_params();
    let first = planner.best_paths(exact);
    planner.run_iterations(40, search, rng);
    let second = planner.best_paths(exact);
    for (a, b) in first.iter().zip(&second) {
        let (i, j) = a.pair;
        if let Some(sp) = planner.search_path(i, j) {
            let recomputed = path_cost_with(&sp.points, &params, |q| search.clearance(q));
            prop_assert!(
                rel_eq(recomputed, sp.cost),
                "search cost {} but the path costs {}",
                sp.cost,
                recomputed
            );
            prop_assert_eq!(sp.points[0], landmarks[i.index()]);
            prop_assert_eq!(*sp.points.last().unwrap(), landmarks[j.index()]);
        }
        if let (Some(pa), None) = (&a.path, &b.path) {
            prop_assert!(false, "a path of cost {} disappeared", pa.cost);
        }
        if let Some(p) = &b.path {
            prop_assert_eq!(p.points[0], landmarks[i.index()]);
            prop_assert_eq!(*p.points.last().unwrap(), landmarks[j.index()]);
            let score = exact.score_path(&p.points);
            prop_assert!(score.valid);
            prop_assert!(
                rel_eq(score.cost, p.cost),
                "reported {} but scores {}",
                p.cost,
                score.cost
            );
            if let Some(pa) = &a.path {
                prop_assert!(p.cost <= pa.cost, "reported cost rose from {} to {}", pa.cost, p.cost);
            }
        }
        // Post-processing of the current tree path keeps it valid, keeps its ends and never raises its cost.
        if let Some(sp) = planner.search_path(i, j) {
            let raw = exact.score_path(&sp.points);
            prop_assert!(raw.valid, "tree paths are valid in the exact space");
            for out in [
                optimize_path(&sp.points, exact, &config.path),
                shortcut(&sp.points, exact, 8),
            ] {
                let score = exact.score_path(&out);
                prop_assert!(score.valid);
                prop_assert!(score.cost <= raw.cost, "{} > {}", score.cost, raw.cost);
                prop_assert_eq!(
                    (out[0], *out.last().unwrap()),
                    (sp.points[0], *sp.points.last().unwrap())
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn growth_keeps_every_invariant(s in scenario()) {
        let exact = space_of(&s);
        if s.field {
            run(&s, &exact.fast(), &exact)?;
        } else {
            run(&s, &exact, &exact)?;
        }
    }
}
