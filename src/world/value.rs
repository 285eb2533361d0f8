//! Reading typed values out of spanned TOML, each failure a diagnostic
//! into the world file.

use serde::Deserialize;
use toml::Spanned;
use toml::de::{DeTable, DeValue, ValueDeserializer};

use super::diagnostics;
use crate::diag::Diagnostic;
use crate::span::{FileId, Span};

pub(super) fn span(file: FileId, range: std::ops::Range<usize>) -> Span {
    Span::new(file, range)
}

pub(super) fn kind(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

fn bad(file: FileId, v: &Spanned<DeValue<'_>>, key: &str, wanted: &str) -> Diagnostic {
    diagnostics::bad_value(key, wanted, kind(v.get_ref()), span(file, v.span()))
}

/// A number as written: its value, which may be infinite or NaN (TOML has
/// `inf` and `nan`, and `1e400` overflows), its literal and where it is.
#[derive(Clone, Debug)]
pub(crate) struct Num {
    pub value: f64,
    pub text: String,
    pub span: Span,
}

/// Any number; only a value of another type is refused here. Whether it
/// is finite and in range is for the caller, which knows what it means.
/// TOML refuses a number too large for its type (an integer past 64 bits,
/// `1e400`); as a distance such a number is still one, an infinite one.
pub(super) fn number(file: FileId, v: &Spanned<DeValue<'_>>, key: &str) -> Result<Num, Diagnostic> {
    let text = match v.get_ref() {
        DeValue::Integer(i) => i.as_str(),
        DeValue::Float(f) => f.as_str(),
        _ => return Err(bad(file, v, key, "a finite number")),
    };
    let overflowed = if text.starts_with('-') { f64::NEG_INFINITY } else { f64::INFINITY };
    let value = f64::deserialize(ValueDeserializer::from(v.clone())).unwrap_or(overflowed);
    Ok(Num { value, text: text.to_string(), span: span(file, v.span()) })
}

pub(super) fn vec3(file: FileId, v: &Spanned<DeValue<'_>>, key: &str, what: &str) -> Result<[Num; 3], Diagnostic> {
    let wanted = format!("3 numbers {what}");
    let DeValue::Array(items) = v.get_ref() else {
        return Err(bad(file, v, key, &wanted));
    };
    if items.len() != 3 {
        return Err(diagnostics::bad_count(key, &wanted, items.len(), span(file, v.span())));
    }
    let [x, y, z] = [0, 1, 2].map(|i| number(file, &items[i], key));
    Ok([x?, y?, z?])
}

pub(super) fn string<'a>(file: FileId, v: &'a Spanned<DeValue<'_>>, key: &str) -> Result<&'a str, Diagnostic> {
    match v.get_ref() {
        DeValue::String(s) => Ok(s),
        _ => Err(bad(file, v, key, "a string")),
    }
}

pub(super) fn boolean(file: FileId, v: &Spanned<DeValue<'_>>, key: &str) -> Result<bool, Diagnostic> {
    match v.get_ref() {
        DeValue::Boolean(b) => Ok(*b),
        _ => Err(bad(file, v, key, "`true` or `false`")),
    }
}

pub(super) fn table<'a, 'i>(
    file: FileId,
    v: &'a Spanned<DeValue<'i>>,
    key: &str,
) -> Result<&'a DeTable<'i>, Diagnostic> {
    match v.get_ref() {
        DeValue::Table(t) => Ok(t),
        _ => Err(bad(file, v, key, "a table")),
    }
}
