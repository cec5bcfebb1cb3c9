//! The views rows of `cargo xtask bench` (issue 15): for one simulated mission, the size of the HTML replay
//! and of the MCAP file, the share of the run's wall time that making and writing both adds, and the page's
//! first frame in headless Chromium (`<body data-first-frame-ms>`, `CONTRACTS.md` section 7).
//!
//! The full bench runs `fixtures/cluttered-300.toml` (a 300 m mission, the size the targets name); `--quick`
//! runs `fixtures/cluttered-50.toml`, so the CI smoke bench stays fast. The run has an iteration budget (one
//! nominal second), so its plan and trace are the same on every machine; only the times vary. Where no
//! Chromium is installed the first-frame row says so instead of a figure.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::sim::{simulate_with, SimConfig, SimHooks};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};
use tpp_supervisor::views::{html::html_page, mcap::mcap_bytes, Replay};

/// Targets of issue 15 for a 300 m mission.
const HTML_TARGET_MB: f64 = 5.0;
const MCAP_TARGET_MB: f64 = 50.0;
const WRITE_SHARE_TARGET: f64 = 0.10;
const FIRST_FRAME_TARGET_MS: f64 = 1000.0;
/// Headless Chromium loads of the page; the median is reported.
const CHROMIUM_RUNS: usize = 3;

/// What one views run measured.
#[derive(Clone, Debug)]
pub struct ViewsRun {
    /// The fixture simulated.
    pub world: String,
    /// Simulated mission time, seconds.
    pub mission_s: f64,
    /// Wall time of the simulation (recording its scans and map changes), seconds.
    pub run_s: f64,
    /// Wall time of building the replay, encoding the page and the MCAP file and writing both, seconds.
    pub write_s: f64,
    /// Page size, bytes.
    pub html_bytes: usize,
    /// MCAP size, bytes.
    pub mcap_bytes: usize,
    /// Median first frame in milliseconds since navigation, or why it was not measured.
    pub first_frame_ms: Result<f64, String>,
}

/// Runs the views bench (the quick world when `quick`), writing `views.html` and `views.mcap` into `dir`.
pub fn run_views(quick: bool, dir: &Path) -> Result<ViewsRun> {
    let name = if quick {
        "cluttered-50.toml"
    } else {
        "cluttered-300.toml"
    };
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures").join(name);
    let world = tpp_geom::load_world(&file).with_context(|| format!("loading {}", file.display()))?;
    let seed = 1;
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let config = SimConfig::new(BaseConfig {
        budget: PlanBudget::Iterations(tpp_supervisor::defaults::NOMINAL_ITERATIONS_PER_SECOND),
        seed,
    });
    let hooks = SimHooks {
        should_stop: None,
        record: true,
    };
    let t0 = Instant::now();
    let out = simulate_with(&world, &config, &solver, hooks).map_err(|e| anyhow!("{e}"))?;
    let run_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let replay = Replay::from_outcome(&world, &out);
    let html = html_page(&replay);
    let mcap = mcap_bytes(&replay).map_err(|e| anyhow!("encoding the MCAP file: {e}"))?;
    let (html_path, mcap_path) = (dir.join("views.html"), dir.join("views.mcap"));
    std::fs::write(&html_path, &html).context("writing views.html")?;
    std::fs::write(&mcap_path, &mcap).context("writing views.mcap")?;
    let write_s = t1.elapsed().as_secs_f64();
    let mission_s = out.trace.executed_path.last().map_or(0.0, |p| p[0]);
    Ok(ViewsRun {
        world: name.to_owned(),
        mission_s,
        run_s,
        write_s,
        html_bytes: html.len(),
        mcap_bytes: mcap.len(),
        first_frame_ms: first_frame_ms(&html_path, mission_s / 2.0),
    })
}

/// The first Chromium on `PATH` (`chromium`, `chromium-browser`, `google-chrome`).
fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |dir| dir.join(name)))
        .find(|p| p.is_file())
}

/// The median of [`CHROMIUM_RUNS`] headless loads of `page` at `#t=t`: `<body data-first-frame-ms>`.
fn first_frame_ms(page: &Path, t: f64) -> Result<f64, String> {
    let bin = chromium().ok_or("skipped: no chromium on PATH (apt-get install chromium)")?;
    let page = page.canonicalize().map_err(|e| format!("skipped: {e}"))?;
    let url = format!("file://{}#t={t:.1}", page.display());
    let mut runs = Vec::new();
    for _ in 0..CHROMIUM_RUNS {
        let out = Command::new(&bin)
            .args(["--headless", "--no-sandbox", "--disable-gpu", "--dump-dom", &url])
            .output()
            .map_err(|e| format!("skipped: {} did not start: {e}", bin.display()))?;
        let dom = String::from_utf8_lossy(&out.stdout);
        let ms = dom
            .split("data-first-frame-ms=\"")
            .nth(1)
            .and_then(|rest| rest.split('"').next())
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(|| "failed: the page has no data-first-frame-ms after load".to_owned())?;
        runs.push(ms);
    }
    runs.sort_by(f64::total_cmp);
    Ok(runs[runs.len() / 2])
}

/// The Markdown section of a views run: one row per target.
pub fn views_markdown(run: &ViewsRun) -> String {
    let mb = |b: usize| b as f64 / 1e6;
    let hit = |ok: bool| if ok { "hit" } else { "missed" };
    let share = run.write_s / run.run_s.max(1e-9);
    let frame = match &run.first_frame_ms {
        Ok(ms) => format!(
            "| first frame (headless Chromium, median of {CHROMIUM_RUNS}) | {ms:.0} ms | <= {FIRST_FRAME_TARGET_MS:.0} ms | {} |",
            hit(*ms <= FIRST_FRAME_TARGET_MS)
        ),
        Err(why) => format!("| first frame (headless Chromium) | {why} | <= {FIRST_FRAME_TARGET_MS:.0} ms | - |"),
    };
    format!(
        "## Views of a run (`simulate --html`, `--mcap`)\n\n\
         `{}`, seed 1, one nominal second of iterations: mission {:.1} s simulated, run {:.2} s wall \
         (recording scans and map changes), views {:.2} s wall (replay, encoding, writing). Targets are \
         issue 15's for a 300 m mission.\n\n\
         | figure | measured | target | |\n| --- | ---: | --- | --- |\n\
         | HTML replay size | {:.2} MB | <= {HTML_TARGET_MB} MB | {} |\n\
         | MCAP size | {:.2} MB | <= {MCAP_TARGET_MB} MB | {} |\n\
         | views' share of the run's wall time | {:.1}% | <= {:.0}% | {} |\n{frame}\n",
        run.world,
        run.mission_s,
        run.run_s,
        run.write_s,
        mb(run.html_bytes),
        hit(mb(run.html_bytes) <= HTML_TARGET_MB),
        mb(run.mcap_bytes),
        hit(mb(run.mcap_bytes) <= MCAP_TARGET_MB),
        100.0 * share,
        100.0 * WRITE_SHARE_TARGET,
        hit(share <= WRITE_SHARE_TARGET),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_names_every_target_and_a_skipped_frame() {
        let run = ViewsRun {
            world: "w.toml".into(),
            mission_s: 100.0,
            run_s: 10.0,
            write_s: 2.0,
            html_bytes: 6_000_000,
            mcap_bytes: 1_000_000,
            first_frame_ms: Err("skipped: no chromium on PATH".into()),
        };
        let md = views_markdown(&run);
        assert!(md.contains("| HTML replay size | 6.00 MB | <= 5 MB | missed |"), "{md}");
        assert!(md.contains("| MCAP size | 1.00 MB | <= 50 MB | hit |"), "{md}");
        assert!(md.contains("| 20.0% | <= 10% | missed |"), "{md}");
        assert!(md.contains("skipped: no chromium on PATH"), "{md}");
    }
}
