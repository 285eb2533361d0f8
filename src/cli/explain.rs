//! `rhino explain [CODE]`: a diagnostic code's documentation, as
//! `rustc --explain` prints an error's; without a code, every code with
//! its meaning.

use std::process::ExitCode;

use clap::builder::{PossibleValue, TypedValueParser};
use rhino::diag::codes;

/// The code argument: any text (an unknown code is refused here, with the
/// nearest codes, not by clap), and the codes as the values the shells'
/// completions offer, each with its meaning.
#[derive(Clone)]
pub struct CodeName;

impl TypedValueParser for CodeName {
    type Value = String;

    fn parse_ref(
        &self,
        _cmd: &clap::Command,
        _arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<String, clap::Error> {
        Ok(value.to_string_lossy().into_owned())
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(codes::ALL.iter().map(|c| PossibleValue::new(c.code).help(c.meaning))))
    }
}

pub fn run(code: Option<&str>) -> Result<ExitCode, ExitCode> {
    let Some(name) = code else {
        super::out(&codes::listing());
        return Ok(ExitCode::SUCCESS);
    };
    if let Some(code) = codes::find(name) {
        super::out(&format!("{}\n", code.explanation()));
        return Ok(ExitCode::SUCCESS);
    }
    let nearest = codes::nearest(name);
    let hint = match nearest.as_slice() {
        [] => String::new(),
        [one] => format!("; did you mean {one}?"),
        [first @ .., last] => format!("; did you mean {} or {last}?", first.join(", ")),
    };
    eprintln!("error: `{name}` is not a code of rhino's diagnostics{hint}");
    eprintln!("note: `rhino explain` lists them");
    Err(super::io_failure())
}
