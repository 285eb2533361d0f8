//! Drive files: the format's laws, and that nothing damaged is trusted.

use proptest::prelude::*;
use rhino_drive::{self as drive, DriveFile, Limit, ReadError, Segment, SegmentKind};

mod common;

fn pins() -> DriveFile {
    common::compile_example("pins")
}

#[test]
fn a_compiled_file_reads_back_equal() {
    let file = pins();
    assert_eq!(drive::read(&drive::encode(&file)).unwrap(), file);
}

/// The bytes as DRIVE_FORMAT.md defines them: postcard of the header, of
/// each segment and of the ahead bits after the magic and version, then
/// the CRC-32 of all.
fn reference_bytes(file: &DriveFile) -> Vec<u8> {
    version_bytes(file, drive::VERSION)
}

/// [`reference_bytes`] as version 2 wrote them, with no ahead bits.
fn version_bytes(file: &DriveFile, version: u16) -> Vec<u8> {
    let mut out = drive::MAGIC.to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    if version == drive::VERSION {
        out = postcard::to_extend(&file.header, out).unwrap();
    } else {
        // Before version 4 the profile's controller ended at its one speed:
        // the header without the six motors' speeds (six f64, the
        // profile's last 48 bytes).
        let profile = postcard::to_allocvec(&file.header.profile).unwrap();
        let header = postcard::to_allocvec(&file.header).unwrap();
        out.extend_from_slice(&profile[..profile.len() - 48]);
        out.extend_from_slice(&header[profile.len()..]);
    }
    for s in &file.segments {
        out = postcard::to_extend(s, out).unwrap();
    }
    if version != drive::VERSION_2 {
        out = postcard::to_extend(file.ahead.bytes(), out).unwrap();
    }
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

#[test]
fn the_encoder_writes_the_formats_bytes_a_segment_at_a_time() {
    // Pins many times over: larger than the encoder's buffer.
    let mut file = pins();
    let one = file.segments.clone();
    for _ in 0..400 {
        file.segments.extend(one.iter().cloned());
    }
    file.header.segment_count = file.segments.len() as u32;
    file.header.sample_count = file.segments.iter().map(|s| s.steps.len() as u64).sum();
    file.ahead = drive::Ahead::none(file.header.sample_count);
    for i in (0..file.header.sample_count).step_by(3) {
        file.ahead.set(i);
    }
    let expected = reference_bytes(&file);
    assert!(expected.len() > 1 << 20, "{}", expected.len());
    assert_eq!(drive::encode(&file), expected);
    // Segments encoded once and written again give the same bytes.
    let encoded: Vec<drive::EncodedSegment> = one.iter().map(|s| drive::EncodedSegment::new(&s.view())).collect();
    let mut e = drive::Encoder::new(Vec::new(), &file.header).unwrap();
    for (i, s) in file.segments.iter().enumerate() {
        if i % 3 == 0 { e.segment(&s.view()).unwrap() } else { e.encoded(&encoded[i % one.len()]).unwrap() }
    }
    assert_eq!(e.finish(&file.ahead).unwrap(), expected);
}

#[test]
fn compiling_twice_gives_the_same_bytes() {
    assert_eq!(drive::encode(&pins()), drive::encode(&pins()));
}

#[test]
fn every_single_byte_flip_is_refused() {
    let bytes = drive::encode(&pins());
    for i in 0..bytes.len() {
        for mask in [0x01u8, 0x80, 0xFF, 0x5A] {
            let mut bad = bytes.clone();
            bad[i] ^= mask;
            assert!(drive::read(&bad).is_err(), "flipping byte {i} with {mask:#04x} was accepted");
        }
    }
}

#[test]
fn every_truncation_is_refused() {
    let bytes = drive::encode(&pins());
    for len in 0..bytes.len() {
        assert!(drive::read(&bytes[..len]).is_err(), "truncation to {len} bytes was accepted");
    }
}

#[test]
fn the_checks_name_what_is_wrong() {
    let bytes = drive::encode(&pins());
    let mut other = bytes.clone();
    other[0] = b'X';
    assert!(matches!(drive::read(&other), Err(ReadError::Magic { .. })));
    let mut v5 = bytes.clone();
    v5[8] = 5;
    let e = drive::read(&v5).unwrap_err();
    assert!(matches!(e, ReadError::Version { found: 5 }), "{e}");
    assert!(e.to_string().contains("reads versions 2 to 4"));
    let mut damaged = bytes.clone();
    damaged[100] ^= 1;
    assert!(matches!(drive::read(&damaged), Err(ReadError::Checksum { .. })));
}

/// A file whose checksum is right but whose motion is not: made by hand,
/// as a buggy or hostile writer would.
#[test]
fn a_valid_checksum_does_not_make_bad_motion_acceptable() {
    let mut file = pins();
    // Motor F's limits are -964..964: walk it past them in legal steps.
    let f = 5;
    let seg = &mut file.segments[0];
    seg.steps = vec![[0, 0, 0, 0, 0, -50]; 20];
    seg.end_counts[f] = -1000;
    for other in 0..5 {
        seg.end_counts[other] = file.header.start_counts[other];
    }
    file.header.sample_count = file.segments.iter().map(|s| s.steps.len() as u64).sum();
    file.ahead = drive::Ahead::none(file.header.sample_count);
    match drive::read(&drive::encode(&file)) {
        Err(ReadError::Limit { segment: 0, motor: 'F', counts, limit: Limit { min: -964, .. }, .. }) => {
            assert!(counts < -964)
        }
        other => panic!("{other:?}"),
    }

    let mut file = pins();
    file.segments[1].steps[0][4] = 96; // past ±95, whatever the limits
    assert!(matches!(
        drive::read(&drive::encode(&file)),
        Err(ReadError::Step { segment: 1, motor: 'E', step: 96, .. })
    ));

    let mut file = pins();
    file.segments[2].end_counts[0] += 1;
    assert!(matches!(drive::read(&drive::encode(&file)), Err(ReadError::EndCounts { segment: 2, motor: 'A', .. })));

    let mut file = pins();
    file.header.cycle_start = Some(3);
    assert!(matches!(drive::read(&drive::encode(&file)), Err(ReadError::Cycle { .. })));
}

fn segment() -> impl Strategy<Value = Segment> {
    (
        any::<u32>(),
        ".{0,20}",
        prop::sample::select(vec![SegmentKind::Move, SegmentKind::Gripper, SegmentKind::Reset, SegmentKind::Moves]),
        prop::array::uniform5(-1e3..1e3f64),
        prop::array::uniform6(any::<i32>()),
        prop::option::of(prop::array::uniform16(-1e3..1e3f64)),
        prop::collection::vec(prop::array::uniform6(-95i8..=95), 0..20),
    )
        .prop_map(|(line, text, kind, end_links_deg, end_counts, target, steps)| Segment {
            line,
            text,
            kind,
            end_links_deg,
            end_counts,
            target,
            steps,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// decode(encode(x)) = x, at the level of the bytes: any header and
    /// segments survive; the motion checks are the next test's business.
    #[test]
    fn encode_then_decode_is_the_identity(
        segments in prop::collection::vec(segment(), 0..6),
        name in ".{0,30}",
        cycle in prop::option::of(any::<u32>()),
        counts_per_second in 1e-3..1e6f64,
    ) {
        let mut file = pins();
        file.header.program_name = name;
        file.header.cycle_start = cycle;
        file.header.profile.controller.counts_per_second = counts_per_second;
        file.header.profile.controller.motor_counts_per_second[5] = counts_per_second;
        file.header.segment_count = segments.len() as u32;
        file.segments = segments;
        file.ahead = drive::Ahead::none(file.header.sample_count);
        let bytes = drive::encode(&file);
        prop_assert_eq!(&bytes, &reference_bytes(&file));
        prop_assert_eq!(drive::verify::decode_unchecked(&bytes).unwrap(), file);
    }

    #[test]
    fn arbitrary_bytes_are_refused_without_panic(bytes in prop::collection::vec(any::<u8>(), 0..300), magic in any::<bool>()) {
        let mut bytes = bytes;
        if magic && bytes.len() >= 10 {
            bytes[..8].copy_from_slice(b"RHINODRV");
            bytes[8..10].copy_from_slice(&drive::VERSION.to_le_bytes());
        }
        let _ = drive::read(&bytes);
    }
}

/// A file of version 2 is read, and lets no motor ahead; of version 3, with
/// its bits; both with every motor at the profile's one speed.
#[test]
fn files_of_the_versions_before_read_with_one_speed_for_all() {
    let mut file = pins();
    file.header.profile.controller.motor_counts_per_second = [150.0; drive::MOTORS];
    let read = drive::read(&version_bytes(&file, drive::VERSION_2)).unwrap();
    assert_eq!(read.segments, file.segments);
    assert_eq!(read.header, file.header);
    assert_eq!((read.ahead.len(), read.ahead.count()), (file.header.sample_count, 0));
    let read = drive::read(&version_bytes(&file, drive::VERSION_3)).unwrap();
    assert_eq!((read.header, read.ahead), (file.header.clone(), file.ahead.clone()));
    file.header.profile.controller.motor_counts_per_second[5] = 120.0;
    let read = drive::read(&version_bytes(&file, drive::VERSION)).unwrap();
    assert_eq!(read.header.profile.controller.speeds()[5], 120.0, "version 4 carries each motor's");
}

/// The ahead bits come back as written, and none is trusted where the
/// player must not take a motor ahead: out of the file's last sample, or
/// into or out of a gripper's step.
#[test]
fn ahead_bits_read_back_and_are_refused_where_no_motor_may_go_ahead() {
    let mut file = pins();
    let n = file.header.sample_count;
    let g = file.header.profile.gripper.motor.index();
    let steps: Vec<[i8; drive::MOTORS]> = file.segments.iter().flat_map(|s| s.steps.clone()).collect();
    let free: Vec<u64> = (0..n - 1).filter(|&i| steps[i as usize][g] == 0 && steps[i as usize + 1][g] == 0).collect();
    file.ahead = drive::Ahead::none(n);
    for &i in &free {
        file.ahead.set(i);
    }
    assert_eq!(drive::verify::ahead_allowed(&file), file.ahead, "every sample the reader lets ahead");
    let read = drive::read(&drive::encode(&file)).unwrap();
    assert_eq!(read.ahead.count(), free.len() as u64);
    assert!(free.iter().all(|&i| read.ahead.get(i)));
    let gripper = (0..n - 1).find(|i| !free.contains(i)).unwrap();
    for (bad, why) in [(n - 1, "the file's last"), (gripper, "moves the gripper")] {
        let mut f = file.clone();
        f.ahead.set(bad);
        match drive::read(&drive::encode(&f)) {
            Err(ReadError::Ahead { sample, why: w }) => assert!(sample == bad && w.contains(why), "{sample} {w}"),
            other => panic!("{other:?}"),
        }
    }
    // Bits past the last sample, or too few bytes, do not decode.
    let mut bytes = reference_bytes(&file);
    let at = bytes.len() - 5;
    assert_eq!(n % 8, 3, "pins has 59 samples");
    bytes[at] |= 0x80;
    let crc = crc32fast::hash(&bytes[..bytes.len() - 4]);
    let len = bytes.len();
    bytes[len - 4..].copy_from_slice(&crc.to_le_bytes());
    assert!(matches!(drive::read(&bytes), Err(ReadError::Malformed { .. })), "{:?}", drive::read(&bytes));
}

/// Two facts DRIVE_FORMAT.md states, so that a reader written from it works.
#[test]
fn the_documented_encoding_is_the_one_written() {
    assert_eq!(crc32fast::hash(b"123456789"), 0xCBF4_3926);
    let bytes = drive::encode(&pins());
    assert_eq!(&bytes[..8], b"RHINODRV");
    assert_eq!(&bytes[8..10], &[4, 0]);
    // The header's first field, the profile name: varint length, then UTF-8.
    assert_eq!(&bytes[10..14], &[3, b'x', b'r', b'2']);
    let n = bytes.len();
    assert_eq!(u32::from_le_bytes(bytes[n - 4..].try_into().unwrap()), crc32fast::hash(&bytes[..n - 4]));
}

/// The limits a reader enforces are the embedded profile's: a count limit
/// cannot widen what the link ranges allow, and a file that leaves them is
/// refused whatever its checksum.
#[test]
fn the_limits_come_from_the_embedded_profile() {
    let mut file = pins();
    let before = file.limits();
    let f = file.header.profile.motors.iter_mut().find(|m| m.motor.letter() == 'F').unwrap();
    f.max_counts = Some(100_000);
    f.min_counts = Some(-100_000);
    // The waist's link range (±135°) still bounds it at ±964 counts.
    assert_eq!(file.limits(), before);
    let file = drive::read(&drive::encode(&file)).unwrap();
    assert_eq!(file.limits()[5], Limit { min: -964, max: 964 });
}

/// Every number the player computes a time or a count from is range-checked
/// when the file is read, so nothing downstream can overflow or divide by it.
#[test]
fn absurd_controller_numbers_are_refused_when_read() {
    type Damage = fn(&mut DriveFile);
    let cases: [(&str, Damage); 5] = [
        ("speed", |f| f.header.profile.controller.counts_per_second = 1e-300),
        ("speed", |f| f.header.profile.controller.counts_per_second = f64::NAN),
        ("baud", |f| f.header.profile.controller.baud = 0),
        ("max_counts_per_command", |f| f.header.profile.controller.max_counts_per_command = 96),
        ("counts_per_deg", |f| f.header.profile.motors[0].counts_per_deg = f64::INFINITY),
    ];
    for (what, damage) in cases {
        let mut file = pins();
        damage(&mut file);
        match drive::read(&drive::encode(&file)) {
            Err(e @ ReadError::Profile { .. }) => {
                assert!(e.to_string().contains(what), "{what}: {e}")
            }
            other => panic!("{what}: {other:?}"),
        }
    }
}
