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

/// The allowed values of a number: `(min, max]` or `[min, max]`, either end open when absent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: Option<f64>,
    /// `min` itself is refused (`> 0` rather than `>= 0`).
    pub min_exclusive: bool,
    pub max: Option<f64>,
}

impl Range {
    /// `v` finite and in the range, or the error that says why, about `field`: `NotPositive` or
    /// `Negative` for a range from 0, else `OutOfRange`.
    /// (`field` as a trait object: one copy of the check in the page's module, not one per caller.)
    pub fn check(&self, field: &dyn Fn() -> FieldPath, v: f64) -> Result<(), InputError> {
        if !v.is_finite() {
            return Err(InputError::NotFinite {
                field: field(),
                value: v,
            });
        }
        match self.min {
            Some(0.0) if self.min_exclusive && v <= 0.0 => {
                return Err(InputError::NotPositive {
                    field: field(),
                    value: v,
                });
            }
            Some(0.0) if v < 0.0 => {
                return Err(InputError::Negative {
                    field: field(),
                    value: v,
                });
            }
            _ => {}
        }
        let low = self
            .min
            .is_some_and(|min| v < min || (self.min_exclusive && v == min));
        if low || self.max.is_some_and(|max| v > max) {
            return Err(InputError::OutOfRange {
                field: field(),
                value: v,
                min: self.min.unwrap_or(f64::NEG_INFINITY),
                max: self.max.unwrap_or(f64::INFINITY),
            });
        }
        Ok(())
    }
}

/// `> 0`.
pub const POSITIVE: Range = Range {
    min: Some(0.0),
    min_exclusive: true,
    max: None,
};
/// Finite, any sign.
pub const ANY: Range = Range {
    min: None,
    min_exclusive: false,
    max: None,
};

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
#[derive(Debug, Clone, PartialEq)]
pub enum PlanError {
    Input(InputError),
    Walk(WalkError),
    Export(ExportError),
    Frontier(FrontierError),
}

impl From<InputError> for PlanError {
    fn from(e: InputError) -> PlanError {
        PlanError::Input(e)
    }
}

impl From<WalkError> for PlanError {
    fn from(e: WalkError) -> PlanError {
        PlanError::Walk(e)
    }
}

impl From<ExportError> for PlanError {
    fn from(e: ExportError) -> PlanError {
        PlanError::Export(e)
    }
}

impl From<FrontierError> for PlanError {
    fn from(e: FrontierError) -> PlanError {
        PlanError::Frontier(e)
    }
}

// The messages (`Display`) are in [`crate::messages`], which names fields by the schema's labels.
impl std::error::Error for PlanError {}
impl std::error::Error for InputError {}
impl std::error::Error for WalkError {}
impl std::error::Error for ExportError {}
impl std::error::Error for FrontierError {}

/// The plan's text or values are bad: found before planning ([`crate::Plan::from_json`],
/// [`crate::Plan::validate`]).
#[derive(Debug, Clone, PartialEq)]
pub enum InputError {
    /// The text is not valid JSON for a plan (syntax, truncation, wrong type, unknown field).
    Json {
        path: FieldPath,
        message: String,
        line: usize,
        column: usize,
    },
    /// `format` is not the one this version reads.
    Format {
        expected: &'static str,
        found: String,
    },
    /// The text is JSON but not an object (`{ … }`), which a plan is.
    NotAnObject { found: &'static str },
    /// A field the page or the JSON left empty (`null`) where the plan needs a value; `holds`
    /// is what the field is.
    Empty { field: FieldPath, holds: Holds },
    /// A number is NaN or infinite.
    NotFinite { field: FieldPath, value: f64 },
    /// A length, time, weight or mass that must be strictly positive is not.
    NotPositive { field: FieldPath, value: f64 },
    /// A quantity that may be zero but not negative is negative.
    Negative { field: FieldPath, value: f64 },
    /// A number outside the range this field allows.
    OutOfRange {
        field: FieldPath,
        value: f64,
        min: f64,
        max: f64,
    },
    /// A limit pair is empty.
    EmptyRange {
        field: FieldPath,
        min: f64,
        max: f64,
    },
    /// The pelvis is not above the ankle joints.
    ComBelowAnkle {
        com_height_m: f64,
        ankle_height_m: f64,
    },
    /// `export_period_s` is not an integer multiple of `dt_s`.
    ExportPeriod { export_period_s: f64, dt_s: f64 },
    /// `export_period_s` is not an integer multiple of the physics step `sim.dt_s`.
    SimStep { export_period_s: f64, dt_s: f64 },
    /// A servo's rotor inertia is below the least armature the physics replay steps
    /// ([`crate::body::MIN_ARMATURE_KG_M2`]); `joint` is the first such joint.
    SimArmature {
        field: FieldPath,
        joint: &'static str,
        value: f64,
        limit: f64,
    },
    /// The physics replay would need more steps than it allows.
    TooManySimSteps {
        steps: f64,
        settle_s: f64,
        duration_s: f64,
        dt_s: f64,
        limit: usize,
    },
    /// The walk would need more samples than the planner allows.
    TooManySamples {
        samples: f64,
        duration_s: f64,
        dt_s: f64,
        limit: usize,
    },
    /// Fewer footprints than the initial stance needs.
    TooFewFootprints { count: usize },
    /// More footprints than the planner allows.
    TooManyFootprints { count: usize, limit: usize },
    /// Two consecutive footprints are on the same side.
    SidesNotAlternating {
        index: usize,
        previous: usize,
        side: &'static str,
    },
    /// In a stance (two consecutive footprints) the left sole is not left of the right sole.
    FeetCrossed {
        left: usize,
        right: usize,
        left_y_m: f64,
        right_y_m: f64,
        min_gap_m: f64,
    },
    /// A servo map's `sign` is neither 1 nor −1.
    ServoSign { field: FieldPath, value: i8 },
    /// A footprint is turned (`yaw_rad` not 0) on a robot without hip yaw joints.
    YawWithoutHipYaw { footprint: usize, yaw_rad: f64 },
    /// A per-joint servo setting names a joint the robot does not have (a hip yaw, with
    /// `robot.hip_yaw` false).
    AbsentJoint {
        field: FieldPath,
        joint: &'static str,
    },
    /// The two soles of a stance (consecutive footprints) overlap.
    SolesOverlap { a: usize, b: usize, depth_m: f64 },
    /// The swinging sole passes through the sole of the stance foot it steps past.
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
    HipYawLimit {
        footprint: usize,
        previous: usize,
        relative_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
}

/// The plan is valid but the robot cannot walk it: found while planning ([`crate::walk::plan`]).
#[derive(Debug, Clone, PartialEq)]
pub enum WalkError {
    /// The robot cannot stand at t = 0: the hips at the COM height are further above the ankles
    /// than the legs reach (or closer than the folded leg), wherever the feet are.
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
    Unreachable {
        footprint: usize,
        side: &'static str,
        t_s: f64,
        distance_m: f64,
        min_m: f64,
        max_m: f64,
    },
    /// The Riccati equation of a controller has no usable solution for these weights.
    RiccatiFailed {
        controller: &'static str,
        qe: f64,
        r: f64,
        dt_s: f64,
    },
    /// A joint angle leaves its limit.
    JointLimit {
        joint: &'static str,
        t_s: f64,
        value_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
    /// A joint's command, its planned angle plus what its servo gives way under the load
    /// ([`crate::compliance`]), leaves the joint's limit.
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
#[derive(Debug, Clone, PartialEq)]
pub enum ExportError {
    /// `export_period_s` is not a whole number of microseconds, which `gait.h` needs for
    /// `ZMPWALK_PERIOD_US`.
    PeriodMicroseconds { export_period_s: f64 },
    /// A joint angle does not fit the firmware format: its integer code is outside the format's
    /// range or the servo's `[min, max]`. Never clamped or wrapped.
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
    FlashBudget {
        bytes: u64,
        samples: usize,
        joints: usize,
        budget_bytes: u64,
    },
    /// The board's example cannot play this servo format: the Arduino sketch sends RC pulses.
    BoardServo {
        board: &'static str,
        preset: &'static str,
    },
    /// A calibration the Arduino sketch cannot apply to an angle format: it plays angles as RC
    /// pulses of 2000 µs per π rad, trimmed and signed.
    SketchCalibration {
        joint: &'static str,
        field: &'static str,
        preset: &'static str,
    },
    /// The firmware bundle was given another number of example files than its board takes.
    Examples {
        board: &'static str,
        expected: usize,
        given: usize,
    },
}

/// The frontier search's bracket is bad ([`crate::frontier::Bracket::new`]).
#[derive(Debug, Clone, PartialEq)]
pub enum FrontierError {
    /// An end of the bracket is NaN or infinite.
    NotFinite { end: &'static str, value: f64 },
    /// The bracket's fastest end is not above 0.
    NotPositive { min_s: f64 },
    /// The bracket is narrower than the search's resolution.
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
