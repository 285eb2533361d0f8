//! What the first reply after a command says of it. The line has no
//! checksum: a lost byte of `F-12` CR can leave `F-2` or `F-1` (a digit
//! lost: executed, wrongly) or nothing valid at all (the letter, the sign
//! or the carriage return lost: not executed). The reply, the motor's
//! remaining count, is weighed against every one of these: a verdict is
//! given only when one alone fits. Nothing is guessed.

/// What the controller executed of a command, as far as one reply tells.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// It executed the command as sent.
    Confirmed,
    /// It executed nothing: the command was lost on the line.
    NotExecuted,
    /// More than one outcome fits (`fits`, counts executed), or none does.
    Uncertain { fits: Vec<u8> },
}

/// The counts a command of `n` leaves if one of its digits is lost.
fn one_digit_lost(n: u8) -> Vec<u8> {
    let digits = n.to_string();
    if digits.len() < 2 {
        return Vec::new();
    }
    (0..digits.len())
        .filter_map(|i| {
            let mut d = digits.clone();
            d.remove(i);
            d.parse().ok()
        })
        .collect()
}

/// `n`: the counts commanded (1..=95); `remaining`: the motor's reply;
/// `moved_max`: the most counts it can have moved between receiving the
/// command and answering (from the elapsed time at the fastest speed the
/// motors are assumed to run).
pub fn judge(n: u8, remaining: u8, moved_max: u32) -> Verdict {
    let mut outcomes = vec![n];
    outcomes.extend(one_digit_lost(n));
    outcomes.push(0);
    outcomes.sort_unstable();
    outcomes.dedup();
    // Executing h counts, the motor reports h less what it has moved.
    let fits: Vec<u8> = outcomes
        .into_iter()
        .filter(|&h| remaining <= h && u32::from(h - remaining) <= moved_max && (h > 0 || remaining == 0))
        .collect();
    match fits.as_slice() {
        [h] if *h == n => Verdict::Confirmed,
        [0] => Verdict::NotExecuted,
        _ => Verdict::Uncertain { fits },
    }
}

/// The most a command of `n` can execute with one digit lost (0 for a
/// one-digit command, which then executes nothing).
pub fn lost_digit_max(n: u8) -> u8 {
    one_digit_lost(n).into_iter().max().unwrap_or(0)
}

/// Whether a reply can confirm a command of `n` counts at all, when the
/// motor has run at `counts_per_second` for `seconds` before answering:
/// what is left must exceed every lost-digit outcome.
pub fn confirmable(n: u8, counts_per_second: f64, seconds: f64) -> bool {
    f64::from(n) - counts_per_second * seconds > f64::from(lost_digit_max(n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn lost_digits() {
        assert_eq!(one_digit_lost(12), vec![2, 1]);
        assert_eq!(one_digit_lost(50), vec![0, 5]);
        assert!(one_digit_lost(7).is_empty());
    }

    #[test]
    fn clear_cases() {
        // All 12 still to go: nothing else reports 12.
        assert_eq!(judge(12, 12, 3), Verdict::Confirmed);
        // 0 at once from a one-digit command that cannot have finished.
        assert_eq!(judge(5, 0, 1), Verdict::NotExecuted);
        // A 12 that left 2 when it cannot have moved 10: `F-2` ran.
        assert_eq!(judge(12, 2, 3), Verdict::Uncertain { fits: vec![2] });
        // 0 from a two-digit command: lost entirely, or a lost digit that
        // finished already. Not known.
        assert_eq!(judge(12, 0, 1), Verdict::Uncertain { fits: vec![0, 1] });
        // A one-count command reporting 0 may have run or not.
        assert_eq!(judge(1, 0, 1), Verdict::Uncertain { fits: vec![0, 1] });
        assert_eq!(judge(1, 1, 1), Verdict::Confirmed);
    }

    proptest! {
        /// The law: whatever was executed (the command, a lost digit of
        /// it, or nothing) and however far the motor moved within the
        /// bound, the verdict never names another outcome.
        #[test]
        fn the_verdict_never_contradicts_what_happened(
            n in 1u8..=95, pick in 0usize..3, moved in 0u32..100, bound in 0u32..100,
        ) {
            let mut outcomes = vec![n, 0];
            outcomes.extend(one_digit_lost(n));
            let executed = outcomes[pick % outcomes.len()];
            let moved = moved.min(bound).min(u32::from(executed));
            let remaining = executed - moved as u8;
            match judge(n, remaining, bound) {
                Verdict::Confirmed => prop_assert_eq!(executed, n),
                Verdict::NotExecuted => prop_assert_eq!(executed, 0),
                Verdict::Uncertain { fits } => prop_assert!(fits.contains(&executed)),
            }
        }
    }
}
