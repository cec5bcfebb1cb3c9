//! Clearance and eq. (1) queries on a world built from a ROS map_server map.
//!
//! Loads `fixtures/office.toml`, whose obstacles come from `fixtures/maps/office.yaml` and its PGM image,
//! then asks the exact [`Space`] for the clearance at every landmark and for the eq. (1) cost, validity and
//! length of the straight move from the base to each other landmark (a wall in the way makes it invalid) and
//! along the corridor.
//!
//! Run it with `cargo run -p tpp-geom --example ros_map_queries`.

use std::path::Path;

use tpp_geom::{load_world, CostSpace, ObstacleSet, Space};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/office.toml");
    let world = load_world(&file)?;
    let space = Space::from_world(&world, ObstacleSet::Known);
    println!(
        "{}: {} obstacles from the ROS map, robot radius {} m",
        world.name,
        world.obstacles.len(),
        space.robot_radius()
    );
    for l in &world.landmarks {
        let delta = space.clearance(l.at);
        println!(
            "  {:<10} clearance {delta:.3} m, state cost 1/delta^2 = {:.3}",
            l.name,
            space.state_cost(l.at)
        );
    }
    let base = &world.landmarks[world.mission.start.index()];
    for l in world.landmarks.iter().filter(|l| l.name != base.name) {
        let straight = [base.at, l.at];
        let score = space.score_path(&straight);
        if score.valid {
            println!(
                "  {} -> {}: straight line valid, eq. (1) cost {:.3}, {:.2} m",
                base.name, l.name, score.cost, score.length
            );
        } else {
            println!(
                "  {} -> {}: a wall is in the way (min clearance {:.2} m)",
                base.name, l.name, score.min_clearance
            );
        }
    }
    // Along the corridor the straight line is free: its eq. (1) cost weighs the length by the clearance.
    let east = tpp_geom::point(base.at.x + 12.0, base.at.y);
    let score = space.score_path(&[base.at, east]);
    println!(
        "  corridor {:?} -> {:?}: valid {}, eq. (1) cost {:.3}, {:.2} m, min clearance {:.2} m",
        base.at, east, score.valid, score.cost, score.length, score.min_clearance
    );
    Ok(())
}
