//! `validate`: the command-line front end. Thin: parse, call the library,
//! map the result to an exit code (0 ok, 1 check failed / not computable,
//! 2 bad input).
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match granular_annulus::cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help/version to stdout (exit 0) and usage errors to
            // stderr (exit 2).
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match granular_annulus::cli::run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
