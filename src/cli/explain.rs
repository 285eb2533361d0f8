//! `rhino explain [CODE]`: a diagnostic code's documentation, as
//! `rustc --explain` prints an error's; without a code, every code with
//! its meaning.

use std::process::ExitCode;

use rhino::diag::codes;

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
