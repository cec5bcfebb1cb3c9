//! Shared by the views tests: a small world with an unknown box, one simulated run of it with the trace,
//! the HTML page and the MCAP file written, and the robot's position at `t` from the trace.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use serde_json::Value;

/// A 40 m x 12 m hall: a box the map does not show on the way from "base" to "a", a known pillar, a task.
pub const WORLD: &str = r#"
name = "views-test"
[bounds]
min = [0.0, 0.0]
max = [40.0, 12.0]
[[obstacles]]
shape = "rect"
min = [19.0, 5.0]
max = [21.0, 7.0]
known = false
[[obstacles]]
shape = "circle"
center = [12.0, 9.0]
radius = 1.0
[[landmarks]]
name = "base"
at = [3.0, 6.0]
[[landmarks]]
name = "a"
at = [37.0, 6.0]
tasks = ["inspect"]
[mission]
start = "base"
goal = "base"
"#;

/// One finished run: where its files are, and the trace.
pub struct Run {
    /// Keeps the folder alive.
    pub dir: tempfile::TempDir,
    pub world: PathBuf,
    pub html: PathBuf,
    pub mcap: PathBuf,
    pub trace: Value,
}

/// Runs `da-tpp` with `args`.
pub fn da_tpp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args(args)
        .output()
        .expect("the da-tpp binary runs")
}

/// The run every test of a binary shares (made once).
pub fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let world = dir.path().join("world.toml");
        std::fs::write(&world, WORLD).unwrap();
        let (html, mcap, trace) = (
            dir.path().join("run.html"),
            dir.path().join("run.mcap"),
            dir.path().join("run.json"),
        );
        let out = da_tpp(&[
            "simulate",
            s(&world),
            "--time",
            "0.2",
            "--iterations-per-second",
            "100",
            "--trace",
            s(&trace),
            "--html",
            s(&html),
            "--mcap",
            s(&mcap),
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "simulate failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let trace = serde_json::from_str(&std::fs::read_to_string(&trace).unwrap()).unwrap();
        Run {
            dir,
            world,
            html,
            mcap,
            trace,
        }
    })
}

/// A path as the `&str` of an argument.
pub fn s(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// The driven path of a trace as `[t, x, y]`.
pub fn executed(trace: &Value) -> Vec<[f64; 3]> {
    trace["executed_path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let p = p.as_array().unwrap();
            [p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap()]
        })
        .collect()
}

/// The robot's position at `t`, interpolated linearly between the trace's points (an implementation of
/// its own, so the page's is checked against something independent).
pub fn robot_at(path: &[[f64; 3]], t: f64) -> (f64, f64) {
    let first = path[0];
    if t <= first[0] {
        return (first[1], first[2]);
    }
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        if t < b[0] {
            let s = (t - a[0]) / (b[0] - a[0]);
            return (a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]));
        }
    }
    let last = path[path.len() - 1];
    (last[1], last[2])
}

/// Chromium, or a clear failure when it is missing.
pub fn chromium() -> PathBuf {
    let candidates = [
        std::env::var("CHROMIUM").unwrap_or_default(),
        "/usr/bin/chromium".into(),
        "/usr/bin/chromium-browser".into(),
    ];
    candidates
        .iter()
        .filter(|c| !c.is_empty())
        .map(PathBuf::from)
        .find(|p| p.exists())
        .unwrap_or_else(|| {
            panic!(
                "the browser tests need Chromium and none was found (looked at $CHROMIUM, /usr/bin/chromium, \
                 /usr/bin/chromium-browser): install it with `apt-get install -y chromium` (.ci/run does)"
            )
        })
}

/// Runs headless Chromium on `url` with `extra` flags, its own profile folder, and returns its output.
pub fn headless(url: &str, extra: &[&str]) -> Output {
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "chromium failed on {url}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The `file://` URL of a page with a fragment.
pub fn page_url(path: &Path, fragment: &str) -> String {
    format!("file://{}{fragment}", path.canonicalize().unwrap().display())
}
