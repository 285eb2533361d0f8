//! The Mark III's command syntax, one byte at a time. A malformed command
//! is reported and dropped, and the byte that broke it starts afresh, as a
//! controller reading a noisy line would; or, holding half commands (what
//! a real one does is not documented: this is the worse case), a move
//! whose carriage return is lost takes every byte after it as its own
//! until a carriage return comes, and answers nothing meanwhile.

use rhino_drive::Motor;

/// What a complete command asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Event {
    Move { motor: Motor, counts: i64 },
    Query { motor: Motor },
    Limits,
    Error(String),
}

#[derive(Clone, Debug, Default, PartialEq, Eq)]
enum State {
    #[default]
    Idle,
    /// A motor letter was read.
    Letter(Motor),
    /// A motor letter, a sign and digits so far.
    Number { motor: Motor, negative: bool, digits: String },
    /// A move broken before its carriage return, held until one comes.
    Held(String),
}

#[derive(Default)]
pub struct Parser {
    state: State,
    /// Hold a broken move until a carriage return, rather than start
    /// afresh at the byte that broke it.
    hold_partial: bool,
}

/// At most this much of a held command is kept for the log.
const HELD_MAX: usize = 32;

/// Upper-case letters only, as the controller reads them.
fn motor(byte: u8) -> Option<Motor> {
    byte.checked_sub(b'A').and_then(|i| Motor::from_index(usize::from(i)))
}

impl Parser {
    /// A parser that holds a broken move to its carriage return, or not.
    pub fn new(hold_partial: bool) -> Parser {
        Parser { hold_partial, ..Parser::default() }
    }

    pub fn feed(&mut self, byte: u8) -> Vec<Event> {
        let mut out = Vec::new();
        self.step(byte, &mut out);
        out
    }

    fn step(&mut self, byte: u8, out: &mut Vec<Event>) {
        match std::mem::take(&mut self.state) {
            State::Idle => match byte {
                b'\r' | b'\n' | b' ' => {}
                b'I' => out.push(Event::Limits),
                b => match motor(b) {
                    Some(m) => self.state = State::Letter(m),
                    None => out.push(Event::Error(format!("unexpected byte 0x{b:02x}"))),
                },
            },
            State::Letter(m) => match byte {
                b'?' => out.push(Event::Query { motor: m }),
                b'+' | b'-' => self.state = State::Number { motor: m, negative: byte == b'-', digits: String::new() },
                _ => {
                    out.push(Event::Error(format!("motor letter {m} followed by 0x{byte:02x}")));
                    self.step(byte, out);
                }
            },
            State::Number { motor, negative, mut digits } => match byte {
                b'0'..=b'9' if digits.len() < 4 => {
                    digits.push(byte as char);
                    self.state = State::Number { motor, negative, digits };
                }
                b'\r' if !digits.is_empty() => {
                    let n: i64 = digits.parse().expect("digits");
                    out.push(Event::Move { motor, counts: if negative { -n } else { n } });
                }
                _ if self.hold_partial => {
                    let sign = if negative { '-' } else { '+' };
                    self.state = State::Held(format!("{motor}{sign}{digits}"));
                    self.step(byte, out);
                }
                _ => {
                    let sign = if negative { '-' } else { '+' };
                    out.push(Event::Error(format!("unterminated move {motor}{sign}{digits}")));
                    self.step(byte, out);
                }
            },
            State::Held(mut text) => match byte {
                b'\r' => out.push(Event::Error(format!("malformed command {text:?}, held to its carriage return"))),
                _ => {
                    if text.len() < HELD_MAX {
                        text.push(byte as char);
                    }
                    self.state = State::Held(text);
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(c: char) -> Motor {
        Motor::from_letter(c).unwrap()
    }

    fn all(bytes: &[u8]) -> Vec<Event> {
        let mut p = Parser::default();
        bytes.iter().flat_map(|b| p.feed(*b)).collect()
    }

    #[test]
    fn moves_queries_and_limits() {
        assert_eq!(
            all(b"F-12\rE+40\rF?I"),
            vec![
                Event::Move { motor: m('F'), counts: -12 },
                Event::Move { motor: m('E'), counts: 40 },
                Event::Query { motor: m('F') },
                Event::Limits
            ]
        );
    }

    #[test]
    fn a_lost_carriage_return_drops_the_move_and_keeps_what_follows() {
        let e = all(b"F-12F?");
        assert!(matches!(&e[0], Event::Error(m) if m.contains("unterminated")));
        assert_eq!(e[1], Event::Query { motor: m('F') });
    }

    fn held(bytes: &[u8]) -> Vec<Event> {
        let mut p = Parser::new(true);
        bytes.iter().flat_map(|b| p.feed(*b)).collect()
    }

    #[test]
    fn a_held_half_move_answers_nothing_until_its_carriage_return() {
        // Its CR lost: the query after it is taken as part of it.
        assert_eq!(held(b"F-12F?F?I"), vec![]);
        let e = held(b"F-12F?\rF?");
        assert!(matches!(&e[0], Event::Error(m) if m.contains("F-12F?")), "{e:?}");
        assert_eq!(e[1], Event::Query { motor: m('F') });
        // Complete moves are moves still.
        assert_eq!(held(b"E+40\r"), vec![Event::Move { motor: m('E'), counts: 40 }]);
    }

    #[test]
    fn the_cancel_ends_a_held_half_move_without_running_it() {
        let cancel = rhino_drive::ControllerKind::Mark3.protocol().cancel_partial();
        for parse in [all as fn(&[u8]) -> Vec<Event>, held] {
            for half in [&b"D+4"[..], b"D+", b"D", b"D+48D?D?", b""] {
                let bytes = [half, cancel, b"I"].concat();
                let e = parse(&bytes);
                assert!(e.iter().all(|e| !matches!(e, Event::Move { .. })), "{half:?}: {e:?}");
                assert_eq!(e.last(), Some(&Event::Limits), "{half:?}: {e:?}");
            }
        }
    }

    #[test]
    fn a_move_without_its_sign_is_refused_not_guessed() {
        // A lost `-` must not turn `F-12` into `F+12`.
        let e = all(b"F12\r");
        assert!(e.iter().all(|e| !matches!(e, Event::Move { .. })), "{e:?}");
    }

    #[test]
    fn out_of_byte_counts_parse_for_the_caller_to_refuse() {
        assert_eq!(all(b"D+200\r"), vec![Event::Move { motor: m('D'), counts: 200 }]);
    }
}
