//! Command-line errors caught by the argument parser obey the same contract as every other error: exit 2 and
//! one sentence on stderr, nothing on stdout.

use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args(args)
        .output()
        .expect("da-tpp runs");
    (
        out.status.code().expect("exits normally"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_flags_and_subcommands_exit_2_with_one_line() {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/warehouse.toml");
    for args in [
        vec!["frobnicate"],
        vec!["plan", world, "--time", "-1"],
        vec!["plan", world, "--no-such-flag"],
        vec!["simulate"],
    ] {
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: nothing on stdout");
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{args:?}: one line, got {stderr:?}"
        );
        assert!(stderr.starts_with("da-tpp: "), "{args:?}: {stderr}");
    }
}

#[test]
fn help_and_version_succeed() {
    for args in [vec!["--help"], vec!["--version"], vec!["plan", "--help"]] {
        let (code, stdout, _) = run(&args);
        assert_eq!(code, 0, "{args:?}");
        assert!(!stdout.is_empty());
    }
}
