//! The world file: named homogeneous transforms (the paper's world mode),
//! in TOML. Entry: [`load`]. Every problem is a diagnostic pointing into
//! the file; all of them are collected in one pass.

pub(crate) mod bound;
mod define;
pub(crate) mod diagnostics;
pub mod object;
mod value;

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use toml::Spanned;
use toml::de::DeTable;

use crate::diag::{Diagnostic, Diagnostics, codes};
use crate::source::SourceMap;
use crate::span::{FileId, Span};
use crate::suggest::did_you_mean;
use crate::syntax::token::{is_keyword, is_name};
use diagnostics::Skew;
use value::span;

pub use bound::WORKSPACE_MM;

/// How far n, o, a may be from orthonormal: a hand-typed 0.7071 is fine,
/// a wrong sign or a swapped component is not.
pub(crate) const ORTHONORMAL_TOL: f64 = 1e-3;

const TOP_KEYS: &[&str] = &["robot", "frames", "objects", "cell"];

/// The forms a frame can take. A frame gives exactly one, by its keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FormKind {
    PositionRpy,
    Noap,
    Translate,
    Identity,
    Define,
}

impl FormKind {
    const ALL: [FormKind; 5] =
        [FormKind::PositionRpy, FormKind::Noap, FormKind::Translate, FormKind::Identity, FormKind::Define];

    /// As messages name it.
    fn name(self) -> &'static str {
        match self {
            FormKind::PositionRpy => "position + rpy",
            FormKind::Noap => "n, o, a, p",
            FormKind::Translate => "translate",
            FormKind::Identity => "identity",
            FormKind::Define => "define",
        }
    }

    /// Its keys, every one required.
    fn keys(self) -> &'static [&'static str] {
        match self {
            FormKind::PositionRpy => &["position", "rpy"],
            FormKind::Noap => &["n", "o", "a", "p"],
            FormKind::Translate => &["translate"],
            FormKind::Identity => &["identity"],
            FormKind::Define => &["define"],
        }
    }

    /// Every key a frame may have: those of all the forms.
    fn all_keys() -> Vec<&'static str> {
        FormKind::ALL.iter().flat_map(|f| f.keys().iter().copied()).collect()
    }
}

/// The keys of the form `key` belongs to (`"rpy"` → `["position", "rpy"]`),
/// or `None` when no form has it: what an editor of the file needs to
/// replace one form by another.
pub fn form_keys(key: &str) -> Option<&'static [&'static str]> {
    FormKind::ALL.into_iter().map(FormKind::keys).find(|keys| keys.contains(&key))
}

#[derive(Clone, Debug)]
pub struct Frame {
    /// As written in the file.
    pub name: String,
    /// Case-folded, for lookup.
    pub key: String,
    /// The name in the file (the table header).
    pub span: Span,
    pub transform: Isometry3<f64>,
    /// Given as a bare `translate`: an offset to compose with a place
    /// (`PIN1 APPROACH`), not a place itself.
    pub offset: bool,
}

#[derive(Clone, Debug)]
pub struct World {
    pub file: FileId,
    pub robot: Option<(String, Span)>,
    /// In file order.
    pub frames: Vec<Frame>,
    index: HashMap<String, usize>,
    /// The work cell's objects, in file order.
    pub objects: Vec<object::Object>,
    pub cell: object::CellSettings,
}

impl World {
    pub fn get(&self, key: &str) -> Option<&Frame> {
        self.index.get(&crate::name::key(key)).map(|&i| &self.frames[i])
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.frames.iter().map(|f| f.name.as_str())
    }
}

/// A frame before defines are resolved.
enum Form {
    Direct(Isometry3<f64>),
    /// The names composed, each with its span, and the whole value's span;
    /// `true`: halfway between the two names (`a mid b`), not composed.
    Define(Vec<(String, Span)>, Span, bool),
}

struct Pending {
    name: String,
    key: String,
    span: Span,
    form: Option<Form>,
    offset: bool,
}

pub fn load(map: &SourceMap, file: FileId) -> (Option<World>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let text = &map.get(file).text;
    let (root, errors) = DeTable::parse_recoverable(text);
    // Only the first syntax error: TOML's recovery turns one missing `]`
    // into a cascade of errors that are not really there.
    if let Some(e) = errors.into_iter().min_by_key(|e| e.span().map_or(0, |s| s.start)) {
        {
            let message = format!("the world file is not valid TOML: {}", e.message().trim());
            diags.push(crate::toml_syntax::diagnostic(file, text, e.span(), codes::TOML_SYNTAX, message));
        }
        return (None, diags);
    }
    let mut robot = None;
    let mut pending = Vec::new();
    let mut objects = Vec::new();
    let mut cell = object::CellSettings::default();
    for (k, v) in root.get_ref().iter() {
        match k.get_ref().as_ref() {
            "robot" => match value::string(file, v, "robot") {
                Ok(s) => robot = Some((s.to_string(), span(file, v.span()))),
                Err(d) => diags.push(d),
            },
            "frames" => match value::table(file, v, "frames") {
                Ok(t) => pending = frames(file, t, &mut diags),
                Err(d) => diags.push(d),
            },
            "objects" => match value::table(file, v, "objects") {
                Ok(t) => objects = object::pending(file, t, &mut diags),
                Err(d) => diags.push(d),
            },
            "cell" => match value::table(file, v, "cell") {
                Ok(t) => cell = object::settings(file, t, &mut diags),
                Err(d) => diags.push(d),
            },
            other => diags.push(unknown_key(file, k, other, TOP_KEYS, "at the top level of the world file")),
        }
    }
    let frames = define::resolve(pending, &mut diags);
    let objects = object::resolve(file, objects, &frames, &mut diags);
    if diags.has_errors() {
        return (None, diags);
    }
    let index = frames.iter().enumerate().map(|(i, f)| (f.key.clone(), i)).collect();
    (Some(World { file, robot, frames, index, objects, cell }), diags)
}

fn unknown_key(
    file: FileId,
    k: &Spanned<toml::de::DeString<'_>>,
    name: &str,
    allowed: &[&str],
    place: &str,
) -> Diagnostic {
    let nearest = did_you_mean(name, allowed.iter().copied());
    diagnostics::unknown_key(name, span(file, k.span()), allowed, place, nearest)
}

fn frames(file: FileId, table: &DeTable<'_>, diags: &mut Diagnostics) -> Vec<Pending> {
    let mut out: Vec<Pending> = Vec::new();
    let mut seen: HashMap<String, Span> = HashMap::new();
    for (k, v) in table.iter() {
        let name = k.get_ref().to_string();
        let name_span = span(file, k.span());
        let key = crate::name::key(&name);
        if !is_name(&name) {
            diags.push(diagnostics::bad_frame_name(&name, name_span, is_keyword(&name)));
            continue;
        }
        if let Some(first) = seen.get(&key) {
            diags.push(diagnostics::duplicate_frame(&name, name_span, *first));
            continue;
        }
        seen.insert(key.clone(), name_span);
        let (form, offset) = match value::table(file, v, &format!("frames.{name}")) {
            Ok(t) => (form(file, &name, name_span, t, diags), t.get("translate").is_some()),
            Err(d) => {
                diags.push(d);
                (None, false)
            }
        };
        out.push(Pending { name, key, span: name_span, form, offset });
    }
    out
}

fn form(file: FileId, name: &str, name_span: Span, t: &DeTable<'_>, diags: &mut Diagnostics) -> Option<Form> {
    let frame_keys = FormKind::all_keys();
    let mut ok = true;
    for (k, _) in t.iter() {
        if !frame_keys.contains(&k.get_ref().as_ref()) {
            diags.push(unknown_key(file, k, k.get_ref(), &frame_keys, &format!("in frame `{name}`")));
            ok = false;
        }
    }
    if !ok {
        // A misspelt key would only reappear as a missing one.
        return None;
    }
    let get = |key: &str| t.iter().find(|(k, _)| k.get_ref() == key);
    let present: Vec<FormKind> =
        FormKind::ALL.into_iter().filter(|f| f.keys().iter().any(|k| get(k).is_some())).collect();
    let kind = match present[..] {
        [] => {
            diags.push(diagnostics::no_form(name, name_span));
            return None;
        }
        [kind] => kind,
        _ => {
            let forms: Vec<(&str, Option<Span>)> = present
                .iter()
                .map(|form| (form.name(), form.keys().iter().find_map(|k| get(k)).map(|(k, _)| span(file, k.span()))))
                .collect();
            diags.push(diagnostics::two_forms(name, name_span, &forms));
            return None;
        }
    };
    let missing: Vec<&str> = kind.keys().iter().copied().filter(|k| get(k).is_none()).collect();
    if !missing.is_empty() {
        let translate = kind == FormKind::PositionRpy && missing == ["rpy"];
        diags.push(diagnostics::incomplete_form(name, name_span, kind.name(), &missing, translate));
        return None;
    }
    // Every key of `kind` is present: each arm below reads only its own.
    let v = |k: &str| get(k).expect("a key of the frame's form, checked present").1;
    let vec3 = |k: &str, what: &str| value::vec3(file, v(k), k, what).map_err(|d| vec![d]);
    let position = |k: &str| vec3(k, "[x, y, z] in mm").and_then(|n| bound::position(name, k, &n));
    let direction = |k: &str| vec3(k, "[x, y, z]").and_then(|n| bound::direction(name, k, &n));
    let rpy = || vec3("rpy", "[roll, pitch, yaw] in degrees").and_then(|n| bound::angles(name, &n));
    let result: Result<Form, Vec<Diagnostic>> = match kind {
        FormKind::PositionRpy => both(position("position"), rpy()).map(|(p, r)| {
            let rot = Rotation3::from_euler_angles(r[0].to_radians(), r[1].to_radians(), r[2].to_radians());
            Form::Direct(Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot.into()))
        }),
        FormKind::Noap => {
            let (n, o, a, p) = (direction("n"), direction("o"), direction("a"), position("p"));
            both(both(n, o), both(a, p)).and_then(|((n, o), (a, p))| {
                let spans: Vec<Span> = ["n", "o", "a"].iter().map(|k| span(file, v(k).span())).collect();
                let rot = noa(name, name_span, &[n, o, a], &spans).map_err(|d| vec![d])?;
                Ok(Form::Direct(Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot)))
            })
        }
        FormKind::Translate => position("translate").map(|p| Form::Direct(Isometry3::translation(p[0], p[1], p[2]))),
        FormKind::Identity => match value::boolean(file, v("identity"), "identity") {
            Ok(true) => Ok(Form::Direct(Isometry3::identity())),
            Ok(false) => Err(vec![diagnostics::identity_false(span(file, v("identity").span()))]),
            Err(d) => Err(vec![d]),
        },
        FormKind::Define => define::parse(file, v("define")).map_err(|d| vec![d]),
    };
    result.map_err(|ds| diags.extend(ds)).ok()
}

/// Both results, or every error of either.
fn both<A, B>(a: Result<A, Vec<Diagnostic>>, b: Result<B, Vec<Diagnostic>>) -> Result<(A, B), Vec<Diagnostic>> {
    match (a, b) {
        (Ok(a), Ok(b)) => Ok((a, b)),
        (a, b) => Err(a.err().into_iter().chain(b.err()).flatten().collect()),
    }
}

/// Checks n, o, a and returns the nearest rotation.
fn noa(name: &str, name_span: Span, v: &[[f64; 3]], spans: &[Span]) -> Result<UnitQuaternion<f64>, Diagnostic> {
    let [n, o, a] = [0, 1, 2].map(|i| Vector3::from(v[i]));
    let labels = ["n", "o", "a"];
    let mut worst: (f64, Skew, Vec<usize>) = (0.0, Skew::Length(1.0), vec![]);
    for (i, x) in [n, o, a].iter().enumerate() {
        let dev = (x.norm() - 1.0).abs();
        if dev > worst.0 {
            worst = (dev, Skew::Length(x.norm()), vec![i]);
        }
    }
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let d = [n, o, a][i].dot(&[n, o, a][j]);
        if d.abs() > worst.0 {
            worst = (d.abs(), Skew::Dot(d), vec![i, j]);
        }
    }
    if worst.0 > ORTHONORMAL_TOL {
        let at: Vec<(&str, Span)> = worst.2.iter().map(|&i| (labels[i], spans[i])).collect();
        return Err(diagnostics::not_orthonormal(name, name_span, worst.1, &at));
    }
    let handed = n.cross(&o).dot(&a);
    if handed < 0.0 {
        return Err(diagnostics::left_handed(name, name_span, spans[2]));
    }
    let m = Matrix3::from_columns(&[n, o, a]);
    Ok(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_eps(&m, 1e-12, 100, Rotation3::identity())))
}

/// `--emit world`: every frame as position and rotation rows.
pub(crate) fn dump(world: &World) -> String {
    let mut s = String::new();
    if let Some((robot, _)) = &world.robot {
        s.push_str(&format!("robot {robot}\n"));
    }
    for f in &world.frames {
        s.push_str(&format!("frame {}\n{}", f.key, matrix_text(&f.transform)));
    }
    s
}

/// A transform as four rows of the homogeneous matrix, fixed precision,
/// without negative zeros, so dumps are stable across platforms.
pub(crate) fn matrix_text(t: &Isometry3<f64>) -> String {
    let m = t.to_homogeneous();
    let fmt = |x: f64| crate::text::fixed(x, 4);
    let mut s = String::new();
    for r in 0..4 {
        let row: Vec<String> = (0..4).map(|c| format!("{:>10}", fmt(m[(r, c)]))).collect();
        s.push_str(&format!("  {}\n", row.join(" ")));
    }
    s
}
