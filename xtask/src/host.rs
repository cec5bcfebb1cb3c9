//! What every benchmark report records about where it ran: the CPU model, the core count and the git revision.

/// The CPU model from `/proc/cpuinfo`, or "unknown CPU".
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".to_string())
}

/// Logical cores available to this process (at least 1).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Runs git with `args` in the workspace; its trimmed stdout when it succeeds.
fn git(args: &[&str]) -> Option<String> {
    std::process::Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

/// True when tracked files differ from `HEAD` (untracked files do not count: benchmarks write under the
/// git-ignored `target/`). `None` when git cannot tell.
pub fn tree_is_dirty() -> Option<bool> {
    git(&["status", "--porcelain", "--untracked-files=no"]).map(|s| !s.is_empty())
}

/// The commit the working tree was built from, as a 12-digit hash with `-dirty` appended when tracked files
/// differ from it, or "unknown": never a bare commit for a tree that is not that commit.
pub fn git_revision() -> String {
    match (git(&["rev-parse", "--short=12", "HEAD"]), tree_is_dirty()) {
        (Some(rev), Some(false)) => rev,
        (Some(rev), _) => format!("{rev}-dirty"),
        (None, _) => "unknown".to_string(),
    }
}

/// Refuses a benchmark run on a dirty tree unless `allow_dirty` (the `--allow-dirty` flag): results must name
/// the commit they measured. Returns the revision to record.
pub fn revision_for_results(allow_dirty: bool) -> anyhow::Result<String> {
    let rev = git_revision();
    if rev.ends_with("-dirty") && !allow_dirty {
        anyhow::bail!(
            "the working tree has uncommitted changes, so results could not name the commit they measured: \
             commit first, or pass --allow-dirty to record the revision as {rev}"
        );
    }
    Ok(rev)
}

/// The first three fields of `/proc/loadavg` (the machine's load over 1, 5 and 15 minutes), or `unknown`.
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".to_string())
}
