//! `da-tpp cost WORLD PATHS.json`: scores polylines by the rules of `CONTRACTS.md` section 1.
//!
//! Input: a JSON list of paths, each a list of `[x, y]` robot centres. Output (stdout): a JSON list with one
//! `{"valid", "cost", "length", "min_clearance"}` per path, in input order, computed with exact clearance
//! against the world's known obstacles and walls. `cost` is `null` when a cost sample is not free (infinite);
//! a path with a point outside the bounds is `valid: false` at once, with `cost` and `min_clearance` null;
//! `min_clearance` is the smallest exact clearance anywhere along the path (negative where it overlaps an obstacle).

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;
use tpp_geom::{point, ObstacleSet, Point, Space};

use super::load::load_world_arg;
use super::{CliError, CliResult, EXIT_OK};

/// Arguments of `da-tpp cost`.
#[derive(Debug, Args)]
pub struct CostArgs {
    /// The world file (TOML).
    pub world: PathBuf,
    /// A JSON file holding a list of paths, each a list of [x, y] points.
    pub paths: PathBuf,
}

/// One scored path, as printed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scored {
    /// Every point of every segment is free.
    pub valid: bool,
    /// The section-1 cost; `None` when a cost sample is not free (infinite) or a point leaves the bounds.
    pub cost: Option<f64>,
    /// The polyline length, metres.
    pub length: f64,
    /// The smallest exact clearance along the path; `None` when a point leaves the bounds.
    pub min_clearance: Option<f64>,
}

/// Scores `path` in `space` (the known obstacles of `world`) as `da-tpp cost` prints it.
pub fn score(world: &tpp_geom::World, space: &Space, path: &[Point]) -> Scored {
    if let Some(outside) = leaves_bounds(world, path) {
        return outside;
    }
    let s = space.score_path(path);
    Scored {
        valid: s.valid,
        cost: finite(s.cost),
        length: s.length,
        min_clearance: finite(s.min_clearance),
    }
}

/// Parses the paths file: a list of lists of `[x, y]` with finite coordinates.
fn parse_paths(text: &str, file: &Path) -> Result<Vec<Vec<Point>>, CliError> {
    let shown = file.display();
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| CliError::bad_input(format!("{shown}:{}:{}: not valid JSON: {e}", e.line(), e.column())))?;
    let list = value
        .as_array()
        .ok_or_else(|| CliError::bad_input(format!("{shown}: expected a JSON list of paths at the top level")))?;
    let mut paths = Vec::with_capacity(list.len());
    for (i, path) in list.iter().enumerate() {
        let points = path
            .as_array()
            .ok_or_else(|| CliError::bad_input(format!("{shown}: paths[{i}] is not a list of [x, y] points")))?;
        if points.is_empty() {
            return Err(CliError::bad_input(format!(
                "{shown}: paths[{i}] is empty; a path needs at least one point"
            )));
        }
        let mut out = Vec::with_capacity(points.len());
        for (k, p) in points.iter().enumerate() {
            let xy = p
                .as_array()
                .filter(|a| a.len() == 2)
                .and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)));
            match xy {
                Some((x, y)) if x.is_finite() && y.is_finite() => out.push(point(x, y)),
                _ => {
                    return Err(CliError::bad_input(format!(
                        "{shown}: paths[{i}][{k}] must be a pair of finite numbers [x, y]"
                    )))
                }
            }
        }
        paths.push(out);
    }
    Ok(paths)
}

/// A path with a point outside the bounds is invalid at once, without sampling its cost (a point at
/// 1e300 would take for ever): `valid: false`, `cost` and `min_clearance` null, its polyline length.
fn leaves_bounds(world: &tpp_geom::World, path: &[Point]) -> Option<Scored> {
    if path.iter().all(|&p| world.bounds.contains(p)) {
        return None;
    }
    let length = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    Some(Scored {
        valid: false,
        cost: None,
        length,
        min_clearance: None,
    })
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Runs `da-tpp cost`.
pub fn run(args: CostArgs) -> CliResult {
    let world = load_world_arg(&args.world)?;
    let text = super::load::read_input_text(&args.paths, "paths file")?;
    let paths = parse_paths(&text, &args.paths)?;
    let space = Space::from_world(&world, ObstacleSet::Known);
    let scored: Vec<Scored> = paths.iter().map(|p| score(&world, &space, p)).collect();
    let json =
        serde_json::to_string_pretty(&scored).map_err(|e| CliError::failure(format!("cannot print JSON: {e}")))?;
    super::output::write_atomic(std::path::Path::new("-"), format!("{json}\n").as_bytes())?;
    Ok(EXIT_OK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_good_and_rejects_bad_paths() {
        let f = Path::new("p.json");
        let ok = parse_paths("[[[0, 0], [1.5, 2]], [[3, 4]]]", f).unwrap();
        assert_eq!(ok.len(), 2);
        assert_eq!(ok[0][1], point(1.5, 2.0));
        for (bad, needle) in [
            ("{", "not valid JSON"),
            ("{\"a\": 1}", "list of paths"),
            ("[[]]", "paths[0] is empty"),
            ("[[[0, 0], [1]]]", "paths[0][1]"),
            ("[[[0, 0], [\"x\", 1]]]", "paths[0][1]"),
            ("[5]", "paths[0] is not a list"),
        ] {
            let e = parse_paths(bad, f).unwrap_err();
            assert_eq!(e.code, 2);
            assert!(e.message.contains(needle), "{bad}: {}", e.message);
            assert!(e.message.starts_with("p.json"), "names the file: {}", e.message);
        }
    }
}
