//! `validate`: the command-line front end. Thin: parse, call the library,
//! map the result to an exit code (0 ok, 1 check failed / not computable,
//! 2 bad input).
// clippy.toml's platform-libm ban is for md/ only (see md::fmath).
#![allow(clippy::disallowed_methods)]
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // A closed stdout ends the program quietly (SIGPIPE's default action);
    // SIGTERM and SIGINT wait for the write in progress.
    granular_annulus::cli::signals::install();
    let cli = match granular_annulus::cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // Help and version go to stdout (exit 0). A usage error is bad
            // input: one line on stderr naming the flag and the problem,
            // exit 2 (clap's first line; the usage block is dropped).
            if !e.use_stderr() {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            let text = e.render().to_string();
            let first: Vec<&str> = text
                .lines()
                .skip_while(|l| l.trim().is_empty())
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            // clap's typo suggestions ("tip: a similar argument exists:
            // '--omega'") follow the first paragraph: keep them.
            let tips: Vec<&str> = text
                .lines()
                .map(str::trim)
                .filter(|l| l.starts_with("tip:"))
                .collect();
            let mut line = first.join(" ");
            for t in tips {
                line += "; ";
                line += t;
            }
            eprintln!("{line} (see --help)");
            return ExitCode::from(2);
        }
    };
    match granular_annulus::cli::run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {}", e.render());
            ExitCode::from(e.exit_code())
        }
    }
}
