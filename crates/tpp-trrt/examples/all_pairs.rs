//! All-pairs paths with the multi-tree T-RRT*: one tree per landmark, grown together, and the best path
//! between every pair of landmarks with its exact eq. (1) cost.
//!
//! The map is a 30 m x 20 m room with two walls; the planner searches in the fast clearance field and every
//! path it returns is re-scored with the exact clearance. Run it with
//! `cargo run -p tpp-trrt --example all_pairs`.

use rand::SeedableRng;
use tpp_geom::{point, Bounds, CostParams, Shape, Space};
use tpp_trrt::Planner;
use tpp_trrt::{ChaCha8Rng, Config, MultiTree};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(30.0, 20.0)),
        0.4,
        CostParams::default(),
    );
    space.add_obstacle(&Shape::Rect {
        min: point(9.0, 0.0),
        max: point(11.0, 13.0),
    });
    space.add_obstacle(&Shape::Rect {
        min: point(19.0, 7.0),
        max: point(21.0, 20.0),
    });
    space.build_field(0.1);
    let landmarks = [point(3.0, 15.0), point(15.0, 17.0), point(27.0, 3.0), point(15.0, 2.0)];
    let mut planner = MultiTree::new(Config::for_space(&space), &landmarks, &space.fast())?;
    // Same seed, same trees, same paths.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut iterations = 0;
    while !planner.is_connected() && iterations < 20_000 {
        planner.run_iterations(500, &space.fast(), &mut rng);
        iterations += 500;
    }
    println!("landmark graph connected after {iterations} iterations; 3000 more to improve");
    planner.run_iterations(3000, &space.fast(), &mut rng);
    for pair in planner.best_paths(&space) {
        let (a, b) = pair.pair;
        match pair.path {
            Some(path) => println!(
                "  {} - {}: cost {:.3}, length {:.2} m, {} points",
                a.index(),
                b.index(),
                path.cost,
                path.length,
                path.points.len()
            ),
            None => println!("  {} - {}: no path yet", a.index(), b.index()),
        }
    }
    Ok(())
}
