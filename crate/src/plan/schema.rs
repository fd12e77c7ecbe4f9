//! The plan's schema: every setting of the plan (each scalar field outside the footprint list and
//! the per-joint servo overrides) with its JSON path, label, unit, kind, range and group, in one
//! table, [`FIELDS`]. Each section of the plan lists its own settings (`#[derive(Schema)]` on its
//! struct, [`crate::setting`]), so that a setting is written once: its field, type, default and
//! doc comment, and a `#[schema(...)]` attribute.
//!
//! - [`crate::Plan::validate`] checks each field's range from it ([`check`]); only the checks
//!   that relate two fields (the COM above the ankle, the preview horizon above `dt_s`, …) are
//!   written out in `plan.rs`.
//! - The page builds its settings form from [`groups`] (the binding's `plan_schema()`), with
//!   each field's default read from [`crate::Plan::default`].
//! - The user guide's field table is [`markdown`] (`zmpwalk schema` prints it;
//!   `cargo test --test generated` writes it into `docs/book/src/generated/settings.md`).
//!
//! A test checks that [`FIELDS`] lists exactly the leaves of the default plan's JSON.

use super::Plan;
use crate::error::{FieldPath, InputError};
use crate::kinematics::{ALL_JOINT_NAMES, Joints};
use crate::servo::{Overrides, Servos};
use crate::setting::{Applies, Field, Group, Kind, Schema, Value, settings};
use serde::Serialize;
use std::sync::LazyLock;

impl Group {
    /// In the page's order, the order of its steps: the robot (geometry, masses, joint limits,
    /// servos), the steps' timing, the replay's stabilizer (in the main column of the third
    /// step, before its side column), the controller, the verification and the physics replay,
    /// the export.
    pub const ALL: [Group; 10] = [
        Group::Geometry,
        Group::Masses,
        Group::JointLimits,
        Group::Servo,
        Group::Timing,
        Group::Stabilizer,
        Group::Controller,
        Group::Verification,
        Group::Simulation,
        Group::Export,
    ];

    /// `(id, legend, note)`.
    fn text(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Group::Geometry => ("geometry", "Robot geometry", ""),
            Group::Masses => (
                "masses",
                "Masses",
                "Point masses at the pelvis and at each hip, knee and ankle; the cart-table model puts the COM at the pelvis centre, the verification uses them all.",
            ),
            Group::Timing => ("timing", "Timing", ""),
            Group::Controller => (
                "controller",
                "Controller",
                "lq_servo: the paper (no preview, lags); preview: Kajita 2003; exact: the ZMP equation solved over the walk.",
            ),
            Group::Servo => (
                "servo",
                "Servos",
                "The servo of every joint (robot.servo.joints: per-joint changes in the plan JSON). A field left empty keeps the preset's value. The checks compare each joint's torque with a fraction of stall and its speed with the torque–speed line.",
            ),
            Group::Verification => (
                "verification",
                "Verification",
                "Stable when the multi-mass ZMP (every point mass) keeps this margin inside the support area; the correction runs the controller again on its error (Kajita 2003).",
            ),
            Group::Export => (
                "export",
                "Firmware export (gait.h)",
                "q15: angle/π as Q15; qN: radians with N fraction bits; servo: the servo's own units, with each joint's zero, sign and limits from the calibration table.",
            ),
            Group::Simulation => (
                "simulation",
                "Physics replay",
                "zmpwalk simulate: the joint table played on the servos in a rigid-body simulation (rapier3d); walks, or falls, rocks or slips by these thresholds.",
            ),
            Group::Stabilizer => (
                "stabilizer",
                "Stabilizer",
                "Off by default: the pelvis's tilt, as the IMU of the physics replay reads it, corrects the support legs' ankles and hips in the replayed rows.",
            ),
            Group::JointLimits => ("joint_limits", "Joint limits [rad]", ""),
        }
    }
}

/// Every setting of the plan: the rows of the plan's sections (`#[derive(Schema)]`, in each
/// section's order), by group in [`Group`]'s order, the order [`check`] tries them in.
pub static FIELDS: LazyLock<Vec<Field>> = LazyLock::new(|| {
    let mut fields = Vec::new();
    settings("", Plan::ROWS, &mut fields);
    fields.sort_by_key(|f| f.group);
    fields
});

/// The field at a dotted path.
pub fn field(path: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.path == path)
}

/// Checks every number of `plan` against its field's range, the servo's changes for all joints
/// and for each joint too (`check_servo`). The error names the field by its path (an array's
/// element by the array's path: a joint-limit pair's, `robot.joint_limits_rad.knee`).
pub fn check(plan: &Plan) -> Result<(), InputError> {
    for f in FIELDS.iter().filter(|f| !f.optional) {
        let value = match plan.value_at(&f.path) {
            Value::Number(v) => v,
            Value::Integer(n) => n as f64,
            Value::Name(_) | Value::Bool(_) | Value::Null => continue,
        };
        let path = f
            .path
            .rsplit_once('.')
            .filter(|(_, i)| i.parse::<usize>().is_ok())
            .map_or(&*f.path, |(array, _)| array);
        f.range.check(&|| FieldPath::new(path), value)?;
    }
    check_servo(&plan.robot.servo, plan.robot.joints())
}

/// Every given field of `servo` finite and in the range of its row (the torque, speed and
/// stiffness > 0, the inertia, damping, backlash, friction and delay ≥ 0, none above
/// [`crate::servo::MAX_SERVO_VALUE`], backlash at most π, the delay at most
/// [`crate::servo::MAX_COMMAND_DELAY_S`]), a joint's own change by the row of the field for all
/// joints; each joint changed one of `joints`.
fn check_servo(servo: &Servos, joints: Joints) -> Result<(), InputError> {
    let check = |path: &FieldPath, o: Overrides| -> Result<(), InputError> {
        for (name, value) in o.given() {
            let Some(value) = value else { continue };
            let row = format!("robot.servo.{name}");
            let range = field(&row)
                .unwrap_or_else(|| unreachable!("{row} is a row of the schema"))
                .range;
            range.check(&|| path.clone().key(name), value)?;
        }
        Ok(())
    };
    check(&FieldPath::new("robot.servo"), servo.overrides())?;
    for (name, o) in ALL_JOINT_NAMES.iter().zip(servo.joints.as_array()) {
        if let Some(&o) = o {
            let field = FieldPath::new("robot.servo.joints").key(*name);
            if joints.index(name).is_none() {
                return Err(InputError::AbsentJoint { field, joint: name });
            }
            check(&field, o)?;
        }
    }
    Ok(())
}

/// An option of the field at `path` as the page's choice shows it: in plain words first, the
/// name the plan JSON takes after (`look-ahead, preview`); a name that is
/// a part's name already (a servo, a board) as it is.
pub fn option_words(path: &str, name: &str) -> String {
    let words = match (path, name) {
        ("controller.kind", "lq_servo") => "the paper's tracking",
        ("controller.kind", "preview") => "look-ahead",
        ("controller.kind", "exact") => "exact solution",
        ("export.format", "q15") => "fraction of π",
        ("export.format", "servo") => "servo units",
        ("export.format", q) if q.starts_with('q') => {
            return format!("radians, {} fraction bits, {q}", &q[1..]);
        }
        ("export.servo.preset", "rc_pwm_us") => "RC pulse µs",
        ("export.servo.preset", "dynamixel_ax") => "Dynamixel AX units",
        ("export.servo.preset", "dynamixel_x") => "Dynamixel X units",
        ("export.servo.preset", "kondo_ics") => "Kondo ICS units",
        ("sim.command", "hold") => "hold each row",
        ("sim.command", "linear") => "ramp between rows",
        _ => return name.to_string(),
    };
    format!("{words}, {name}")
}

/// A field as the page reads it: the table's entry with the default plan's value.
#[derive(Debug, Clone, Serialize)]
pub struct FieldInfo {
    pub path: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub kind: Kind,
    pub options: Option<&'static [&'static str]>,
    /// Each option in the user's words, in `options` order ([`option_words`]).
    pub option_words: Option<Vec<String>>,
    pub default: Value,
    pub min: Option<f64>,
    pub min_exclusive: bool,
    pub max: Option<f64>,
    pub step: Option<f64>,
    pub doc: &'static str,
    /// `null` is allowed (the preset's value).
    pub optional: bool,
    pub applies: Option<Applies>,
}

/// A group of fields as the page shows it.
#[derive(Debug, Clone, Serialize)]
pub struct GroupInfo {
    pub id: &'static str,
    pub legend: &'static str,
    pub note: &'static str,
    pub fields: Vec<FieldInfo>,
}

/// The settings in their groups, each field with its default.
pub fn groups() -> Vec<GroupInfo> {
    let defaults = Plan::default();
    Group::ALL
        .iter()
        .map(|&g| {
            let (id, legend, note) = g.text();
            let fields = FIELDS
                .iter()
                .filter(|f| f.group == g)
                .map(|f| FieldInfo {
                    path: &f.path,
                    label: f.label,
                    unit: f.unit,
                    kind: f.kind,
                    options: (f.kind == Kind::Enum).then_some(f.options),
                    option_words: (f.kind == Kind::Enum)
                        .then(|| f.options.iter().map(|o| option_words(&f.path, o)).collect()),
                    default: defaults.value_at(&f.path),
                    min: f.range.min,
                    min_exclusive: f.range.min_exclusive,
                    max: f.range.max,
                    step: f.step,
                    doc: f.doc,
                    optional: f.optional,
                    applies: f.applies,
                })
                .collect();
            GroupInfo {
                id,
                legend,
                note,
                fields,
            }
        })
        .collect()
}

/// A bound as the user guide shows it: `1e6` rather than `1000000`.
fn short(v: f64) -> String {
    if v.abs() >= 1e6 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The user guide's table of the plan's settings: path, unit, default, allowed values, meaning.
pub fn markdown() -> String {
    let mut out =
        String::from("| field | unit | default | allowed | meaning |\n|---|---|---|---|---|\n");
    for g in groups() {
        for f in g.fields {
            let allowed = match f.kind {
                Kind::Enum => f
                    .options
                    .unwrap_or_default()
                    .iter()
                    .map(|o| format!("`{o}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                Kind::Boolean => "`true`, `false`".to_string(),
                Kind::Number | Kind::Integer => {
                    let lo = match f.min {
                        Some(min) if f.min_exclusive => format!("> {}", short(min)),
                        Some(min) => format!("≥ {}", short(min)),
                        None => String::new(),
                    };
                    let hi = f
                        .max
                        .map(|max| format!("≤ {}", short(max)))
                        .unwrap_or_default();
                    let integer = if f.kind == Kind::Integer {
                        "integer "
                    } else {
                        ""
                    };
                    match (lo.is_empty(), hi.is_empty()) {
                        (true, true) => format!("{integer}any"),
                        (false, true) => format!("{integer}{lo}"),
                        (true, false) => format!("{integer}{hi}"),
                        (false, false) => format!("{integer}{lo}, {hi}"),
                    }
                }
            };
            let default = if f.optional {
                "the preset's".to_string()
            } else {
                // As the plan's JSON writes it.
                let json = serde_json::to_string(&f.default)
                    .unwrap_or_else(|e| unreachable!("a value always serialises: {e}"));
                format!("`{json}`")
            };
            out.push_str(&format!(
                "| `{}` | {} | {default} | {allowed} | {} |\n",
                FieldPath::new(f.path),
                f.unit,
                f.doc
            ));
        }
    }
    out
}

/// A unit a field of unit `unit` reads: typed as any of `names`, the value in the field's unit
/// is the typed number × `times` / `per` (two factors, so that a millimetre is divided by an
/// exact 1000 and "15 mm" is the double nearest 0.015, not 15 × 0.001).
struct TypedUnit {
    names: &'static [&'static str],
    times: f64,
    per: f64,
}

const fn typed(names: &'static [&'static str], times: f64, per: f64) -> TypedUnit {
    TypedUnit { names, times, per }
}

/// The standard gravity g₀ \[m/s²\] (exact by definition): a kilogram-force centimetre (hobby
/// servos' torque, "11 kg·cm") is g₀ / 100 N·m.
const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// The units each field unit reads, its own first (the names compared without spaces and
/// without case, `*` and `.` read as `·`). Only units of the same quantity: a number is never
/// read in a unit its field is not.
const TYPED_UNITS: &[(&str, &[TypedUnit])] = &[
    (
        "m",
        &[
            typed(&["m"], 1.0, 1.0),
            typed(&["cm"], 1.0, 100.0),
            typed(&["mm"], 1.0, 1000.0),
        ],
    ),
    ("s", &[typed(&["s"], 1.0, 1.0), typed(&["ms"], 1.0, 1000.0)]),
    (
        "kg",
        &[typed(&["kg"], 1.0, 1.0), typed(&["g"], 1.0, 1000.0)],
    ),
    // The page's own fields in degrees (a footprint's yaw, the generator's turn).
    (
        "°",
        &[
            typed(&["°", "deg"], 1.0, 1.0),
            typed(&["rad"], 180.0, std::f64::consts::PI),
        ],
    ),
    (
        "rad",
        &[
            typed(&["rad"], 1.0, 1.0),
            typed(&["°", "deg"], std::f64::consts::PI, 180.0),
        ],
    ),
    (
        "rad/s",
        &[
            typed(&["rad/s"], 1.0, 1.0),
            typed(&["°/s", "deg/s"], std::f64::consts::PI, 180.0),
        ],
    ),
    (
        "N·m",
        &[
            typed(&["N·m", "Nm"], 1.0, 1.0),
            typed(
                &["kgf·cm", "kg·cm", "kgcm", "kgfcm"],
                STANDARD_GRAVITY_M_S2,
                100.0,
            ),
        ],
    ),
    ("N·m/rad", &[typed(&["N·m/rad", "Nm/rad"], 1.0, 1.0)]),
    ("N·m·s/rad", &[typed(&["N·m·s/rad", "Nms/rad"], 1.0, 1.0)]),
    (
        "kg·m²",
        &[typed(&["kg·m²", "kg·m^2", "kgm²", "kgm2"], 1.0, 1.0)],
    ),
    ("bytes", &[typed(&["bytes", "byte", "B"], 1.0, 1.0)]),
    ("m/s²", &[typed(&["m/s²", "m/s^2", "m/s2"], 1.0, 1.0)]),
    ("rad/s/√Hz", &[typed(&["rad/s/√Hz"], 1.0, 1.0)]),
    ("m/s²/√Hz", &[typed(&["m/s²/√Hz"], 1.0, 1.0)]),
    ("of stall", &[typed(&["%"], 1.0, 100.0)]),
];

/// Why a typed text is not a value of its field ([`read_number`]).
#[derive(Debug, Clone, PartialEq)]
pub enum TypedError {
    /// Nothing typed.
    Empty { unit: String },
    /// No number at the start of the text.
    NotANumber { text: String },
    /// A number too large for a double (`1e999`).
    NotFinite { text: String },
    /// A number, then a unit the field does not read.
    Unit {
        text: String,
        typed: String,
        unit: String,
    },
}

/// The units a field of `unit` reads, as a list in words ("m, cm or mm").
fn unit_list(unit: &str) -> String {
    let names: Vec<&str> = TYPED_UNITS
        .iter()
        .find(|(u, _)| *u == unit)
        .map(|(_, all)| all.iter().map(|t| t.names[0]).collect())
        .unwrap_or_default();
    match names.split_last() {
        None => String::new(),
        Some((last, [])) => (*last).to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

impl std::fmt::Display for TypedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TypedError::Empty { unit } if unit.is_empty() => write!(f, "empty: type a number"),
            TypedError::Empty { unit } => write!(f, "empty: type a number in {}", unit_list(unit)),
            TypedError::NotFinite { text } => write!(f, "“{text}” is too large a number"),
            TypedError::NotANumber { text } => write!(
                f,
                "“{text}” is not a number: type digits, with a decimal point or comma"
            ),
            TypedError::Unit { text, typed, unit } if unit.is_empty() => write!(
                f,
                "“{text}”: this field takes a plain number, without a unit (not “{typed}”)"
            ),
            TypedError::Unit { text, typed, unit } => write!(
                f,
                "“{text}”: this field reads {}, not “{typed}”",
                unit_list(unit)
            ),
        }
    }
}

impl std::error::Error for TypedError {}

/// A unit's name as it is compared: no spaces, lower case, `*`, `.` and `⋅` as `·`.
fn unit_key(name: &str) -> String {
    name.chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| match c {
            '*' | '.' | '⋅' => '·',
            c => c,
        })
        .flat_map(char::to_lowercase)
        .collect()
}

/// The number at the start of `text` (a decimal point or a decimal comma, an exponent) and what
/// follows it, or `None` when it does not start with one.
fn split_number(text: &str) -> Option<(f64, &str)> {
    let b = text.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let whole = digits(i);
    let mut end = whole;
    if matches!(b.get(end), Some(b'.' | b',')) {
        end = digits(end + 1);
    }
    if end == i || (end == whole + 1 && whole == i) {
        return None; // no digit before or after the decimal mark
    }
    i = end;
    if matches!(b.get(i), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(b.get(i + 1), Some(b'+' | b'-')));
        let exp = digits(i + 1 + sign);
        if exp > i + 1 + sign {
            end = exp;
        }
    }
    let number: f64 = text[..end].replace(',', ".").parse().ok()?;
    Some((number, &text[end..]))
}

/// A number as the user types it into a field of unit `unit` (a [`Field::unit`]): digits with
/// a decimal point or a decimal comma, and optionally a unit of the same quantity, read into
/// the field's unit ("10cm" and "100 mm" are 0.1 in a field in m, "5°" is 0.0873 in one in
/// rad, "300 ms" is 0.3 in one in s). Anything else is refused, never read as another number.
pub fn read_number(text: &str, unit: &str) -> Result<f64, TypedError> {
    let text = text.trim();
    if text.is_empty() {
        return Err(TypedError::Empty { unit: unit.into() });
    }
    let Some((number, rest)) = split_number(text) else {
        return Err(TypedError::NotANumber { text: text.into() });
    };
    let rest = rest.trim();
    // More of a number after the number ("1.5.2", "2e", "1 000"): not one number.
    if rest
        .starts_with(|c: char| c.is_ascii_digit() || matches!(c, '.' | ',' | '+' | '-' | 'e' | 'E'))
    {
        return Err(TypedError::NotANumber { text: text.into() });
    }
    if !number.is_finite() {
        return Err(TypedError::NotFinite { text: text.into() });
    }
    if rest.is_empty() {
        return Ok(number);
    }
    let key = unit_key(rest);
    let known = TYPED_UNITS
        .iter()
        .find(|(u, _)| *u == unit)
        .and_then(|(_, all)| {
            all.iter()
                .find(|t| t.names.iter().any(|n| unit_key(n) == key))
        });
    match known {
        // "1e308 kg·cm" is finite in its unit, not in the field's.
        Some(t) if !(number * t.times / t.per).is_finite() => {
            Err(TypedError::NotFinite { text: text.into() })
        }
        Some(t) => Ok(number * t.times / t.per),
        None => Err(TypedError::Unit {
            text: text.into(),
            typed: rest.into(),
            unit: unit.into(),
        }),
    }
}

/// What a number of each unit is shown to: the page's footprint fields to the millimetre, the
/// millisecond and the tenth of a degree, as decimals of the unit.
const SHOWN_DECIMALS: &[(&str, usize)] = &[("m", 3), ("s", 3), ("°", 1)];

/// `value` (in `unit`) as a field shows it: rounded to what the unit is shown to (m and s to
/// three decimals, ° to one: "0.15" for the sum 0.05 + 0.05 + 0.05, 0.150 000 000 000 000 02, in m),
/// without trailing zeros; in a unit not listed, every digit (the shortest text that reads
/// back as `value`).
pub fn shown_number(value: f64, unit: &str) -> String {
    let Some(&(_, decimals)) = SHOWN_DECIMALS.iter().find(|(u, _)| *u == unit) else {
        return value.to_string();
    };
    let text = format!("{value:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    // "-0.0001" rounds to "-0": it is 0 as shown.
    if text == "-0" { "0" } else { text }.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::names::Names;
    use crate::plan::ExportFormat;
    use crate::setting::MAX_LENGTH_M;

    const TEN: Joints = Joints { hip_yaw: false };

    /// Dotted paths of every scalar of a JSON value (array elements by index).
    fn leaves(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
        let join = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        match v {
            serde_json::Value::Object(o) => o.iter().for_each(|(k, v)| leaves(v, &join(k), out)),
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, v)| leaves(v, &join(&i.to_string()), out)),
            _ => out.push(prefix.to_string()),
        }
    }

    /// The default plan with hip yaw and yaw limits other than the default: its JSON has every
    /// field (the hip yaw's are written only when not their defaults).
    fn every_field_written() -> Plan {
        let mut plan = Plan::default();
        plan.robot.hip_yaw = true;
        plan.robot.joint_limits_rad.hip_yaw = [-0.5, 0.5];
        plan.sim.imu.seed = 2;
        plan.stabilizer.enabled = true;
        plan
    }

    #[test]
    fn fields_are_the_leaves_of_the_plan() {
        let all = serde_json::to_value(every_field_written()).unwrap();
        let mut want = Vec::new();
        leaves(&all, "", &mut want);
        // The format string, the footprint list and the per-joint overrides are not settings.
        want.retain(|p| p != "format" && !p.starts_with("footprints."));
        let mut have: Vec<String> = FIELDS
            .iter()
            .filter(|f| !f.optional)
            .map(|f| f.path.to_string())
            .collect();
        want.sort();
        have.sort();
        assert_eq!(have, want);
    }

    /// A number of the schema that is always present.
    fn is_number(f: &Field) -> bool {
        matches!(f.kind, Kind::Number | Kind::Integer) && !f.optional
    }

    #[test]
    fn numbers_read_the_field_at_their_path() {
        // A plan whose every number differs, so that a getter reading another field shows.
        let mut plan = every_field_written();
        let mut v = serde_json::to_value(&plan).unwrap();
        for (i, f) in FIELDS.iter().enumerate() {
            if is_number(f) {
                let keys: Vec<&str> = f.path.split('.').collect();
                let mut at = &mut v;
                for k in &keys {
                    at = match at {
                        serde_json::Value::Array(a) => &mut a[k.parse::<usize>().unwrap()],
                        _ => &mut at[*k],
                    };
                }
                *at = serde_json::json!(1000 + i);
            }
        }
        plan = serde_json::from_value(v).unwrap();
        for (i, f) in FIELDS.iter().enumerate().filter(|(_, f)| is_number(f)) {
            let want = 1000 + i as u64;
            let value = plan.value_at(&f.path);
            assert!(
                value == Value::Number(want as f64) || value == Value::Integer(want),
                "{}: {value:?}",
                f.path
            );
        }
    }

    #[test]
    fn defaults_are_the_default_plans_values() {
        // The default plan's JSON, with the fields it leaves out at their defaults put in.
        let mut defaults = serde_json::to_value(Plan::default()).unwrap();
        defaults["robot"]["hip_yaw"] = false.into();
        defaults["robot"]["joint_limits_rad"]["hip_yaw"] =
            serde_json::to_value(crate::robot::HIP_YAW_LIMITS_RAD).unwrap();
        defaults["sim"]["imu"] = serde_json::to_value(super::super::Imu::default()).unwrap();
        defaults["stabilizer"] =
            serde_json::to_value(super::super::StabilizerSettings::default()).unwrap();
        assert_eq!(
            serde_json::from_value::<Plan>(defaults.clone()).unwrap(),
            Plan::default()
        );
        for f in FIELDS.iter().filter(|f| !f.optional) {
            let at = f.path.split('.').fold(&defaults, |v, k| match v {
                serde_json::Value::Array(a) => &a[k.parse::<usize>().unwrap()],
                _ => &v[k],
            });
            let default = serde_json::to_value(Plan::default().value_at(&f.path)).unwrap();
            assert_eq!(&default, at, "{}", f.path);
        }
    }

    #[test]
    fn the_hip_yaw_fields_are_written_only_when_not_their_defaults() {
        let text = Plan::default().to_json();
        assert!(
            !text.contains("hip_yaw") && !text.contains("yaw_rad"),
            "{text}"
        );
        let mut plan = Plan::default();
        plan.robot.hip_yaw = true;
        let text = plan.to_json();
        assert!(text.contains("\"hip_yaw\": true"), "{text}");
        assert_eq!(Plan::from_json(&text).unwrap(), plan);
        let plan = every_field_written();
        assert_eq!(Plan::from_json(&plan.to_json()).unwrap(), plan);
    }

    #[test]
    fn export_format_options_are_the_names_the_plan_reads() {
        for f in ExportFormat::NAMES {
            let format: ExportFormat = f.parse().unwrap();
            assert_eq!(format.to_string(), *f);
            assert_eq!(format.name(), *f);
        }
        assert_eq!(
            ExportFormat::NAMES.len(),
            2 + usize::from(super::super::MAX_FRAC_BITS) + 1
        );
    }

    #[test]
    fn every_group_has_fields_and_defaults_are_filled() {
        for g in groups() {
            assert!(!g.fields.is_empty(), "{}", g.id);
            for f in g.fields {
                assert_eq!(f.default == Value::Null, f.optional, "{}", f.path);
                if let Some(a) = f.applies {
                    assert!(field(a.path).is_some(), "{} applies by {}", f.path, a.path);
                }
            }
        }
    }

    #[test]
    fn ranges_refuse_what_they_say() {
        let mut p = Plan::default();
        p.robot.shank_m = 0.0;
        assert!(
            matches!(check(&p), Err(InputError::NotPositive { ref field, .. }) if field == "robot.shank_m")
        );
        p.robot.shank_m = 101.0;
        assert!(
            matches!(check(&p), Err(InputError::OutOfRange { ref field, max, .. }) if field == "robot.shank_m" && max == MAX_LENGTH_M)
        );
        let mut p = Plan::default();
        p.robot.mass_kg.knee = -1.0;
        assert!(matches!(check(&p), Err(InputError::Negative { .. })));
        let mut p = Plan::default();
        p.verify.correction_passes = 0;
        assert!(matches!(
            check(&p),
            Err(InputError::OutOfRange { min: 1.0, .. })
        ));
        let mut p = Plan::default();
        p.robot.joint_limits_rad.knee[1] = f64::NAN;
        assert!(
            matches!(check(&p), Err(InputError::NotFinite { ref field, .. }) if field == "robot.joint_limits_rad.knee")
        );
        assert!(check(&Plan::default()).is_ok());
    }

    /// `read_number` of `text` in a field of `unit`, which must be `want` within 1e-12.
    fn reads(text: &str, unit: &str, want: f64) {
        let got = read_number(text, unit).unwrap_or_else(|e| panic!("{text:?} in {unit}: {e}"));
        assert!(
            (got - want).abs() <= 1e-12,
            "{text:?} in {unit}: {got} ≠ {want}"
        );
    }

    #[test]
    fn typed_numbers_read_every_unit_of_their_quantity() {
        let deg = std::f64::consts::PI / 180.0;
        for (text, want) in [("0.1", 0.1), ("0,1", 0.1), ("0.1 m", 0.1), ("10cm", 0.1)] {
            reads(text, "m", want);
        }
        for (text, want) in [
            ("100 mm", 0.1),
            ("15mm", 0.015),
            ("1,5 cm", 0.015),
            ("-.5M", -0.5),
        ] {
            reads(text, "m", want);
        }
        // Divided by an exact 1000: the double nearest 0.015, as typing 0.015 gives.
        assert_eq!(read_number("15 mm", "m"), Ok(0.015));
        assert_eq!(read_number("10cm", "m"), Ok(0.1));
        for (text, want) in [("300 ms", 0.3), ("0.3s", 0.3), ("1e-1 s", 0.1)] {
            reads(text, "s", want);
        }
        reads("250 g", "kg", 0.25);
        reads("1.2kg", "kg", 1.2);
        for (text, want) in [
            ("5°", 5.0 * deg),
            ("5 deg", 5.0 * deg),
            ("-90 DEG", -90.0 * deg),
        ] {
            reads(text, "rad", want);
        }
        reads("0.2 rad", "rad", 0.2);
        reads("90", "°", 90.0);
        reads("90 deg", "°", 90.0);
        reads("0.5 rad", "°", 0.5 / deg);
        reads("300 °/s", "rad/s", 300.0 * deg);
        reads("5.2 deg/s", "rad/s", 5.2 * deg);
        reads("4 rad/s", "rad/s", 4.0);
        for text in ["1.1 N·m", "1.1 Nm", "1.1 N*m", "1.1 N.m", "1,1 n m"] {
            reads(text, "N·m", 1.1);
        }
        reads("11 kg·cm", "N·m", 11.0 * 0.098_066_5);
        reads("11 kgf.cm", "N·m", 11.0 * 0.098_066_5);
        reads("2 Nm/rad", "N·m/rad", 2.0);
        reads("0.04 N·m·s/rad", "N·m·s/rad", 0.04);
        reads("0.03 kg·m^2", "kg·m²", 0.03);
        reads("2048 bytes", "bytes", 2048.0);
        reads("2048 B", "bytes", 2048.0);
        reads("80%", "of stall", 0.8);
        reads("0.8", "of stall", 0.8);
        reads("0.6", "", 0.6);
        reads("+2", "", 2.0);
        reads("5.", "", 5.0);
        reads("  7  ", "", 7.0);
    }

    #[test]
    fn numbers_are_shown_to_what_their_unit_is_shown_to() {
        let sum = 0.05 + 0.05 + 0.05;
        assert_ne!(sum, 0.15);
        assert_eq!(shown_number(sum, "m"), "0.15");
        assert_eq!(shown_number(0.0005, "m"), "0.001"); // to the millimetre
        assert_eq!(shown_number(-0.0001, "m"), "0");
        assert_eq!(shown_number(2.0, "m"), "2");
        assert_eq!(shown_number(0.265_185_546_875, "s"), "0.265");
        assert_eq!(shown_number(15.011_269, "°"), "15");
        assert_eq!(shown_number(-12.46, "°"), "-12.5");
        // Other units: every digit, as typed.
        assert_eq!(shown_number(0.0385, "N·m·s/rad"), "0.0385");
        assert_eq!(shown_number(sum, ""), sum.to_string());
        // What is shown reads back as the value rounded.
        assert_eq!(read_number(&shown_number(sum, "m"), "m"), Ok(0.15));
    }

    /// The refusal of `text` in a field of `unit` (which must refuse it).
    fn refused(text: &str, unit: &str) -> TypedError {
        read_number(text, unit).expect_err(text)
    }

    #[test]
    fn typed_nothing_is_refused_as_empty() {
        for text in ["", "  ", "\t"] {
            assert_eq!(refused(text, "m"), TypedError::Empty { unit: "m".into() });
        }
        assert_eq!(
            refused("", "m").to_string(),
            "empty: type a number in m, cm or mm"
        );
        assert_eq!(refused("", "").to_string(), "empty: type a number");
    }

    #[test]
    fn typed_text_without_a_number_first_is_refused_as_not_a_number() {
        for text in [
            "abc", ".", "-", "+.", "e5", "cm", "°5", ",5,", "1.5.2", "2e", "1 000", "5-",
        ] {
            assert_eq!(
                refused(text, "m"),
                TypedError::NotANumber { text: text.into() },
                "{text:?}"
            );
        }
        assert_eq!(
            refused(" abc ", "m").to_string(),
            "“abc” is not a number: type digits, with a decimal point or comma"
        );
    }

    #[test]
    fn typed_numbers_beyond_a_double_are_refused_as_too_large() {
        assert_eq!(
            refused("1e999", "m"),
            TypedError::NotFinite {
                text: "1e999".into()
            }
        );
        // Finite as typed, not once read into the field's unit.
        assert!(matches!(
            refused("1e308 kg·cm", "N·m"),
            TypedError::NotFinite { .. }
        ));
        assert_eq!(
            refused("-1e999", "").to_string(),
            "“-1e999” is too large a number"
        );
    }

    #[test]
    fn typed_units_of_another_quantity_are_refused_never_read() {
        let unit = refused("10 kg", "m");
        assert_eq!(
            unit,
            TypedError::Unit {
                text: "10 kg".into(),
                typed: "kg".into(),
                unit: "m".into()
            }
        );
        assert_eq!(
            unit.to_string(),
            "“10 kg”: this field reads m, cm or mm, not “kg”"
        );
        for (text, field_unit) in [
            ("10c", "m"),
            ("5°", "m"),
            ("10 cm", "s"),
            ("300 ms", "rad"),
            ("5 deg", "rad/s"),
            ("1 in", "m"),
            ("5 km", "m"),
            ("10cmx", "m"),
            ("1 kB", "bytes"),
            ("80 %", "N·m"),
        ] {
            assert!(
                matches!(refused(text, field_unit), TypedError::Unit { .. }),
                "{text:?} in {field_unit:?}"
            );
        }
        assert_eq!(
            refused("1 ms", "rad").to_string(),
            "“1 ms”: this field reads rad or °, not “ms”"
        );
    }

    #[test]
    fn typed_units_in_a_field_without_one_are_refused() {
        assert_eq!(
            refused("3 m", ""),
            TypedError::Unit {
                text: "3 m".into(),
                typed: "m".into(),
                unit: String::new()
            }
        );
        assert_eq!(
            refused("3 m", "").to_string(),
            "“3 m”: this field takes a plain number, without a unit (not “m”)"
        );
    }

    #[test]
    fn every_unit_of_the_schema_reads_its_own_name() {
        for f in FIELDS.iter().filter(|f| matches!(f.kind, Kind::Number)) {
            let text = format!("2 {}", f.unit);
            let want = if f.unit == "of stall" {
                None
            } else {
                Some(2.0)
            };
            assert_eq!(read_number(&text, f.unit).ok(), want, "{}", f.path);
            assert_eq!(read_number("2", f.unit), Ok(2.0), "{}", f.path);
        }
    }

    #[test]
    fn a_servo_change_is_checked_by_its_row_and_named() {
        let mut servos = Servos::default();
        *servos.joints.get_mut("r_knee").unwrap() = Some(Overrides {
            stall_torque_nm: Some(0.0),
            ..Overrides::default()
        });
        let e = check_servo(&servos, TEN).unwrap_err();
        // In words; the path is the error's field (the CLI prints it, the page on hover).
        assert_eq!(
            e.to_string(),
            "right knee stall torque must be more than 0 N·m and at most 1e9 N·m, got 0"
        );
        assert_eq!(
            e.field().unwrap(),
            "robot.servo.joints.r_knee.stall_torque_nm"
        );
        let servos = Servos {
            backlash_rad: Some(4.0),
            ..Servos::default()
        };
        assert!(matches!(
            check_servo(&servos, TEN),
            Err(InputError::OutOfRange { ref field, .. }) if field == "robot.servo.backlash_rad"
        ));
        let servos = Servos {
            rotor_inertia_kg_m2: Some(-1.0),
            ..Servos::default()
        };
        assert!(matches!(
            check_servo(&servos, TEN),
            Err(InputError::Negative { .. })
        ));
        let servos = Servos {
            damping_nm_s_per_rad: Some(f64::NAN),
            ..Servos::default()
        };
        assert!(matches!(
            check_servo(&servos, TEN),
            Err(InputError::NotFinite { .. })
        ));
    }

    #[test]
    fn a_hip_yaw_override_needs_the_hip_yaw() {
        let mut servos = Servos::default();
        *servos.joints.get_mut("r_hip_yaw").unwrap() = Some(Overrides::default());
        let e = check_servo(&servos, TEN).unwrap_err();
        assert_eq!(
            e.to_string(),
            "right hip yaw: the robot has no such joint (it has no hip yaw joints)"
        );
        assert_eq!(e.field().unwrap(), "robot.servo.joints.r_hip_yaw");
        assert_eq!(check_servo(&servos, Joints { hip_yaw: true }), Ok(()));
    }
}
