//! `rhino plot`: a static picture of a program's (or a drive file's)
//! trace, as SVG or PNG by the output's extension. Written even when the
//! program has errors (they are drawn in red: exit 1), never when an input
//! cannot be read or the output's format is unknown (exit 2).

use std::path::Path;
use std::process::ExitCode;

use rhino::plot::{self, Format, Kind, Options};

use crate::Inputs;

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ViewArg {
    /// From above: x to the right, y up.
    Top,
    /// From the arm's right: x to the right, z up.
    Side,
    /// From in front of the arm, facing it: y to the right, z up.
    Front,
}

impl From<ViewArg> for plot::View {
    fn from(v: ViewArg) -> Self {
        match v {
            ViewArg::Top => plot::View::Top,
            ViewArg::Side => plot::View::Side,
            ViewArg::Front => plot::View::Front,
        }
    }
}

pub struct PlotArgs {
    pub output: std::path::PathBuf,
    pub counts: bool,
    pub view: Option<ViewArg>,
    pub width: u32,
    pub height: u32,
}

pub fn run(inputs: &Inputs, args: &PlotArgs) -> Result<ExitCode, ExitCode> {
    let format = format_of(&args.output)?;
    let kind = match (args.view, args.counts) {
        (Some(v), _) => Kind::View(v.into()),
        (None, true) => Kind::Counts,
        (None, false) => Kind::Links,
    };
    let (trace, code) = super::trace::load(inputs)?;
    let opts = Options { kind, width: args.width, height: args.height };
    let bytes = format.render(&trace, &opts).map_err(|e| {
        eprintln!("error: {e}");
        super::io_failure()
    })?;
    super::files::write(&args.output, &bytes).map_err(|e| {
        eprintln!("error: cannot write `{}`: {e}", args.output.display());
        super::io_failure()
    })?;
    Ok(ExitCode::from(code))
}

fn format_of(output: &Path) -> Result<Format, ExitCode> {
    Format::from_path(output).ok_or_else(|| {
        eprintln!(
            "error: `{}`: the plot's format follows the output's extension, which must be .svg or .png",
            output.display()
        );
        super::io_failure()
    })
}
