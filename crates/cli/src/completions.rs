//! `perform-cli completions SHELL` and `perform-cli man`: shell completion scripts and man
//! pages generated from the same argument definitions the parser uses, so they cannot go
//! stale.

use crate::exit::{Outcome, bad_input, evaluation};
use std::path::Path;

/// Writes the completion script for `shell` to stdout.
pub fn completions(shell: clap_complete::Shell, mut cmd: clap::Command) -> Outcome {
    let name = cmd.get_name().to_string();
    clap_complete::generate(shell, &mut cmd, name, &mut std::io::stdout());
    Ok(())
}

/// Writes the man page of `perform-cli` to stdout, or with `out` one page per command
/// (`perform-cli.1`, `perform-cli-run.1`, ...) into that directory, each written whole
/// (a temporary file, then renamed).
pub fn man(cmd: clap::Command, out: Option<&Path>) -> Outcome {
    let Some(dir) = out else {
        let mut page = Vec::new();
        clap_mangen::Man::new(cmd)
            .render(&mut page)
            .map_err(evaluation)?;
        print!("{}", String::from_utf8_lossy(&page));
        return Ok(());
    };
    std::fs::create_dir_all(dir)
        .map_err(|e| bad_input(anyhow::anyhow!("--out {}: {e}", dir.display())))?;
    write_pages(&cmd, cmd.get_name(), dir)
}

/// The page of `cmd` (named `name`) and, recursively, of each of its subcommands.
fn write_pages(cmd: &clap::Command, name: &str, dir: &Path) -> Outcome {
    let mut page = Vec::new();
    clap_mangen::Man::new(cmd.clone().display_name(name.to_string()))
        .render(&mut page)
        .map_err(evaluation)?;
    let path = dir.join(format!("{name}.1"));
    let tmp = dir.join(format!(".{name}.1.tmp"));
    std::fs::write(&tmp, &page)
        .and_then(|()| std::fs::rename(&tmp, &path))
        .map_err(|e| evaluation(anyhow::anyhow!("{}: {e}", path.display())))?;
    for sub in cmd.get_subcommands() {
        if sub.get_name() == "help" {
            continue;
        }
        write_pages(sub, &format!("{name}-{}", sub.get_name()), dir)?;
    }
    Ok(())
}
