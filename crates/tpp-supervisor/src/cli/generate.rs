//! `da-tpp generate KIND --size S --landmarks N --seed K`: print a random world of the paper's kinds
//! (`CONTRACTS.md` section 2) as world TOML on stdout.
//!
//! `KIND` is `cluttered`, `structured` or `posts` (corridors of thin posts, every post unknown and a robot
//! with a 720-beam laser by default); `--layout rooms|blocks` picks the structured layout (default
//! rooms), `--unknown FRACTION` marks that share of the obstacles unknown, `--movers N` adds people and forklifts on
//! routes, `--transient N` pallets and doors with `present` intervals, `--density D` overrides the
//! covered fraction of the area (not of posts worlds: their passages set it). The first line is a comment with the command that makes the same world.
//! Out-of-range values exit 2; a world that cannot be made (too many landmarks, too dense) exits 1.

use std::fmt::Write as _;
use std::io::Write as _;

use clap::{Args, ValueEnum};
use tpp_geom::generate::{generate, GenerateError, GeneratorConfig, Layout, WorldKind};
use tpp_geom::io::world_to_toml;

use super::{CliError, CliResult, EXIT_OK};

/// The kinds of world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum KindArg {
    /// Random boxes, discs and convex polygons.
    Cluttered,
    /// Rooms with doorways between corridors, or a grid of blocks (see `--layout`).
    Structured,
    /// Corridors of thin posts (0.075 m) with passages of 1.5 to 2.5 robot diameters, all unknown.
    Posts,
}

/// The structured layouts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LayoutArg {
    /// Rooms with doorways, in buildings between corridors.
    Rooms,
    /// A grid of blocks between aisles or streets (warehouse, town).
    Blocks,
}

/// Arguments of `da-tpp generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// The kind of world.
    #[arg(value_enum)]
    pub kind: KindArg,
    /// Side of the square world, in metres (5 to 1000).
    #[arg(long, value_name = "S", default_value_t = 100.0)]
    pub size: f64,
    /// Number of landmarks, the base included.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub landmarks: usize,
    /// Seed of every random choice.
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub seed: u64,
    /// Layout of a structured world (default rooms).
    #[arg(long, value_enum)]
    pub layout: Option<LayoutArg>,
    /// Fraction of the obstacles that are unknown (found only by the sensor), in [0, 1] (default 0; 1 for posts).
    #[arg(long, value_name = "FRACTION")]
    pub unknown: Option<f64>,
    /// Fraction of the area covered by obstacles (structured: by small clutter), in [0, 0.9).
    #[arg(long, value_name = "D")]
    pub density: Option<f64>,
    /// The world's name (default KIND-SIZE-seedK).
    #[arg(long)]
    pub name: Option<String>,
    /// Moving obstacles: people and forklifts shuttling on routes through the aisles (unknown, `route` + `speed`).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub movers: usize,
    /// Transient obstacles: pallets taken away and doors closed for a while (unknown, `present`).
    #[arg(long = "transient", value_name = "N", default_value_t = 0)]
    pub transients: usize,
}

impl GenerateArgs {
    /// The generator configuration these arguments ask for.
    pub fn config(&self) -> Result<GeneratorConfig, CliError> {
        let kind = match (self.kind, self.layout) {
            (KindArg::Cluttered | KindArg::Posts, Some(_)) => {
                return Err(CliError::bad_input("--layout applies only to structured worlds"));
            }
            (KindArg::Posts, None) if self.density.is_some() => {
                return Err(CliError::bad_input(
                    "--density does not apply to posts worlds: their passage widths set how many posts there are",
                ));
            }
            (KindArg::Posts, None) => WorldKind::Posts,
            (KindArg::Cluttered, None) => WorldKind::Cluttered,
            (KindArg::Structured, None | Some(LayoutArg::Rooms)) => WorldKind::Structured(Layout::Rooms),
            (KindArg::Structured, Some(LayoutArg::Blocks)) => WorldKind::Structured(Layout::Blocks),
        };
        let mut config = GeneratorConfig::for_size(kind, self.size);
        config.landmarks = self.landmarks;
        config.seed = self.seed;
        if let Some(u) = self.unknown {
            config.unknown_fraction = u;
        }
        if let Some(d) = self.density {
            config.obstacle_density = d;
        }
        config.name.clone_from(&self.name);
        config.movers = self.movers;
        config.transients = self.transients;
        Ok(config)
    }

    /// The command line that makes the same world, for the comment at the top of the output.
    fn command_line(&self) -> String {
        let kind = match self.kind {
            KindArg::Cluttered => "cluttered",
            KindArg::Structured => "structured",
            KindArg::Posts => "posts",
        };
        let mut s = format!(
            "da-tpp generate {kind} --size {} --landmarks {} --seed {}",
            self.size, self.landmarks, self.seed
        );
        if let Some(layout) = self.layout {
            s.push_str(match layout {
                LayoutArg::Rooms => " --layout rooms",
                LayoutArg::Blocks => " --layout blocks",
            });
        }
        if let Some(u) = self.unknown {
            let _ = write!(s, " --unknown {u}");
        }
        if let Some(d) = self.density {
            let _ = write!(s, " --density {d}");
        }
        if self.movers > 0 {
            let _ = write!(s, " --movers {}", self.movers);
        }
        if self.transients > 0 {
            let _ = write!(s, " --transient {}", self.transients);
        }
        if let Some(name) = &self.name {
            let plain = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c));
            // Quoting (Rust's, close to the shell's) keeps the comment on one line whatever the name holds.
            if plain {
                let _ = write!(s, " --name {name}");
            } else {
                let _ = write!(s, " --name {name:?}");
            }
        }
        s
    }
}

/// Runs `da-tpp generate`: the world goes to stdout only once it has been made in full.
pub fn run(args: &GenerateArgs) -> CliResult {
    let config = args.config()?;
    let world = generate(&config).map_err(|e| match e {
        GenerateError::InvalidConfig { .. } => CliError::bad_input(e.to_string()),
        other => CliError::failure(format!("cannot generate the world: {other}")),
    })?;
    let text = format!("# {}\n{}", args.command_line(), world_to_toml(&world));
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
        .map_err(|e| CliError::failure(format!("cannot write the world to stdout: {e}")))?;
    Ok(EXIT_OK)
}
