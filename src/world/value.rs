//! Reading typed values out of spanned TOML, each failure a diagnostic
//! into the world file.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::diag::{Diagnostic, codes};
use crate::span::{FileId, Span};

pub fn span(file: FileId, range: std::ops::Range<usize>) -> Span {
    Span::new(file, range)
}

pub fn kind(v: &DeValue<'_>) -> &'static str {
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
    Diagnostic::error(codes::BAD_VALUE, format!("`{key}` must be {wanted}, found {}", kind(v.get_ref())))
        .with_label(span(file, v.span()), format!("expected {wanted}"))
}

/// A number as written: its value, which may be infinite or NaN (TOML has
/// `inf` and `nan`, and `1e400` overflows), its literal and where it is.
#[derive(Clone, Debug)]
pub struct Num {
    pub value: f64,
    pub text: String,
    pub span: Span,
}

/// Any number; only a value of another type is refused here. Whether it
/// is finite and in range is for the caller, which knows what it means.
pub fn number(file: FileId, v: &Spanned<DeValue<'_>>, key: &str) -> Result<Num, Diagnostic> {
    let (parsed, text) = match v.get_ref() {
        DeValue::Integer(i) => {
            let digits = i.as_str().replace('_', "");
            let (neg, digits) = match digits.strip_prefix('-') {
                Some(d) => (true, d.to_string()),
                None => (false, digits.trim_start_matches('+').to_string()),
            };
            let digits = digits.trim_start_matches("0x").trim_start_matches("0o").trim_start_matches("0b");
            let n = i64::from_str_radix(digits, i.radix()).ok().map(|n| n as f64);
            // Decimal digits past i64 are still a number, a large one.
            let n = n.or_else(|| if i.radix() == 10 { digits.parse::<f64>().ok() } else { None });
            (n.map(|n| if neg { -n } else { n }), i.as_str())
        }
        DeValue::Float(f) => (f.as_str().replace('_', "").parse::<f64>().ok(), f.as_str()),
        _ => (None, ""),
    };
    let value = parsed.ok_or_else(|| bad(file, v, key, "a finite number"))?;
    Ok(Num { value, text: text.to_string(), span: span(file, v.span()) })
}

pub fn vec3(file: FileId, v: &Spanned<DeValue<'_>>, key: &str, what: &str) -> Result<[Num; 3], Diagnostic> {
    let wanted = format!("3 numbers {what}");
    let DeValue::Array(items) = v.get_ref() else {
        return Err(bad(file, v, key, &wanted));
    };
    if items.len() != 3 {
        return Err(Diagnostic::error(
            codes::BAD_VALUE,
            format!("`{key}` must be {wanted}, found {} numbers", items.len()),
        )
        .with_label(span(file, v.span()), format!("expected {wanted}")));
    }
    let [x, y, z] = [0, 1, 2].map(|i| number(file, &items[i], key));
    Ok([x?, y?, z?])
}

pub fn string<'a>(file: FileId, v: &'a Spanned<DeValue<'_>>, key: &str) -> Result<&'a str, Diagnostic> {
    match v.get_ref() {
        DeValue::String(s) => Ok(s),
        _ => Err(bad(file, v, key, "a string")),
    }
}

pub fn boolean(file: FileId, v: &Spanned<DeValue<'_>>, key: &str) -> Result<bool, Diagnostic> {
    match v.get_ref() {
        DeValue::Boolean(b) => Ok(*b),
        _ => Err(bad(file, v, key, "`true` or `false`")),
    }
}

pub fn table<'a, 'i>(file: FileId, v: &'a Spanned<DeValue<'i>>, key: &str) -> Result<&'a DeTable<'i>, Diagnostic> {
    match v.get_ref() {
        DeValue::Table(t) => Ok(t),
        _ => Err(bad(file, v, key, "a table")),
    }
}
