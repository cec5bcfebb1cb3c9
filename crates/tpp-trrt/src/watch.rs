//! A watch on the growth of the planners that run on one thread, for a caller on another thread (the
//! Python bindings, which keep the interpreter responsive while a plan runs): it sees the iteration count
//! and the pairs connected, and can stop the growth.
//!
//! [`watch_this_thread`] sets the watch of the current thread. While it is set, [`crate::MultiTree::step`]
//! reports to it, and once [`Watch::stop`] was called every step does nothing (no iteration is counted)
//! and the wall-clock loops (`run_for`, `run_until`) return at once, so that what is left of a plan
//! (post-processing, the task planner) runs on the trees grown so far. Without a watch, or with one that
//! is never stopped, the planners behave exactly as they would without it: same seed, same trees.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

/// Progress of the growth on a watched thread, and its stop switch. Shared between threads.
#[derive(Debug, Default)]
pub struct Watch {
    stop: AtomicBool,
    iterations: AtomicU64,
    connected_pairs: AtomicU64,
}

impl Watch {
    /// A watch that has seen nothing, not stopped.
    pub fn new() -> Arc<Self> {
        Arc::new(Self::default())
    }

    /// Stops the growth on the watched thread (from any thread).
    pub fn stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// True once [`Watch::stop`] was called.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// The iteration count of the planner that stepped last on the watched thread.
    pub fn iterations(&self) -> u64 {
        self.iterations.load(Ordering::Relaxed)
    }

    /// The landmark pairs with a path found, in the planner that stepped last on the watched thread.
    pub fn connected_pairs(&self) -> u64 {
        self.connected_pairs.load(Ordering::Relaxed)
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Arc<Watch>>> = const { RefCell::new(None) };
}

/// Sets (or with `None` clears) the watch of the current thread.
pub fn watch_this_thread(watch: Option<Arc<Watch>>) {
    CURRENT.with(|w| *w.borrow_mut() = watch);
}

/// True when the current thread's watch was stopped (false without a watch). For loops outside this crate
/// that wait on the growth (growing until connected, say).
pub fn stop_requested() -> bool {
    CURRENT.with(|w| w.borrow().as_ref().is_some_and(|w| w.stopped()))
}

/// Reports a step about to run with the planner's figures; false when the watch says stop.
pub(crate) fn go_on(iterations: u64, connected_pairs: usize) -> bool {
    CURRENT.with(|w| match w.borrow().as_ref() {
        None => true,
        Some(w) => {
            w.iterations.store(iterations, Ordering::Relaxed);
            w.connected_pairs.store(connected_pairs as u64, Ordering::Relaxed);
            !w.stopped()
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stopped_watch_stops_only_its_own_thread() {
        let watch = Watch::new();
        watch_this_thread(Some(watch.clone()));
        assert!(go_on(5, 2));
        assert_eq!((watch.iterations(), watch.connected_pairs()), (5, 2));
        watch.stop();
        assert!(!go_on(6, 2) && stop_requested());
        assert!(std::thread::spawn(|| go_on(1, 0) && !stop_requested()).join().unwrap());
        watch_this_thread(None);
        assert!(go_on(7, 3) && !stop_requested());
        assert_eq!(watch.iterations(), 6);
    }
}
