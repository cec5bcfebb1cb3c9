//! Finding the planners: an environment variable first, then the installed Python package that ships the
//! planner, then `PATH`. Nothing is ever downloaded.
//!
//! | planner | variable | Python package (pip) | on `PATH` |
//! | --- | --- | --- | --- |
//! | LPG-td | `TPP_LPG` (the binary) | `up-lpg`: `up_lpg/lpg` | `lpg` |
//! | ENHSP | `TPP_ENHSP_JAR` (the jar, run with `java -jar`) | `up-enhsp`: `up_enhsp/ENHSP/enhsp.jar` | `enhsp` |
//! | Metric-FF | `TPP_METRIC_FF` (the binary) | none | `metric-ff`, `Metric-FF`, `ff` |
//!
//! Java is `TPP_JAVA` when set, else `java` on `PATH`. The Python package is found by asking `python3` (then
//! `python`) where `importlib` would load it from, without importing it (the packages' own imports need
//! `unified_planning`, which is not required here), with a time limit.

use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::external::run::{run, Invocation};
use crate::external::ExternalError;

/// Environment lookup: `std::env::var_os` in production, a map in tests.
pub type Env<'a> = &'a dyn Fn(&str) -> Option<OsString>;

/// Environment variable naming the LPG-td binary.
pub const LPG_VAR: &str = "TPP_LPG";
/// Environment variable naming the ENHSP jar.
pub const ENHSP_VAR: &str = "TPP_ENHSP_JAR";
/// Environment variable naming the Metric-FF binary.
pub const METRIC_FF_VAR: &str = "TPP_METRIC_FF";
/// Environment variable naming the Java executable.
pub const JAVA_VAR: &str = "TPP_JAVA";

/// The process environment.
pub fn process_env(key: &str) -> Option<OsString> {
    std::env::var_os(key)
}

/// LPG-td: `TPP_LPG`, else `lpg` inside the `up_lpg` Python package, else `lpg` on `PATH`.
///
/// # Errors
/// [`ExternalError::NotFound`] listing what was tried.
pub fn locate_lpg(env: Env<'_>) -> Result<Invocation, ExternalError> {
    let mut tried = Vec::new();
    if let Some(p) = from_var(env, LPG_VAR, &mut tried)? {
        return Ok(Invocation::program(p));
    }
    if let Some(dir) = python_package_dir(env, "up_lpg", &mut tried) {
        let bin = dir.join("lpg");
        if bin.is_file() {
            return Ok(Invocation::program(bin));
        }
        tried.push(format!("{} (missing)", bin.display()));
    }
    find_in_path(env, &["lpg"], &mut tried)
        .map(Invocation::program)
        .ok_or_else(|| not_found("LPG-td", tried))
}

/// ENHSP: `java -jar $TPP_ENHSP_JAR`, else the jar inside the `up_enhsp` Python package, else `enhsp` on `PATH`.
///
/// # Errors
/// [`ExternalError::NotFound`] listing what was tried.
pub fn locate_enhsp(env: Env<'_>) -> Result<Invocation, ExternalError> {
    let mut tried = Vec::new();
    let jar = match from_var(env, ENHSP_VAR, &mut tried)? {
        Some(jar) => Some(jar),
        None => python_package_dir(env, "up_enhsp", &mut tried).and_then(|dir| {
            let jar = dir.join("ENHSP").join("enhsp.jar");
            let found = jar.is_file();
            if !found {
                tried.push(format!("{} (missing)", jar.display()));
            }
            found.then_some(jar)
        }),
    };
    if let Some(jar) = jar {
        let java = match from_var(env, JAVA_VAR, &mut tried)? {
            Some(java) => java,
            None => {
                find_in_path(env, &["java"], &mut tried).ok_or_else(|| not_found("Java (for ENHSP)", tried.clone()))?
            }
        };
        return Ok(Invocation {
            program: java,
            args: vec!["-jar".into(), jar.into_os_string()],
        });
    }
    find_in_path(env, &["enhsp"], &mut tried)
        .map(Invocation::program)
        .ok_or_else(|| not_found("ENHSP", tried))
}

/// Metric-FF: `TPP_METRIC_FF`, else `metric-ff`, `Metric-FF` or `ff` on `PATH`.
///
/// # Errors
/// [`ExternalError::NotFound`] listing what was tried.
pub fn locate_metric_ff(env: Env<'_>) -> Result<Invocation, ExternalError> {
    let mut tried = Vec::new();
    if let Some(p) = from_var(env, METRIC_FF_VAR, &mut tried)? {
        return Ok(Invocation::program(p));
    }
    find_in_path(env, &["metric-ff", "Metric-FF", "ff"], &mut tried)
        .map(Invocation::program)
        .ok_or_else(|| not_found("Metric-FF", tried))
}

fn not_found(planner: &'static str, tried: Vec<String>) -> ExternalError {
    ExternalError::NotFound {
        planner,
        tried: tried.join("; "),
    }
}

/// The file a variable names; an error when it is set to something that is not a file.
fn from_var(env: Env<'_>, var: &str, tried: &mut Vec<String>) -> Result<Option<PathBuf>, ExternalError> {
    match env(var) {
        Some(v) if !v.is_empty() => {
            let p = PathBuf::from(v);
            if p.is_file() {
                Ok(Some(p))
            } else {
                tried.push(format!("${var}={}", p.display()));
                Err(ExternalError::NotFound {
                    planner: planner_of(var),
                    tried: format!("${var} is set to {}, which is not a file", p.display()),
                })
            }
        }
        _ => {
            tried.push(format!("${var} (unset)"));
            Ok(None)
        }
    }
}

fn planner_of(var: &str) -> &'static str {
    match var {
        LPG_VAR => "LPG-td",
        ENHSP_VAR => "ENHSP",
        METRIC_FF_VAR => "Metric-FF",
        _ => "Java (for ENHSP)",
    }
}

/// The first executable file named one of `names` in `$PATH`.
fn find_in_path(env: Env<'_>, names: &[&str], tried: &mut Vec<String>) -> Option<PathBuf> {
    let path = env("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        for name in names {
            let candidate = dir.join(name);
            if is_executable(&candidate) {
                return Some(candidate);
            }
        }
    }
    tried.push(format!("{} on PATH", names.join(", ")));
    None
}

fn is_executable(p: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        p.metadata()
            .map(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
            .unwrap_or(false)
    }
    #[cfg(not(unix))]
    {
        p.is_file()
    }
}

/// Where the Python package `package` is installed, asking `python3` then `python` (10 s limit each).
fn python_package_dir(env: Env<'_>, package: &str, tried: &mut Vec<String>) -> Option<PathBuf> {
    const SCRIPT: &str = "import importlib.util as u, sys\n\
        s = u.find_spec(sys.argv[1])\n\
        print(list(s.submodule_search_locations)[0] if s and s.submodule_search_locations else '')\n";
    let mut no_python = Vec::new();
    for python in ["python3", "python"] {
        let Some(exe) = find_in_path(env, &[python], &mut no_python) else {
            continue;
        };
        let Ok(dir) = tempfile::tempdir() else { continue };
        let args: Vec<OsString> = vec!["-c".into(), SCRIPT.into(), OsStr::new(package).into()];
        if let Ok(out) = run(&Invocation::program(&exe), &args, dir.path(), Duration::from_secs(10)) {
            let line = out.stdout.trim();
            if !line.is_empty() {
                return Some(PathBuf::from(line));
            }
        }
        tried.push(format!(
            "Python package {package} (not installed for {})",
            exe.display()
        ));
    }
    if no_python.len() == 2 {
        tried.push(format!("Python package {package} (no python3 or python on PATH)"));
    }
    None
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn env_of(map: BTreeMap<&'static str, OsString>) -> impl Fn(&str) -> Option<OsString> {
        move |k| map.get(k).cloned()
    }

    #[test]
    fn variable_wins_and_must_name_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let bin = dir.path().join("my-lpg");
        std::fs::write(&bin, "#!/bin/sh\n").unwrap();
        let env = env_of(BTreeMap::from([(LPG_VAR, bin.clone().into_os_string())]));
        assert_eq!(locate_lpg(&env).unwrap(), Invocation::program(&bin));
        let env = env_of(BTreeMap::from([(LPG_VAR, dir.path().join("nope").into_os_string())]));
        let err = locate_lpg(&env).unwrap_err();
        assert!(err.to_string().contains("TPP_LPG is set to"), "{err}");
    }

    #[test]
    fn enhsp_jar_runs_with_java_and_path_is_searched() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let jar = dir.path().join("enhsp.jar");
        std::fs::write(&jar, "").unwrap();
        let java = dir.path().join("java");
        std::fs::write(&java, "#!/bin/sh\n").unwrap();
        std::fs::set_permissions(&java, std::fs::Permissions::from_mode(0o755)).unwrap();
        let env = env_of(BTreeMap::from([
            (ENHSP_VAR, jar.clone().into_os_string()),
            ("PATH", dir.path().into()),
        ]));
        let inv = locate_enhsp(&env).unwrap();
        assert_eq!(inv.program, java);
        assert_eq!(inv.args, vec![OsString::from("-jar"), jar.into_os_string()]);

        let ff = dir.path().join("metric-ff");
        std::fs::write(&ff, "#!/bin/sh\n").unwrap();
        std::fs::set_permissions(&ff, std::fs::Permissions::from_mode(0o755)).unwrap();
        let env = env_of(BTreeMap::from([("PATH", dir.path().into())]));
        assert_eq!(locate_metric_ff(&env).unwrap().program, ff);
        let empty = env_of(BTreeMap::new());
        let err = locate_metric_ff(&empty).unwrap_err();
        assert!(matches!(
            err,
            ExternalError::NotFound {
                planner: "Metric-FF",
                ..
            }
        ));
    }
}
