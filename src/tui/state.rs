//! Where the simulator is: the playback clock (the controller's executed
//! time) and the last sample done by it, playing or not, the speed, and
//! how keys and the clock move it. No terminal and no clock of its own:
//! the event loop hands it keys and the time that went by.

use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::panel::Listing;
use super::scene::Scene;
use super::shown::Shown;
use crate::trace::Trace;

/// The playback speeds, slowest first (as the page offers them).
pub const SPEEDS: [f64; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];

/// The speed a simulator starts at: 1×.
const NORMAL_SPEED: usize = 2;

/// The longest step of the playback clock: a pause of the process (a
/// suspended ssh session) does not skip the program.
const LONGEST_TICK_S: f64 = 0.25;

/// What the event loop does after a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Nothing changed.
    Nothing,
    /// The state changed: draw again.
    Redraw,
    Quit,
}

#[derive(Debug)]
pub struct State {
    sample: usize,
    playing: bool,
    speed: usize,
    /// The playback clock, in the trace's seconds.
    clock: f64,
    /// Each sample's time, and its segment.
    times: Vec<f64>,
    segment_of: Vec<Option<usize>>,
    /// Each segment's first and last sample (see [`segment_range`]).
    segments: Vec<(usize, usize)>,
    pub(super) scene: Scene,
    pub(super) listing: Listing,
    /// The samples flagged with an error.
    pub(super) errors: Vec<usize>,
}

/// A segment's samples as the keys step over them: a segment without
/// samples (a MOVE that failed) is the sample where the arm stopped.
fn segment_range(first: usize, samples: usize, last_sample: usize) -> (usize, usize) {
    let first = first.min(last_sample);
    (first, (first + samples.max(1) - 1).min(last_sample))
}

impl State {
    /// What the screen shows: the sample, or between samples the executed
    /// pose at the clock's time.
    pub(super) fn shown(&self, trace: &Trace) -> Shown {
        let sample = &trace.samples[self.sample()];
        if !self.between_samples() {
            return Shown::of_sample(sample);
        }
        self.scene.executed.at(trace, self.time()).unwrap_or_else(|| Shown::of_sample(sample))
    }

    /// At the trace's first sample, paused, at 1×.
    pub fn new(trace: &Trace) -> State {
        let last = trace.samples.len().saturating_sub(1);
        State {
            sample: 0,
            playing: false,
            speed: NORMAL_SPEED,
            clock: 0.0,
            times: trace.samples.iter().map(|s| s.t).collect(),
            segment_of: trace.samples.iter().map(|s| s.segment).collect(),
            segments: trace.segments.iter().map(|g| segment_range(g.first_sample, g.samples, last)).collect(),
            scene: Scene::new(trace),
            listing: Listing::new(trace),
            errors: trace.samples.iter().filter(|s| s.flags.error.is_some()).map(|s| s.index).collect(),
        }
    }

    /// The last sample done by the clock.
    pub fn sample(&self) -> usize {
        self.sample
    }

    /// The playback clock, seconds of the executed trace.
    pub fn time(&self) -> f64 {
        self.clock
    }

    /// True when the clock is between two samples (playing, or paused or
    /// sought there): the screen shows the executed pose, not a sample's.
    pub fn between_samples(&self) -> bool {
        self.clock != self.time_of(self.sample)
    }

    pub fn playing(&self) -> bool {
        self.playing
    }

    /// The speed as a factor of real time.
    pub fn speed(&self) -> f64 {
        SPEEDS[self.speed]
    }

    fn last(&self) -> usize {
        self.times.len().saturating_sub(1)
    }

    fn time_of(&self, k: usize) -> f64 {
        self.times.get(k).copied().unwrap_or(0.0)
    }

    /// Goes to sample `k` (clamped to the trace) and pauses.
    pub fn go(&mut self, k: usize) {
        self.sample = k.min(self.last());
        self.playing = false;
        self.clock = self.time_of(self.sample);
    }

    /// Pauses at time `t` (clamped to the trace) of the executed path.
    pub fn seek(&mut self, t: f64) {
        let t = if t.is_finite() { t.clamp(0.0, self.time_of(self.last())) } else { 0.0 };
        self.playing = false;
        self.clock = t;
        self.sample = self.sample_at(t);
    }

    /// The last sample whose time is at or before `t`.
    fn sample_at(&self, t: f64) -> usize {
        self.times.partition_point(|&x| x <= t).saturating_sub(1)
    }

    fn toggle_play(&mut self) {
        if self.playing {
            self.playing = false;
            return;
        }
        if self.sample >= self.last() {
            self.sample = 0;
            self.clock = self.time_of(0);
        }
        self.playing = self.last() > 0;
    }

    /// One segment on: to the end of this one, or of the next one that
    /// ends later; back: to the sample before this segment began.
    fn step_segment(&mut self, forward: bool) {
        let here = self.segment_of.get(self.sample).copied().flatten();
        let to = match (forward, here) {
            (true, None) => self.segments.first().map_or(self.last(), |s| s.1),
            (true, Some(k)) => {
                let end = self.segments.get(k).map_or(self.sample, |s| s.1);
                if self.sample < end {
                    end
                } else {
                    let later = self.segments.get(k + 1..).unwrap_or_default();
                    later.iter().map(|s| s.1).find(|&e| e > self.sample).unwrap_or(self.last())
                }
            }
            (false, None) => 0,
            (false, Some(k)) => self.segments.get(k).map_or(0, |s| s.0.saturating_sub(1)),
        };
        self.go(to);
    }

    /// The next sample with an error after this one, else the first: `e`
    /// goes round them as the page's key does.
    fn next_error(&mut self) {
        let next = self.errors.iter().find(|&&k| k > self.sample).or(self.errors.first());
        if let Some(&k) = next {
            self.go(k);
        }
    }

    /// What `key` does. Space plays or pauses; ← and → step one sample,
    /// `[` and `]` (or Shift+← and Shift+→) one segment; Home and End go
    /// to the ends; `e` to the next error; `+` and `-` change the speed;
    /// `q`, Esc and Ctrl-C quit.
    pub fn key(&mut self, key: KeyEvent) -> Action {
        if key.kind == KeyEventKind::Release {
            return Action::Nothing;
        }
        let before = (self.sample, self.playing, self.speed, self.clock);
        let shift = key.modifiers.contains(KeyModifiers::SHIFT);
        match key.code {
            KeyCode::Char('c') if key.modifiers.contains(KeyModifiers::CONTROL) => return Action::Quit,
            KeyCode::Char('q' | 'Q') | KeyCode::Esc => return Action::Quit,
            KeyCode::Char(' ') => self.toggle_play(),
            KeyCode::Right if shift => self.step_segment(true),
            KeyCode::Left if shift => self.step_segment(false),
            KeyCode::Right => self.go(self.sample + 1),
            // Between samples, back is to the last one done.
            KeyCode::Left if self.between_samples() => self.go(self.sample),
            KeyCode::Left => self.go(self.sample.saturating_sub(1)),
            KeyCode::Char(']') => self.step_segment(true),
            KeyCode::Char('[') => self.step_segment(false),
            KeyCode::Home => self.go(0),
            KeyCode::End => self.go(self.last()),
            KeyCode::Char('e' | 'E') => self.next_error(),
            KeyCode::Char('+' | '=') => self.speed = (self.speed + 1).min(SPEEDS.len() - 1),
            KeyCode::Char('-' | '_') => self.speed = self.speed.saturating_sub(1),
            _ => {}
        }
        if (self.sample, self.playing, self.speed, self.clock) == before { Action::Nothing } else { Action::Redraw }
    }

    /// Advances the playback clock by `elapsed` real seconds at the speed.
    /// True when playing: the arm moves along its executed path between
    /// samples too (and playback stops at the end).
    pub fn tick(&mut self, elapsed: std::time::Duration) -> bool {
        if !self.playing {
            return false;
        }
        self.clock += elapsed.as_secs_f64().min(LONGEST_TICK_S) * self.speed();
        if self.clock >= self.time_of(self.last()) {
            self.sample = self.last();
            self.clock = self.time_of(self.sample);
            self.playing = false;
            return true;
        }
        self.sample = self.sample_at(self.clock);
        true
    }
}
