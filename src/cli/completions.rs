//! `validate completions SHELL`: the shell completion script of the whole
//! command line, generated from its clap definition by `clap_complete`.
use crate::Error;
use clap::CommandFactory;

/// Arguments of `validate completions`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Install, e.g.:\n  \
    validate completions bash > ~/.local/share/bash-completion/completions/validate\n  \
    validate completions zsh > ~/.zfunc/_validate   (with fpath+=~/.zfunc before compinit)\n  \
    validate completions fish > ~/.config/fish/completions/validate.fish")]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// The completion script of `validate` for `shell`.
pub fn script(shell: clap_complete::Shell) -> Vec<u8> {
    let mut cmd = super::Cli::command();
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut cmd, "validate", &mut out);
    out
}

/// Run `validate completions`: the script on standard output.
///
/// # Errors
/// [`Error::Harness`] when standard output cannot be written.
pub fn run(a: &CompletionsArgs) -> Result<u8, Error> {
    crate::io::write_stdout(&script(a.shell)).map_err(|e| {
        crate::harness::HarnessError::io(std::path::Path::new("standard output"), e)
    })?;
    Ok(0)
}
