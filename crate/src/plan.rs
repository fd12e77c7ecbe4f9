//! The plan: the public input (JSON format `zmpwalk-plan/1`), its defaults and its validation.
//!
//! Frames follow REP-103: world x forward, y left, z up; metres, seconds, radians, kilograms.
//! Every field has a default (an empty object `{}` is the default walk) and unknown fields are an
//! error. [`Plan::from_json`] parses and validates; [`Plan::validate`] checks a plan built in code.

use crate::error::{ANY, FieldPath, Holds, InputError, POSITIVE, PlanError, Range, Segment};
use crate::footsteps::{self, Direction, Footprint, StepTiming};
use crate::kinematics::{ALL_JOINT_NAMES, ByJoint, Joints, PerJoint};
use crate::names::Names;
use crate::robot::Robot;
use crate::setting::{LENGTH, NON_NEGATIVE, Schema, at_most};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::fmt;

pub mod schema;

/// The `format` string this version reads and writes.
pub const FORMAT: &str = "zmpwalk-plan/1";
/// Largest number of samples (at `dt_s`) a plan may imply.
pub const MAX_SAMPLES: usize = 1_000_000;
/// Longest preview horizon \[s\]: far beyond what preview control needs (Kajita uses 1.6 s), and a
/// bound on the size of the preview-gain table.
pub const MAX_PREVIEW_S: f64 = 10.0;
/// Most passes of the multi-body correction a plan may ask for.
pub const MAX_CORRECTION_PASSES: u32 = 10;

/// Tolerance on `duration / dt` so that a duration that is a multiple of `dt` up to rounding
/// keeps its last sample.
const SAMPLE_EPS: f64 = 1e-9;

/// A walk to plan: robot, timing, controller and footprints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
pub struct Plan {
    #[schema(skip)]
    pub format: String,
    pub robot: Robot,
    pub timing: Timing,
    pub controller: Controller,
    pub export: Export,
    #[schema(skip)]
    pub footprints: Vec<Footprint>,
    pub verify: Verify,
    pub sim: Sim,
    /// The IMU feedback added to the table's rows ([`crate::stabilizer`]); off by default, and
    /// written only when not its default, so that a plan without it reads as before it.
    #[serde(skip_serializing_if = "StabilizerSettings::is_default")]
    pub stabilizer: StabilizerSettings,
}

/// Step timing and sampling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Timing)]
pub struct Timing {
    /// planner sample period.
    #[schema(label = "planner time step, dt", unit = "s", range = POSITIVE, step = 0.001)]
    #[schema(before = "export_period_s")]
    pub dt_s: f64,
    /// single-support time of a step (a footprint may override it).
    #[schema(label = "single support", unit = "s", range = POSITIVE, step = 0.05)]
    pub single_support_s: f64,
    /// double-support time before a step (a footprint may override it).
    #[schema(label = "double support", unit = "s", range = POSITIVE, step = 0.05)]
    pub double_support_s: f64,
    /// standing before the first step.
    #[schema(label = "stand before", unit = "s", range = POSITIVE, step = 0.1)]
    pub start_s: f64,
    /// standing after the last step.
    #[schema(label = "stand after", unit = "s", range = POSITIVE, step = 0.1)]
    pub end_s: f64,
    /// peak lift of the swing foot.
    #[schema(label = "step height", unit = "m", range = LENGTH, step = 0.005)]
    pub step_height_m: f64,
    /// period of the exported table (the paper's Tc), an integer multiple of dt_s.
    #[schema(label = "table period, Tc", unit = "s", range = POSITIVE, step = 0.005)]
    pub export_period_s: f64,
}

/// Which COM generator to run, and its weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Controller)]
pub struct Controller {
    /// lq_servo (the paper), preview (Kajita 2003) or exact.
    #[schema(label = "body path generator (COM)")]
    pub kind: ControllerKind,
    /// weight on the ZMP tracking error.
    #[schema(label = "ZMP error weight, qe", range = POSITIVE, step = 0.1)]
    #[schema(applies(path = "controller.kind", values = ["lq_servo", "preview"]))]
    pub qe: f64,
    /// weight on the input (jerk for preview, its derivative for lq_servo).
    #[schema(label = "input weight (jerk), r", range = POSITIVE, step = 1e-7)]
    #[schema(applies(path = "controller.kind", values = ["lq_servo", "preview"]))]
    pub r: f64,
    /// preview horizon, between dt_s and 10 s.
    #[schema(label = "preview horizon", unit = "s", range = at_most(POSITIVE, MAX_PREVIEW_S))]
    #[schema(step = 0.1, applies(path = "controller.kind", values = ["preview"]))]
    pub preview_s: f64,
    /// feed the reference this much early (0 = the paper's method).
    #[schema(label = "lead", unit = "s", range = NON_NEGATIVE, step = 0.05)]
    #[schema(applies(path = "controller.kind", values = ["lq_servo"]))]
    pub lead_s: f64,
}

/// Stability verification of the planned walk with the legs' masses ([`crate::verify`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Verification)]
pub struct Verify {
    /// distance the multi-mass ZMP must keep inside the support area for "stable" (at most half
    /// the sole's smaller side).
    #[schema(label = "required margin", unit = "m", range = NON_NEGATIVE, step = 0.001)]
    pub min_margin_m: f64,
    /// run the controller again on the multi-mass ZMP error (Kajita 2003's two-stage scheme).
    ///
    /// The controller runs on the reference minus the multi-mass ZMP error, so that the ZMP of
    /// the robot with heavy legs follows the reference too.
    #[schema(label = "multi-body correction")]
    pub multibody_correction: bool,
    /// passes of the correction when it is on.
    ///
    /// Each re-runs the controller and the IK.
    #[schema(label = "correction passes", range = CORRECTION_PASSES, step = 1.0)]
    #[schema(applies(path = "verify.multibody_correction", values = [true]))]
    pub correction_passes: u32,
    /// fraction of stall torque a servo may carry (ROBOTIS: stable motion at 1/5 of stall or
    /// less).
    ///
    /// Of each servo's stall torque ([`crate::servo`]).
    #[schema(label = "usable torque", unit = "of stall", range = at_most(POSITIVE, 1.0))]
    #[schema(step = 0.05, before = "min_margin_m")]
    pub torque_fraction: f64,
}

/// `verify.correction_passes`: `[1, MAX_CORRECTION_PASSES]`.
const CORRECTION_PASSES: Range = Range {
    min: Some(1.0),
    min_exclusive: false,
    max: Some(MAX_CORRECTION_PASSES as f64),
};

/// The physics replay of the joint table (`zmpwalk simulate`, the crate `zmpwalk_physics`): the
/// step, the floor, how the rows are played, and the thresholds of its verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Simulation)]
pub struct Sim {
    /// physics step, at most 1 ms; timing.export_period_s an integer multiple of it.
    ///
    /// At most [`MAX_SIM_DT_S`]; the replay checks the multiple (`zmpwalk_physics::check_plan`).
    #[schema(label = "physics step", unit = "s", range = at_most(POSITIVE, MAX_SIM_DT_S))]
    #[schema(step = 0.0001)]
    pub dt_s: f64,
    /// Coulomb friction coefficient between the soles and the floor.
    #[schema(label = "floor friction", range = at_most(NON_NEGATIVE, 10.0), step = 0.05)]
    pub friction: f64,
    /// hold: row k commanded for export_period_s (as the firmware plays it); linear: from row k
    /// to row k + 1.
    #[schema(label = "command")]
    pub command: SimCommand,
    /// the first row held before the walk, the robot standing in its pose.
    #[schema(label = "settle", unit = "s", range = at_most(NON_NEGATIVE, 10.0), step = 0.1)]
    pub settle_s: f64,
    /// falls when the pelvis drops this far below the plan's pelvis height.
    #[schema(label = "fall: pelvis drop", unit = "m", range = LENGTH, step = 0.005)]
    pub max_pelvis_drop_m: f64,
    /// falls when the pelvis tilts this far from upright.
    #[schema(label = "fall: pelvis tilt", unit = "rad", range = ANGLE, step = 0.05)]
    pub max_pelvis_tilt_rad: f64,
    /// rocks when a sole the plan has on the ground tilts this far from flat.
    #[schema(label = "rock: sole tilt", unit = "rad", range = ANGLE, step = 0.01)]
    pub max_sole_tilt_rad: f64,
    /// slips when a sole the plan has on the ground slides this far while it stands.
    #[schema(label = "slip: sole slide", unit = "m", range = LENGTH, step = 0.001)]
    pub max_sole_slip_m: f64,
    /// slips when the final pelvis lies this far (horizontally) from the plan's.
    #[schema(label = "slip: final error", unit = "m", range = LENGTH, step = 0.005)]
    pub max_final_error_m: f64,
    /// slips when the final pelvis heading is this far from the plan's.
    ///
    /// A turn the soles did not follow: they twisted on the floor.
    #[schema(label = "slip: final heading", unit = "rad", range = ANGLE, step = 0.01)]
    pub max_final_heading_error_rad: f64,
    /// The IMU on the pelvis, as the replay reads it for the stabilizer; written only when not
    /// its default.
    #[serde(skip_serializing_if = "Imu::is_default")]
    pub imu: Imu,
}

/// The IMU on the pelvis, an MPU-6050-class part read at its lowest full scales (gyro ±250 °/s
/// at 131 LSB per °/s, accelerometer ±2 g at 16 384 LSB per g: raw 16-bit counts), as the
/// physics replay models it (`zmpwalk_physics`'s `imu` module: noise, bias, quantisation,
/// saturation, latency). The defaults are the datasheet's (InvenSense PS-MPU-6000A-00 rev. 3.4,
/// tables 6.1 and 6.2): the noise densities, and the initial zero-rate and zero-g tolerances as
/// the bias of an uncalibrated part (the stabilizer calibrates both away while the robot
/// stands at the start, [`crate::stabilizer`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Simulation)]
pub struct Imu {
    /// coordinate of the IMU in the pelvis's frame.
    #[schema(label = "IMU position", unit = "m", step = 0.005)]
    pub position_m: [f64; 3],
    /// of the IMU's axes against the pelvis's (R = Rz·Ry·Rx, sensor to pelvis).
    ///
    /// `R = Rz(yaw)·Ry(pitch)·Rx(roll)` takes a vector in the sensor's axes to the pelvis's
    /// (zero: x forward, y left, z up).
    #[schema(label = "IMU mounting", unit = "rad", step = 0.05)]
    #[schema(elements = ["roll", "pitch", "yaw"])]
    pub rpy_rad: [f64; 3],
    /// gyro rate noise spectral density (MPU-6050: 0.005 °/s/√Hz), white, per reading over the
    /// row.
    #[schema(label = "gyro noise density", unit = "rad/s/√Hz")]
    #[schema(range = at_most(NON_NEGATIVE, 1.0), step = 0.00001)]
    pub gyro_noise_rad_s_rthz: f64,
    /// accelerometer noise power spectral density (MPU-6050: 400 µg/√Hz), white, per reading
    /// over the row.
    #[schema(label = "accelerometer noise density", unit = "m/s²/√Hz")]
    #[schema(range = at_most(NON_NEGATIVE, 10.0), step = 0.0001)]
    pub accel_noise_m_s2_rthz: f64,
    /// component of the constant gyro bias in the sensor's axes (MPU-6050: initial zero-rate
    /// tolerance ±20 °/s), within ±250 °/s.
    #[schema(label = "gyro bias", unit = "rad/s", range = GYRO_FULL_SCALE, step = 0.01)]
    pub gyro_bias_rad_s: [f64; 3],
    /// component of the constant accelerometer bias in the sensor's axes (MPU-6050: zero-g
    /// tolerance ±50 mg in x, y, ±80 mg in z), within ±2 g.
    #[schema(label = "accelerometer bias", unit = "m/s²", range = ACCEL_FULL_SCALE)]
    #[schema(step = 0.01)]
    pub accel_bias_m_s2: [f64; 3],
    /// from a reading to its use by the stabilizer, in whole rows of the table.
    ///
    /// From the end of a reading's averaging, rounded to whole rows.
    #[schema(label = "IMU latency", unit = "s", range = at_most(NON_NEGATIVE, 1.0), step = 0.01)]
    pub latency_s: f64,
    /// seed of the IMU's noise: the same seed, the same noise.
    ///
    /// The replay stays reproducible.
    #[schema(label = "IMU noise seed", range = at_most(NON_NEGATIVE, u32::MAX as f64))]
    #[schema(step = 1.0)]
    pub seed: u32,
}

impl Imu {
    fn is_default(&self) -> bool {
        *self == Imu::default()
    }
}

/// 20 °/s \[rad/s\] and 50 mg, 80 mg \[m/s²\]: the datasheet's initial tolerances ([`Imu`]).
const GYRO_BIAS_RAD_S: f64 = 20.0 * std::f64::consts::PI / 180.0;
const G_M_S2: f64 = 9.80665;

impl Default for Imu {
    fn default() -> Self {
        Imu {
            position_m: [0.0; 3],
            rpy_rad: [0.0; 3],
            gyro_noise_rad_s_rthz: 0.005 * std::f64::consts::PI / 180.0,
            accel_noise_m_s2_rthz: 400e-6 * G_M_S2,
            gyro_bias_rad_s: [GYRO_BIAS_RAD_S, -GYRO_BIAS_RAD_S, GYRO_BIAS_RAD_S],
            accel_bias_m_s2: [0.05 * G_M_S2, -0.05 * G_M_S2, 0.08 * G_M_S2],
            latency_s: 0.01,
            seed: 1,
        }
    }
}

/// The stabilizer's gains ([`crate::stabilizer`]): corrections of the support legs' ankles and
/// hips from the pelvis's fused pitch and roll and their rates (a positive gain opposes the
/// tilt), and the step timing's speed-up of the table from the rates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Stabilizer)]
pub struct StabilizerSettings {
    /// add the IMU feedback's corrections to the rows of the replay (off by default: user guide,
    /// Stabilizer).
    ///
    /// The replay plays the table's integers through the stabilizer.
    #[schema(label = "stabilizer")]
    pub enabled: bool,
    /// the complementary filter's: the accelerometer's tilt corrects the integrated gyro over
    /// this; at least timing.export_period_s.
    #[schema(label = "tilt filter time constant", unit = "s", range = at_most(POSITIVE, 100.0))]
    #[schema(step = 0.1)]
    pub filter_time_constant_s: f64,
    /// the support legs' ankle pitch correction per pelvis pitch (rad/rad); positive opposes
    /// the tilt.
    #[schema(label = "ankle pitch per tilt", range = GAIN, step = 0.05)]
    pub ankle_pitch_kp: f64,
    /// the support legs' ankle pitch correction per pelvis pitch rate (rad/(rad/s)); positive
    /// opposes the tilt.
    #[schema(label = "ankle pitch per tilt rate", unit = "s", range = RATE_GAIN, step = 0.005)]
    pub ankle_pitch_kd_s: f64,
    /// the support legs' hip pitch correction per pelvis pitch (rad/rad); positive opposes
    /// the tilt.
    #[schema(label = "hip pitch per tilt", range = GAIN, step = 0.05)]
    pub hip_pitch_kp: f64,
    /// the support legs' hip pitch correction per pelvis pitch rate (rad/(rad/s)); positive
    /// opposes the tilt.
    #[schema(label = "hip pitch per tilt rate", unit = "s", range = RATE_GAIN, step = 0.005)]
    pub hip_pitch_kd_s: f64,
    /// the support legs' ankle roll correction per pelvis roll (rad/rad); positive opposes
    /// the tilt.
    #[schema(label = "ankle roll per tilt", range = GAIN, step = 0.05)]
    pub ankle_roll_kp: f64,
    /// the support legs' ankle roll correction per pelvis roll rate (rad/(rad/s)); positive
    /// opposes the tilt.
    #[schema(label = "ankle roll per tilt rate", unit = "s", range = RATE_GAIN, step = 0.005)]
    pub ankle_roll_kd_s: f64,
    /// the support legs' hip roll correction per pelvis roll (rad/rad); positive opposes
    /// the tilt.
    #[schema(label = "hip roll per tilt", range = GAIN, step = 0.05)]
    pub hip_roll_kp: f64,
    /// the support legs' hip roll correction per pelvis roll rate (rad/(rad/s)); positive
    /// opposes the tilt.
    #[schema(label = "hip roll per tilt rate", unit = "s", range = RATE_GAIN, step = 0.005)]
    pub hip_roll_kd_s: f64,
    /// in single support, the table's extra rows per row per pelvis roll rate towards the swing
    /// foot beyond timing_deadband_rad_s ((rows/row)/(rad/s)): the swing is cut short and its
    /// foot put down where the body falls.
    #[schema(label = "step timing per roll rate", unit = "s", range = TIMING_GAIN, step = 0.5)]
    pub timing_roll_kd_s: f64,
    /// in single support, the table's extra rows per row per forward pelvis pitch rate beyond
    /// timing_deadband_rad_s ((rows/row)/(rad/s)).
    #[schema(label = "step timing per pitch rate", unit = "s", range = TIMING_GAIN, step = 0.5)]
    pub timing_pitch_kd_s: f64,
    /// the pelvis rate below which the step timing keeps the table's pace.
    #[schema(label = "step timing deadband", unit = "rad/s", range = GYRO_RANGE, step = 0.05)]
    pub timing_deadband_rad_s: f64,
    /// the most extra rows per row the step timing plays (0 keeps the table's pace).
    #[schema(label = "step timing's largest speed-up", range = at_most(NON_NEGATIVE, 4.0))]
    #[schema(step = 0.5)]
    pub timing_max_speedup: f64,
    /// in single support, the swing leg's hip roll outwards per pelvis roll rate towards its
    /// side (rad/(rad/s)), its ankle roll turning the sole back by as much: the foot steps out
    /// where the body falls, never in (a swing foot cannot cross under the body).
    ///
    /// The offset follows over step_time_constant_s and is held while that leg stands.
    #[schema(label = "step out per roll rate", unit = "s", range = STEP_GAIN, step = 0.01)]
    pub step_roll_kd_s: f64,
    /// the step-out follows its target with this time constant; one of a row or less follows
    /// it within the row.
    #[schema(label = "step out time constant", unit = "s", range = at_most(POSITIVE, 10.0))]
    #[schema(step = 0.01)]
    pub step_time_constant_s: f64,
    /// the largest correction of one joint; the joint's limits hold too.
    #[schema(label = "largest correction", unit = "rad", range = at_most(POSITIVE, 0.5))]
    #[schema(step = 0.01)]
    pub max_correction_rad: f64,
}

/// ±250 °/s \[rad/s\] and ±2 g \[m/s²\]: the IMU's full scales ([`Imu`]), the range of its
/// biases.
const GYRO_FULL_SCALE_RAD_S: f64 = 250.0 * std::f64::consts::PI / 180.0;
const GYRO_FULL_SCALE: Range = symmetric(GYRO_FULL_SCALE_RAD_S);
const ACCEL_FULL_SCALE: Range = symmetric(2.0 * G_M_S2);
/// A stabilizer's gain per tilt \[rad/rad\] and per tilt rate \[s\]: the fixed point's ranges
/// ([`crate::stabilizer`]).
const GAIN: Range = symmetric(crate::stabilizer::MAX_KP);
const RATE_GAIN: Range = symmetric(crate::stabilizer::MAX_KD_S);
/// The step timing's gain \[s\] and deadband \[rad/s\]: the fixed point's range, and the gyro's
/// full scale.
const TIMING_GAIN: Range = at_most(NON_NEGATIVE, crate::stabilizer::MAX_TIMING_KD_S);
/// The step-out's gain \[s\]: outwards only, in the fixed point's range.
const STEP_GAIN: Range = at_most(NON_NEGATIVE, crate::stabilizer::MAX_KD_S);
const GYRO_RANGE: Range = at_most(NON_NEGATIVE, GYRO_FULL_SCALE_RAD_S);

/// `[-max, max]`.
const fn symmetric(max: f64) -> Range {
    Range {
        min: Some(-max),
        min_exclusive: false,
        max: Some(max),
    }
}

impl StabilizerSettings {
    fn is_default(&self) -> bool {
        *self == StabilizerSettings::default()
    }
}

impl Default for StabilizerSettings {
    fn default() -> Self {
        StabilizerSettings {
            enabled: false,
            filter_time_constant_s: 5.0,
            ankle_pitch_kp: 0.0,
            ankle_pitch_kd_s: 0.05,
            hip_pitch_kp: 0.0,
            hip_pitch_kd_s: 0.0,
            ankle_roll_kp: 0.0,
            ankle_roll_kd_s: 0.1,
            hip_roll_kp: 0.5,
            hip_roll_kd_s: 0.0,
            timing_roll_kd_s: 6.0,
            timing_pitch_kd_s: 6.0,
            timing_deadband_rad_s: 0.3,
            timing_max_speedup: 2.0,
            step_roll_kd_s: 0.2,
            step_time_constant_s: 0.05,
            max_correction_rad: 0.2,
        }
    }
}

/// An angle threshold: `(0, π]`.
const ANGLE: Range = at_most(POSITIVE, std::f64::consts::PI);

/// Largest physics step \[s\] (1 kHz: the servos' position loops run at about that rate).
pub const MAX_SIM_DT_S: f64 = 0.001;
/// Most physics steps a plan may ask for (settle and walk): 2.8 hours of walk at 1 ms, minutes
/// of computing.
pub const MAX_SIM_STEPS: usize = 10_000_000;

/// How the physics replay plays the table's rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SimCommand {
    /// Row k is commanded for `export_period_s` (zero-order hold, as the firmware's
    /// `gait_tick` plays it).
    #[default]
    Hold,
    /// The command moves linearly from row k to row k + 1 over the period.
    Linear,
}

impl SimCommand {
    pub const ALL: [SimCommand; 2] = [SimCommand::Hold, SimCommand::Linear];

    /// Name as in the plan JSON.
    pub const fn name(self) -> &'static str {
        match self {
            SimCommand::Hold => "hold",
            SimCommand::Linear => "linear",
        }
    }
}

impl Default for Sim {
    fn default() -> Self {
        Sim {
            dt_s: MAX_SIM_DT_S,
            friction: 0.8,
            command: SimCommand::Hold,
            settle_s: 0.5,
            max_pelvis_drop_m: 0.05,
            max_pelvis_tilt_rad: 0.5,
            max_sole_tilt_rad: 0.1,
            max_sole_slip_m: 0.01,
            max_final_error_m: 0.05,
            max_final_heading_error_rad: 0.2,
            imu: Imu::default(),
        }
    }
}

/// The three COM generators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// Huy et al. 2013: continuous-time optimal tracking with integral action (no preview).
    LqServo,
    /// Kajita et al. 2003: discrete preview control.
    Preview,
    /// Nishiwaki & Kagami 2002: the discretised ZMP equation solved over the whole walk.
    Exact,
}

impl ControllerKind {
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::LqServo,
        ControllerKind::Preview,
        ControllerKind::Exact,
    ];

    /// Name as in the plan JSON.
    pub const fn name(self) -> &'static str {
        match self {
            ControllerKind::LqServo => "lq_servo",
            ControllerKind::Preview => "preview",
            ControllerKind::Exact => "exact",
        }
    }
}

/// The firmware export (`gait.h`, `joints_fixed.csv`, see [`crate::export::firmware`]): how each
/// joint angle becomes a 16-bit integer, and how much flash the table may take.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Export)]
pub struct Export {
    /// the board of the firmware bundle (gait.h, the example program for it and a README) and
    /// of the flash fit.
    ///
    /// See [`crate::export::bundle`] and [`crate::export::board`].
    #[schema(label = "board")]
    pub board: BoardKind,
    /// number format of gait.h: q15 (angle/π), qN (radians with N fraction bits) or servo.
    #[schema(label = "number format")]
    pub format: ExportFormat,
    /// Servo maps of the `servo` format (checked always, used only by `servo`).
    pub servo: Servo,
    /// largest table gait.h may hold (131072: about what a dsPIC30F6014 has free).
    #[schema(label = "flash budget", unit = "bytes", range = POSITIVE, step = 1024.0)]
    pub flash_budget_bytes: u64,
    /// command each joint its planned angle plus what its servo gives way under its load,
    /// (torque + damping × speed) / stiffness, so that a soft servo lands on the plan (user
    /// guide: Servo give).
    ///
    /// In the firmware table, the command columns of `joints.csv` and the physics replay
    /// ([`crate::compliance`]); false commands the planned angles.
    #[schema(label = "compensate servo give")]
    pub compensate_compliance: bool,
}

/// The boards a firmware bundle is made for; in JSON their [`BoardKind::name`]s
/// (`by_name_serde`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BoardKind {
    /// Arduino Uno or Nano (ATmega328P): the sketch `examples/firmware/arduino/zmpwalk_servo`.
    #[default]
    ArduinoUno,
    /// Arduino Mega 2560 (ATmega2560): the same sketch.
    ArduinoMega,
    /// Any C99 compiler (plain `const` tables): the Cortex-M example `examples/firmware/arm`.
    GenericC,
    /// dsPIC30F6014 under XC16 (the paper's board): `gait.h` and a README.
    Dspic30f6014,
}

impl BoardKind {
    pub const ALL: [BoardKind; 4] = [
        BoardKind::ArduinoUno,
        BoardKind::ArduinoMega,
        BoardKind::GenericC,
        BoardKind::Dspic30f6014,
    ];

    /// Name as in the plan JSON.
    pub const fn name(self) -> &'static str {
        match self {
            BoardKind::ArduinoUno => "arduino_uno",
            BoardKind::ArduinoMega => "arduino_mega",
            BoardKind::GenericC => "generic_c",
            BoardKind::Dspic30f6014 => "dspic30f6014",
        }
    }
}

/// Largest `N` of the `qN` format: Q0.15 radians would only span ±1 rad, and its name would be
/// that of `q15` (angle/π).
pub const MAX_FRAC_BITS: u8 = 14;

/// Number format of the firmware table; in JSON the strings `q15`, `q0` … `q14`, `servo` (read
/// by its `FromStr`, written by its `Display`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// `q15`: the angle divided by π as a signed Q15 fraction, 1 LSB = π/32768 rad ≈ 0.0055°.
    Q15,
    /// `qN`: the angle in radians as a signed 16-bit number with `frac_bits` = N fraction bits,
    /// 1 LSB = 2^−N rad (`q12`: 1/4096 rad, range ±8 rad).
    Radians { frac_bits: u8 },
    /// `servo`: unsigned 16-bit servo units from the per-joint maps of [`Servo`].
    Servo,
}

impl std::fmt::Display for ExportFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExportFormat::Q15 => f.write_str("q15"),
            ExportFormat::Radians { frac_bits } => write!(f, "q{frac_bits}"),
            ExportFormat::Servo => f.write_str("servo"),
        }
    }
}

impl std::str::FromStr for ExportFormat {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "q15" => return Ok(ExportFormat::Q15),
            "servo" => return Ok(ExportFormat::Servo),
            _ => {}
        }
        // `q0` … `q14`, written plainly (no sign, no leading zero) so that it reads back the same.
        let frac_bits = s.strip_prefix('q').and_then(|n| {
            let bits = n.parse::<u8>().ok()?;
            (bits <= MAX_FRAC_BITS && n == bits.to_string()).then_some(bits)
        });
        match frac_bits {
            Some(frac_bits) => Ok(ExportFormat::Radians { frac_bits }),
            None => Err(format!(
                "unknown export format `{s}`, expected `q15` (angle/pi), `q0` ... `q{MAX_FRAC_BITS}` (radians with N fraction bits) or `servo`"
            )),
        }
    }
}

/// The formats' names, in the page's order: `q15`, then `qN` at index N + 1, `servo` last (a test
/// checks that each reads back as the format whose name it is).
impl Names for ExportFormat {
    const NAMES: &'static [&'static str] = &[
        "q15", "q0", "q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8", "q9", "q10", "q11", "q12",
        "q13", "q14", "servo",
    ];

    /// The name; a `qN` beyond [`MAX_FRAC_BITS`] has none (no plan text reads as one).
    fn name(self) -> &'static str {
        match self {
            ExportFormat::Q15 => Self::NAMES[0],
            ExportFormat::Radians { frac_bits } if frac_bits <= MAX_FRAC_BITS => {
                Self::NAMES[1 + usize::from(frac_bits)]
            }
            ExportFormat::Radians { frac_bits } => {
                unreachable!("q{frac_bits}: formats end at q{MAX_FRAC_BITS}")
            }
            ExportFormat::Servo => Self::NAMES[Self::NAMES.len() - 1],
        }
    }
}

impl<'de> Deserialize<'de> for ExportFormat {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_str(crate::names::Parse(std::marker::PhantomData))
    }
}

impl Serialize for ExportFormat {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

/// The servos of the `servo` format: a preset for all joints and per-joint changes to it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Export)]
pub struct Servo {
    /// the servos' units: of the servo format, and of the calibration check
    /// (export.servo.joints: per-joint zero, sign, units_per_rad, min, max).
    #[schema(label = "servo units")]
    pub preset: ServoPreset,
    /// Per-joint changes to the preset: the zero offsets and sign flips a robot needs after
    /// assembly, or another servo on some joint.
    #[schema(skip)]
    pub joints: ByJoint<ServoOverride>,
}

/// Common hobby servos, each a [`ServoMap`] (see [`ServoPreset::map`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ServoPreset {
    /// RC servo pulse width \[µs\]: 1500 µs centre, 500–2500 µs over 180°.
    #[default]
    RcPwmUs,
    /// Dynamixel AX-12 position: 0–1023, 1024 units over 300° (0.293°/unit), centre 512.
    DynamixelAx,
    /// Dynamixel X and MX position: 0–4095, 4096 units over 360° (0.088°/unit), centre 2048.
    DynamixelX,
    /// Kondo ICS position: 3500–11500 for ±135°, centre 7500.
    KondoIcs,
}

impl ServoPreset {
    pub const ALL: [ServoPreset; 4] = [
        ServoPreset::RcPwmUs,
        ServoPreset::DynamixelAx,
        ServoPreset::DynamixelX,
        ServoPreset::KondoIcs,
    ];

    /// Name as in the plan JSON.
    pub const fn name(self) -> &'static str {
        match self {
            ServoPreset::RcPwmUs => "rc_pwm_us",
            ServoPreset::DynamixelAx => "dynamixel_ax",
            ServoPreset::DynamixelX => "dynamixel_x",
            ServoPreset::KondoIcs => "kondo_ics",
        }
    }

    /// The preset's map, the same for every joint, sign +1.
    pub fn map(self) -> ServoMap {
        let per_degree = |units: f64, degrees: f64| units / degrees.to_radians();
        let (zero, units_per_rad, min, max) = match self {
            ServoPreset::RcPwmUs => (1500.0, per_degree(2000.0, 180.0), 500, 2500),
            ServoPreset::DynamixelAx => (512.0, per_degree(1024.0, 300.0), 0, 1023),
            ServoPreset::DynamixelX => (2048.0, per_degree(4096.0, 360.0), 0, 4095),
            ServoPreset::KondoIcs => (7500.0, per_degree(8000.0, 270.0), 3500, 11500),
        };
        ServoMap {
            zero,
            sign: 1,
            units_per_rad,
            min,
            max,
        }
    }
}

/// How a servo turns a joint angle into its command:
/// `value = zero + sign · units_per_rad · angle`, which must lie in `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoMap {
    /// Command at angle 0 (straight leg, foot flat) \[servo units\].
    pub zero: f64,
    /// +1 when the servo turns the joint's way (REP-103), −1 when it is mounted the other way.
    pub sign: i8,
    /// \[servo units / rad\], > 0.
    pub units_per_rad: f64,
    /// Smallest and largest command \[servo units\].
    pub min: u16,
    pub max: u16,
}

/// Changes to the preset for one joint; an absent field keeps the preset's value.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ServoOverride {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zero: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sign: Option<i8>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units_per_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<u16>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<u16>,
}

impl ServoOverride {
    /// `base` with this override's fields put in.
    pub fn apply(&self, base: ServoMap) -> ServoMap {
        ServoMap {
            zero: self.zero.unwrap_or(base.zero),
            sign: self.sign.unwrap_or(base.sign),
            units_per_rad: self.units_per_rad.unwrap_or(base.units_per_rad),
            min: self.min.unwrap_or(base.min),
            max: self.max.unwrap_or(base.max),
        }
    }
}

impl Servo {
    /// The map of each of the robot's joints (preset, then its override), in
    /// [`Joints::names`] order.
    pub fn maps(&self, joints: Joints) -> PerJoint<ServoMap> {
        let base = self.preset.map();
        joints.select(
            self.joints
                .as_array()
                .map(|o| o.map_or(base, |o| o.apply(base))),
        )
    }
}

impl Default for Export {
    fn default() -> Self {
        Export {
            board: BoardKind::default(),
            format: ExportFormat::Q15,
            servo: Servo::default(),
            flash_budget_bytes: 131_072,
            compensate_compliance: true,
        }
    }
}

impl Default for Plan {
    /// The default walk: 9 steps, 8 forward of 5 cm and the closing step.
    fn default() -> Self {
        Plan {
            format: FORMAT.to_string(),
            robot: Robot::default(),
            timing: Timing::default(),
            controller: Controller::default(),
            export: Export::default(),
            footprints: footsteps::generate(9, 0.05, 0.08, Direction::Forward),
            verify: Verify::default(),
            sim: Sim::default(),
            stabilizer: StabilizerSettings::default(),
        }
    }
}

impl Default for Timing {
    fn default() -> Self {
        Timing {
            dt_s: 0.005,
            single_support_s: 0.5,
            double_support_s: 0.1,
            start_s: 1.0,
            end_s: 1.0,
            step_height_m: 0.02,
            export_period_s: 0.01,
        }
    }
}

impl Default for Controller {
    fn default() -> Self {
        Controller {
            kind: ControllerKind::Preview,
            qe: 1.0,
            r: 1e-6,
            preview_s: 1.6,
            lead_s: 0.0,
        }
    }
}

impl Default for Verify {
    fn default() -> Self {
        Verify {
            min_margin_m: 0.005,
            multibody_correction: false,
            correction_passes: 1,
            torque_fraction: 0.2,
        }
    }
}

/// Reads a plan with serde's derived `Deserialize` (`deny_unknown_fields`, every missing member
/// its `Default`); serde_json gives the line and column (1-based) where reading stopped, and
/// [`path_at`] the path of the value there. Text after the plan object is refused ("trailing
/// characters").
fn read_json(text: &str) -> Result<Plan, InputError> {
    // Windows Notepad saves UTF-8 with a byte-order mark, which RFC 8259 (section 8.1) lets a
    // reader ignore.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // serde's derived structs read an array too (the fields in order), so JSON that is a value
    // but not an object is refused here, before any of it is read as a plan: valid JSON, or
    // JSON nested deeper than serde_json reads. Text that is not JSON (or is cut off) goes on
    // to serde_json, whose message says where.
    let start = text.trim_start_matches([' ', '\t', '\n', '\r']);
    if let Some(found) = json_kind(start) {
        let checked = serde_json::from_str::<serde_json::Value>(start);
        if checked.as_ref().map_or_else(
            |e| e.to_string().starts_with("recursion limit exceeded"),
            |_| true,
        ) {
            return Err(InputError::NotAnObject { found });
        }
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let json_error = |path: FieldPath, e: serde_json::Error| {
        // A number left empty (the page sends an empty field as `null`) in a text that is
        // valid JSON (a syntax error elsewhere is the one to report) is said in words.
        // Read by `Trace`, the reader `path_at` has anyway (not a second one, serde's
        // `IgnoredAny`: 873 bytes of the page's gzipped module).
        let valid = || {
            let mut de = serde_json::Deserializer::from_str(text);
            let mut path = Vec::new();
            let trace = Trace {
                path: &mut path,
                depth: 0,
                segment: None,
            };
            trace.deserialize(&mut de).is_ok() && de.end().is_ok()
        };
        let located = e.to_string();
        if let Some(expected) = located.strip_prefix("invalid type: null, expected ") {
            if e.is_data() && valid() {
                return InputError::Empty {
                    field: path,
                    holds: Holds::expected(expected),
                };
            }
        }
        // serde_json's Display appends " at line L column C"; the path comes before the message.
        let suffix = format!(" at line {} column {}", e.line(), e.column());
        InputError::Json {
            path,
            // A key quoted from the text may hold control characters: the message stays one line.
            message: crate::error::one_line(located.strip_suffix(&suffix).unwrap_or(&located)),
            line: e.line(),
            column: e.column(),
        }
    };
    let plan = Plan::deserialize(&mut de)
        .map_err(|e| json_error(path_at(text, e.line(), e.column()), e))?;
    de.end().map_err(|e| json_error(FieldPath::root(), e))?;
    Ok(plan)
}

/// What a JSON value that is not an object holds, from its first character, in words; `None`
/// for an object, and for text that starts no JSON value.
fn json_kind(text: &str) -> Option<&'static str> {
    match text.chars().next()? {
        '[' => Some("a list"),
        '"' => Some("a string"),
        't' | 'f' => Some("true or false"),
        'n' => Some("null"),
        '-' | '0'..='9' => Some("a number"),
        _ => None,
    }
}

/// The path of the value serde_json was reading when it stopped at `line`, `column` of `text`:
/// the text up to there read again by serde_json as plain JSON, keeping the key or index of each
/// value it enters. That text is valid JSON as far as it goes (serde_json read it), so the second
/// reading ends at its end, inside the value the error is about (a value read whole, such as a
/// string of the wrong type, stays on the path). One generic reader in place of
/// serde_path_to_error, whose wrapper around every `Deserialize` grew the page's module
/// (docs/engineering.md, Module size: the figure).
fn path_at(text: &str, line: usize, column: usize) -> FieldPath {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let mut end = (line_start + column).min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let mut path = Vec::new();
    // Its own error is the end of the text (or the first one's, when that was a syntax error).
    let _ = Trace {
        path: &mut path,
        depth: 0,
        segment: None,
    }
    // `get`, not slicing: a slice's panic message would bring Unicode tables into the `.wasm`.
    .deserialize(&mut serde_json::Deserializer::from_str(
        text.get(..end).unwrap_or(text),
    ));
    path.into()
}

/// A JSON value read for its path only ([`path_at`]). `path` holds the segments of the values
/// entered so far; a value at `depth` puts its `segment` (an array index) there.
struct Trace<'p> {
    path: &'p mut Vec<Segment>,
    depth: usize,
    segment: Option<Segment>,
}

impl<'de> DeserializeSeed<'de> for Trace<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        if let Some(segment) = self.segment {
            self.path.truncate(self.depth);
            self.path.push(segment);
        }
        d.deserialize_any(Trace {
            depth: self.path.len(),
            path: self.path,
            segment: None,
        })
    }
}

impl<'de> Visitor<'de> for Trace<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        Ok(())
    }

    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        Ok(())
    }

    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        Ok(())
    }

    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        Ok(())
    }

    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        Ok(())
    }

    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        Ok(())
    }

    /// Each element's index replaces the one before it; after the array, its own segment is
    /// the last.
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut index = 0;
        while seq
            .next_element_seed(Trace {
                path: &mut *self.path,
                depth: self.depth,
                segment: Some(Segment::Index(index)),
            })?
            .is_some()
        {
            index += 1;
        }
        self.path.truncate(self.depth);
        Ok(())
    }

    /// Each key replaces the one before it (a key quoted from the text keeps the message on
    /// one line); after the object, its own segment is the last.
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            self.path.truncate(self.depth);
            self.path
                .push(Segment::Key(Cow::Owned(crate::error::one_line(&key))));
            map.next_value_seed(Trace {
                path: &mut *self.path,
                depth: self.depth + 1,
                segment: None,
            })?;
        }
        self.path.truncate(self.depth);
        Ok(())
    }
}

crate::names::by_name_serde!(BoardKind, ControllerKind, SimCommand, ServoPreset);

impl Plan {
    /// Parses and validates a plan. Errors name the JSON path of the offending field.
    pub fn from_json(text: &str) -> Result<Plan, PlanError> {
        let plan = read_json(text)?;
        plan.validate()?;
        Ok(plan)
    }

    /// Pretty JSON of the plan, with every default written out, except the hip yaw's settings:
    /// `robot.hip_yaw`, its limits and a footprint's `yaw_rad` are written when they are not
    /// their defaults (false, [`crate::robot::HIP_YAW_LIMITS_RAD`], 0), so that the plan of a robot without
    /// hip yaw, and every file that holds it or its digest, reads as it did before them.
    pub fn to_json(&self) -> String {
        // Not `expect`: its message would print the error with `Debug`, whose string escaping
        // brings Unicode tables into the WebAssembly.
        serde_json::to_string_pretty(self)
            .unwrap_or_else(|e| unreachable!("a plan always serialises: {e}"))
    }

    /// Checks everything that can be checked before planning: format, numbers, footprints and
    /// the sample budget. Reach and joint limits are checked while planning.
    pub fn validate(&self) -> Result<(), PlanError> {
        if self.format != FORMAT {
            return Err(InputError::Format {
                expected: FORMAT,
                found: self.format.clone(),
            }
            .into());
        }
        schema::check(self)?;
        self.validate_robot()?;
        self.validate_timing()?;
        self.validate_controller()?;
        self.validate_export()?;
        self.validate_footprints()?;
        self.validate_verify()?;
        self.validate_stabilizer()?;
        let samples = (self.duration_s() / self.timing.dt_s + SAMPLE_EPS).floor() + 1.0;
        if samples.is_nan() || samples > MAX_SAMPLES as f64 {
            return Err(InputError::TooManySamples {
                samples,
                duration_s: self.duration_s(),
                dt_s: self.timing.dt_s,
                limit: MAX_SAMPLES,
            }
            .into());
        }
        Ok(())
    }

    fn validate_robot(&self) -> Result<(), InputError> {
        let r = &self.robot;
        if r.com_height_m <= r.ankle_height_m {
            return Err(InputError::ComBelowAnkle {
                com_height_m: r.com_height_m,
                ankle_height_m: r.ankle_height_m,
            });
        }
        let joints = r.joints();
        let limits = r.joint_limits_rad.as_array();
        for (name, &[lo, hi]) in joints.leg_names().iter().zip(&limits[joints.absent()..]) {
            if lo >= hi {
                return Err(InputError::EmptyRange {
                    field: FieldPath::new("robot.joint_limits_rad").key(*name),
                    min: lo,
                    max: hi,
                });
            }
        }
        Ok(())
    }

    fn validate_timing(&self) -> Result<(), InputError> {
        let t = &self.timing;
        let ratio = t.export_period_s / t.dt_s;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-9 * ratio {
            return Err(InputError::ExportPeriod {
                export_period_s: t.export_period_s,
                dt_s: t.dt_s,
            });
        }
        Ok(())
    }

    fn validate_controller(&self) -> Result<(), InputError> {
        let c = &self.controller;
        if c.preview_s < self.timing.dt_s {
            return Err(InputError::OutOfRange {
                field: FieldPath::new("controller.preview_s"),
                value: c.preview_s,
                min: self.timing.dt_s,
                max: MAX_PREVIEW_S,
            });
        }
        Ok(())
    }

    fn validate_export(&self) -> Result<(), InputError> {
        let e = &self.export;
        let joints = self.robot.joints();
        let base = e.servo.preset.map();
        for (name, given) in ALL_JOINT_NAMES.iter().zip(e.servo.joints.as_array()) {
            // The presets are valid, so only an override can make a map bad.
            let Some(given) = given else { continue };
            let field = || FieldPath::new("export.servo.joints").key(*name);
            if joints.index(name).is_none() {
                return Err(InputError::AbsentJoint {
                    field: field(),
                    joint: name,
                });
            }
            let map = given.apply(base);
            ANY.check(&|| field().key("zero"), map.zero)?;
            POSITIVE.check(&|| field().key("units_per_rad"), map.units_per_rad)?;
            if map.sign != 1 && map.sign != -1 {
                return Err(InputError::ServoSign {
                    field: field().key("sign"),
                    value: map.sign,
                });
            }
            if map.min >= map.max {
                return Err(InputError::EmptyRange {
                    field: field(),
                    min: map.min.into(),
                    max: map.max.into(),
                });
            }
        }
        Ok(())
    }

    fn validate_footprints(&self) -> Result<(), InputError> {
        footsteps::check_footprints(&self.footprints, &self.robot)
    }

    fn validate_verify(&self) -> Result<(), InputError> {
        let v = &self.verify;
        // No point of a sole is farther than half its smaller side from the sole's edge: a
        // larger margin can never be kept in single support.
        let max = self.robot.foot_length_m.min(self.robot.foot_width_m) / 2.0;
        if v.min_margin_m > max {
            return Err(InputError::OutOfRange {
                field: FieldPath::new("verify.min_margin_m"),
                value: v.min_margin_m,
                min: 0.0,
                max,
            });
        }
        Ok(())
    }

    fn validate_stabilizer(&self) -> Result<(), InputError> {
        // The tilt filter's fixed point takes one row's share of its time constant, at most 1
        // (a shorter one would trust the accelerometer's every jolt). The step-out's share is
        // at most 1 by construction (Stabilizer::new): it may follow within a row.
        let name = "stabilizer.filter_time_constant_s";
        let tau_s = self.stabilizer.filter_time_constant_s;
        if tau_s < self.timing.export_period_s {
            return Err(InputError::OutOfRange {
                field: FieldPath::new(name),
                value: tau_s,
                min: self.timing.export_period_s,
                max: schema::field(name)
                    .and_then(|f| f.range.max)
                    .unwrap_or(f64::INFINITY),
            });
        }
        Ok(())
    }

    /// Physics steps per exported row (call after [`Plan::validate`]).
    pub fn sim_steps_per_row(&self) -> usize {
        (self.timing.export_period_s / self.sim.dt_s).round() as usize
    }

    /// Step timing with the plan's defaults.
    pub fn step_timing(&self) -> StepTiming {
        StepTiming {
            single_support_s: self.timing.single_support_s,
            double_support_s: self.timing.double_support_s,
            start_s: self.timing.start_s,
            end_s: self.timing.end_s,
        }
    }

    /// Total duration of the walk \[s\] (stance, every step, the final double support, stance).
    pub fn duration_s(&self) -> f64 {
        let t = &self.timing;
        let steps: f64 = self
            .footprints
            .iter()
            .skip(2)
            .map(|f| {
                f.single_support_s.unwrap_or(t.single_support_s)
                    + f.double_support_s.unwrap_or(t.double_support_s)
            })
            .sum();
        t.start_s + steps + t.double_support_s + t.end_s
    }

    /// Number of samples at `dt_s`, t = 0, dt, … up to the duration (call after [`Plan::validate`]).
    pub fn sample_count(&self) -> usize {
        (self.duration_s() / self.timing.dt_s + SAMPLE_EPS).floor() as usize + 1
    }

    /// Export decimation: samples at `dt_s` per exported row.
    pub fn export_stride(&self) -> usize {
        (self.timing.export_period_s / self.timing.dt_s).round() as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_object_is_the_default_walk() {
        assert_eq!(Plan::from_json("{}").unwrap(), Plan::default());
    }

    #[test]
    fn default_round_trips_through_json() {
        let p = Plan::default();
        assert_eq!(Plan::from_json(&p.to_json()).unwrap(), p);
    }

    #[test]
    fn default_walk_duration() {
        // 1 s stance, 9 steps of 0.6 s, 0.1 s final double support, 1 s stance.
        assert!((Plan::default().duration_s() - 7.5).abs() < 1e-12);
    }
}
