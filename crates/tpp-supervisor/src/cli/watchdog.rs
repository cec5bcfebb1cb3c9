//! The last line of `--time`: an answer printed at the deadline when planning has not answered yet.
//!
//! `CONTRACTS.md` section 2 allows `--time` plus 10% plus 0.2 s, from the start of the command, on any
//! map. Loading and preparing a huge map (a million obstacles, the R-tree, the clearance field) is not
//! interruptible, so `plan` arms a [`Watchdog`] as soon as the world is checked: a thread that sleeps
//! until just before that limit and then, unless the command has answered, prints the prepared answer
//! (nothing connected, exit 4) and ends the process. The command takes [`answer`] before it prints,
//! so exactly one of the two answers reaches stdout, and never a part of both.

use std::io::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// Held by whoever prints the answer.
static ANSWER: Mutex<()> = Mutex::new(());
/// Set once the answer is (being) printed.
static ANSWERED: AtomicBool = AtomicBool::new(false);

/// When the watchdog answers: `--time` plus this share of it plus [`SLACK`] (the contract allows 10%
/// and 0.2 s; the rest is for waking the thread and printing on a loaded machine).
const SHARE: f64 = 0.07;
/// See [`SHARE`].
const SLACK: Duration = Duration::from_millis(120);

/// An armed watchdog; see the module docs. Dropping it does not disarm it: [`answer`] does.
#[derive(Debug)]
pub struct Watchdog;

impl Watchdog {
    /// Arms the watchdog for a command started at `started` with a budget of `time_s` seconds: at the
    /// deadline, unless [`answer`] was called, the text `fallback` makes goes to stdout and the process
    /// exits with `code`.
    pub fn arm(started: Instant, time_s: f64, fallback: impl FnOnce() -> String + Send + 'static, code: u8) -> Self {
        let at = started + Duration::from_secs_f64(time_s * (1.0 + SHARE)) + SLACK;
        std::thread::spawn(move || {
            let now = Instant::now();
            if at > now {
                std::thread::sleep(at - now);
            }
            let _guard = ANSWER.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            if ANSWERED.swap(true, Ordering::SeqCst) {
                return;
            }
            let mut out = std::io::stdout().lock();
            let _ = out.write_all(fallback().as_bytes());
            let _ = out.flush();
            std::process::exit(i32::from(code));
        });
        Self
    }
}

/// Claims the right to print the command's own answer. Call it just before printing; keep the guard
/// until the answer is written. When the watchdog has answered already, this blocks until the
/// watchdog ends the process.
pub fn answer() -> MutexGuard<'static, ()> {
    let guard = ANSWER.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if ANSWERED.swap(true, Ordering::SeqCst) {
        // The watchdog printed and is about to exit; never print a second answer.
        drop(guard);
        loop {
            std::thread::park();
        }
    }
    guard
}
