//! Narrow-passage sampling, A/B: how many landmark pairs the multi-tree T-RRT* connects within a number of
//! iterations with the bridge test (`Config::bridge_bias`, the default) and without it (`bridge_bias = 0`,
//! uniform and landmark sampling alone), on the same worlds and seeds.
//!
//! The initial temperature of the transition test is varied too: doorways are uphill in state cost, so the
//! test, not only sampling, decides how soon a tree passes one.
//!
//! Iterations, not time, so the figures are reproducible on a shared machine. Run it with
//! `cargo run --release -p tpp-trrt --example narrow_passages -- CHECKPOINTS SEEDS VARIANTS WORLD.toml...`,
//! e.g. `-- 30000,100000 5 0:1:0,0.2:1:1 fixtures/structured-100.toml` (checkpoints in iterations, seeds
//! 1..=SEEDS, each variant `bridge_bias:init_temperature:skip`, skip 1 when bridge samples skip the transition test).
//! Prints one Markdown row per world, seed and sampler: connected pairs at each checkpoint, the iteration
//! that connected the landmark graph and the one that connected every pair.

use std::path::Path;

use rand::SeedableRng;
use tpp_geom::{ObstacleSet, Point, Real, Space};
use tpp_trrt::{field_spacing, ChaCha8Rng, Config, MultiTree};

/// Connected pairs at each checkpoint, iteration of the connected graph, iteration of all pairs.
type Row = (Vec<usize>, Option<u64>, Option<u64>);

fn run(space: &Space, landmarks: &[Point], config: Config, seed: u64, checkpoints: &[u64]) -> Row {
    let fast = space.fast();
    let mut planner = MultiTree::new(config, landmarks, &fast).expect("landmarks are free");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let m = landmarks.len();
    let all = m * (m - 1) / 2;
    let mut all_at = None;
    let mut found = Vec::new();
    for &c in checkpoints {
        while planner.iterations() < c {
            planner.step(&fast, &mut rng);
            if all_at.is_none() && planner.connected_pair_count() == all {
                all_at = Some(planner.iterations());
            }
        }
        found.push(planner.connected_pair_count());
    }
    (found, planner.iterations_to_connected(), all_at)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        return Err("usage: narrow_passages CHECKPOINTS SEEDS VARIANTS WORLD.toml...".into());
    }
    let checkpoints: Vec<u64> = args[0].split(',').map(str::parse).collect::<Result<_, _>>()?;
    let seeds: u64 = args[1].parse()?;
    let mut variants: Vec<(Real, Real, bool)> = Vec::new();
    for v in args[2].split(',') {
        let parts: Vec<&str> = v.split(':').collect();
        let [bias, temperature, skip] = parts[..] else {
            return Err("a variant is BRIDGE_BIAS:T_INIT:SKIP (SKIP 0 or 1)".into());
        };
        variants.push((bias.parse()?, temperature.parse()?, skip == "1"));
    }
    println!(
        "| world | seed | sampler | pairs connected at {} | connected at | all pairs at |",
        args[0]
    );
    println!("| --- | --- | --- | --- | --- | --- |");
    let show = |v: Option<u64>| v.map_or("-".to_string(), |x| x.to_string());
    for file in &args[3..] {
        let world = tpp_geom::load_world(Path::new(file))?;
        let mut space = Space::from_world(&world, ObstacleSet::Known);
        space.build_field(field_spacing(&world.bounds));
        let landmarks: Vec<Point> = world.landmarks.iter().map(|l| l.at).collect();
        let m = landmarks.len();
        for seed in 1..=seeds {
            for &(bias, temperature, skip) in &variants {
                let name = format!("bridge {bias}, T_init {temperature}, skip test {skip}");
                let mut config = Config::for_space(&space);
                config.bridge_bias = bias;
                config.bridge_skips_transition = skip;
                config.transition.init_temperature = temperature;
                config.transition.max_temperature = config.transition.max_temperature.max(temperature);
                let (found, connected, all) = run(&space, &landmarks, config, seed, &checkpoints);
                let found: Vec<String> = found.iter().map(|f| format!("{f}/{}", m * (m - 1) / 2)).collect();
                println!(
                    "| {file} | {seed} | {name} | {} | {} | {} |",
                    found.join(", "),
                    show(connected),
                    show(all)
                );
            }
        }
    }
    Ok(())
}
