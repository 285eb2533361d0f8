//! `rhino man [-o DIR]`: a man page for `rhino`, one for each subcommand
//! (`rhino-check.1`, `rhino-robot-urdf.1`, ...), and one for `rhino-play`,
//! whose command its library lends (the compiler does not link the
//! player's binary, only its argument definitions).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Every page of `command` and its subcommands, as (file name, roff).
fn pages(command: clap::Command) -> std::io::Result<Vec<(String, Vec<u8>)>> {
    fn walk(command: clap::Command, out: &mut Vec<(String, Vec<u8>)>) -> std::io::Result<()> {
        for sub in command.get_subcommands().filter(|s| !s.is_hide_set()).cloned() {
            walk(sub, out)?;
        }
        let explain = command.get_name() == "explain";
        let man = clap_mangen::Man::new(command);
        let mut roff = Vec::new();
        if explain {
            explain_page(&man, &mut roff)?
        } else {
            man.render(&mut roff)?
        }
        out.push((man.get_filename(), roff));
        Ok(())
    }
    // Built once from the top, so that each subcommand's page is named
    // for its whole path (`rhino-robot-show`), as clap displays it.
    let mut command = command.disable_help_subcommand(true);
    command.build();
    let mut out = Vec::new();
    walk(command, &mut out)?;
    Ok(out)
}

/// `rhino-explain.1`: its help's list of codes as a section of its own,
/// a code to a paragraph (roff would fill the lines of the help's list
/// into one).
fn explain_page(man: &clap_mangen::Man, out: &mut Vec<u8>) -> std::io::Result<()> {
    use std::io::Write;
    man.render_title(out)?;
    man.render_name_section(out)?;
    man.render_synopsis_section(out)?;
    man.render_description_section(out)?;
    man.render_options_section(out)?;
    writeln!(out, ".SH CODES")?;
    for code in rhino::diag::codes::ALL {
        let meaning = code.meaning.replace('\\', "\\e").replace('-', "\\-");
        writeln!(out, ".TP\n\\fB{}\\fR\n{meaning}", code.code)?;
    }
    man.render_version_section(out)
}

pub fn run(rhino: clap::Command, output: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    let dir = output.unwrap_or_else(|| PathBuf::from("."));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("error: cannot make the folder `{}`: {e}", dir.display());
        return Err(super::io_failure());
    }
    let mut all = Vec::new();
    for command in [rhino, rhino_play::command()] {
        all.extend(pages(command).map_err(|e| {
            eprintln!("error: cannot render a man page: {e}");
            super::io_failure()
        })?);
    }
    for (name, roff) in &all {
        let path = Path::new(&dir).join(name);
        if let Err(e) = super::files::write(&path, roff) {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            return Err(super::io_failure());
        }
    }
    super::out(&format!("wrote {} in {}\n", rhino_drive::counted(all.len() as u64, "man page"), dir.display()));
    Ok(ExitCode::SUCCESS)
}
