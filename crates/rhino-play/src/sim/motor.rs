//! One motor as its encoder sees it, and the limit switches.

/// The encoder's tolerance: travel within this of a whole count is that count.
const EPS: f64 = 1e-9;

/// A motor: where it is, where it is going, and where it stalls.
#[derive(Clone, Debug)]
pub struct Axis {
    /// Position in counts, fractional while a move is under way.
    pub pos: f64,
    /// Where the commanded moves take it, in counts.
    pub target: i64,
    /// A stall point: the motor stops there and never reaches a target beyond it.
    pub stall_at: Option<i64>,
    /// The limit switch: closed at `p <= s` for `s < 0`, at `p >= s` for `s > 0`.
    pub switch_at: Option<i64>,
}

impl Axis {
    pub fn at(count: i64) -> Axis {
        Axis { pos: count as f64, target: count, stall_at: None, switch_at: None }
    }

    /// Counts still to go, as `X?` reports them: a count is done only once
    /// it has been travelled in full.
    pub fn remaining(&self) -> i64 {
        ((self.target as f64 - self.pos).abs() - EPS).ceil().max(0.0) as i64
    }

    /// The position as the encoder reads it: the counts fully travelled
    /// toward the target, so that `target - encoder` is always
    /// `±remaining()`. For a move away from the reference (count 0) this is
    /// the position truncated toward the reference.
    pub fn encoder(&self) -> i64 {
        let toward = if self.target as f64 >= self.pos { 1 } else { -1 };
        self.target - toward * self.remaining()
    }

    /// Whether the limit switch is closed at the encoder's position.
    pub fn switch_closed(&self) -> bool {
        let p = self.encoder();
        match self.switch_at {
            Some(s) if s < 0 => p <= s,
            Some(s) if s > 0 => p >= s,
            _ => false,
        }
    }

    /// Where the motor comes to rest: the target, or a stall point on the
    /// way to it (a target exactly at it is reached).
    fn goal(&self) -> f64 {
        let goal = self.target as f64;
        match self.stall_at.map(|s| s as f64) {
            Some(s) if (s - self.pos) * (goal - s) >= 0.0 && goal != s => s,
            _ => goal,
        }
    }

    /// Seconds until the motor reaches its target at `speed` counts a
    /// second, its count done; `None` if it stalls on the way.
    pub fn seconds_to_target(&self, speed: f64) -> Option<f64> {
        let goal = self.goal();
        (goal == self.target as f64).then(|| (goal - self.pos).abs() / speed)
    }

    /// Moves up to `counts` toward the target, but never past a stall
    /// point that lies on the way (a target exactly at it is reached).
    pub fn advance(&mut self, counts: f64) {
        let goal = self.goal();
        let d = goal - self.pos;
        self.pos = if d.abs() <= counts { goal } else { self.pos + counts * d.signum() };
    }
}

/// The `I` answer's bits for motors A..H: bit0 is motor C, up to bit5 for
/// H; a set bit means that motor's switch is not closed (a motor without a
/// switch has its bit set).
pub fn limit_bits(motors: &[Axis]) -> u8 {
    (0..6).fold(0u8, |bits, i| bits | (u8::from(!motors[2 + i].switch_closed()) << i))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moving(from: i64, to: i64, pos: f64) -> Axis {
        Axis { pos, target: to, ..Axis::at(from) }
    }

    #[test]
    fn a_count_is_done_only_once_fully_travelled() {
        assert_eq!(moving(0, 10, 0.0).remaining(), 10);
        assert_eq!(moving(0, 10, 0.5).remaining(), 10);
        assert_eq!(moving(0, 10, 9.0).remaining(), 1);
        assert_eq!(moving(0, 10, 9.999).remaining(), 1);
        assert_eq!(moving(0, 10, 10.0 - 1e-12).remaining(), 0, "within the tolerance");
        assert_eq!(moving(0, 10, 10.0).remaining(), 0);
        assert_eq!(moving(0, -10, -9.5).remaining(), 1);
        assert_eq!(moving(0, -10, -0.2).remaining(), 10);
    }

    #[test]
    fn the_encoder_reads_the_counts_fully_travelled() {
        assert_eq!(moving(0, 10, 9.5).encoder(), 9);
        assert_eq!(moving(0, -60, -49.5).encoder(), -49, "truncated toward the reference");
        assert_eq!(moving(-60, 0, -50.5).encoder(), -51, "a move toward the reference");
        let mut m = moving(0, 40, 0.0);
        for _ in 0..97 {
            m.advance(0.37);
            assert_eq!(m.encoder(), m.target - m.remaining());
        }
        assert_eq!((m.encoder(), m.remaining()), (35, 5));
    }

    #[test]
    fn a_stalled_motor_rests_at_the_stall_with_counts_left() {
        let mut m = Axis { stall_at: Some(-50), ..Axis::at(0) };
        m.target = -100;
        m.advance(1000.0);
        assert_eq!((m.encoder(), m.remaining()), (-50, 50));
    }

    #[test]
    fn a_motor_reaches_its_target_at_its_speed_or_never_past_a_stall() {
        let at = |pos, target| Axis { pos, target, ..Axis::at(0) };
        assert_eq!(at(0.0, 40).seconds_to_target(100.0), Some(0.4));
        assert_eq!(at(-2.5, -10).seconds_to_target(100.0), Some(0.075));
        assert_eq!(at(3.0, 3).seconds_to_target(100.0), Some(0.0));
        let stalls = Axis { stall_at: Some(-50), ..at(0.0, -100) };
        assert_eq!(stalls.seconds_to_target(100.0), None);
        let exactly = Axis { stall_at: Some(-50), ..at(0.0, -50) };
        assert_eq!(exactly.seconds_to_target(100.0), Some(0.5));
    }

    #[test]
    fn switch_bits_set_while_open_clear_once_closed() {
        let mut motors: Vec<Axis> = (0..8).map(|_| Axis::at(0)).collect();
        for m in &mut motors[2..6] {
            m.switch_at = Some(-50);
        }
        motors[6].switch_at = Some(30);
        assert_eq!(limit_bits(&motors), 0b11_1111, "every switch open at the reference");
        // C exactly at its switch: closed. D half way past -49: still open.
        motors[2] = Axis { switch_at: Some(-50), ..Axis::at(-50) };
        motors[3] = Axis { switch_at: Some(-50), ..moving(0, -60, -49.5) };
        assert_eq!(limit_bits(&motors), 0b11_1110);
        // D a hair short of -50 on its way to -60: still open; past it: closed.
        motors[3].pos = -49.99;
        assert_eq!(limit_bits(&motors), 0b11_1110);
        motors[3].pos = -50.01;
        assert_eq!(limit_bits(&motors), 0b11_1100);
        // E far on the other side of the reference: open.
        motors[4] = Axis { switch_at: Some(-50), ..Axis::at(1000) };
        // G's switch at +30 closes from 30 on; H has none.
        motors[6] = Axis { switch_at: Some(30), ..Axis::at(31) };
        motors[7] = Axis::at(-5000);
        assert_eq!(limit_bits(&motors), 0b10_1100);
        // A and B are not in the byte.
        motors[0] = Axis { switch_at: Some(-1), ..Axis::at(-9) };
        assert_eq!(limit_bits(&motors), 0b10_1100);
    }
}
