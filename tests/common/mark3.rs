//! The tests' own model of how a Mark III runs a sample, written from the
//! protocol notes and not from the compiler's model, for the oracles that
//! hold the compiler to the executed path.

use rhino_drive::MOTORS;

/// The counts every `dt` seconds of one sample from `from` by `steps`, and
/// at its end, as a Mark III runs it: commands largest step first (ties F
/// to A), each `3 + digits` characters (letter, sign, digits, CR) and then
/// a 3-character query and reply before the next; each motor from its
/// carriage return on at `speed` counts a second, with no ramp.
#[allow(dead_code)]
pub fn executed(from: &[i64; MOTORS], steps: &[i64; MOTORS], char_s: f64, speed: f64, dt: f64) -> Vec<[f64; MOTORS]> {
    let mut order: Vec<usize> = (0..MOTORS).rev().filter(|&m| steps[m] != 0).collect();
    order.sort_by_key(|&m| std::cmp::Reverse(steps[m].abs()));
    let mut starts = [0.0; MOTORS];
    let mut clock = 0.0;
    for &m in &order {
        let chars = 3.0 + if steps[m].abs() < 10 { 1.0 } else { 2.0 };
        starts[m] = clock + chars * char_s;
        clock += (chars + 3.0) * char_s;
    }
    let end = order.iter().map(|&m| starts[m] + steps[m].abs() as f64 / speed).fold(0.0, f64::max);
    let n = (end / dt).ceil() as usize;
    (0..=n)
        .map(|k| {
            let t = (k as f64 * dt).min(end);
            std::array::from_fn(|m| {
                let run = ((t - starts[m]) * speed).clamp(0.0, steps[m].abs() as f64);
                from[m] as f64 + run * steps[m].signum() as f64
            })
        })
        .collect()
}
