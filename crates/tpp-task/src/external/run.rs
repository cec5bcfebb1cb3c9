//! Running a planner as a subprocess: in a given directory, output to files (so a chatty planner can never
//! block on a full pipe), with a wall-clock limit after which the whole process group is killed.

use std::ffi::OsString;
use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// How to start a planner: a program and the arguments that come before the planner's own (for ENHSP,
/// `java` with `-jar enhsp.jar`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invocation {
    /// The executable.
    pub program: PathBuf,
    /// Leading arguments.
    pub args: Vec<OsString>,
}

impl Invocation {
    /// Runs `program` with no leading arguments.
    pub fn program(program: impl Into<PathBuf>) -> Self {
        Self {
            program: program.into(),
            args: Vec::new(),
        }
    }
}

/// What a finished (or killed) run left behind.
#[derive(Debug)]
pub(crate) struct RunOutput {
    /// Exit status (`None` when it was killed after the limit and could not be reaped).
    pub status: Option<ExitStatus>,
    /// Standard output, lossily decoded.
    pub stdout: String,
    /// Standard error, lossily decoded.
    pub stderr: String,
    /// True when the limit passed and the process was killed.
    pub timed_out: bool,
}

/// Runs `invocation` followed by `args` in `dir`, killing it after `limit`.
pub(crate) fn run(invocation: &Invocation, args: &[OsString], dir: &Path, limit: Duration) -> io::Result<RunOutput> {
    let (out_path, err_path) = (dir.join("planner.stdout"), dir.join("planner.stderr"));
    let mut command = Command::new(&invocation.program);
    command
        .args(&invocation.args)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(File::create(&out_path)?)
        .stderr(File::create(&err_path)?);
    #[cfg(unix)]
    {
        // Its own process group, so a timeout kills what it started too (a shell script's children, a JVM).
        use std::os::unix::process::CommandExt;
        command.process_group(0);
    }
    let mut child = spawn(&mut command)?;
    let started = Instant::now();
    let mut poll = Duration::from_millis(1);
    let (status, timed_out) = loop {
        if let Some(status) = child.try_wait()? {
            break (Some(status), false);
        }
        let elapsed = started.elapsed();
        if elapsed >= limit {
            kill(&mut child);
            break (child.wait().ok(), true);
        }
        std::thread::sleep(poll.min(limit - elapsed));
        poll = (poll * 2).min(Duration::from_millis(20));
    };
    let read = |p: &Path| std::fs::read(p).map(|b| String::from_utf8_lossy(&b).into_owned());
    Ok(RunOutput {
        status,
        stdout: read(&out_path)?,
        stderr: read(&err_path)?,
        timed_out,
    })
}

/// How long [`spawn`] keeps retrying a program that is still open for writing.
const BUSY_RETRY: Duration = Duration::from_millis(500);

/// Starts `command`, retrying for up to [`BUSY_RETRY`] while the kernel says the executable is busy
/// (`ETXTBSY`). That happens when the program file was just written and some process still holds it open for
/// writing: a concurrent `fork` in this process inherits the writer's descriptor until its `exec`, and an
/// installer may still be closing the file.
fn spawn(command: &mut Command) -> io::Result<Child> {
    let started = Instant::now();
    loop {
        match command.spawn() {
            Err(e) if e.kind() == io::ErrorKind::ExecutableFileBusy && started.elapsed() < BUSY_RETRY => {
                std::thread::sleep(Duration::from_millis(5));
            }
            other => return other,
        }
    }
}

/// Kills the child's process group (Unix) and the child itself.
fn kill(child: &mut Child) {
    #[cfg(unix)]
    {
        // `kill -KILL -- -PGID` reaches every process of the group; std has no safe call for that.
        let group = format!("-{}", child.id());
        let _ = Command::new("kill")
            .args(["-KILL", "--", &group])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
    }
    let _ = child.kill();
}

/// The last `lines` lines of `text`, at most `chars` characters, trimmed.
pub(crate) fn tail(text: &str, lines: usize, chars: usize) -> String {
    let all: Vec<&str> = text.trim_end().lines().collect();
    let joined = all[all.len().saturating_sub(lines)..].join("\n");
    let skip = joined.chars().count().saturating_sub(chars);
    joined.chars().skip(skip).collect::<String>().trim().to_string()
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn sh(script: &str) -> (Invocation, Vec<OsString>) {
        (Invocation::program("/bin/sh"), vec!["-c".into(), script.into()])
    }

    #[test]
    fn captures_output_and_status() {
        let dir = tempfile::tempdir().unwrap();
        let (inv, args) = sh("echo out; echo err >&2; exit 3");
        let out = run(&inv, &args, dir.path(), Duration::from_secs(20)).unwrap();
        assert_eq!(out.stdout, "out\n");
        assert_eq!(out.stderr, "err\n");
        assert_eq!(out.status.and_then(|s| s.code()), Some(3));
        assert!(!out.timed_out);
    }

    #[test]
    fn kills_after_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let (inv, args) = sh("sleep 30 & sleep 30; echo never");
        let started = Instant::now();
        let out = run(&inv, &args, dir.path(), Duration::from_millis(200)).unwrap();
        assert!(out.timed_out);
        assert!(out.stdout.is_empty());
        assert!(started.elapsed() < Duration::from_secs(20));
    }

    #[test]
    fn a_program_still_open_for_writing_is_retried() {
        use std::io::Write;
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let program = dir.path().join("busy");
        let mut writer = File::create(&program).unwrap();
        writer.write_all(b"#!/bin/sh\necho ran\n").unwrap();
        std::fs::set_permissions(&program, std::fs::Permissions::from_mode(0o755)).unwrap();
        // While `writer` is open, exec fails with ETXTBSY; close it shortly after the run starts.
        let closer = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(60));
            drop(writer);
        });
        let out = run(&Invocation::program(&program), &[], dir.path(), Duration::from_secs(20)).unwrap();
        closer.join().unwrap();
        assert_eq!(out.stdout, "ran\n");
    }

    #[test]
    fn a_program_busy_for_ever_is_an_error() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let program = dir.path().join("busy");
        let _writer = File::create(&program).unwrap();
        std::fs::set_permissions(&program, std::fs::Permissions::from_mode(0o755)).unwrap();
        let err = run(&Invocation::program(&program), &[], dir.path(), Duration::from_secs(20)).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::ExecutableFileBusy);
    }

    #[test]
    fn tails() {
        assert_eq!(tail("a\nb\nc\n", 2, 100), "b\nc");
        assert_eq!(tail("abcdef", 5, 3), "def");
    }
}
