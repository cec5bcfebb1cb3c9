//! The command line's failures as the Python exceptions of `da_tpp.errors`: exit code 2 is `BadInput`,
//! 3 `NoPlan`, 4 `Unconnected`, anything else `Error`; a panic is `InternalError`. Each carries the
//! command line's one sentence (control characters escaped as on stderr).

use pyo3::prelude::*;
use tpp_supervisor::cli::common::escape_control;
use tpp_supervisor::cli::CliError;

/// The exception class `name` of `da_tpp.errors`, made with `message`.
pub fn raise(py: Python<'_>, name: &str, message: &str) -> PyErr {
    let made = py
        .import("da_tpp.errors")
        .and_then(|m| m.getattr(name))
        .and_then(|class| class.call1((message,)));
    match made {
        Ok(exception) => PyErr::from_value(exception),
        Err(e) => e,
    }
}

/// The exception class name of a command-line exit code.
pub fn class_of(code: u8) -> &'static str {
    match code {
        2 => "BadInput",
        3 => "NoPlan",
        4 => "Unconnected",
        _ => "Error",
    }
}

/// A [`CliError`] as its exception.
pub fn cli(py: Python<'_>, e: CliError) -> PyErr {
    raise(py, class_of(e.code), &escape_control(&e.message))
}

/// A bad argument (`BadInput`) in one sentence.
pub fn bad_input(py: Python<'_>, message: impl AsRef<str>) -> PyErr {
    raise(py, "BadInput", message.as_ref())
}

/// What a panic said, for `InternalError`.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "no message".to_string());
    format!(
        "internal error (a bug in da-tpp; please report it): {}",
        escape_control(&what)
    )
}
