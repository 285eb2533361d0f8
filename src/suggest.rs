//! "Did you mean …?": the closest candidate by edit distance, when close.

/// Edit distance, case-insensitive, counting a swap of two neighbouring
/// letters as one edit (optimal string alignment): `MOEV` is one from `MOVE`.
fn distance(a: &str, b: &str) -> usize {
    strsim::osa_distance(&a.to_ascii_lowercase(), &b.to_ascii_lowercase())
}

/// The candidate nearest to `word`, if within a third of its length (at
/// least 1, at most 3 edits). Ties go to the first candidate given.
pub(crate) fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).clamp(1, 3);
    candidates
        .into_iter()
        .map(|c| (distance(word, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Up to `most` candidates, all at the smallest distance from `word` found
/// (within the limit of [`closest`]), in the order given: for a code, where
/// several are one edit away (`E061` from `E0601` and `E0611`), each of them.
pub(crate) fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>, most: usize) -> Vec<&'a str> {
    let limit = (word.chars().count() / 3).clamp(1, 3);
    let scored: Vec<(usize, &str)> =
        candidates.into_iter().map(|c| (distance(word, c), c)).filter(|(d, _)| *d <= limit).collect();
    let Some(best) = scored.iter().map(|(d, _)| *d).min() else { return Vec::new() };
    scored.into_iter().filter(|(d, _)| *d == best).map(|(_, c)| c).take(most).collect()
}

pub(crate) fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    closest(word, candidates).map(|c| format!("did you mean `{c}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_near_name_and_not_a_far_one() {
        assert_eq!(closest("hole3", ["pin1", "hole1"]), Some("hole1"));
        assert_eq!(closest("MOEV", ["MOVE", "OPEN"]), Some("MOVE"));
        assert_eq!(closest("table", ["pin1", "hole1"]), None);
    }

    #[test]
    fn gives_every_candidate_at_the_nearest_distance() {
        assert_eq!(nearest("E0650", ["E0601", "E0605", "E0650x"], 5), ["E0605", "E0650x"]);
        assert_eq!(nearest("E061", ["E0601", "E0611", "E0101"], 5), ["E0601", "E0611"]);
        assert!(nearest("nothing", ["E0601"], 5).is_empty());
    }
}
