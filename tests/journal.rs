//! The playback journal is read as evidence, never trusted: each damage
//! an adversary or a crash can do is refused with the line it is on, or,
//! for a last line cut short, dropped (what it announced never happened).

mod common;

use std::path::{Path, PathBuf};

use rhino_drive::{DriveFile, Motor};
use rhino_play::Plan;
use rhino_play::journal::{self, Header, Journal, JournalError, Pending, Record, Standing};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rhino-journal-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("run.journal")
}

fn header(file: &DriveFile, cycles: Option<u64>) -> Header {
    Header {
        file_sha256: "ab".repeat(32),
        drive_path: "x.rhd".into(),
        cycles,
        base: file.header.start_counts.map(i64::from),
    }
}

/// A journal of `samples` whole samples of `file`, as the player writes it.
fn played(path: &Path, file: &DriveFile, cycles: Option<u64>, samples: u64) {
    let plan = Plan::new(file, header(file, cycles).base, cycles).unwrap();
    let mut j = Journal::create(path, &header(file, cycles)).unwrap();
    for g in 0..samples {
        let steps = plan.steps(g);
        for m in Motor::driven().filter(|m| steps[m.index()] != 0) {
            let step = steps[m.index()];
            j.record(Record::Intent { sample: g, motor: m, step }).unwrap();
            j.record(Record::Sent { sample: g, motor: m, step }).unwrap();
        }
        j.record(Record::Done { sample: g }).unwrap();
    }
}

fn sealed(text: &str) -> String {
    format!("{text} #{:08x}\n", crc32fast::hash(text.as_bytes()))
}

fn append(path: &Path, text: &str) {
    use std::io::Write;
    std::fs::OpenOptions::new().append(true).open(path).unwrap().write_all(text.as_bytes()).unwrap();
}

fn standing(path: &Path, file: &DriveFile, cycles: Option<u64>) -> Result<Standing, JournalError> {
    let loaded = journal::load(path)?;
    let plan = Plan::new(file, loaded.header.base, cycles).unwrap();
    journal::standing(path, &loaded, &plan)
}

fn refused(path: &Path, file: &DriveFile, cycles: Option<u64>, says: &str) {
    match standing(path, file, cycles) {
        Err(e) => assert!(e.to_string().contains(says), "expected {says:?}, got: {e}"),
        Ok(st) => panic!("accepted: {st:?}"),
    }
}

#[test]
fn a_journal_the_player_wrote_reads_back() {
    let (file, path) = (common::compile_example("pins"), scratch("ok"));
    played(&path, &file, None, 11);
    let st = standing(&path, &file, None).unwrap();
    assert_eq!((st.next, st.sent.len(), st.pending, st.ended), (11, 0, None, false));
    let plan = Plan::new(&file, header(&file, None).base, None).unwrap();
    assert_eq!(st.counts(&plan), plan.position_after(11));
}

#[test]
fn an_announced_command_without_its_verdict_is_pending_not_sent() {
    let (file, path) = (common::compile_example("pins"), scratch("pending"));
    played(&path, &file, None, 3);
    append(&path, &sealed("intent 3 F-11"));
    let st = standing(&path, &file, None).unwrap();
    assert_eq!(st.pending, Some(Pending { sample: 3, motor: Motor::from_letter('F').unwrap(), step: -11 }));
    assert!(st.sent.is_empty());
}

/// Pins with every sample that may let a motor ahead letting it.
fn pins_ahead() -> DriveFile {
    let mut file = common::compile_example("pins");
    file.ahead = rhino_drive::verify::ahead_allowed(&file);
    rhino_drive::read(&rhino_drive::encode(&file)).unwrap()
}

/// All of sample 3's commands (`F-11 E+40 D+48 B-21`), as sent.
fn sample_3() -> String {
    ["F-11", "E+40", "D+48", "B-21"]
        .iter()
        .map(|c| sealed(&format!("intent 3 {c}")) + &sealed(&format!("sent 3 {c}")))
        .collect()
}

#[test]
fn a_motor_ahead_where_the_file_lets_it_is_counted_with_its_sample() {
    let (file, path) = (pins_ahead(), scratch("ahead"));
    let plan = Plan::new(&file, header(&file, None).base, None).unwrap();
    assert!(plan.ahead(3));
    played(&path, &file, None, 3);
    append(&path, &(sample_3() + &sealed("intent 4 E+40") + &sealed("sent 4 E+40") + &sealed("intent 4 D+48")));
    let st = standing(&path, &file, None).unwrap();
    let (e, d) = (Motor::from_letter('E').unwrap(), Motor::from_letter('D').unwrap());
    assert_eq!((st.next, st.sent.len(), st.ahead.clone()), (3, 4, vec![e]));
    assert_eq!(st.pending, Some(Pending { sample: 4, motor: d, step: 48 }));
    let mut at = plan.position_after(4);
    at[e.index()] += 40;
    assert_eq!(st.counts(&plan), at);
    at[d.index()] += 48;
    assert_eq!(st.counts_with_pending(&plan), at);
    // Sample 3 done: the motor ahead is one of sample 4's sent.
    append(&path, &(sealed("sent 4 D+48") + &sealed("done 3")));
    let st = standing(&path, &file, None).unwrap();
    assert_eq!((st.next, st.sent.clone(), st.ahead.len()), (4, vec![e, d], 0));
}

#[test]
fn a_motor_ahead_where_the_file_does_not_let_it_or_too_soon_is_refused() {
    let file = pins_ahead();
    let path = scratch("ahead-not-let");
    played(&path, &file, None, 3);
    append(&path, &(sample_3() + &sealed("intent 4 E+40")));
    // Without the bits, the same journal is refused.
    let mut without = common::compile_example("pins");
    without.ahead = rhino_drive::Ahead::none(without.header.sample_count);
    refused(&path, &without, None, "sample 4 where sample 3 is the next not done");
    let path = scratch("ahead-too-soon");
    played(&path, &file, None, 3);
    append(&path, &(sealed("intent 3 F-11") + &sealed("sent 3 F-11") + &sealed("intent 4 E+40")));
    refused(&path, &file, None, "went ahead to sample 4 before motors");
    let path = scratch("ahead-two");
    played(&path, &file, None, 3);
    append(&path, &(sample_3() + &sealed("intent 5 E+40")));
    refused(&path, &file, None, "sample 5 where sample 3 is the next not done");
}

#[test]
fn samples_past_the_end_are_refused() {
    let (file, path) = (common::compile_example("pins"), scratch("past-end"));
    played(&path, &file, None, 59);
    append(&path, &sealed("done 59"));
    refused(&path, &file, None, "past the run's last sample");
}

#[test]
fn a_sample_out_of_order_is_refused_however_large() {
    let file = common::compile_example("pins");
    for (k, n) in ["100", "1000000000000", "18446744073709551614", "18446744073709551615", "10"].iter().enumerate() {
        let path = scratch(&format!("order-{k}"));
        played(&path, &file, None, 11);
        append(&path, &sealed(&format!("done {n}")));
        refused(&path, &file, None, "is the next");
    }
}

#[test]
fn a_sample_done_again_is_refused() {
    let (file, path) = (common::compile_example("pins"), scratch("backwards"));
    played(&path, &file, None, 11);
    append(&path, &sealed("done 10"));
    refused(&path, &file, None, "sample 10 done where sample 11 is the next");
}

#[test]
fn a_command_other_than_the_files_is_refused() {
    let (file, path) = (common::compile_example("pins"), scratch("step"));
    played(&path, &file, None, 5);
    append(&path, &sealed("intent 5 F+99"));
    refused(&path, &file, None, "sample 5 has `F-12` for motor F");
}

#[test]
fn a_sample_done_before_its_commands_were_sent_is_refused() {
    let (file, path) = (common::compile_example("pins"), scratch("early-done"));
    played(&path, &file, None, 2);
    append(&path, &(sealed("intent 2 F-12") + &sealed("sent 2 F-12") + &sealed("done 2")));
    refused(&path, &file, None, "done before motors");
}

#[test]
fn a_verdict_without_its_announcement_is_refused() {
    let (file, path) = (common::compile_example("pins"), scratch("no-intent"));
    played(&path, &file, None, 2);
    append(&path, &sealed("sent 2 F-12"));
    refused(&path, &file, None, "never announced");
}

#[test]
fn a_flipped_bit_is_refused_in_the_middle_and_dropped_at_the_end() {
    let (file, path) = (common::compile_example("pins"), scratch("flip"));
    played(&path, &file, None, 12);
    let text = std::fs::read_to_string(&path).unwrap();
    // `done 11` → `done 19`: one bit.
    let flipped = text.replace("done 11 #", "done 19 #");
    assert_ne!(flipped, text);
    std::fs::write(&path, &flipped).unwrap();
    // The last line: announced nothing that happened; the run goes on
    // from sample 11, whose commands are all recorded sent.
    let st = standing(&path, &file, None).unwrap();
    assert_eq!(st.next, 11);
    assert!(journal::load(&path).unwrap().torn_tail);
    // Not the last line: the journal is damaged.
    append(&path, &sealed("intent 11 F-12"));
    match journal::load(&path) {
        Err(JournalError::Damaged { line, .. }) => assert!(line > 5),
        other => panic!("{other:?}"),
    }
}

#[test]
fn lines_torn_by_two_kills_are_refused_and_a_torn_last_line_is_dropped() {
    let (file, path) = (common::compile_example("pins"), scratch("torn"));
    played(&path, &file, None, 1);
    // What two writes a line used to leave after two kills.
    append(&path, "sent 1 F-12sent 1 E+40\n");
    append(&path, &sealed("intent 1 F-12"));
    assert!(matches!(journal::load(&path), Err(JournalError::Damaged { .. })));

    let path = scratch("torn-last");
    played(&path, &file, None, 1);
    append(&path, &sealed("intent 1 F-12"));
    append(&path, "sent 1 F-1");
    let loaded = journal::load(&path).unwrap();
    assert!(loaded.torn_tail);
    // Resuming appends after the last whole line, never onto the torn one.
    let mut j = Journal::append(&path, loaded.valid_len).unwrap();
    j.record(Record::Unsent { sample: 1, motor: Motor::from_letter('F').unwrap(), step: -12 }).unwrap();
    let st = standing(&path, &file, None).unwrap();
    assert_eq!((st.next, st.pending), (1, None));
}

#[test]
fn a_cycling_run_is_bounded_by_its_cycles_and_looked_up_directly() {
    let (file, path) = (common::compile_example("cell"), scratch("cycles"));
    let plan = Plan::new(&file, header(&file, Some(2)).base, Some(2)).unwrap();
    let total = plan.total().unwrap();
    played(&path, &file, Some(2), total);
    append(&path, &sealed(&format!("done {total}")));
    refused(&path, &file, Some(2), "past the run's last sample");
    // Far into an endless run, the position is that of the same place in
    // the first repetition, found by arithmetic (a walk would not end).
    let forever = Plan::new(&file, header(&file, None).base, None).unwrap();
    let once: u64 = file.segments.iter().map(|s| s.steps.len() as u64).sum();
    let prefix: u64 =
        file.segments[..file.header.cycle_start.unwrap() as usize].iter().map(|s| s.steps.len() as u64).sum();
    let period = once - prefix;
    let far = 1_000_000_000_000u64;
    let same = once + (far - once) % period;
    assert_eq!(forever.position_after(far), forever.position_after(same));
    assert_eq!(forever.steps(far), forever.steps(same));
    assert_eq!(forever.position_after(once + period), forever.position_after(once));
}

#[test]
fn not_a_journal_is_refused() {
    let file = common::compile_example("pins");
    let path = scratch("not");
    std::fs::write(&path, "rhino-play journal 1\nfile ab\n").unwrap();
    refused(&path, &file, None, "is not a rhino-play journal");
    refused(Path::new("/dev/zero"), &file, None, "is not a rhino-play journal");
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    fn record_soup() -> impl Strategy<Value = String> {
        let kind = prop::sample::select(vec!["intent", "sent", "unsent", "uncertain", "done", "end", "base", "file"]);
        let motor = prop::sample::select(vec!["A", "B", "C", "D", "E", "F", "G", "Z", ""]);
        (kind, any::<u64>(), 0u64..70, motor, any::<i16>(), any::<bool>()).prop_map(|(k, big, small, m, step, sane)| {
            let sample = if sane { small } else { big };
            format!("{k} {sample} {m}{step:+}")
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        /// Any bytes at all: refused or read, never a panic.
        #[test]
        fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
            let path = scratch("fuzz-bytes");
            std::fs::write(&path, &bytes).unwrap();
            let _ = journal::load(&path);
        }

        /// Well-sealed lines in any order and with any numbers, after a
        /// valid header: checked against the file, never a panic.
        #[test]
        fn arbitrary_records_never_panic(lines in prop::collection::vec(record_soup(), 0..40), cycles in prop::option::of(1u64..4)) {
            let file = common::compile_example(if cycles.is_some() { "cell" } else { "pins" });
            let path = scratch("fuzz-records");
            Journal::create(&path, &header(&file, cycles)).unwrap();
            for l in &lines {
                append(&path, &sealed(l));
            }
            let _ = standing(&path, &file, cycles);
        }
    }
}

#[test]
fn a_deferred_done_goes_to_disk_with_the_next_record_or_on_flush_and_only_once() {
    let (file, path) = (common::compile_example("pins"), scratch("deferred"));
    let plan = Plan::new(&file, header(&file, None).base, None).unwrap();
    let mut j = Journal::create(&path, &header(&file, None)).unwrap();
    for g in 0..2 {
        let steps = plan.steps(g);
        for m in Motor::driven().filter(|m| steps[m.index()] != 0) {
            let step = steps[m.index()];
            j.record(Record::Intent { sample: g, motor: m, step }).unwrap();
            j.record(Record::Sent { sample: g, motor: m, step }).unwrap();
        }
        j.defer(Record::Done { sample: g });
    }
    // Sample 0's `done` went out with sample 1's first intent; sample 1's
    // is still held.
    assert_eq!(standing(&path, &file, None).unwrap().next, 1);
    j.flush().unwrap();
    assert_eq!(standing(&path, &file, None).unwrap().next, 2);
    j.flush().unwrap();
    assert_eq!(standing(&path, &file, None).unwrap().next, 2, "nothing written twice");
}
