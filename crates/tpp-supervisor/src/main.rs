//! `da-tpp`: the command line of DA-TPP (`CONTRACTS.md` section 2).
//!
//! Exit codes: 0 success; 2 bad input (file, flag or value); 3 no plan exists; 4 no plan within the
//! deadline; 130 interrupted (SIGINT or SIGTERM); 1 any other failure. Errors go to stderr as one
//! sentence, control characters escaped; stdout is never partial. With no arguments the usage goes to
//! stderr and the exit code is 2.

use std::process::ExitCode;

use clap::{CommandFactory, Parser};
use tpp_supervisor::cli::common::escape_control;
use tpp_supervisor::cli::{Cli, Command, EXIT_BAD_INPUT};
use tpp_supervisor::interrupt;

/// Flags that take a number, and what they allow: a negative value would otherwise read as an unknown
/// flag (`--time -1`), which says nothing useful.
const NUMBER_FLAGS: &[(&str, &str)] = &[
    ("--time", "a number of seconds > 0"),
    ("--seed", "a whole number in [0, 18446744073709551615]"),
    ("--iterations", "a whole number >= 1"),
    ("--size", "a size in metres > 0"),
    ("--landmarks", "a whole number >= 1"),
    ("--width", "a width in pixels from 50 to 20000"),
    ("--anytime-rate", "a number of work units per second >= 0"),
];

/// The sentence for a flag given a negative number, if the command line has one.
fn negative_number(args: &[String]) -> Option<String> {
    args.windows(2).find_map(|w| {
        let (flag, value) = (w[0].as_str(), w[1].as_str());
        let (_, allowed) = NUMBER_FLAGS.iter().find(|(f, _)| *f == flag)?;
        (value.starts_with('-') && value.len() > 1 && value[1..].parse::<f64>().is_ok())
            .then(|| format!("{flag} {value} is not allowed: {flag} takes {allowed}"))
    })
}

/// True for the commands that poll [`interrupt::requested`] and finish by themselves on a signal.
fn stops_by_itself(command: &Command) -> bool {
    match command {
        Command::Simulate(_) => true,
        #[cfg(feature = "ros2")]
        Command::SimRobot(_) | Command::Ros2(_) => true,
        _ => false,
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect();
    if args.len() <= 1 {
        let _ = Cli::command().write_help(&mut std::io::stderr());
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    if let Some(sentence) = negative_number(&args) {
        eprintln!("da-tpp: {}", escape_control(&sentence));
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version requests are successes; everything else clap rejects is bad input.
            if !e.use_stderr() {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            // One sentence on stderr, as for every other error: clap's first line, without its usage block.
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("bad command line");
            let first = first.trim_start_matches("error: ").trim_end_matches('.');
            eprintln!("da-tpp: {}; see da-tpp --help", escape_control(first));
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    // `simulate` stops by itself on a signal (it writes its trace, marked interrupted), and so does
    // `sim-robot` (it prints its summary); every other command ends at once, between writes.
    let exit_at_once = !stops_by_itself(&cli.command);
    if let Err(e) = interrupt::install(exit_at_once) {
        eprintln!("da-tpp: cannot install the SIGINT/SIGTERM handler: {e}");
        return ExitCode::from(1);
    }
    let result = tpp_supervisor::cli::run(cli);
    if interrupt::requested() {
        return ExitCode::from(interrupt::EXIT_INTERRUPTED);
    }
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("da-tpp: {}", escape_control(&e.message));
            ExitCode::from(e.code)
        }
    }
}
