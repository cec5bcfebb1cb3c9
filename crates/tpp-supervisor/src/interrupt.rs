//! SIGINT and SIGTERM (`CONTRACTS.md` section 2: exit 130, nothing partial on stdout, no half-written
//! file).
//!
//! [`install`] starts a thread that waits for either signal and sets a process-wide flag, which long
//! loops poll with [`requested`]. What happens next depends on the command:
//! - by default ([`install`] with `exit_at_once`), the thread ends the process at once with exit code
//!   [`EXIT_INTERRUPTED`], but only between writes: it first takes the lock that [`critical`] hands out
//!   (held by every output file write, see [`crate::cli::output`]) and the stdout lock, so a file is
//!   either renamed into place whole or not at all, and stdout holds nothing or all of what was printed;
//! - for a command that finishes by itself (`simulate` writes its trace with `"interrupted": true`), the
//!   flag alone is set; the command polls [`requested`] and `main` exits 130 when it returns. A second
//!   signal ends the process at once, as above.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Exit code of an interrupted run.
pub const EXIT_INTERRUPTED: u8 = 130;

static REQUESTED: AtomicBool = AtomicBool::new(false);
static EXIT_AT_ONCE: AtomicBool = AtomicBool::new(true);
static CRITICAL: Mutex<()> = Mutex::new(());

/// True once SIGINT or SIGTERM has arrived (after [`install`]). Cheap: one atomic load.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Marks the run as interrupted, as a signal would (for tests and for code that stops on its own).
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// A section that an interrupt must not cut in half (writing and renaming an output file): while the
/// guard lives, a signal only sets the flag, and the process ends once the guard is dropped.
pub fn critical() -> MutexGuard<'static, ()> {
    CRITICAL.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Installs the handler for SIGINT and SIGTERM. With `exit_at_once`, a signal ends the process with
/// exit code 130 (between writes); without it, the first signal only sets [`requested`].
///
/// # Errors
/// When the operating system refuses the handler.
pub fn install(exit_at_once: bool) -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    EXIT_AT_ONCE.store(exit_at_once, Ordering::Relaxed);
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new()
        .name("da-tpp-signals".into())
        .spawn(move || {
            for _ in signals.forever() {
                let second = REQUESTED.swap(true, Ordering::Relaxed);
                if second || EXIT_AT_ONCE.load(Ordering::Relaxed) {
                    exit_between_writes();
                }
            }
        })?;
    Ok(())
}

/// Ends the process with exit code 130 once no output file is being written and nothing is being
/// printed.
fn exit_between_writes() -> ! {
    let _file = critical();
    let _out = std::io::stdout().lock();
    std::process::exit(i32::from(EXIT_INTERRUPTED))
}
