//! Errors for bad input: each variant carries the numbers that explain it.
//!
//! A plan that is malformed, inconsistent or asks the robot for a pose it cannot take is a
//! [`PlanError`], split by the stage that refuses it: [`InputError`] (the plan's text and
//! values), [`WalkError`] (planning), [`ExportError`] (the firmware format), [`FrontierError`]
//! (the search bracket), each joined into [`PlanError`] by `From`. An error about a field names
//! it by a typed [`FieldPath`]. A plan that runs but whose ZMP leaves the support area is *not* an error: that
//! outcome is reported in [`crate::walk::Metrics`] and [`crate::verify::Verification`].

use std::borrow::Cow;
use std::fmt;
use thiserror::Error;

/// Shows a number plainly in the usual range and in exponent form when very large or small, so
/// that `1e300` stays one short token in a message.
pub(crate) struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e9).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// `text` with control characters escaped (`\n` → `\\n`), so that a key or value quoted from
/// the input keeps an error message on one line.
pub(crate) fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A field as a message names it, in the user's words (issue 27): its label from the schema
/// (`thigh length (knee to hip), l2`), a footprint's field by the footprint's number from 1
/// (`footprint 4, x (forward)`), a joint's setting by the joint (`right knee zero`), a pair of
/// joint limits by its joint (`knee limits`), else its last key in words. The path itself is
/// the error's [`PlanError::field`]: the page shows it on hover, the CLI after the message.
struct Named<'a>(&'a FieldPath);

impl fmt::Display for Named<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // A joint's own setting: the joint, then the setting's label where the schema has it
        // (`robot.servo`'s, [`schema_field`]).
        if let [
            ..,
            Segment::Key(joints),
            Segment::Key(joint),
            Segment::Key(setting),
        ] = self.0.segments()
            && joints == "joints"
        {
            let setting = schema_field(self.0).map_or_else(|| words(setting), |s| s.label.into());
            return write!(f, "{} {setting}", crate::kinematics::joint_words(joint));
        }
        if let Some(s) = schema_field(self.0).filter(|s| !is_limit_pair(self.0, s)) {
            return f.write_str(s.label);
        }
        let key = |s: &Segment| match s {
            Segment::Key(k) => Some(k.to_string()),
            Segment::Index(_) => None,
        };
        match self.0.segments() {
            [Segment::Key(k), Segment::Index(i)] if k == "footprints" => write!(f, "{}", Foot(*i)),
            [Segment::Key(k), Segment::Index(i), Segment::Key(field)] if k == "footprints" => {
                write!(f, "{}, {}", Foot(*i), footprint_words(field))
            }
            [.., Segment::Key(j), Segment::Key(k)] if j == "joint_limits_rad" => {
                write!(f, "{} limits", crate::kinematics::joint_words(k))
            }
            [.., Segment::Key(joints), Segment::Key(joint)] if joints == "joints" => {
                f.write_str(&crate::kinematics::joint_words(joint))
            }
            [.., last] => f.write_str(&key(last).map_or_else(|| "value".into(), |k| words(&k))),
            [] => f.write_str("the plan"),
        }
    }
}

/// Whether `path` is a pair of joint limits (`robot.joint_limits_rad.knee`), which the schema
/// finds by its lower limit (`s`).
fn is_limit_pair(path: &FieldPath, s: &crate::plan::schema::Field) -> bool {
    s.path.ends_with(".0") && matches!(path.segments().last(), Some(Segment::Key(_)))
}

/// A key in words: its unit's suffix dropped, underscores as spaces (`max_pelvis_tilt_rad` →
/// `max pelvis tilt`).
fn words(key: &str) -> String {
    let bare = UNIT_SUFFIXES
        .iter()
        .find_map(|(suffix, _)| key.strip_suffix(suffix))
        .unwrap_or(key);
    bare.replace('_', " ")
}

/// A footprint's field in words.
fn footprint_words(key: &str) -> String {
    match key {
        "x_m" => "x (forward)".into(),
        "y_m" => "y (left)".into(),
        "yaw_rad" => "heading".into(),
        other => words(other),
    }
}

/// A footprint as messages name it: by its number from 1, as the top view labels it
/// (`footprint 1` is `footprints[0]`).
struct Foot(usize);

impl fmt::Display for Foot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "footprint {}", self.0 + 1)
    }
}

/// A joint as messages name it (`the right knee` for `r_knee`).
struct Joint<'a>(&'a str);

impl fmt::Display for Joint<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the {}", crate::kinematics::joint_words(self.0))
    }
}

/// A field of the schema by its label (`Label("robot.ankle_height_m")` is `ankle height`).
struct Label(&'static str);

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(crate::plan::schema::field(self.0).map_or(self.0, |s| s.label))
    }
}

/// The schema row of a path; a joint-limit pair (`robot.joint_limits_rad.knee`) by its lower one.
/// A joint's servo override (`robot.servo.joints.r_knee.stall_torque_nm`) by the setting it
/// overrides (`robot.servo.stall_torque_nm`): its label, unit and range.
fn schema_field(path: &FieldPath) -> Option<&'static crate::plan::schema::Field> {
    use crate::plan::schema::field;
    if let [
        Segment::Key(robot),
        Segment::Key(servo),
        Segment::Key(joints),
        Segment::Key(_),
        Segment::Key(setting),
    ] = path.segments()
        && robot == "robot"
        && servo == "servo"
        && joints == "joints"
    {
        return field(&format!("robot.servo.{setting}"));
    }
    let text = path.to_string().replace('[', ".").replace(']', "");
    field(&text).or_else(|| field(&format!("{text}.0")))
}

/// The units a key's name ends in, the longest suffix first (`_rad_s` before `_s`).
const UNIT_SUFFIXES: [(&str, &str); 6] = [
    ("_rad_s", "rad/s"),
    ("_nm", "N·m"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_s", "s"),
];

/// The unit of a path: the schema's, else the one its name ends in ([`UNIT_SUFFIXES`]).
fn unit_of(path: &FieldPath) -> &'static str {
    if let Some(f) = schema_field(path) {
        return f.unit;
    }
    let text = path.to_string();
    UNIT_SUFFIXES
        .iter()
        .find(|(suffix, _)| text.ends_with(suffix))
        .map_or("", |(_, unit)| unit)
}

/// What a number must be, in words with its unit: the schema's range for a field the schema has
/// (`must be more than 0 m and at most 100 m`), else `fallback` (a bound and whether it is
/// exclusive, with an optional upper bound).
struct Rule<'a> {
    field: &'a FieldPath,
    min: Option<f64>,
    min_exclusive: bool,
    max: Option<f64>,
}

impl Rule<'_> {
    fn new(field: &FieldPath, min: Option<f64>, min_exclusive: bool, max: Option<f64>) -> Rule<'_> {
        match schema_field(field) {
            Some(s) if s.range.min.is_some() || s.range.max.is_some() => Rule {
                field,
                min: s.range.min,
                min_exclusive: s.range.min_exclusive,
                max: s.range.max,
            },
            _ => Rule {
                field,
                min,
                min_exclusive,
                max: max.filter(|m| m.is_finite()),
            },
        }
    }
}

impl fmt::Display for Rule<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unit = unit_of(self.field);
        let u = |v: f64| Quantity(v, unit);
        match (self.min.filter(|m| m.is_finite()), self.max) {
            (Some(lo), Some(hi)) if self.min_exclusive => {
                write!(f, "must be more than {} and at most {}", u(lo), u(hi))
            }
            (Some(lo), Some(hi)) => write!(f, "must be between {} and {}", u(lo), u(hi)),
            (Some(lo), None) if self.min_exclusive => write!(f, "must be more than {}", u(lo)),
            (Some(lo), None) => write!(f, "must be {} or more", u(lo)),
            (None, Some(hi)) => write!(f, "must be at most {}", u(hi)),
            (None, None) => write!(f, "must be a number"),
        }
    }
}

/// A number with its unit (`0.005 m`, `3`).
struct Quantity(f64, &'static str);

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.1 {
            "" => write!(f, "{}", Num(self.0)),
            unit => write!(f, "{} {unit}", Num(self.0)),
        }
    }
}

/// What a field holds, as the message about it left empty (`null`) says: read from what
/// serde expected there ([`Holds::expected`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Holds {
    Number,
    /// A group of settings, a JSON object (`robot`, `export.servo.joints`).
    Object,
    /// A list (the footprints).
    List,
    /// A `[lower, upper]` pair of numbers (a joint's limits).
    Pair,
    /// `true` or `false`.
    Boolean,
    /// A name from a list (`controller.kind`, a footprint's `side`) or the `format` string.
    Name,
}

impl Holds {
    /// The kind of value serde's message "invalid type: null, expected …" names (`f64`,
    /// `struct Robot`, `a sequence`, `an array of length 2`, `a boolean`, `a string`).
    pub fn expected(expected: &str) -> Holds {
        let starts = |p: &str| expected.starts_with(p);
        if starts("struct ") || starts("an object") {
            Holds::Object
        } else if starts("a sequence") {
            Holds::List
        } else if starts("an array") {
            Holds::Pair
        } else if starts("a boolean") {
            Holds::Boolean
        } else if starts("a string") {
            Holds::Name
        } else {
            Holds::Number
        }
    }
}

/// The message of a field left empty: what it holds and what to write there.
struct Emptied<'a>(&'a FieldPath, Holds);

impl fmt::Display for Emptied<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let field = self.0;
        write!(f, "{} is empty; ", Named(field))?;
        match self.1 {
            Holds::Number => write!(
                f,
                "type a number, which {}",
                Rule::new(field, None, false, None)
            ),
            // A footprint is the one object of the plan that has no defaults.
            Holds::Object if field.segments().len() == 2 && field.footprint_index().is_some() => {
                f.write_str("it is a footprint, {\"side\": \"left\", \"x_m\": 0, \"y_m\": 0.04}")
            }
            Holds::Object => f.write_str(
                "it is a group of settings, an object { … } (write {} for the defaults, or leave it out)",
            ),
            Holds::List => f.write_str(
                "it is a list of footprints, [{\"side\": \"left\", \"x_m\": 0, \"y_m\": 0.04}, …], at least 2",
            ),
            Holds::Pair => f.write_str("it is a pair of numbers, [lower, upper]"),
            Holds::Boolean => f.write_str("it is true or false"),
            Holds::Name => match options(field) {
                [] => f.write_str("it is a name in quotes"),
                [one] => write!(f, "it is the name \"{one}\""),
                names => {
                    f.write_str("it is one of the names")?;
                    for (i, n) in names.iter().enumerate() {
                        let sep = if i == 0 { " " } else { ", " };
                        write!(f, "{sep}\"{n}\"")?;
                    }
                    Ok(())
                }
            },
        }
    }
}

/// The names a field of names takes: the schema's options, a footprint's sides, the format.
fn options(field: &FieldPath) -> &'static [&'static str] {
    if let Some(f) = schema_field(field) {
        return f.options;
    }
    match field.segments().last() {
        Some(Segment::Key(k)) if k == "side" => &["left", "right"],
        Some(Segment::Key(k)) if k == "format" => &[crate::plan::FORMAT],
        _ => &[],
    }
}

/// Where in the plan an error is: the path of a field, typed (`robot`, `joint_limits_rad`,
/// `knee`; `footprints`, 3, `x_m`). Shown as `robot.joint_limits_rad.knee`, `footprints[3].x_m`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldPath(Vec<Segment>);

/// One step of a [`FieldPath`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    Key(Cow<'static, str>),
    Index(usize),
}

impl FieldPath {
    /// A path from its text: keys joined by `.`, array indices as `[3]` or as a key that is a
    /// number (`footprints[3].x_m`, `robot.joint_limits_rad.knee.0`).
    pub fn new(text: &'static str) -> FieldPath {
        let mut segments = Vec::new();
        for part in text.split('.') {
            let mut pieces = part.split('[');
            let key = pieces.next().unwrap_or_default();
            match key.parse() {
                Ok(i) => segments.push(Segment::Index(i)),
                Err(_) => segments.push(Segment::Key(Cow::Borrowed(key))),
            }
            for index in pieces {
                let index = index.trim_end_matches(']');
                match index.parse() {
                    Ok(i) => segments.push(Segment::Index(i)),
                    Err(_) => segments.push(Segment::Key(Cow::Borrowed(index))),
                }
            }
        }
        FieldPath(segments)
    }

    /// The whole plan (shown as `.`).
    pub fn root() -> FieldPath {
        FieldPath(Vec::new())
    }

    /// `footprints[index].key`.
    pub fn footprint(index: usize, key: &'static str) -> FieldPath {
        FieldPath(vec![
            Segment::Key(Cow::Borrowed("footprints")),
            Segment::Index(index),
            Segment::Key(Cow::Borrowed(key)),
        ])
    }

    /// This path with `key` after it.
    pub fn key(mut self, key: impl Into<Cow<'static, str>>) -> FieldPath {
        self.0.push(Segment::Key(key.into()));
        self
    }

    pub fn segments(&self) -> &[Segment] {
        &self.0
    }

    /// The footprint this path is in (`3` for `footprints[3].x_m`).
    pub fn footprint_index(&self) -> Option<usize> {
        match self.0.as_slice() {
            [Segment::Key(k), Segment::Index(i), ..] if k == "footprints" => Some(*i),
            _ => None,
        }
    }
}

impl From<&'static str> for FieldPath {
    fn from(dotted: &'static str) -> FieldPath {
        FieldPath::new(dotted)
    }
}

/// A path compares with its text (`path == "robot.shank_m"`).
impl PartialEq<str> for FieldPath {
    fn eq(&self, other: &str) -> bool {
        let text = self.to_string();
        text == other
    }
}

impl PartialEq<&str> for FieldPath {
    fn eq(&self, other: &&str) -> bool {
        self == *other
    }
}

impl From<Vec<Segment>> for FieldPath {
    fn from(segments: Vec<Segment>) -> FieldPath {
        FieldPath(segments)
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str(".");
        }
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) if i == 0 => f.write_str(k)?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// Why a plan was refused, by the stage that refused it. The `Display` text is one line naming
/// the field or footprint and the value; it is what the CLI prints and what the page shows.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Walk(#[from] WalkError),
    #[error(transparent)]
    Export(#[from] ExportError),
    #[error(transparent)]
    Frontier(#[from] FrontierError),
}

/// The plan's text or values are bad: found before planning ([`crate::Plan::from_json`],
/// [`crate::Plan::validate`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// The text is not valid JSON for a plan (syntax, truncation, wrong type, unknown field).
    #[error("plan JSON: {path}: {message} (line {line}, column {column})")]
    Json {
        path: FieldPath,
        message: String,
        line: usize,
        column: usize,
    },
    /// `format` is not the one this version reads.
    #[error("format: expected \"{expected}\", found \"{}\"", one_line(.found))]
    Format {
        expected: &'static str,
        found: String,
    },
    /// The text is JSON but not an object (`{ … }`), which a plan is.
    #[error("plan JSON: a plan is a JSON object {{ … }}, and this text holds {found}")]
    NotAnObject { found: &'static str },
    /// A field the page or the JSON left empty (`null`) where the plan needs a value; `holds`
    /// is what the field is.
    #[error("{}", Emptied(.field, *.holds))]
    Empty { field: FieldPath, holds: Holds },
    /// A number is NaN or infinite.
    #[error("{} must be a finite number, got {}", Named(.field), Num(*.value))]
    NotFinite { field: FieldPath, value: f64 },
    /// A length, time, weight or mass that must be strictly positive is not.
    #[error("{} {}, got {}", Named(.field), Rule::new(.field, Some(0.0), true, None), Num(*.value))]
    NotPositive { field: FieldPath, value: f64 },
    /// A quantity that may be zero but not negative is negative.
    #[error("{} {}, got {}", Named(.field), Rule::new(.field, Some(0.0), false, None), Num(*.value))]
    Negative { field: FieldPath, value: f64 },
    /// A number outside the range this field allows.
    #[error("{} {}, got {}", Named(.field), Rule::new(.field, Some(*.min), false, Some(*.max)), Num(*.value))]
    OutOfRange {
        field: FieldPath,
        value: f64,
        min: f64,
        max: f64,
    },
    /// A limit pair is empty.
    #[error("{}: the lower limit {} must be below the upper limit {}", Named(.field), Num(*.min), Num(*.max))]
    EmptyRange {
        field: FieldPath,
        min: f64,
        max: f64,
    },
    /// The pelvis is not above the ankle joints.
    #[error("{} {} m must be above the {} {} m", Label("robot.com_height_m"), Num(*.com_height_m), Label("robot.ankle_height_m"), Num(*.ankle_height_m))]
    ComBelowAnkle {
        com_height_m: f64,
        ankle_height_m: f64,
    },
    /// `export_period_s` is not an integer multiple of `dt_s`.
    #[error("{} {} s is not a whole number of {} steps of {} s", Label("timing.export_period_s"), Num(*.export_period_s), Label("timing.dt_s"), Num(*.dt_s))]
    ExportPeriod { export_period_s: f64, dt_s: f64 },
    /// `export_period_s` is not an integer multiple of the physics step `sim.dt_s`.
    #[error("{} {} s does not divide the {} {} s", Label("sim.dt_s"), Num(*.dt_s), Label("timing.export_period_s"), Num(*.export_period_s))]
    SimStep { export_period_s: f64, dt_s: f64 },
    /// A servo's rotor inertia is below the least armature the physics replay steps
    /// ([`crate::body::MIN_ARMATURE_KG_M2`]); `joint` is the first such joint.
    #[error("{}: {} kg·m² on {} is below {} kg·m², the least rotor inertia the physics replay steps", Named(.field), Num(*.value), Joint(.joint), Num(*.limit))]
    SimArmature {
        field: FieldPath,
        joint: &'static str,
        value: f64,
        limit: f64,
    },
    /// The physics replay would need more steps than it allows.
    #[error("{}: the replay needs {} physics steps (settle {} s + walk {} s at {} s), more than the {limit} it takes", Label("sim.dt_s"), Num(*.steps), Num(*.settle_s), Num(*.duration_s), Num(*.dt_s))]
    TooManySimSteps {
        steps: f64,
        settle_s: f64,
        duration_s: f64,
        dt_s: f64,
        limit: usize,
    },
    /// The walk would need more samples than the planner allows.
    #[error("the walk needs {} samples (its {} s at a {} of {} s), more than the {limit} the planner takes", Num(*.samples), Num(*.duration_s), Label("timing.dt_s"), Num(*.dt_s))]
    TooManySamples {
        samples: f64,
        duration_s: f64,
        dt_s: f64,
        limit: usize,
    },
    /// Fewer footprints than the initial stance needs.
    #[error("footprints: a plan needs at least 2 (the initial stance), and this one has {count}")]
    TooFewFootprints { count: usize },
    /// More footprints than the planner allows.
    #[error("footprints: {count}, more than the {limit} a plan takes")]
    TooManyFootprints { count: usize, limit: usize },
    /// Two consecutive footprints are on the same side.
    #[error(
        "{}: a {side} foot after the {side} foot of {}; left and right must alternate", Foot(*.index), Foot(*.previous)
    )]
    SidesNotAlternating {
        index: usize,
        previous: usize,
        side: &'static str,
    },
    /// In a stance (two consecutive footprints) the left sole is not left of the right sole.
    #[error("{} (left, y {} m) must be left of {} (right, y {} m) by at least the foot width {} m (the soles would overlap)", Foot(*.left), Num(*.left_y_m), Foot(*.right), Num(*.right_y_m), Num(*.min_gap_m))]
    FeetCrossed {
        left: usize,
        right: usize,
        left_y_m: f64,
        right_y_m: f64,
        min_gap_m: f64,
    },
    /// A servo map's `sign` is neither 1 nor −1.
    #[error("{}: must be 1 or -1, got {value}", Named(.field))]
    ServoSign { field: FieldPath, value: i8 },
    /// A footprint is turned (`yaw_rad` not 0) on a robot without hip yaw joints.
    #[error("{}: a heading of {} rad turns the sole, which needs hip yaw joints, and the robot has none (without them, 10 joints, it cannot turn its feet)", Foot(*.footprint), Num(*.yaw_rad))]
    YawWithoutHipYaw { footprint: usize, yaw_rad: f64 },
    /// A per-joint servo setting names a joint the robot does not have (a hip yaw, with
    /// `robot.hip_yaw` false).
    #[error("{}: the robot has no such joint (it has no hip yaw joints)", Named(.field))]
    AbsentJoint {
        field: FieldPath,
        joint: &'static str,
    },
    /// The two soles of a stance (consecutive footprints) overlap.
    #[error(
        "{} and {} (a stance): the soles overlap by {depth_m:.4} m; move or turn them apart", Foot(*.a), Foot(*.b)
    )]
    SolesOverlap { a: usize, b: usize, depth_m: f64 },
    /// The swinging sole passes through the sole of the stance foot it steps past.
    #[error("the step from {} to {}: the swinging sole passes through the sole on {} (overlap {depth_m:.4} m at {:.0} % of the step); move or turn them apart", Foot(*.from), Foot(*.to), Foot(*.stance), 100.0 * .progress)]
    SwingCollision {
        from: usize,
        to: usize,
        stance: usize,
        /// The deepest overlap along the path \[m\], and where: the step's progress in [0, 1].
        depth_m: f64,
        progress: f64,
    },
    /// In a stance the soles' headings differ so much that the hip yaw (half the difference:
    /// the pelvis turns to the mean heading) leaves its limit.
    #[error("{}: its heading differs from {}'s by {relative_rad:.4} rad, which turns the hip yaws by ±{:.4} rad, outside their limit [{}, {}] rad", Foot(*.footprint), Foot(*.previous), .relative_rad.abs() / 2.0, Num(*.min_rad), Num(*.max_rad))]
    HipYawLimit {
        footprint: usize,
        previous: usize,
        relative_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
}

/// The plan is valid but the robot cannot walk it: found while planning ([`crate::walk::plan`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WalkError {
    /// The robot cannot stand at t = 0: the hips at the COM height are further above the ankles
    /// than the legs reach (or closer than the folded leg), wherever the feet are.
    #[error(
        "the robot cannot stand: at a pelvis height of {com_height_m} m the hips are {height_m:.4} m above the ankles (ankle height {ankle_height_m} m), outside the legs' reach [{min_m:.4}, {max_m:.4}] m (thigh {thigh_m} m, shank {shank_m} m); a pelvis height from {:.4} m to {:.4} m can stand",
        .ankle_height_m + .min_m, .ankle_height_m + .max_m
    )]
    CannotStand {
        com_height_m: f64,
        ankle_height_m: f64,
        thigh_m: f64,
        shank_m: f64,
        /// The hips' height above the ankle joints \[m\].
        height_m: f64,
        min_m: f64,
        max_m: f64,
    },
    /// The leg cannot reach the ankle target: the hip–ankle distance is outside [|l1 − l2|, l1 + l2].
    #[error(
        "{} ({side} leg) at t = {t_s:.3} s: the hip is {distance_m:.6} m from the ankle, outside the leg's reach [{min_m:.6}, {max_m:.6}] m", Foot(*.footprint)
    )]
    Unreachable {
        footprint: usize,
        side: &'static str,
        t_s: f64,
        distance_m: f64,
        min_m: f64,
        max_m: f64,
    },
    /// The Riccati equation of a controller has no usable solution for these weights.
    #[error("the controller ({controller}) has no stabilising solution (Riccati) for the ZMP error weight qe {}, the input weight r {} and a time step of {} s; choose weights closer to qe 1, r 1e-6", Num(*.qe), Num(*.r), Num(*.dt_s))]
    RiccatiFailed {
        controller: &'static str,
        qe: f64,
        r: f64,
        dt_s: f64,
    },
    /// A joint angle leaves its limit.
    #[error("{} at t = {t_s:.3} s: {value_rad:.4} rad is outside its limit [{}, {}] rad", Joint(.joint), Num(*.min_rad), Num(*.max_rad))]
    JointLimit {
        joint: &'static str,
        t_s: f64,
        value_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
    /// A joint's command, its planned angle plus what its servo gives way under the load
    /// ([`crate::compliance`]), leaves the joint's limit.
    #[error("{} at t = {t_s:.3} s: the command {value_rad:.4} rad (the planned {planned_rad:.4} rad plus {:.4} rad that its servo gives way under {load_nm:.3} N·m) is outside its limit [{}, {}] rad; widen the limit, use a stiffer servo, or turn off {}", Joint(.joint), .value_rad - .planned_rad, Num(*.min_rad), Num(*.max_rad), Label("export.compensate_compliance"))]
    CommandLimit {
        joint: &'static str,
        t_s: f64,
        value_rad: f64,
        planned_rad: f64,
        /// What the spring carries: the torque plus the damper's `kv·q̇` \[N·m\].
        load_nm: f64,
        min_rad: f64,
        max_rad: f64,
    },
}

/// The walk cannot be written in the firmware format ([`crate::export::firmware`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExportError {
    /// `export_period_s` is not a whole number of microseconds, which `gait.h` needs for
    /// `ZMPWALK_PERIOD_US`.
    #[error("{} {} s is not a whole number of microseconds (gait.h gives the period in microseconds)", Label("timing.export_period_s"), Num(*.export_period_s))]
    PeriodMicroseconds { export_period_s: f64 },
    /// A joint angle does not fit the firmware format: its integer code is outside the format's
    /// range or the servo's `[min, max]`. Never clamped or wrapped.
    #[error(
        "{} {format}: {} at t = {t_s:.3} s: {value_rad:.4} rad gives {code:.1}, outside [{min}, {max}]", Label("export.format"), Joint(.joint)
    )]
    Range {
        format: String,
        joint: &'static str,
        t_s: f64,
        value_rad: f64,
        /// The code before rounding.
        code: f64,
        min: i64,
        max: i64,
    },
    /// The firmware table is larger than `export.flash_budget_bytes`.
    #[error(
        "gait.h: the table takes {bytes} bytes of flash ({samples} rows x {joints} joints x 2 bytes), more than the {} of {budget_bytes} bytes",
        Label("export.flash_budget_bytes")
    )]
    FlashBudget {
        bytes: u64,
        samples: usize,
        joints: usize,
        budget_bytes: u64,
    },
    /// The board's example cannot play this servo format: the Arduino sketch sends RC pulses.
    #[error(
        "{}: {preset} servos take positions over their serial bus, and the {board} sketch drives RC servos: choose the RC pulse units (rc_pwm_us), an angle number format (q15), or the board generic C (generic_c)",
        Label("export.servo.preset")
    )]
    BoardServo {
        board: &'static str,
        preset: &'static str,
    },
    /// A calibration the Arduino sketch cannot apply to an angle format: it plays angles as RC
    /// pulses of 2000 µs per π rad, trimmed and signed.
    #[error(
        "{} {field}: the Arduino sketch plays angle number formats (q15, qN) as RC pulses (2000 us per pi rad, the trim and sign of each joint), so it cannot apply a {field} in {preset} units; choose the number format servo with the RC pulse units (rc_pwm_us), where gait.h holds the calibrated pulse widths", crate::kinematics::joint_words(.joint)
    )]
    SketchCalibration {
        joint: &'static str,
        field: &'static str,
        preset: &'static str,
    },
    /// The firmware bundle was given another number of example files than its board takes.
    #[error("firmware bundle for {board}: {given} example files given, the board takes {expected}")]
    Examples {
        board: &'static str,
        expected: usize,
        given: usize,
    },
}

/// The frontier search's bracket is bad ([`crate::frontier::Bracket::new`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FrontierError {
    /// An end of the bracket is NaN or infinite.
    #[error("frontier.{end}: must be a finite number, got {}", Num(*.value))]
    NotFinite { end: &'static str, value: f64 },
    /// The bracket's fastest end is not above 0.
    #[error("frontier.min_s: must be > 0, got {}", Num(*.min_s))]
    NotPositive { min_s: f64 },
    /// The bracket is narrower than the search's resolution.
    #[error("frontier bracket (min_s + 0.01 s <= max_s): lower limit {} must be below upper limit {}", Num(*.min_s), Num(*.max_s))]
    Empty { min_s: f64, max_s: f64 },
}

impl PlanError {
    /// The plan field this error is about: what the page highlights.
    pub fn field(&self) -> Option<FieldPath> {
        match self {
            PlanError::Input(e) => e.field(),
            // The limit that the angle leaves: one pair for both legs.
            PlanError::Walk(
                WalkError::JointLimit { joint, .. } | WalkError::CommandLimit { joint, .. },
            ) => {
                let (_, j) = joint.split_once('_')?;
                Some(FieldPath::new("robot.joint_limits_rad").key(j))
            }
            PlanError::Walk(WalkError::Unreachable { footprint, .. }) => {
                Some(FieldPath::footprint(*footprint, "x_m"))
            }
            PlanError::Walk(WalkError::CannotStand { .. }) => {
                Some(FieldPath::new("robot.com_height_m"))
            }
            PlanError::Walk(WalkError::RiccatiFailed { .. }) => {
                Some(FieldPath::new("controller.r"))
            }
            PlanError::Export(ExportError::PeriodMicroseconds { .. }) => {
                Some(FieldPath::new("timing.export_period_s"))
            }
            PlanError::Export(ExportError::FlashBudget { .. }) => {
                Some(FieldPath::new("export.flash_budget_bytes"))
            }
            PlanError::Export(ExportError::Range { .. }) => Some(FieldPath::new("export.format")),
            PlanError::Export(ExportError::BoardServo { .. }) => {
                Some(FieldPath::new("export.servo.preset"))
            }
            PlanError::Export(ExportError::SketchCalibration { joint, field, .. }) => Some(
                FieldPath::new("export.servo.joints")
                    .key(*joint)
                    .key(*field),
            ),
            PlanError::Export(ExportError::Examples { .. }) => None,
            PlanError::Frontier(_) => None,
        }
    }

    /// The footprint this error is about, when it is about one (the page highlights it): the
    /// later footprint of a pair that does not alternate or whose soles cross, the footprint a
    /// leg cannot reach, or the one in the field's path (`footprints[3].x_m`).
    pub fn footprint(&self) -> Option<usize> {
        match self {
            PlanError::Input(InputError::SidesNotAlternating { index, .. }) => Some(*index),
            PlanError::Input(InputError::FeetCrossed { left, right, .. }) => Some(*left.max(right)),
            PlanError::Walk(WalkError::Unreachable { footprint, .. }) => Some(*footprint),
            _ => self.field()?.footprint_index(),
        }
    }
}

impl InputError {
    /// The field this error is about.
    pub fn field(&self) -> Option<FieldPath> {
        match self {
            InputError::Json { path: field, .. }
            | InputError::Empty { field, .. }
            | InputError::NotFinite { field, .. }
            | InputError::NotPositive { field, .. }
            | InputError::Negative { field, .. }
            | InputError::OutOfRange { field, .. }
            | InputError::EmptyRange { field, .. }
            | InputError::ServoSign { field, .. }
            | InputError::SimArmature { field, .. }
            | InputError::AbsentJoint { field, .. } => Some(field.clone()),
            InputError::YawWithoutHipYaw { footprint, .. }
            | InputError::HipYawLimit { footprint, .. } => {
                Some(FieldPath::footprint(*footprint, "yaw_rad"))
            }
            InputError::SolesOverlap { b: footprint, .. }
            | InputError::SwingCollision { to: footprint, .. } => {
                Some(FieldPath::footprint(*footprint, "x_m"))
            }
            InputError::Format { .. } => Some(FieldPath::new("format")),
            InputError::NotAnObject { .. } => None,
            InputError::ComBelowAnkle { .. } => Some(FieldPath::new("robot.com_height_m")),
            InputError::ExportPeriod { .. } => Some(FieldPath::new("timing.export_period_s")),
            InputError::TooManySamples { .. } => Some(FieldPath::new("timing.dt_s")),
            InputError::SimStep { .. } | InputError::TooManySimSteps { .. } => {
                Some(FieldPath::new("sim.dt_s"))
            }
            InputError::TooFewFootprints { .. } | InputError::TooManyFootprints { .. } => {
                Some(FieldPath::new("footprints"))
            }
            InputError::SidesNotAlternating { index, .. } => {
                Some(FieldPath::footprint(*index, "side"))
            }
            InputError::FeetCrossed { left, right, .. } => {
                Some(FieldPath::footprint(*left.max(right), "y_m"))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_is_named_in_words() {
        let named = |path: &'static str| Named(&FieldPath::new(path)).to_string();
        assert_eq!(named("robot.thigh_m"), "thigh length (knee to hip), l2");
        assert_eq!(named("robot.joint_limits_rad.knee.0"), "knee lower");
        assert_eq!(named("robot.joint_limits_rad.knee"), "knee limits");
        assert_eq!(named("footprints[0]"), "footprint 1");
        assert_eq!(named("footprints[3].x_m"), "footprint 4, x (forward)");
        assert_eq!(named("footprints[3].yaw_rad"), "footprint 4, heading");
        assert_eq!(named("robot.servo.joints.r_knee"), "right knee");
        assert_eq!(
            named("robot.servo.joints.l_knee.stall_torque_nm"),
            "left knee stall torque"
        );
        assert_eq!(named("export.servo.joints.r_knee.zero"), "right knee zero");
        // A joint's servo override has its setting's unit (stiffness ends in `_rad`, not rad).
        let stiffness = FieldPath::new("robot.servo.joints.r_knee.stiffness_nm_per_rad");
        assert_eq!(unit_of(&stiffness), "N·m/rad");
        assert_eq!(unit_of(&FieldPath::new("footprints[3].yaw_rad")), "rad");
        assert_eq!(named("generator.distance_m"), "distance");
        assert_eq!(Named(&FieldPath::root()).to_string(), "the plan");
    }
    use crate::Plan;

    #[test]
    fn footprint_errors_name_their_footprint() {
        let mut p = Plan::default();
        p.footprints[5].side = p.footprints[4].side;
        assert_eq!(p.validate().unwrap_err().footprint(), Some(5));

        let mut p = Plan::default();
        p.footprints[3].y_m = -0.06;
        let e = p.validate().unwrap_err();
        assert!(
            matches!(e, PlanError::Input(InputError::FeetCrossed { .. })),
            "{e}"
        );
        assert_eq!(e.footprint(), Some(3));

        let mut p = Plan::default();
        p.footprints[2].x_m = 0.25;
        let e = crate::plan(&p).unwrap_err();
        assert!(
            matches!(e, PlanError::Walk(WalkError::Unreachable { .. })),
            "{e}"
        );
        assert_eq!(e.footprint(), Some(2));

        let mut p = Plan::default();
        p.footprints[7].x_m = f64::NAN;
        assert_eq!(p.validate().unwrap_err().footprint(), Some(7));

        let e = Plan::from_json(r#"{"footprints": [{"side": "left", "x_m": 0, "y_m": 0}, {"side": "right", "x_m": "a"}]}"#)
            .unwrap_err();
        assert_eq!(e.footprint(), Some(1), "{e}");
    }

    #[test]
    fn other_errors_name_no_footprint() {
        let mut p = Plan::default();
        p.robot.shank_m = 0.0;
        assert_eq!(p.validate().unwrap_err().footprint(), None);
        let e = Plan::from_json(r#"{"robot": {"shin_m": 0.1}}"#).unwrap_err();
        assert_eq!(e.footprint(), None);
        assert_eq!(FieldPath::new("footprints").footprint_index(), None);
        assert_eq!(FieldPath::new("robot.shank_m").footprint_index(), None);
        assert_eq!(FieldPath::footprint(4, "x_m").footprint_index(), Some(4));
    }

    #[test]
    fn paths_show_as_dotted_keys_and_indices() {
        assert_eq!(
            FieldPath::footprint(3, "x_m").to_string(),
            "footprints[3].x_m"
        );
        assert_eq!(
            FieldPath::new("robot.joint_limits_rad.knee.1").to_string(),
            "robot.joint_limits_rad.knee[1]"
        );
        assert_eq!(FieldPath::root().to_string(), ".");
        assert_eq!(
            FieldPath::new("footprints[3].x_m"),
            FieldPath::footprint(3, "x_m")
        );
        let e =
            Plan::from_json(r#"{"robot": {"joint_limits_rad": {"knee": [0, "a"]}}}"#).unwrap_err();
        let field = e.field().unwrap();
        assert_eq!(field, FieldPath::new("robot.joint_limits_rad.knee.1"));
        assert_eq!(field, "robot.joint_limits_rad.knee[1]");
    }
}
