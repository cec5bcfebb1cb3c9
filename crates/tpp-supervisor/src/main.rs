//! `da-tpp`: the command line of DA-TPP (`CONTRACTS.md` section 2).
//!
//! Exit codes: 0 success; 2 bad input (file, flag or value); 3 no plan exists; 1 any other failure. Errors go
//! to stderr as one sentence; stdout is never partial.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = match tpp_supervisor::cli::Cli::try_parse() {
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
            eprintln!(
                "da-tpp: {}; see da-tpp --help",
                first.trim_start_matches("error: ").trim_end_matches('.')
            );
            return ExitCode::from(2);
        }
    };
    match tpp_supervisor::cli::run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("da-tpp: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}
