//! World file semantics that a dump cannot show at a glance.

use nalgebra::{Isometry3, Point3, Vector3};
use rhino::geom::midpoint;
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

fn codes_of(text: &str) -> Vec<&'static str> {
    let mut map = SourceMap::new();
    let (file, _) = map.add("w.toml", text.as_bytes().to_vec());
    let (w, diags) = load(&map, file);
    assert_eq!(w.is_none(), diags.has_errors());
    diags.0.iter().map(|d| d.code.code).collect()
}

#[test]
fn every_non_finite_or_far_number_is_refused_where_it_is_written() {
    for x in ["inf", "+inf", "-inf", "nan", "+nan", "-nan", "1e400", "100000.001", "-1e200", "99999999999999999999"] {
        let codes = codes_of(&format!("[frames.t]\nposition = [0, {x}, 0]\nrpy = [0, 0, 0]\n"));
        assert_eq!(codes, ["E0313"], "position {x}");
        let codes = codes_of(&format!("[frames.t]\ntranslate = [{x}, {x}, 1]\n"));
        assert_eq!(codes, ["E0313", "E0313"], "translate {x}");
    }
    for x in ["inf", "-nan", "1e400"] {
        assert_eq!(codes_of(&format!("[frames.t]\nposition = [0, 0, 0]\nrpy = [0, {x}, 0]\n")), ["E0313"], "rpy {x}");
        let noa = format!("[frames.t]\nn = [1, 0, 0]\no = [0, 1, {x}]\na = [0, 0, 1]\np = [0, 0, 0]\n");
        assert_eq!(codes_of(&noa), ["E0313"], "o {x}");
    }
    // Up to the bound, and huge angles (they are still angles), are fine.
    assert!(codes_of("[frames.t]\nposition = [100000, -100000, 1e-300]\nrpy = [1e300, 0, 0]\n").is_empty());
}

#[test]
fn a_define_beyond_the_bound_is_refused_and_those_built_on_it_are_not_reported_again() {
    let text = "[frames.a]\ntranslate = [70000, 0, 0]\n[frames.b]\ndefine = \"a a\"\n[frames.c]\ndefine = \"b b\"\n";
    assert_eq!(codes_of(text), ["E0313"]);
}

/// A long chain of defines, in either order, resolves once each: linear
/// in its length (100,000 frames; a pass-until-nothing-changes resolver
/// would take hours on the reversed chain).
#[test]
fn a_long_define_chain_resolves_in_either_order() {
    let n = 100_000;
    let head = "[frames.f0]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n".to_string();
    let links: Vec<String> = (1..n).map(|i| format!("[frames.f{i}]\ndefine = \"f{}\"\n", i - 1)).collect();
    let forward = format!("{head}{}", links.concat());
    let backward = format!("{}{head}", links.iter().rev().cloned().collect::<String>());
    for world in [forward, backward] {
        let mut map = rhino::source::SourceMap::new();
        let (file, _) = map.add("chain.world.toml", world.into_bytes());
        let (w, d) = rhino::world::load(&map, file);
        assert!(!d.has_errors(), "{:?}", d.0.first());
        let w = w.unwrap();
        let last = w.get(&format!("f{}", n - 1)).unwrap();
        assert!((last.transform.translation.vector.x - 300.0).abs() < 1e-9);
    }
}

/// `define = "a mid b"` is a MOVE's `a MID b`: halfway between two frames,
/// in any file order; opposite rotations have no halfway one (E0402).
#[test]
fn a_define_with_mid_is_the_midpoint_of_its_two_frames() {
    let w = world(
        "[frames.half]\ndefine = \"a MID b\"\n[frames.a]\nposition = [300, -80, 40]\nrpy = [180, 0, 0]\n\
         [frames.b]\nposition = [220, 100, 30]\nrpy = [180, 0, 90]\n",
    );
    let (a, b) = (w.get("a").unwrap().transform, w.get("b").unwrap().transform);
    assert!(close(&w.get("half").unwrap().transform, &midpoint(&a, &b).unwrap()));
    let mut map = SourceMap::new();
    let text = "[frames.h]\ndefine = \"a mid b\"\n[frames.a]\nidentity = true\n[frames.b]\nposition = [0, 0, 0]\nrpy = [180, 0, 0]\n";
    let (file, _) = map.add("w.toml", text.as_bytes().to_vec());
    let (w, diags) = load(&map, file);
    assert!(w.is_none());
    assert_eq!(diags.0.iter().map(|d| d.code.code).collect::<Vec<_>>(), ["E0402"]);
}

/// A frame defined from itself is a cycle of one (E0309), underlined at
/// the name that refers back, with a help; never "not a frame", and never
/// "did you mean" the frame itself for another name it gives.
#[test]
fn a_frame_defined_from_itself_is_a_cycle_of_one() {
    let cases = [
        ("[frames.a]\ndefine = \"a\"\n", vec!["E0309"]),
        ("[frames.a]\ndefine = \"A b\"\n[frames.b]\ntranslate = [1, 0, 0]\n", vec!["E0309"]),
        ("[frames.a]\ndefine = \"a b\"\n", vec!["E0309", "E0308"]),
        ("[frames.a]\ndefine = \"a mid a\"\n", vec!["E0309"]),
    ];
    for (text, codes) in cases {
        let mut map = SourceMap::new();
        let (file, _) = map.add("w.toml", text.as_bytes().to_vec());
        let (w, diags) = load(&map, file);
        assert!(w.is_none(), "{text}");
        let got: Vec<&str> = diags.0.iter().map(|d| d.code.code).collect();
        assert_eq!(got, codes, "{text}");
        let cycle = &diags.0[0];
        assert_eq!(cycle.message, "frame `a` is defined from itself, a cycle of one: a -> a", "{text}");
        let label = &cycle.labels[0];
        assert_eq!(&text[label.span.start as usize..label.span.end as usize].to_lowercase(), "a", "{text}");
        assert!(cycle.help.as_deref().is_some_and(|h| h.contains("other frames")), "{text}");
        for d in &diags.0[1..] {
            assert!(!d.help.as_deref().unwrap_or("").contains("`a`"), "{text}: {:?}", d.help);
        }
    }
}
