//! Poses: the halfway pose between two frames, that `MID` moves to and a
//! world file's `mid` defines.

use nalgebra::Isometry3;

/// Position midpoint, rotation slerp at one half; `None` when the rotations
/// are opposite and the halfway rotation is not unique.
pub fn midpoint(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Option<Isometry3<f64>> {
    let p = a.translation.vector.lerp(&b.translation.vector, 0.5);
    // Opposite rotations (180° apart) have no unique halfway rotation.
    if a.rotation.angle_to(&b.rotation) > std::f64::consts::PI - 1e-6 {
        return None;
    }
    let r = a.rotation.try_slerp(&b.rotation, 0.5, 1e-9)?;
    Some(Isometry3::from_parts(p.into(), r))
}
