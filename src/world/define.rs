//! `define = "a b"`: a frame composed of others. Parsed with the other
//! forms; resolved once every frame is read, in any file order.

use std::collections::HashMap;

use nalgebra::Isometry3;
use toml::Spanned;
use toml::de::DeValue;

use super::diagnostics;
use super::value::{self, span};
use super::{Form, Frame, Pending, bound};
use crate::diag::{Diagnostic, Diagnostics};
use crate::name::key;
use crate::span::{FileId, Span};
use crate::suggest::did_you_mean;

pub(super) fn parse(file: FileId, v: &Spanned<DeValue<'_>>) -> Result<Form, Diagnostic> {
    let whole = span(file, v.span());
    let text = v.get_ref().as_str().ok_or_else(|| diagnostics::define_not_string(value::kind(v.get_ref()), whole))?;
    // Names get their own spans when the string is written plainly in
    // quotes, so an unknown name is underlined by itself.
    let inner_start = whole.start as usize + 1;
    let plain = whole.end as usize - whole.start as usize == text.len() + 2;
    let mut names = Vec::new();
    let mut offset = 0;
    for word in text.split_whitespace() {
        let at = text[offset..].find(word).map_or(0, |i| i + offset);
        offset = at + word.len();
        let s = if plain { Span::new(file, inner_start + at..inner_start + at + word.len()) } else { whole };
        names.push((word.to_string(), s));
    }
    // `a mid b`: halfway between two frames, as a MOVE's MID.
    let mids = names.iter().filter(|(n, _)| n.eq_ignore_ascii_case("mid")).count();
    let mid = mids > 0;
    if mid {
        if mids > 1 || names.len() != 3 || !names[1].0.eq_ignore_ascii_case("mid") {
            return Err(diagnostics::define_mid_misplaced(whole));
        }
        names.remove(1);
    }
    if names.is_empty() {
        return Err(diagnostics::define_empty(whole));
    }
    Ok(Form::Define(names, whole, mid))
}

/// Resolves `define`s in any order, without recursion: repeated passes
/// until nothing changes; whatever is left waits on a cycle.
pub(super) fn resolve(pending: Vec<Pending>, diags: &mut Diagnostics) -> Vec<Frame> {
    let index: HashMap<String, usize> = pending.iter().enumerate().map(|(i, p)| (p.key.clone(), i)).collect();
    let mut done: Vec<Option<Isometry3<f64>>> = vec![None; pending.len()];
    let mut broken = vec![false; pending.len()];
    for (i, p) in pending.iter().enumerate() {
        match &p.form {
            Some(Form::Direct(t)) => done[i] = Some(*t),
            None => broken[i] = true,
            Some(Form::Define(names, ..)) => {
                // A frame composed of itself: a cycle of one, said as such.
                let own: Vec<Span> = names.iter().filter(|(n, _)| key(n) == p.key).map(|(_, s)| *s).collect();
                if !own.is_empty() {
                    diags.push(diagnostics::self_cycle(&p.name, &own));
                    broken[i] = true;
                }
                for (n, s) in names {
                    if !index.contains_key(&key(n)) {
                        // Not the frame itself: it cannot be what was meant.
                        let others = pending.iter().filter(|o| o.key != p.key).map(|o| o.name.as_str());
                        let help = did_you_mean(n, others);
                        diags.push(diagnostics::define_unknown(&p.name, n, *s, p.span, help));
                        broken[i] = true;
                    }
                }
            }
        }
    }
    let deps = |i: usize| -> Vec<usize> {
        match &pending[i].form {
            Some(Form::Define(names, ..)) => names.iter().filter_map(|(n, _)| index.get(&key(n)).copied()).collect(),
            _ => Vec::new(),
        }
    };
    // In dependency order (Kahn's): each frame once, when the last frame
    // it is composed of is settled; linear in the frames and their names.
    let mut users: Vec<Vec<usize>> = vec![Vec::new(); pending.len()];
    let mut waiting = vec![0usize; pending.len()];
    for (i, user_waiting) in waiting.iter_mut().enumerate() {
        if done[i].is_none() && !broken[i] {
            for d in deps(i) {
                users[d].push(i);
                *user_waiting += 1;
            }
        }
    }
    let mut settled: Vec<usize> = (0..pending.len()).filter(|&i| done[i].is_some() || broken[i]).collect();
    while let Some(x) = settled.pop() {
        for u in std::mem::take(&mut users[x]) {
            if done[u].is_some() || broken[u] {
                continue;
            }
            if broken[x] {
                broken[u] = true;
                settled.push(u);
                continue;
            }
            waiting[u] -= 1;
            if waiting[u] > 0 {
                continue;
            }
            let parts: Vec<Isometry3<f64>> = deps(u).iter().map(|&d| done[d].expect("settled before")).collect();
            let t = match &pending[u].form {
                Some(Form::Define(names, whole, true)) => match crate::geom::midpoint(&parts[0], &parts[1]) {
                    Some(t) => t,
                    None => {
                        diags.push(mid_ambiguous(&pending[u].name, names, *whole));
                        broken[u] = true;
                        settled.push(u);
                        continue;
                    }
                },
                _ => parts.iter().fold(Isometry3::identity(), |acc, t| acc * t),
            };
            // Checked here, so that no chain of defines can double its way
            // to an overflow.
            if bound::within(&t) {
                done[u] = Some(t);
            } else {
                if let Some(Form::Define(names, whole, _)) = &pending[u].form {
                    diags.push(bound::define_beyond(&pending[u].name, names, *whole, &t));
                }
                broken[u] = true;
            }
            settled.push(u);
        }
    }
    // What is left lies on or behind a cycle: walk to it and report it once.
    let mut reported = vec![false; pending.len()];
    for start in 0..pending.len() {
        if done[start].is_some() || broken[start] || reported[start] {
            continue;
        }
        let mut path = vec![start];
        let cycle = loop {
            let cur = *path.last().expect("non-empty");
            let next = deps(cur).into_iter().find(|&d| done[d].is_none()).expect("an unresolved define waits on one");
            if let Some(pos) = path.iter().position(|&p| p == next) {
                break Some(path[pos..].to_vec());
            }
            // Behind a cycle already reported: walked once, not again.
            if reported[next] {
                break None;
            }
            path.push(next);
        };
        let Some(cycle) = cycle else {
            for &c in &path {
                reported[c] = true;
            }
            continue;
        };
        for &c in &path {
            reported[c] = true;
        }
        if cycle.iter().any(|&c| broken[c]) {
            continue;
        }
        for &c in &cycle {
            broken[c] = true;
        }
        let names: Vec<&str> = cycle.iter().chain(cycle.first()).map(|&c| pending[c].name.as_str()).collect();
        let defines: Vec<(&str, Span)> = cycle
            .iter()
            .filter_map(|&c| match &pending[c].form {
                Some(Form::Define(_, s, _)) => Some((pending[c].name.as_str(), *s)),
                _ => None,
            })
            .collect();
        diags.push(diagnostics::define_cycle(&names, &defines));
    }
    pending
        .into_iter()
        .zip(done)
        .filter_map(|(p, t)| {
            t.map(|transform| Frame { name: p.name, key: p.key, span: p.span, transform, offset: p.offset })
        })
        .collect()
}

fn mid_ambiguous(name: &str, names: &[(String, Span)], whole: Span) -> Diagnostic {
    diagnostics::mid_ambiguous(name, &names[0].0, &names[1].0, whole)
}
