//! Finite numbers and the workspace bound: what the world file refuses so
//! that no NaN, infinity or absurd distance reaches the kinematics, and no
//! diagnostic ever prints one.

use nalgebra::Isometry3;

use super::ORTHONORMAL_TOL;
use super::diagnostics;
use super::value::Num;
use crate::diag::Diagnostic;
use crate::span::Span;

/// How far from the base frame a position may be, along each axis (mm).
/// A thousand times the reach of any arm this program drives, and small
/// enough that squares, sums and compositions of such numbers are exact to
/// far below a millimetre and cannot overflow.
pub const WORKSPACE_MM: f64 = 100_000.0;

/// Whether every coordinate of `t`'s position is within the bound (false
/// for NaN).
pub(crate) fn within(t: &Isometry3<f64>) -> bool {
    t.translation.vector.iter().all(|x| x.abs() <= WORKSPACE_MM)
}

const XYZ: [&str; 3] = ["x", "y", "z"];
const RPY: [&str; 3] = ["roll", "pitch", "yaw"];

/// A literal for a message: as written, unless someone wrote a very long one.
fn literal(n: &Num) -> String {
    if n.text.len() <= 24 { n.text.clone() } else { format!("{:e}", n.value) }
}

fn not_finite(frame: &str, key: &str, part: &str, n: &Num, help: String) -> Diagnostic {
    let lit = n.text.to_ascii_lowercase();
    let overflow = !(lit.contains("nan") || lit.contains("inf"));
    diagnostics::not_finite(frame, key, part, &literal(n), overflow, n.span, help)
}

/// A `position`, `translate` or `p`: every component finite and within
/// the bound; every component that is not, a diagnostic.
pub(crate) fn position(frame: &str, key: &str, nums: &[Num; 3]) -> Result<[f64; 3], Vec<Diagnostic>> {
    let noun = if key == "translate" { "translation" } else { "position" };
    let help = || format!("give the {noun} in millimetres, within {}", diagnostics::bound_text());
    let mut errors = Vec::new();
    for (n, part) in nums.iter().zip(XYZ) {
        if n.value.abs() <= WORKSPACE_MM {
            continue;
        }
        // 1e400 overflows to inf: still a distance, just a far one.
        let lit = n.text.to_ascii_lowercase();
        let written_as_number = !lit.contains("nan") && !lit.contains("inf");
        errors.push(if written_as_number {
            diagnostics::position_beyond(frame, key, part, &literal(n), n.span)
        } else {
            not_finite(frame, key, part, n, help())
        });
    }
    if errors.is_empty() { Ok(nums.clone().map(|n| n.value)) } else { Err(errors) }
}

/// The `rpy` angles (degrees): each finite.
pub(crate) fn angles(frame: &str, nums: &[Num; 3]) -> Result<[f64; 3], Vec<Diagnostic>> {
    let errors: Vec<Diagnostic> = nums
        .iter()
        .zip(RPY)
        .filter(|(n, _)| !n.value.is_finite())
        .map(|(n, part)| not_finite(frame, "rpy", part, n, "give the angle in degrees, such as 90 or -45.5".into()))
        .collect();
    if errors.is_empty() { Ok(nums.clone().map(|n| n.value)) } else { Err(errors) }
}

/// One of `n`, `o`, `a`: each component finite and no larger than a unit
/// vector's can be (the orthonormality check says the rest).
pub(crate) fn direction(frame: &str, key: &str, nums: &[Num; 3]) -> Result<[f64; 3], Vec<Diagnostic>> {
    let mut errors = Vec::new();
    for (n, part) in nums.iter().zip(XYZ) {
        if !n.value.is_finite() {
            errors.push(not_finite(frame, key, part, n, format!("give `{key}` as a unit vector, such as [0, 0, -1]")));
        } else if n.value.abs() > 1.0 + ORTHONORMAL_TOL {
            errors.push(diagnostics::not_unit(frame, key, part, &literal(n), n.span));
        }
    }
    if errors.is_empty() { Ok(nums.clone().map(|n| n.value)) } else { Err(errors) }
}

/// A frame composed of others (`define`) whose position is out of bounds.
pub(crate) fn define_beyond(frame: &str, names: &[(String, Span)], whole: Span, t: &Isometry3<f64>) -> Diagnostic {
    let text: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
    diagnostics::define_beyond(frame, &text, whole, t)
}
