//! Progress bars on stderr for long commands (`plan`, `paths`, `simulate`), drawn with `indicatif` only when
//! stderr is a terminal: nothing at all is written otherwise, so piped and captured output never changes.
//!
//! A command makes one [`Reporter`] and keeps it while it works; the code doing the work reports through the
//! free functions [`best_cost`] and [`mission`], which do nothing when no reporter is active (tests, library
//! use), so the work code needs no handle.

use std::io::IsTerminal as _;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Whether a reporter is active (checked before taking the lock).
static ACTIVE: AtomicBool = AtomicBool::new(false);
/// The active bar and what it shows.
static BAR: Mutex<Option<Shown>> = Mutex::new(None);

struct Shown {
    bar: ProgressBar,
    best: Option<f64>,
}

/// A progress bar for the life of a command; dropping it clears the bar.
#[derive(Debug)]
pub struct Reporter {
    bar: Option<ProgressBar>,
}

impl Reporter {
    /// A bar of the wall time spent out of a deadline of `budget_s` seconds (`plan`, `paths`), with the best
    /// cost reported so far. Hidden unless stderr is a terminal.
    pub fn deadline(what: &str, budget_s: f64) -> Self {
        let len = (budget_s.max(0.0) * 1000.0).round() as u64;
        let template = format!("{{prefix}} [{{bar:30}}] {{elapsed}} of {budget_s} s {{msg}}");
        let style = ProgressStyle::with_template(&template)
            .map(|s| s.progress_chars("=> "))
            .unwrap_or_else(|_| ProgressStyle::default_bar());
        Self::start(what, len.max(1), style, true)
    }

    /// A bar of the tasks done (`simulate`), with the simulated mission time reported by [`mission`].
    pub fn mission(what: &str, tasks_total: usize) -> Self {
        let style = ProgressStyle::with_template("{prefix} [{bar:30}] tasks {pos}/{len} {msg} ({elapsed})")
            .map(|s| s.progress_chars("=> "))
            .unwrap_or_else(|_| ProgressStyle::default_bar());
        Self::start(what, tasks_total as u64, style, false)
    }

    fn start(what: &str, len: u64, style: ProgressStyle, timed: bool) -> Self {
        if !std::io::stderr().is_terminal() {
            return Self { bar: None };
        }
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
        bar.set_style(style);
        bar.set_prefix(what.to_string());
        bar.enable_steady_tick(Duration::from_millis(100));
        if timed {
            tick_elapsed(bar.clone(), len);
        }
        if let Ok(mut shown) = BAR.lock() {
            *shown = Some(Shown {
                bar: bar.clone(),
                best: None,
            });
            ACTIVE.store(true, Ordering::Release);
        }
        Self { bar: Some(bar) }
    }

    /// True when a bar is drawn (stderr is a terminal).
    pub fn is_drawn(&self) -> bool {
        self.bar.is_some()
    }
}

impl Drop for Reporter {
    fn drop(&mut self) {
        if let Some(bar) = self.bar.take() {
            ACTIVE.store(false, Ordering::Release);
            if let Ok(mut shown) = BAR.lock() {
                *shown = None;
            }
            bar.finish_and_clear();
        }
    }
}

/// Moves a deadline bar with the wall clock until it is finished.
fn tick_elapsed(bar: ProgressBar, len: u64) {
    let start = Instant::now();
    std::thread::spawn(move || {
        while !bar.is_finished() {
            bar.set_position((start.elapsed().as_millis() as u64).min(len));
            std::thread::sleep(Duration::from_millis(100));
        }
    });
}

/// Reports a cost the planner reached; the bar shows the lowest. Does nothing without an active reporter.
pub fn best_cost(cost: f64) {
    if !ACTIVE.load(Ordering::Acquire) || !cost.is_finite() {
        return;
    }
    if let Ok(mut guard) = BAR.lock() {
        if let Some(shown) = guard.as_mut() {
            if shown.best.is_none_or(|b| cost < b) {
                shown.best = Some(cost);
                shown.bar.set_message(format!("best cost {cost:.3}"));
            }
        }
    }
}

/// Reports the simulated mission time and the tasks done. Does nothing without an active reporter.
pub fn mission(t: f64, tasks_done: usize, tasks_total: usize) {
    if !ACTIVE.load(Ordering::Acquire) {
        return;
    }
    if let Ok(guard) = BAR.lock() {
        if let Some(shown) = guard.as_ref() {
            shown.bar.set_length(tasks_total as u64);
            shown.bar.set_position(tasks_done as u64);
            shown.bar.set_message(format!("mission {t:.1} s"));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_without_a_reporter_do_nothing() {
        best_cost(3.0);
        mission(1.0, 0, 2);
        assert!(BAR.lock().unwrap().is_none());
    }
}
