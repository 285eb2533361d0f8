//! Numbers in dumps: fixed precision, and never `-0.000`, so that the
//! same motion prints the same text on every platform.

pub(crate) fn fixed(x: f64, prec: usize) -> String {
    let r = format!("{x:.prec$}");
    if r.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        r.trim_start_matches('-').to_string()
    } else {
        r
    }
}
