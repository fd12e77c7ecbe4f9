//! The plan's schema: every setting of the plan (each scalar field outside the footprint list and
//! the per-joint servo overrides) with its JSON path, label, unit, kind, range and group, in one
//! table, [`FIELDS`].
//!
//! - [`crate::Plan::validate`] checks each field's range from it ([`check`]); only the checks
//!   that relate two fields (the COM above the ankle, the preview horizon above `dt_s`, …) are
//!   written out in `plan.rs`.
//! - The page builds its settings form from [`groups`] (the binding's `plan_schema()`), with
//!   each field's default read from [`crate::Plan::default`] through serde.
//! - The user guide's field table is [`markdown`] (`zmpwalk schema` prints it;
//!   `cargo test --test generated` writes it into `docs/book/src/generated/settings.md`).
//!
//! The struct definitions with serde's derives stay the one place for names and types; a test
//! checks that [`FIELDS`] lists exactly the leaves of the default plan's JSON.

use super::{MAX_CORRECTION_PASSES, MAX_LENGTH_M, MAX_MASS_KG, MAX_SIM_DT_S, Plan};
use crate::error::{ANY, FieldPath, InputError, POSITIVE, Range};
use crate::kinematics::{ALL_JOINT_NAMES, Joints};
use crate::servo::{Overrides, Servos};
use serde::Serialize;

/// What a field holds, as the page edits it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Number,
    Integer,
    Boolean,
    /// One of the names of `options`.
    Enum,
}

/// `>= 0`.
const NON_NEGATIVE: Range = Range {
    min: Some(0.0),
    min_exclusive: false,
    max: None,
};
const fn at_most(range: Range, max: f64) -> Range {
    Range {
        max: Some(max),
        ..range
    }
}

/// A robot length: `(0, 100 m]`.
const LENGTH: Range = at_most(POSITIVE, MAX_LENGTH_M);

/// A field's value: its default ([`FieldInfo::default`]), or one another field must hold for
/// this one to apply (`controller.qe` only for `lq_servo` and `preview`). Serialised as the plain
/// JSON value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    Name(&'static str),
    Bool(bool),
    Number(f64),
    Integer(u64),
    /// Absent: the preset's value.
    Null,
}

/// When a field applies: the value at `path` is one of `values`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Applies {
    pub path: &'static str,
    pub values: &'static [Value],
}

/// A group of settings, as the page shows them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    Geometry,
    Masses,
    Timing,
    Controller,
    Servo,
    Verification,
    Export,
    Simulation,
    JointLimits,
}

impl Group {
    /// In the page's order, the order of its steps: the robot (geometry, masses, joint limits,
    /// servos), the steps' timing, the controller, the verification and the physics replay, the
    /// export.
    pub const ALL: [Group; 9] = [
        Group::Geometry,
        Group::Masses,
        Group::JointLimits,
        Group::Servo,
        Group::Timing,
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
            Group::JointLimits => ("joint_limits", "Joint limits [rad]", ""),
        }
    }
}

/// One setting of the plan.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// Dotted JSON path; an array element by its index (`robot.joint_limits_rad.knee.0`).
    pub path: &'static str,
    pub group: Group,
    /// Short label for a form.
    pub label: &'static str,
    /// `m`, `s`, `kg`, `rad`, `bytes`, or empty.
    pub unit: &'static str,
    pub kind: Kind,
    /// The names an `Enum` takes.
    pub options: &'static [&'static str],
    /// The range a number must lie in (always finite).
    pub range: Range,
    /// Step of the page's number input.
    pub step: Option<f64>,
    pub applies: Option<Applies>,
    /// What it means, one line (the user guide's table).
    pub doc: &'static str,
    /// The field may be absent (`null`): then a preset gives its value. Its range is checked
    /// where the preset is applied ([`check`]).
    pub optional: bool,
    /// The field's value of a plan, for a number that is always present.
    value: Option<fn(&Plan) -> f64>,
    /// The field's value of a plan, for a name or a flag.
    choice: Option<fn(&Plan) -> Value>,
}

impl Field {
    /// The field's value in `plan` (`Null` for an optional field, whose value the preset gives).
    pub fn value_in(&self, plan: &Plan) -> Value {
        match (self.value, self.choice) {
            (Some(v), _) if self.kind == Kind::Integer => Value::Integer(v(plan) as u64),
            (Some(v), _) => Value::Number(v(plan)),
            (None, Some(c)) => c(plan),
            (None, None) => Value::Null,
        }
    }
}

// One row of the table below: the arguments are its columns.
#[allow(clippy::too_many_arguments)]
const fn number(
    path: &'static str,
    group: Group,
    label: &'static str,
    unit: &'static str,
    range: Range,
    step: f64,
    doc: &'static str,
    value: fn(&Plan) -> f64,
) -> Field {
    Field {
        path,
        group,
        label,
        unit,
        kind: Kind::Number,
        options: &[],
        range,
        step: Some(step),
        applies: None,
        doc,
        optional: false,
        value: Some(value),
        choice: None,
    }
}

/// A number that may be absent (a change to a preset), with the range its check applies.
const fn optional(
    path: &'static str,
    group: Group,
    label: &'static str,
    unit: &'static str,
    range: Range,
    doc: &'static str,
) -> Field {
    Field {
        path,
        group,
        label,
        unit,
        kind: Kind::Number,
        options: &[],
        range,
        step: None,
        applies: None,
        doc,
        optional: true,
        value: None,
        choice: None,
    }
}

const fn integer(field: Field) -> Field {
    Field {
        kind: Kind::Integer,
        ..field
    }
}

const fn applies(field: Field, path: &'static str, values: &'static [Value]) -> Field {
    Field {
        applies: Some(Applies { path, values }),
        ..field
    }
}

const fn choice(
    path: &'static str,
    group: Group,
    label: &'static str,
    kind: Kind,
    options: &'static [&'static str],
    doc: &'static str,
    value: fn(&Plan) -> Value,
) -> Field {
    Field {
        path,
        group,
        label,
        unit: "",
        kind,
        options,
        range: ANY,
        step: None,
        applies: None,
        doc,
        optional: false,
        value: None,
        choice: Some(value),
    }
}

/// The names of an enum's `ALL`, in its order, by its const `name()`: the options of the enum's
/// field. A macro because a const fn cannot call a method of a type parameter.
macro_rules! names {
    ($t:ty) => {{
        let mut names = [""; <$t>::ALL.len()];
        let mut i = 0;
        while i < names.len() {
            names[i] = <$t>::ALL[i].name();
            i += 1;
        }
        names
    }};
}

const CONTROLLERS: &[&str] = &names!(super::ControllerKind);
const BOARDS: &[&str] = &names!(super::BoardKind);
const SERVO_PRESETS: &[&str] = &names!(super::ServoPreset);
const ROBOT_SERVOS: &[&str] = &names!(crate::servo::Preset);
const SIM_COMMANDS: &[&str] = &names!(super::SimCommand);
/// The names of `export.format`, which has no `ALL` (`q0` … `q14` are one variant; each name
/// parses and reads back, a test checks).
const EXPORT_FORMATS: &[&str] = &[
    "q15", "q0", "q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8", "q9", "q10", "q11", "q12", "q13",
    "q14", "servo",
];
/// Largest servo value a plan may give ([`crate::servo::MAX_SERVO_VALUE`]).
const SERVO_VALUE: Range = at_most(POSITIVE, crate::servo::MAX_SERVO_VALUE);
/// An angle threshold: `(0, π]`.
const ANGLE: Range = at_most(POSITIVE, std::f64::consts::PI);

/// A joint-limit pair as two fields, lower and upper.
macro_rules! joint_limit {
    ($joint:ident, $label:literal) => {
        [
            number(
                concat!("robot.joint_limits_rad.", stringify!($joint), ".0"),
                Group::JointLimits,
                concat!($label, " lower"),
                "rad",
                ANY,
                0.05,
                concat!("lower limit of the ", $label, " (both legs)"),
                |p| p.robot.joint_limits_rad.$joint[0],
            ),
            number(
                concat!("robot.joint_limits_rad.", stringify!($joint), ".1"),
                Group::JointLimits,
                concat!($label, " upper"),
                "rad",
                ANY,
                0.05,
                concat!("upper limit of the ", $label, " (both legs)"),
                |p| p.robot.joint_limits_rad.$joint[1],
            ),
        ]
    };
}

const LQ_OR_PREVIEW: &[Value] = &[Value::Name("lq_servo"), Value::Name("preview")];

const HIP_YAW: &[Value] = &[Value::Bool(true)];

/// Every setting of the plan, in the page's order.
pub const FIELDS: &[Field] = &{
    use Group::*;
    let [hy0, hy1] = joint_limit!(hip_yaw, "hip yaw");
    let [hr0, hr1] = joint_limit!(hip_roll, "hip roll");
    let [hp0, hp1] = joint_limit!(hip_pitch, "hip pitch");
    let [k0, k1] = joint_limit!(knee, "knee");
    let [ap0, ap1] = joint_limit!(ankle_pitch, "ankle pitch");
    let [ar0, ar1] = joint_limit!(ankle_roll, "ankle roll");
    [
        number(
            "robot.shank_m",
            Geometry,
            "shank length (ankle to knee), l1",
            "m",
            LENGTH,
            0.005,
            "l1, ankle–knee length",
            |p| p.robot.shank_m,
        ),
        number(
            "robot.thigh_m",
            Geometry,
            "thigh length (knee to hip), l2",
            "m",
            LENGTH,
            0.005,
            "l2, knee–hip length",
            |p| p.robot.thigh_m,
        ),
        number(
            "robot.hip_width_m",
            Geometry,
            "hip width (hip joint to hip joint), l3",
            "m",
            LENGTH,
            0.005,
            "l3, distance between the hip joints",
            |p| p.robot.hip_width_m,
        ),
        number(
            "robot.ankle_height_m",
            Geometry,
            "ankle height",
            "m",
            LENGTH,
            0.005,
            "ankle joint above the sole",
            |p| p.robot.ankle_height_m,
        ),
        number(
            "robot.foot_length_m",
            Geometry,
            "foot length",
            "m",
            LENGTH,
            0.005,
            "sole length along x, centred on the footprint",
            |p| p.robot.foot_length_m,
        ),
        number(
            "robot.foot_width_m",
            Geometry,
            "foot width",
            "m",
            LENGTH,
            0.005,
            "sole width along y, centred on the footprint",
            |p| p.robot.foot_width_m,
        ),
        number(
            "robot.com_height_m",
            Geometry,
            "pelvis height (the centre of mass), zc",
            "m",
            LENGTH,
            0.005,
            "zc, height of the pelvis centre (the COM, by the paper's assumption); above the ankle joint",
            |p| p.robot.com_height_m,
        ),
        choice(
            "robot.hip_yaw",
            Geometry,
            "hip yaw joints",
            Kind::Boolean,
            &[],
            "a hip yaw joint first in each leg (12-DOF legs): the feet can turn, footprints take yaw_rad",
            |p| Value::Bool(p.robot.hip_yaw),
        ),
        number(
            "robot.mass_kg.pelvis",
            Masses,
            "pelvis",
            "kg",
            at_most(POSITIVE, MAX_MASS_KG),
            0.05,
            "point mass at the pelvis centre",
            |p| p.robot.mass_kg.pelvis,
        ),
        number(
            "robot.mass_kg.hip",
            Masses,
            "each hip",
            "kg",
            at_most(NON_NEGATIVE, MAX_MASS_KG),
            0.01,
            "point mass at each hip joint",
            |p| p.robot.mass_kg.hip,
        ),
        number(
            "robot.mass_kg.knee",
            Masses,
            "each knee",
            "kg",
            at_most(NON_NEGATIVE, MAX_MASS_KG),
            0.01,
            "point mass at each knee",
            |p| p.robot.mass_kg.knee,
        ),
        number(
            "robot.mass_kg.ankle",
            Masses,
            "each ankle",
            "kg",
            at_most(NON_NEGATIVE, MAX_MASS_KG),
            0.01,
            "point mass at each ankle joint",
            |p| p.robot.mass_kg.ankle,
        ),
        number(
            "timing.single_support_s",
            Timing,
            "single support",
            "s",
            POSITIVE,
            0.05,
            "single-support time of a step (a footprint may override it)",
            |p| p.timing.single_support_s,
        ),
        number(
            "timing.double_support_s",
            Timing,
            "double support",
            "s",
            POSITIVE,
            0.05,
            "double-support time before a step (a footprint may override it)",
            |p| p.timing.double_support_s,
        ),
        number(
            "timing.start_s",
            Timing,
            "stand before",
            "s",
            POSITIVE,
            0.1,
            "standing before the first step",
            |p| p.timing.start_s,
        ),
        number(
            "timing.end_s",
            Timing,
            "stand after",
            "s",
            POSITIVE,
            0.1,
            "standing after the last step",
            |p| p.timing.end_s,
        ),
        number(
            "timing.step_height_m",
            Timing,
            "step height",
            "m",
            LENGTH,
            0.005,
            "peak lift of the swing foot",
            |p| p.timing.step_height_m,
        ),
        number(
            "timing.dt_s",
            Timing,
            "planner time step, dt",
            "s",
            POSITIVE,
            0.001,
            "planner sample period",
            |p| p.timing.dt_s,
        ),
        number(
            "timing.export_period_s",
            Timing,
            "table period, Tc",
            "s",
            POSITIVE,
            0.005,
            "period of the exported table (the paper's Tc), an integer multiple of dt_s",
            |p| p.timing.export_period_s,
        ),
        choice(
            "controller.kind",
            Controller,
            "body path generator (COM)",
            Kind::Enum,
            CONTROLLERS,
            "lq_servo (the paper), preview (Kajita 2003) or exact",
            |p| Value::Name(p.controller.kind.name()),
        ),
        applies(
            number(
                "controller.qe",
                Controller,
                "ZMP error weight, qe",
                "",
                POSITIVE,
                0.1,
                "weight on the ZMP tracking error",
                |p| p.controller.qe,
            ),
            "controller.kind",
            LQ_OR_PREVIEW,
        ),
        applies(
            number(
                "controller.r",
                Controller,
                "input weight (jerk), r",
                "",
                POSITIVE,
                1e-7,
                "weight on the input (jerk for preview, its derivative for lq_servo)",
                |p| p.controller.r,
            ),
            "controller.kind",
            LQ_OR_PREVIEW,
        ),
        applies(
            number(
                "controller.preview_s",
                Controller,
                "preview horizon",
                "s",
                at_most(POSITIVE, super::MAX_PREVIEW_S),
                0.1,
                "preview horizon, between dt_s and 10 s",
                |p| p.controller.preview_s,
            ),
            "controller.kind",
            &[Value::Name("preview")],
        ),
        applies(
            number(
                "controller.lead_s",
                Controller,
                "lead",
                "s",
                NON_NEGATIVE,
                0.05,
                "feed the reference this much early (0 = the paper's method)",
                |p| p.controller.lead_s,
            ),
            "controller.kind",
            &[Value::Name("lq_servo")],
        ),
        choice(
            "robot.servo.preset",
            Servo,
            "servo",
            Kind::Enum,
            ROBOT_SERVOS,
            "the servo of every joint: a preset from datasheets and identifications (user guide: Can the servos carry it?), or ideal (infinitely strong and fast)",
            |p| Value::Name(p.robot.servo.preset.name()),
        ),
        optional(
            "robot.servo.stall_torque_nm",
            Servo,
            "stall torque",
            "N·m",
            SERVO_VALUE,
            "stall torque at the supply voltage (the torque–speed line's end)",
        ),
        optional(
            "robot.servo.no_load_speed_rad_s",
            Servo,
            "no-load speed",
            "rad/s",
            SERVO_VALUE,
            "speed without load at the supply voltage (the line's other end)",
        ),
        optional(
            "robot.servo.rotor_inertia_kg_m2",
            Servo,
            "rotor inertia",
            "kg·m²",
            at_most(NON_NEGATIVE, crate::servo::MAX_SERVO_VALUE),
            "armature inertia seen at the output shaft",
        ),
        optional(
            "robot.servo.stiffness_nm_per_rad",
            Servo,
            "stiffness",
            "N·m/rad",
            SERVO_VALUE,
            "position loop as a spring (physics replay)",
        ),
        optional(
            "robot.servo.damping_nm_s_per_rad",
            Servo,
            "damping",
            "N·m·s/rad",
            at_most(NON_NEGATIVE, crate::servo::MAX_SERVO_VALUE),
            "position loop as a damper (physics replay)",
        ),
        optional(
            "robot.servo.backlash_rad",
            Servo,
            "backlash",
            "rad",
            at_most(NON_NEGATIVE, std::f64::consts::PI),
            "play of the gear train (physics replay)",
        ),
        optional(
            "robot.servo.coulomb_friction_nm",
            Servo,
            "Coulomb friction",
            "N·m",
            at_most(NON_NEGATIVE, crate::servo::MAX_SERVO_VALUE),
            "dry friction of the gear train, MuJoCo's frictionloss (physics replay)",
        ),
        optional(
            "robot.servo.command_delay_s",
            Servo,
            "command delay",
            "s",
            at_most(NON_NEGATIVE, crate::servo::MAX_COMMAND_DELAY_S),
            "time a command takes to reach the servo's loop, bus and firmware (physics replay)",
        ),
        number(
            "verify.torque_fraction",
            Verification,
            "usable torque",
            "of stall",
            at_most(POSITIVE, 1.0),
            0.05,
            "fraction of stall torque a servo may carry (ROBOTIS: stable motion at 1/5 of stall or less)",
            |p| p.verify.torque_fraction,
        ),
        number(
            "verify.min_margin_m",
            Verification,
            "required margin",
            "m",
            NON_NEGATIVE,
            0.001,
            "distance the multi-mass ZMP must keep inside the support area for \"stable\" (at most half the sole's smaller side)",
            |p| p.verify.min_margin_m,
        ),
        choice(
            "verify.multibody_correction",
            Verification,
            "multi-body correction",
            Kind::Boolean,
            &[],
            "run the controller again on the multi-mass ZMP error (Kajita 2003's two-stage scheme)",
            |p| Value::Bool(p.verify.multibody_correction),
        ),
        applies(
            integer(number(
                "verify.correction_passes",
                Verification,
                "correction passes",
                "",
                Range {
                    min: Some(1.0),
                    min_exclusive: false,
                    max: Some(MAX_CORRECTION_PASSES as f64),
                },
                1.0,
                "passes of the correction when it is on",
                |p| f64::from(p.verify.correction_passes),
            )),
            "verify.multibody_correction",
            &[Value::Bool(true)],
        ),
        choice(
            "export.board",
            Export,
            "board",
            Kind::Enum,
            BOARDS,
            "the board of the firmware bundle (gait.h, the example program for it and a README) and of the flash fit",
            |p| Value::Name(p.export.board.name()),
        ),
        choice(
            "export.format",
            Export,
            "number format",
            Kind::Enum,
            EXPORT_FORMATS,
            "number format of gait.h: q15 (angle/π), qN (radians with N fraction bits) or servo",
            |p| named(EXPORT_FORMATS, &p.export.format.to_string()),
        ),
        choice(
            "export.servo.preset",
            Export,
            "servo units",
            Kind::Enum,
            SERVO_PRESETS,
            "the servos' units: of the servo format, and of the calibration check (export.servo.joints: per-joint zero, sign, units_per_rad, min, max)",
            |p| Value::Name(p.export.servo.preset.name()),
        ),
        integer(number(
            "export.flash_budget_bytes",
            Export,
            "flash budget",
            "bytes",
            POSITIVE,
            1024.0,
            "largest table gait.h may hold (131072: about what a dsPIC30F6014 has free)",
            |p| p.export.flash_budget_bytes as f64,
        )),
        choice(
            "export.compensate_compliance",
            Export,
            "compensate servo give",
            Kind::Boolean,
            &[],
            "command each joint its planned angle plus what its servo gives way under its load, (torque + damping × speed) / stiffness, so that a soft servo lands on the plan (user guide: Servo give)",
            |p| Value::Bool(p.export.compensate_compliance),
        ),
        number(
            "sim.dt_s",
            Simulation,
            "physics step",
            "s",
            at_most(POSITIVE, MAX_SIM_DT_S),
            0.0001,
            "physics step, at most 1 ms; timing.export_period_s an integer multiple of it",
            |p| p.sim.dt_s,
        ),
        number(
            "sim.friction",
            Simulation,
            "floor friction",
            "",
            at_most(NON_NEGATIVE, 10.0),
            0.05,
            "Coulomb friction coefficient between the soles and the floor",
            |p| p.sim.friction,
        ),
        choice(
            "sim.command",
            Simulation,
            "command",
            Kind::Enum,
            SIM_COMMANDS,
            "hold: row k commanded for export_period_s (as the firmware plays it); linear: from row k to row k + 1",
            |p| Value::Name(p.sim.command.name()),
        ),
        number(
            "sim.settle_s",
            Simulation,
            "settle",
            "s",
            at_most(NON_NEGATIVE, 10.0),
            0.1,
            "the first row held before the walk, the robot standing in its pose",
            |p| p.sim.settle_s,
        ),
        number(
            "sim.max_pelvis_drop_m",
            Simulation,
            "fall: pelvis drop",
            "m",
            LENGTH,
            0.005,
            "falls when the pelvis drops this far below the plan's pelvis height",
            |p| p.sim.max_pelvis_drop_m,
        ),
        number(
            "sim.max_pelvis_tilt_rad",
            Simulation,
            "fall: pelvis tilt",
            "rad",
            ANGLE,
            0.05,
            "falls when the pelvis tilts this far from upright",
            |p| p.sim.max_pelvis_tilt_rad,
        ),
        number(
            "sim.max_sole_tilt_rad",
            Simulation,
            "rock: sole tilt",
            "rad",
            ANGLE,
            0.01,
            "rocks when a sole the plan has on the ground tilts this far from flat",
            |p| p.sim.max_sole_tilt_rad,
        ),
        number(
            "sim.max_sole_slip_m",
            Simulation,
            "slip: sole slide",
            "m",
            LENGTH,
            0.001,
            "slips when a sole the plan has on the ground slides this far while it stands",
            |p| p.sim.max_sole_slip_m,
        ),
        number(
            "sim.max_final_error_m",
            Simulation,
            "slip: final error",
            "m",
            LENGTH,
            0.005,
            "slips when the final pelvis lies this far (horizontally) from the plan's",
            |p| p.sim.max_final_error_m,
        ),
        number(
            "sim.max_final_heading_error_rad",
            Simulation,
            "slip: final heading",
            "rad",
            ANGLE,
            0.01,
            "slips when the final pelvis heading is this far from the plan's",
            |p| p.sim.max_final_heading_error_rad,
        ),
        applies(hy0, "robot.hip_yaw", HIP_YAW),
        applies(hy1, "robot.hip_yaw", HIP_YAW),
        hr0,
        hr1,
        hp0,
        hp1,
        k0,
        k1,
        ap0,
        ap1,
        ar0,
        ar1,
    ]
};

/// The one of `options` that is `name` (an export format's name, made at run time).
fn named(options: &'static [&'static str], name: &str) -> Value {
    options
        .iter()
        .find(|o| **o == name)
        .map_or(Value::Null, |o| Value::Name(o))
}

/// The field at a dotted path.
pub fn field(path: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.path == path)
}

/// Checks every number of `plan` against its field's range, the servo's changes for all joints
/// and for each joint too (`check_servo`). The error names the field by its path (a
/// joint-limit pair by the pair's path, `robot.joint_limits_rad.knee`).
pub fn check(plan: &Plan) -> Result<(), InputError> {
    for f in FIELDS {
        let Some(value) = f.value else { continue };
        let path = f.path.strip_suffix(".0").or(f.path.strip_suffix(".1"));
        f.range
            .check(&|| FieldPath::new(path.unwrap_or(f.path)), value(plan))?;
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
                    path: f.path,
                    label: f.label,
                    unit: f.unit,
                    kind: f.kind,
                    options: (f.kind == Kind::Enum).then_some(f.options),
                    option_words: (f.kind == Kind::Enum)
                        .then(|| f.options.iter().map(|o| option_words(f.path, o)).collect()),
                    default: f.value_in(&defaults),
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
    use crate::plan::ExportFormat;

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

    #[test]
    fn numbers_read_the_field_at_their_path() {
        // A plan whose every number differs, so that a getter reading another field shows.
        let mut plan = every_field_written();
        let mut v = serde_json::to_value(&plan).unwrap();
        for (i, f) in FIELDS.iter().enumerate() {
            if f.value.is_some() {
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
        for (i, f) in FIELDS.iter().enumerate() {
            if let Some(value) = f.value {
                assert_eq!(value(&plan), (1000 + i) as f64, "{}", f.path);
            }
        }
    }

    #[test]
    fn defaults_are_the_default_plans_values() {
        // The default plan's JSON, with the fields it leaves out at their defaults put in.
        let mut defaults = serde_json::to_value(Plan::default()).unwrap();
        defaults["robot"]["hip_yaw"] = false.into();
        defaults["robot"]["joint_limits_rad"]["hip_yaw"] =
            serde_json::to_value(crate::robot::HIP_YAW_LIMITS_RAD).unwrap();
        assert_eq!(
            serde_json::from_value::<Plan>(defaults.clone()).unwrap(),
            Plan::default()
        );
        for f in FIELDS.iter().filter(|f| !f.optional) {
            let at = f.path.split('.').fold(&defaults, |v, k| match v {
                serde_json::Value::Array(a) => &a[k.parse::<usize>().unwrap()],
                _ => &v[k],
            });
            let default = serde_json::to_value(f.value_in(&Plan::default())).unwrap();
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
        for f in EXPORT_FORMATS {
            let format: ExportFormat = f.parse().unwrap();
            assert_eq!(format.to_string(), *f);
        }
        assert_eq!(
            EXPORT_FORMATS.len(),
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
