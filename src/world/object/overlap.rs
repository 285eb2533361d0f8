//! Objects that overlap one another more than [`OVERLAP_MM`]: an error
//! of the world file, since no part can be where another is.

use super::{OVERLAP_MM, Object, diagnostics, solid};
use crate::diag::Diagnostics;
use crate::geom::{self, Pose, Solid};

/// The object as the world file gives it, in its own frame: what is drawn.
pub(crate) fn outline(o: &Object) -> Solid {
    solid(o.shape)
}

/// Two objects overlapping, or one sunk in the table, where they start.
pub(super) fn overlaps(objects: &[Object], diags: &mut Diagnostics) {
    let placed: Vec<Vec<Solid>> =
        objects.iter().map(|o| o.solids_at(&Pose::from_isometry(&o.pose)).collect()).collect();
    for (i, a) in objects.iter().enumerate() {
        let low = placed[i].iter().map(Solid::height).fold(f64::INFINITY, f64::min);
        if low < -OVERLAP_MM {
            diags.push(diagnostics::into_table(&a.name, -low, a.span));
        }
        for (j, b) in objects.iter().enumerate().skip(i + 1) {
            let depth = placed[i]
                .iter()
                .flat_map(|s| placed[j].iter().map(move |t| (s, t)))
                .map(|(s, t)| overlap(s, t))
                .fold(f64::INFINITY, f64::min);
            if depth < -OVERLAP_MM {
                diags.push(diagnostics::overlap((&a.name, a.span), (&b.name, b.span), -depth, OVERLAP_MM));
            }
        }
    }
}

/// The signed distance of two solids where they start (a lower bound of
/// it for solids apart): the exact depth of an overlap, for the message.
pub(super) fn overlap(a: &Solid, b: &Solid) -> f64 {
    let reach = geom::norm(geom::sub(a.centre(), b.centre())) - a.shape.bounding_radius() - b.shape.bounding_radius();
    if reach > 0.0 {
        return reach;
    }
    let d = geom::distance_under(a, b, 0.0);
    if d < 0.0 { geom::deepest(a, b).min(0.0) } else { d }
}
