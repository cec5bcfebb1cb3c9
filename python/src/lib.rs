//! # tpp-python
//!
//! The native half of the `da_tpp` Python package (`da_tpp._da_tpp`): DA-TPP's command line as functions,
//! with numpy arrays where there are arrays. The pure-Python half (`da_tpp/__init__.py`) wraps these into
//! the documented classes (`World`, `Paths`, `Plan`, `TaskResult`, `Trace`).
//!
//! Every answer is built by the same code the `da-tpp` command line prints through (`tpp_supervisor::cli`),
//! so `Plan.to_json()` is `da-tpp plan --json` byte for byte at the same seed and `--iterations` (time fields
//! aside). Planning runs on a thread of its own with the GIL released ([`watched`]); the calling thread
//! wakes every [`watched::POLL`] to take Ctrl-C and to call the `on_progress` callback. Errors are the
//! exceptions of `da_tpp.errors`, each with the command line's one sentence ([`errors`]); a panic becomes
//! `da_tpp.InternalError`, never an abort.

mod errors;
mod planning;
mod trace;
mod watched;
mod world;

use pyo3::prelude::*;

/// The native module `da_tpp._da_tpp`.
#[pymodule]
fn _da_tpp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<world::NativeWorld>()?;
    m.add_class::<trace::NativeTrace>()?;
    m.add_function(wrap_pyfunction!(planning::paths, m)?)?;
    m.add_function(wrap_pyfunction!(planning::plan, m)?)?;
    m.add_function(wrap_pyfunction!(planning::task, m)?)?;
    m.add_function(wrap_pyfunction!(planning::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(planning::generate, m)?)?;
    m.add_function(wrap_pyfunction!(watched::panic_in_worker, m)?)?;
    m.add("POLL_S", watched::POLL.as_secs_f64())?;
    Ok(())
}
