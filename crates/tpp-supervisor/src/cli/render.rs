//! `da-tpp render WORLD [PLAN.json] -o FILE.svg [--heatmap]`: draw a world, and a plan over it
//! (`CONTRACTS.md` section 2).
//!
//! The plan is the JSON of `da-tpp plan --json` (`CONTRACTS.md` section 3): every `move` step's `path` is
//! drawn as an arrowed polyline numbered in order; other fields are ignored. `-o -` writes the SVG to stdout.
//! A bad world or plan exits 2; an output file that cannot be written exits 1.

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Deserialize;
use tpp_geom::{point, Point};

use super::load::load_world_arg;
use super::{CliError, CliResult, EXIT_OK};
use crate::svg::plan::{draw_moves, MovePath};
use crate::svg::{render_world, RenderOptions};

/// Arguments of `da-tpp render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The world file (TOML).
    pub world: PathBuf,
    /// A plan to draw over it (the JSON of `da-tpp plan --json`).
    pub plan: Option<PathBuf>,
    /// Where to write the SVG (`-` for stdout).
    #[arg(short = 'o', long = "output", value_name = "FILE.svg")]
    pub output: PathBuf,
    /// Draw the clearance cost 1/delta^2 as a heat map under the obstacles.
    #[arg(long)]
    pub heatmap: bool,
    /// Width of the map in pixels.
    #[arg(long, value_name = "PX", default_value_t = 800.0)]
    pub width: f64,
}

/// The parts of a plan step the drawing needs.
#[derive(Debug, Deserialize)]
struct StepJson {
    action: String,
    #[serde(default)]
    from: Option<String>,
    #[serde(default)]
    to: Option<String>,
    #[serde(default)]
    path: Option<Vec<[f64; 2]>>,
}

/// The parts of a plan the drawing needs.
#[derive(Debug, Deserialize)]
struct PlanJson {
    steps: Vec<StepJson>,
}

/// The move steps of the plan JSON `text`, in order; `file` names it in errors.
pub fn parse_plan_moves(text: &str, file: &Path) -> Result<Vec<MovePath>, CliError> {
    let plan: PlanJson = serde_json::from_str(text)
        .map_err(|e| CliError::bad_input(format!("{}: not a plan (CONTRACTS.md section 3): {e}", file.display())))?;
    let mut moves = Vec::new();
    for (i, step) in plan.steps.into_iter().enumerate() {
        if step.action != "move" {
            continue;
        }
        let Some(path) = step.path else {
            return Err(CliError::bad_input(format!(
                "{}: steps[{i}] is a move without a path",
                file.display()
            )));
        };
        let points: Vec<Point> = path.iter().map(|p| point(p[0], p[1])).collect();
        if points.len() < 2 {
            let msg = format!(
                "{}: steps[{i}].path has {} point(s), a move needs at least 2",
                file.display(),
                points.len()
            );
            return Err(CliError::bad_input(msg));
        }
        moves.push(MovePath {
            from: step.from.unwrap_or_default(),
            to: step.to.unwrap_or_default(),
            path: points,
        });
    }
    Ok(moves)
}

/// Runs `da-tpp render`.
pub fn run(args: &RenderArgs) -> CliResult {
    if !(args.width.is_finite() && (50.0..=20_000.0).contains(&args.width)) {
        return Err(CliError::bad_input(format!(
            "--width {} is out of range: allowed 50 to 20000 pixels",
            args.width
        )));
    }
    let mut inputs: Vec<&std::path::Path> = vec![&args.world];
    inputs.extend(args.plan.as_deref());
    super::output::check_outputs(&inputs, &[&args.output])?;
    let world = load_world_arg(&args.world)?;
    let moves = match &args.plan {
        Some(file) => {
            let text = super::load::read_input_text(file, "plan")?;
            parse_plan_moves(&text, file)?
        }
        None => Vec::new(),
    };
    let options = RenderOptions {
        width_px: args.width,
        heatmap: args.heatmap,
        ..RenderOptions::default()
    };
    let mut scene = render_world(&world, &options);
    if args.plan.is_some() {
        draw_moves(&mut scene, &moves, "plan", Some("planned move (badge = order)"));
    }
    let svg = scene.to_string();
    super::output::write_atomic(&args.output, svg.as_bytes())?;
    Ok(EXIT_OK)
}
