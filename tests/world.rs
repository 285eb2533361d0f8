//! World file semantics that a dump cannot show at a glance.

use nalgebra::{Isometry3, Point3, Vector3};
use rhino::resolve::midpoint;
use rhino::source::SourceMap;
use rhino::world::{World, load};

fn world(text: &str) -> World {
    let mut map = SourceMap::new();
    let (file, bad) = map.add("w.toml", text.as_bytes().to_vec());
    assert!(bad.is_none());
    let (w, diags) = load(&map, file);
    assert!(!diags.has_errors(), "{:?}", diags.0);
    w.unwrap()
}

fn close(a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
    (a.to_homogeneous() - b.to_homogeneous()).abs().max() < 1e-9
}

#[test]
fn rpy_is_roll_about_x_then_pitch_about_y_then_yaw_about_z_fixed_axes() {
    let w = world("[frames.t]\nposition = [0, 0, 0]\nrpy = [90, 0, 90]\n");
    let t = w.get("t").unwrap().transform;
    // Rz(90)·Rx(90): x goes to y; y goes to z; z goes to x.
    assert!((t * Vector3::x() - Vector3::y()).norm() < 1e-12);
    assert!((t * Vector3::y() - Vector3::z()).norm() < 1e-12);
    assert!((t * Vector3::z() - Vector3::x()).norm() < 1e-12);
}

#[test]
fn noap_and_rpy_forms_agree() {
    let w = world(
        "[frames.a]\nposition = [300, 100, 40]\nrpy = [180, 0, 0]\n\n\
         [frames.b]\nn = [1, 0, 0]\no = [0, -1, 0]\na = [0, 0, -1]\np = [300, 100, 40]\n",
    );
    assert!(close(&w.get("a").unwrap().transform, &w.get("b").unwrap().transform));
}

#[test]
fn define_composes_left_to_right_in_any_file_order_and_ignores_case() {
    let w = world(
        "[frames.c]\ndefine = \"A b\"\n\n[frames.a]\nposition = [100, 0, 0]\nrpy = [0, 0, 90]\n\n\
         [frames.b]\ntranslate = [10, 0, 0]\n",
    );
    let c = w.get("C").unwrap().transform;
    // b's x is a's y after a's yaw of 90°.
    assert!((c * Point3::origin() - Point3::new(100.0, 10.0, 0.0)).norm() < 1e-12);
}

#[test]
fn mid_is_the_position_midpoint_and_the_half_rotation() {
    let a = Isometry3::new(Vector3::new(0.0, 0.0, 0.0), Vector3::zeros());
    let b = Isometry3::new(Vector3::new(100.0, 50.0, 0.0), Vector3::z() * std::f64::consts::FRAC_PI_2);
    let m = midpoint(&a, &b).unwrap();
    assert!((m.translation.vector - Vector3::new(50.0, 25.0, 0.0)).norm() < 1e-12);
    assert!((m.rotation.angle() - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    let flipped = Isometry3::new(Vector3::zeros(), Vector3::x() * std::f64::consts::PI);
    assert!(midpoint(&a, &flipped).is_none());
}
