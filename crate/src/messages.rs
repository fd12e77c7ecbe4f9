//! The words of the errors ([`crate::error`]): each one's message, one line that names the
//! field by its label in the plan's schema ([`crate::plan::schema`]), a footprint by its number
//! from 1 and a joint in words, with the value and what it must be. The CLI prints it and the
//! page shows it; the error's [`crate::PlanError::field`] is the path beside it.
//!
//! Apart from the error types, so that the types sit below every stage that raises them and the
//! words above the schema they read.

use crate::error::{
    ExportError, FieldPath, FrontierError, Holds, InputError, Num, PlanError, Segment, WalkError,
    one_line,
};
use std::fmt;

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
fn is_limit_pair(path: &FieldPath, s: &crate::setting::Field) -> bool {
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
fn schema_field(path: &FieldPath) -> Option<&'static crate::setting::Field> {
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

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::Input(e) => e.fmt(f),
            PlanError::Walk(e) => e.fmt(f),
            PlanError::Export(e) => e.fmt(f),
            PlanError::Frontier(e) => e.fmt(f),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::Json {
                path,
                message,
                line,
                column,
            } => write!(
                f,
                "plan JSON: {path}: {message} (line {line}, column {column})"
            ),
            InputError::Format { expected, found } => write!(
                f,
                "format: expected \"{expected}\", found \"{}\"",
                one_line(found)
            ),
            InputError::NotAnObject { found } => write!(
                f,
                "plan JSON: a plan is a JSON object {{ … }}, and this text holds {found}"
            ),
            InputError::Empty { field, holds } => write!(f, "{}", Emptied(field, *holds)),
            InputError::NotFinite { field, value } => write!(
                f,
                "{} must be a finite number, got {}",
                Named(field),
                Num(*value)
            ),
            InputError::NotPositive { field, value } => write!(
                f,
                "{} {}, got {}",
                Named(field),
                Rule::new(field, Some(0.0), true, None),
                Num(*value)
            ),
            InputError::Negative { field, value } => write!(
                f,
                "{} {}, got {}",
                Named(field),
                Rule::new(field, Some(0.0), false, None),
                Num(*value)
            ),
            InputError::OutOfRange {
                field,
                value,
                min,
                max,
            } => write!(
                f,
                "{} {}, got {}",
                Named(field),
                Rule::new(field, Some(*min), false, Some(*max)),
                Num(*value)
            ),
            InputError::EmptyRange { field, min, max } => write!(
                f,
                "{}: the lower limit {} must be below the upper limit {}",
                Named(field),
                Num(*min),
                Num(*max)
            ),
            InputError::ComBelowAnkle {
                com_height_m,
                ankle_height_m,
            } => write!(
                f,
                "{} {} m must be above the {} {} m",
                Label("robot.com_height_m"),
                Num(*com_height_m),
                Label("robot.ankle_height_m"),
                Num(*ankle_height_m)
            ),
            InputError::ExportPeriod {
                export_period_s,
                dt_s,
            } => write!(
                f,
                "{} {} s is not a whole number of {} steps of {} s",
                Label("timing.export_period_s"),
                Num(*export_period_s),
                Label("timing.dt_s"),
                Num(*dt_s)
            ),
            InputError::SimStep {
                export_period_s,
                dt_s,
            } => write!(
                f,
                "{} {} s does not divide the {} {} s",
                Label("sim.dt_s"),
                Num(*dt_s),
                Label("timing.export_period_s"),
                Num(*export_period_s)
            ),
            InputError::SimArmature {
                field,
                joint,
                value,
                limit,
            } => write!(
                f,
                "{}: {} kg·m² on {} is below {} kg·m², the least rotor inertia the physics replay steps",
                Named(field),
                Num(*value),
                Joint(joint),
                Num(*limit)
            ),
            InputError::TooManySimSteps {
                steps,
                settle_s,
                duration_s,
                dt_s,
                limit,
            } => write!(
                f,
                "{}: the replay needs {} physics steps (settle {} s + walk {} s at {} s), more than the {limit} it takes",
                Label("sim.dt_s"),
                Num(*steps),
                Num(*settle_s),
                Num(*duration_s),
                Num(*dt_s)
            ),
            InputError::TooManySamples {
                samples,
                duration_s,
                dt_s,
                limit,
            } => write!(
                f,
                "the walk needs {} samples (its {} s at a {} of {} s), more than the {limit} the planner takes",
                Num(*samples),
                Num(*duration_s),
                Label("timing.dt_s"),
                Num(*dt_s)
            ),
            InputError::TooFewFootprints { count } => write!(
                f,
                "footprints: a plan needs at least 2 (the initial stance), and this one has {count}"
            ),
            InputError::TooManyFootprints { count, limit } => {
                write!(f, "footprints: {count}, more than the {limit} a plan takes")
            }
            InputError::SidesNotAlternating {
                index,
                previous,
                side,
            } => write!(
                f,
                "{}: a {side} foot after the {side} foot of {}; left and right must alternate",
                Foot(*index),
                Foot(*previous)
            ),
            InputError::FeetCrossed {
                left,
                right,
                left_y_m,
                right_y_m,
                min_gap_m,
            } => write!(
                f,
                "{} (left, y {} m) must be left of {} (right, y {} m) by at least the foot width {} m (the soles would overlap)",
                Foot(*left),
                Num(*left_y_m),
                Foot(*right),
                Num(*right_y_m),
                Num(*min_gap_m)
            ),
            InputError::ServoSign { field, value } => {
                write!(f, "{}: must be 1 or -1, got {value}", Named(field))
            }
            InputError::YawWithoutHipYaw { footprint, yaw_rad } => write!(
                f,
                "{}: a heading of {} rad turns the sole, which needs hip yaw joints, and the robot has none (without them, 10 joints, it cannot turn its feet)",
                Foot(*footprint),
                Num(*yaw_rad)
            ),
            InputError::AbsentJoint { field, .. } => write!(
                f,
                "{}: the robot has no such joint (it has no hip yaw joints)",
                Named(field)
            ),
            InputError::SolesOverlap { a, b, depth_m } => write!(
                f,
                "{} and {} (a stance): the soles overlap by {depth_m:.4} m; move or turn them apart",
                Foot(*a),
                Foot(*b)
            ),
            InputError::SwingCollision {
                from,
                to,
                stance,
                depth_m,
                progress,
            } => write!(
                f,
                "the step from {} to {}: the swinging sole passes through the sole on {} (overlap {depth_m:.4} m at {:.0} % of the step); move or turn them apart",
                Foot(*from),
                Foot(*to),
                Foot(*stance),
                100.0 * progress
            ),
            InputError::HipYawLimit {
                footprint,
                previous,
                relative_rad,
                min_rad,
                max_rad,
            } => write!(
                f,
                "{}: its heading differs from {}'s by {relative_rad:.4} rad, which turns the hip yaws by ±{:.4} rad, outside their limit [{}, {}] rad",
                Foot(*footprint),
                Foot(*previous),
                relative_rad.abs() / 2.0,
                Num(*min_rad),
                Num(*max_rad)
            ),
        }
    }
}

impl fmt::Display for WalkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WalkError::CannotStand {
                com_height_m,
                ankle_height_m,
                thigh_m,
                shank_m,
                height_m,
                min_m,
                max_m,
            } => write!(
                f,
                "the robot cannot stand: at a pelvis height of {com_height_m} m the hips are {height_m:.4} m above the ankles (ankle height {ankle_height_m} m), outside the legs' reach [{min_m:.4}, {max_m:.4}] m (thigh {thigh_m} m, shank {shank_m} m); a pelvis height from {:.4} m to {:.4} m can stand",
                ankle_height_m + min_m,
                ankle_height_m + max_m
            ),
            WalkError::Unreachable {
                footprint,
                side,
                t_s,
                distance_m,
                min_m,
                max_m,
            } => write!(
                f,
                "{} ({side} leg) at t = {t_s:.3} s: the hip is {distance_m:.6} m from the ankle, outside the leg's reach [{min_m:.6}, {max_m:.6}] m",
                Foot(*footprint)
            ),
            WalkError::RiccatiFailed {
                controller,
                qe,
                r,
                dt_s,
            } => write!(
                f,
                "the controller ({controller}) has no stabilising solution (Riccati) for the ZMP error weight qe {}, the input weight r {} and a time step of {} s; choose weights closer to qe 1, r 1e-6",
                Num(*qe),
                Num(*r),
                Num(*dt_s)
            ),
            WalkError::JointLimit {
                joint,
                t_s,
                value_rad,
                min_rad,
                max_rad,
            } => write!(
                f,
                "{} at t = {t_s:.3} s: {value_rad:.4} rad is outside its limit [{}, {}] rad",
                Joint(joint),
                Num(*min_rad),
                Num(*max_rad)
            ),
            WalkError::CommandLimit {
                joint,
                t_s,
                value_rad,
                planned_rad,
                load_nm,
                min_rad,
                max_rad,
            } => write!(
                f,
                "{} at t = {t_s:.3} s: the command {value_rad:.4} rad (the planned {planned_rad:.4} rad plus {:.4} rad that its servo gives way under {load_nm:.3} N·m) is outside its limit [{}, {}] rad; widen the limit, use a stiffer servo, or turn off {}",
                Joint(joint),
                value_rad - planned_rad,
                Num(*min_rad),
                Num(*max_rad),
                Label("export.compensate_compliance")
            ),
        }
    }
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::PeriodMicroseconds { export_period_s } => write!(
                f,
                "{} {} s is not a whole number of microseconds (gait.h gives the period in microseconds)",
                Label("timing.export_period_s"),
                Num(*export_period_s)
            ),
            ExportError::Range {
                format,
                joint,
                t_s,
                value_rad,
                code,
                min,
                max,
            } => write!(
                f,
                "{} {format}: {} at t = {t_s:.3} s: {value_rad:.4} rad gives {code:.1}, outside [{min}, {max}]",
                Label("export.format"),
                Joint(joint)
            ),
            ExportError::FlashBudget {
                bytes,
                samples,
                joints,
                budget_bytes,
            } => write!(
                f,
                "gait.h: the table takes {bytes} bytes of flash ({samples} rows x {joints} joints x 2 bytes), more than the {} of {budget_bytes} bytes",
                Label("export.flash_budget_bytes")
            ),
            ExportError::BoardServo { board, preset } => write!(
                f,
                "{}: {preset} servos take positions over their serial bus, and the {board} sketch drives RC servos: choose the RC pulse units (rc_pwm_us), an angle number format (q15), or the board generic C (generic_c)",
                Label("export.servo.preset")
            ),
            ExportError::SketchCalibration {
                joint,
                field,
                preset,
            } => write!(
                f,
                "{} {field}: the Arduino sketch plays angle number formats (q15, qN) as RC pulses (2000 us per pi rad, the trim and sign of each joint), so it cannot apply a {field} in {preset} units; choose the number format servo with the RC pulse units (rc_pwm_us), where gait.h holds the calibrated pulse widths",
                crate::kinematics::joint_words(joint)
            ),
            ExportError::Examples {
                board,
                expected,
                given,
            } => write!(
                f,
                "firmware bundle for {board}: {given} example files given, the board takes {expected}"
            ),
        }
    }
}

impl fmt::Display for FrontierError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FrontierError::NotFinite { end, value } => write!(
                f,
                "frontier.{end}: must be a finite number, got {}",
                Num(*value)
            ),
            FrontierError::NotPositive { min_s } => {
                write!(f, "frontier.min_s: must be > 0, got {}", Num(*min_s))
            }
            FrontierError::Empty { min_s, max_s } => write!(
                f,
                "frontier bracket (min_s + 0.01 s <= max_s): lower limit {} must be below upper limit {}",
                Num(*min_s),
                Num(*max_s)
            ),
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
}
