//! The loops running at a point of the program's run, and a name for each
//! such state that costs O(1) to compare: the run looks up every state it
//! meets at a JUMP target, and a copy of a deep stack at each would make
//! time and memory grow with depth × steps.

use std::collections::HashMap;

/// One running loop: the REPEAT statement and its iteration (1-based).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(super) struct Frame {
    pub(super) repeat: usize,
    pub(super) iteration: u32,
}

#[derive(Default)]
pub(super) struct LoopStack {
    frames: Vec<Frame>,
    /// Per level, the id of the stack up to it, once asked for; a level
    /// that changes forgets its id (the levels below keep theirs).
    ids: Vec<Option<u32>>,
    /// Ids by (the id of the levels below, the level): equal stacks get
    /// equal ids however they were reached.
    interned: HashMap<(u32, Frame), u32>,
}

impl LoopStack {
    pub(super) fn frames(&self) -> &[Frame] {
        &self.frames
    }

    pub(super) fn last(&self) -> Option<&Frame> {
        self.frames.last()
    }

    pub(super) fn push(&mut self, f: Frame) {
        self.frames.push(f);
        self.ids.push(None);
    }

    pub(super) fn pop(&mut self) -> Option<Frame> {
        self.ids.pop();
        self.frames.pop()
    }

    /// The innermost loop's next iteration.
    pub(super) fn next_iteration(&mut self) {
        if let (Some(f), Some(id)) = (self.frames.last_mut(), self.ids.last_mut()) {
            f.iteration += 1;
            *id = None;
        }
    }

    /// The stack's name: equal for equal stacks, 0 for no loops. Amortised
    /// O(1): each level is named once after each change.
    pub(super) fn id(&mut self) -> u32 {
        let known = self.ids.iter().rposition(Option::is_some).map_or(0, |i| i + 1);
        let mut below = known.checked_sub(1).and_then(|i| self.ids[i]).unwrap_or(0);
        for i in known..self.frames.len() {
            let next = self.interned.len() as u32 + 1;
            below = *self.interned.entry((below, self.frames[i])).or_insert(next);
            self.ids[i] = Some(below);
        }
        below
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(repeat: usize, iteration: u32) -> Frame {
        Frame { repeat, iteration }
    }

    #[test]
    fn equal_stacks_have_equal_names_and_others_do_not() {
        let mut s = LoopStack::default();
        assert_eq!(s.id(), 0);
        s.push(f(1, 1));
        s.push(f(3, 1));
        let a = s.id();
        s.next_iteration();
        let b = s.id();
        assert_ne!(a, b);
        // The same stack reached another way.
        s.pop();
        s.push(f(3, 1));
        assert_eq!(s.id(), a);
        s.pop();
        let outer = s.id();
        assert_ne!(outer, a);
        s.next_iteration();
        s.push(f(3, 1));
        assert_ne!(s.id(), a, "the same inner level in another outer iteration");
        s.pop();
        s.pop();
        assert_eq!(s.id(), 0);
    }
}
