//! Repair after an obstacle appears: a T-RRT* tree from `tpp-trrt`, an RRT^X repair state over it, then a
//! wall across the straight way. The repair invalidates the vertices inside the wall, orphans what hung
//! from them, and re-attaches everything it can; the path to the goal is valid again and costs what the tree
//! says. Removing the wall lets the costs fall back.
//!
//! Run it with `cargo run -p tpp-dynamic --example repair_after_obstacle`.

use rand::SeedableRng;
use tpp_dynamic::{add_obstacle, remove_obstacle, Rrtx, RrtxConfig};
use tpp_geom::{point, Bounds, CostParams, Shape, Space};
use tpp_trrt::Planner;
use tpp_trrt::{ChaCha8Rng, Config, TrrtStar};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(20.0, 10.0)),
        0.3,
        CostParams::default(),
    );
    let config = Config::for_space(&space);
    let (start, goal) = (point(2.0, 5.0), point(18.0, 5.0));
    let mut planner = TrrtStar::new(config, start, goal, &space)?;
    planner.run_iterations(1500, &space, &mut ChaCha8Rng::seed_from_u64(7));
    let mut tree = planner.tree().clone();
    let n = tree.valid_count();
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::for_tree(&config, n), &space)?;
    let goal_vertex = tree.nearest(goal).ok_or("the tree is empty")?.id;
    let before = tree.cost(goal_vertex);
    println!("tree of {n} vertices; cost to the vertex nearest the goal {before:.3}");

    let wall = Shape::Rect {
        min: point(9.0, 2.0),
        max: point(11.0, 8.0),
    };
    let (id, change) = add_obstacle(&mut space, &wall);
    let stats = rrtx.apply(&mut tree, &space, &[change])?;
    rrtx.validate(&tree, &space)?;
    let after = tree.cost(goal_vertex);
    println!(
        "wall added: {} vertices invalidated, {} orphaned and re-attached; cost now {after:.3}",
        stats.invalidated, stats.orphans
    );
    let mut path = Vec::new();
    tree.extend_with_path_points(goal_vertex, &mut path);
    let score = space.score_path(&path);
    println!(
        "repaired path: valid {}, exact cost {:.3}, {} points",
        score.valid,
        score.cost,
        path.len()
    );

    let change = remove_obstacle(&mut space, id).ok_or("the wall was in the space")?;
    rrtx.apply(&mut tree, &space, &[change])?;
    rrtx.validate(&tree, &space)?;
    println!("wall removed: cost back to {:.3}", tree.cost(goal_vertex));
    Ok(())
}
