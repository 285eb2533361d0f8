//! Reusing plans is exact: the same motion and diagnostics as planning
//! every op anew.

use crate::source::SourceMap;
use crate::syntax::{parse, token};
use crate::{kin, lower, resolve, robot, world};

/// Plans `program` in `world` with and without reusing earlier plans.
fn both(program: &str, world_text: &str) -> [(crate::motion::Motion, usize); 2] {
    let mut map = SourceMap::new();
    let (pf, _) = map.add("p.rpl", program.as_bytes().to_vec());
    let (wf, _) = map.add("p.world.toml", world_text.as_bytes().to_vec());
    let tokens = token::lex(pf, &map.get(pf).text);
    let (ast, _) = parse::parse(pf, &tokens);
    let (ir, _) = lower::lower(&ast, 100_000);
    let world = world::load(&map, wf).0.unwrap();
    let (targets, _) = resolve::resolve(ir.as_ref().unwrap(), &world);
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = kin::Arm::new(&profile);
    [true, false].map(|reuse| {
        let (m, d) =
            crate::motion::plan_with(ir.as_ref().unwrap(), targets.as_ref().unwrap(), &[], &profile, &arm, reuse);
        (m, d.0.len())
    })
}

#[test]
fn reusing_plans_changes_nothing_planned_or_reported() {
    let world = "[frames.a]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n\
                 [frames.b]\nposition = [200, 150, 60]\nrpy = [180, 0, 0]\n\
                 [frames.far]\nposition = [700, 0, 50]\nrpy = [180, 0, 0]\n\
                 [frames.c]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n";
    for program in [
        "MOVE a\nMOVE b\nMOVE a\nMOVE b\nMOVES a\nMOVES b\nMOVES a\nMOVE far\nMOVE a\nMOVE far\nEND\n",
        "MOVE a\nMOVE b\nMOVE c\nMOVE b\nMOVES c\nMOVES b\nMOVES a\nEND\n",
        "REPEAT 4\nMOVE a\nCLOSE 20\nMOVE b\nOPEN\nAGAIN\nEND\n",
        "REPEAT 3\nMOVE a\nMOVE far\nMOVE b\nRESET\nAGAIN\nEND\n",
        "L: MOVE a\nMOVE b\nJUMP L\n",
        "REPEAT 3\nMOVE a\nMOVES b\nMOVES a\nMOVES far\nAGAIN\nEND\n",
        "L: MOVES a\nMOVES b\nRESET\nJUMP L\n",
    ] {
        let [(cached, n1), (fresh, n2)] = both(program, world);
        assert_eq!(n1, n2, "{program}");
        assert_eq!(cached.failures, fresh.failures, "{program}");
        assert_eq!(cached.cycle_from, fresh.cycle_from, "{program}");
        let key = |m: &crate::motion::Motion| {
            m.segments.iter().map(|s| (s.op, s.kind, s.samples().to_vec(), s.end_links)).collect::<Vec<_>>()
        };
        assert_eq!(key(&cached), key(&fresh), "{program}");
    }
}

/// Statements of their own that go to one place from one state share one
/// plan, as a loop's passes do: also a frame given apart that is the same
/// place to the bit.
#[test]
fn moves_to_one_place_from_one_state_share_one_plan() {
    let world = "[frames.a]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n\
                 [frames.b]\nposition = [200, 150, 60]\nrpy = [180, 0, 0]\n\
                 [frames.c]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n";
    let [(cached, _), (fresh, _)] = both("MOVE a\nMOVES b\nMOVE c\nMOVES b\nMOVE a\nEND\n", world);
    assert_eq!(cached.segments.len(), 5);
    assert!(cached.segments[3].shares_samples(&cached.segments[1]), "MOVES b from a, twice");
    assert!(cached.segments[4].shares_samples(&cached.segments[2]), "MOVE a and MOVE c from b");
    assert!(!fresh.segments[3].shares_samples(&fresh.segments[1]));
}

#[test]
fn a_loops_passes_share_the_samples_of_one_plan() {
    let world = "[frames.a]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n\
                 [frames.b]\nposition = [200, 150, 60]\nrpy = [180, 0, 0]\n";
    let [(cached, _), (fresh, _)] = both("REPEAT 5\nMOVE a\nCLOSE 20\nMOVE b\nOPEN\nAGAIN\nEND\n", world);
    let (one, n) = (4, cached.segments.len());
    assert_eq!(n, 5 * one);
    // The first pass starts from the reference position, the second from
    // the first's end; from the second on, every pass is the second's.
    for (k, seg) in cached.segments.iter().enumerate().skip(2 * one) {
        assert!(seg.shares_samples(&cached.segments[one + k % one]), "segment {k}");
    }
    assert!(!fresh.segments[2 * one].shares_samples(&fresh.segments[one]));
}
