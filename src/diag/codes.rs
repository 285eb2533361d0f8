//! Every diagnostic code: its one-line meaning, kept forever, and its
//! documentation, `codes/CODE.md` beside this file (what it means, a
//! failing example, the fix). The documentation is included in the binary
//! for `rhino explain` and the language server's hover, and a code without
//! its file does not compile.
//!
//! E00xx input, E01xx syntax, E02xx control flow, E03xx world file,
//! E04xx resolving poses, E05xx robot profile, E06xx motion and cell,
//! W... warnings.

/// One code of the table. Two are equal when their codes are: the code
/// is the identity, the rest is what it says.
#[derive(Clone, Copy, Debug)]
pub struct Code {
    /// `E0605`: what a diagnostic carries and `rhino explain` takes.
    pub code: &'static str,
    /// The one-line meaning.
    pub meaning: &'static str,
    /// Markdown: a paragraph, `## Example` (the files, and the command when
    /// it is not `rhino check example.rpl`), `## Fix`.
    pub doc: &'static str,
}

impl PartialEq for Code {
    fn eq(&self, other: &Code) -> bool {
        self.code == other.code
    }
}

impl Eq for Code {}

impl std::hash::Hash for Code {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.code.hash(state);
    }
}

/// Written as its code, `E0605`, in text as in JSON.
impl std::fmt::Display for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.code)
    }
}

impl serde::Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.code)
    }
}

impl Code {
    /// Whether it is one of the codes of a range, `E01` for the syntax's.
    pub fn is_in(&self, range: &str) -> bool {
        self.code.starts_with(range)
    }

    /// The whole explanation, as `rhino explain` prints it and the
    /// language server shows it: a heading line, then the documentation.
    pub fn explanation(&self) -> String {
        format!("# {}: {}\n\n{}", self.code, self.meaning, self.doc.trim_end())
    }
}

macro_rules! codes {
    ($($name:ident = $code:literal : $what:literal;)*) => {
        $(pub const $name: &Code = &Code {
            code: $code,
            meaning: $what,
            doc: include_str!(concat!("codes/", $code, ".md")),
        };)*
        /// Every code, in order.
        pub const ALL: &[Code] = &[$(*$name),*];
    };
}

codes! {
    NOT_UTF8 = "E0001": "a file is not UTF-8 text";
    NO_WORLD = "E0002": "a program that moves has no world file";
    PAGE_TOO_LONG = "E0003": "a simulator page would hold more samples than one page holds";
    PAGE_WINDOW = "E0004": "the samples asked of a simulator page are not within the motion";
    UNEXPECTED_CHAR = "E0101": "a character that is not part of the language";
    UNEXPECTED_TOKEN = "E0102": "a statement is not of the form the grammar allows";
    NUMBER_RANGE = "E0103": "a number is too large";
    NEGATIVE = "E0104": "a count or amount is negative";
    LABEL_ALONE = "E0105": "a label labels no statement";
    MIXED_NUMBERING = "E0201": "some statements are numbered and others are not";
    NUMBER_ORDER = "E0202": "statement numbers do not strictly increase";
    DUPLICATE_LABEL = "E0203": "a label is defined twice";
    AGAIN_WITHOUT_REPEAT = "E0204": "AGAIN closes no REPEAT";
    REPEAT_WITHOUT_AGAIN = "E0205": "REPEAT has no AGAIN";
    UNKNOWN_LINE = "E0206": "JUMP to a statement number that does not exist";
    UNKNOWN_LABEL = "E0207": "JUMP to a label that does not exist";
    JUMP_INTO_LOOP = "E0208": "JUMP into a REPEAT body from outside it";
    TOO_LONG = "E0209": "the unrolled program exceeds the operation limit";
    EMPTY_CYCLE = "E0210": "an endless cycle that performs no action";
    TOML_SYNTAX = "E0301": "the world file is not valid TOML";
    UNKNOWN_KEY = "E0302": "a key the world file does not define";
    TWO_FORMS = "E0303": "a frame is given in more than one form";
    NO_FORM = "E0304": "a frame is given in no form";
    BAD_VALUE = "E0305": "a world value has the wrong type or length";
    NOT_ORTHONORMAL = "E0306": "n, o, a are not orthonormal";
    LEFT_HANDED = "E0307": "n, o, a are not right-handed";
    DEFINE_UNKNOWN = "E0308": "a define names an unknown frame";
    DEFINE_CYCLE = "E0309": "defines refer to each other in a cycle";
    DUPLICATE_FRAME = "E0310": "two frames have the same name (names ignore case)";
    BAD_FRAME_NAME = "E0311": "a frame name is not a valid program name";
    INCOMPLETE_FORM = "E0312": "a frame form is missing one of its keys";
    WORLD_BOUND = "E0313": "a world number is not finite, or a frame's position is beyond the workspace bound";
    OBJECT_SHAPE = "E0314": "an object's shape is unknown, lacks a key it needs or has one it does not take";
    OBJECT_SIZE = "E0315": "an object's size, or a cell setting, is not a positive finite number";
    OBJECT_FRAME = "E0316": "an object is placed, or grasped, at a frame the world file does not define";
    OBJECT_OVERLAP = "E0317": "two objects overlap where they start, or one is sunk into the table";
    OBJECT_HOLE = "E0318": "a hole that does not fit its box";
    UNKNOWN_FRAME = "E0401": "a MOVE names a frame the world file does not define";
    MID_AMBIGUOUS = "E0402": "the halfway orientation of MID is not unique";
    POSE_BOUND = "E0403": "a MOVE's pose is not finite or lies beyond the workspace bound";
    PROFILE_SCHEMA = "E0501": "the robot profile is not valid TOML or has a wrong field";
    PROFILE_JOINTS = "E0502": "the robot profile does not have five joints";
    PROFILE_MOTOR = "E0503": "a motor letter is unknown, repeated or has no motor entry";
    PROFILE_COUPLING = "E0504": "a coupling row does not have one entry per joint";
    PROFILE_CHUNK = "E0505": "max_counts_per_command is not within 1..=95";
    PROFILE_RANGE = "E0506": "a minimum is greater than its maximum";
    PROFILE_POSITIVE = "E0507": "a rate or amount that must be positive is not";
    PROFILE_CONTROLLER = "E0508": "controller settings the Mark III does not have";
    UNKNOWN_ROBOT = "E0509": "the world file names a robot profile that does not exist or cannot be read";
    PROFILE_REFERENCE = "E0510": "the reference position lies outside a limit";
    PROFILE_SHAPE = "E0511": "the arm is not of the shape the closed-form IK solves";
    PROFILE_LINK_FRAME = "E0512": "a link's shape moves with a frame the arm does not have";
    OUT_OF_REACH = "E0601": "a MOVE's pose is beyond the arm's reach";
    ORIENTATION = "E0602": "a MOVE's orientation is one the five-axis arm cannot take";
    LINK_LIMIT = "E0603": "a MOVE needs a link angle outside the link's range";
    MOTOR_LIMIT = "E0604": "a MOVE needs motor counts outside the motor's range";
    BELOW_TABLE = "E0605": "a point of the arm goes below the table (z < 0)";
    CLOSE_TOO_FAR = "E0606": "CLOSE beyond the gripper's largest close amount";
    CYCLE_UNSETTLED = "E0607": "a cycling program's motion does not repeat";
    LINE_REACH = "E0608": "a MOVES line leaves the arm's reach";
    LINE_ORIENTATION = "E0609": "a MOVES line's orientations leave the five-axis arm's vertical plane";
    LINE_LIMIT = "E0610": "a MOVES line needs a link angle or motor count outside its range";
    LINE_CONFIG = "E0611": "a MOVES line would change the arm's configuration or spin its waist";
    LINE_HALF_TURN = "E0612": "a MOVES between orientations half a turn apart";
    COLLISION = "E0613": "a link, a finger or a carried part touches an object or the table during a motion";
    LINE_TOLERANCE = "E0614": "a MOVES line cannot be held within its tolerance at the arm's counts";
    EXECUTED_LIMIT = "E0615": "a link leaves its range between two samples, as the controller runs the motors";
    SQUEEZE = "E0616": "a CLOSE closes the fingers past the part they take";
    GRASP_PUSH = "E0617": "a finger presses into the part a CLOSE takes, deeper than the world file allows, before the CLOSE";
    MISSING_END = "W0201": "the program runs off its end without END";
    UNREACHABLE = "W0202": "statements that never run";
    ROBOT_MISMATCH = "W0501": "the world file names another robot than the profile in use";
    SINGULAR = "W0601": "the wrist is on the base axis: the waist angle is kept";
    CONFIG_CHANGE = "W0602": "the arm changes configuration between two moves";
    IDLE_CYCLE = "W0603": "a cycle that moves nothing after its first pass";
    CLEARANCE = "W0604": "a link passes an object nearer than the cell's clearance";
    GRIPS_NOTHING = "W0605": "a CLOSE takes no movable object";
    FLOATING = "W0606": "a part released where nothing holds it up";
    CELL_UNSETTLED = "W0607": "a cycle whose passes keep leaving the parts otherwise than they found them";
}

/// The code named `name` (case ignored: `e0605` is `E0605`).
pub fn find(name: &str) -> Option<&'static Code> {
    ALL.iter().find(|c| c.code.eq_ignore_ascii_case(name.trim()))
}

/// The codes nearest to a name that is none (`E0650`: `E0605`), nearest
/// first; none when no code is near.
pub fn nearest(name: &str) -> Vec<&'static str> {
    crate::suggest::nearest(name.trim(), ALL.iter().map(|c| c.code), 5)
}

/// Every code with its meaning, a line each, for `rhino explain` and the
/// man page.
pub fn listing() -> String {
    ALL.iter().map(|c| format!("{}  {}\n", c.code, c.meaning)).collect()
}
