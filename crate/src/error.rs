//! Errors for bad input: each variant carries the numbers that explain it.
//!
//! A plan that is malformed, inconsistent or asks the robot for a pose it cannot take is a
//! [`PlanError`]. A plan that runs but whose ZMP leaves the support area is *not* an error: that
//! outcome is reported in [`crate::walk::Metrics`].

use thiserror::Error;

/// Why a plan was refused. The `Display` text is one line naming the field or footprint and the
/// value; it is what the CLI prints and what the page shows.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// The text is not valid JSON for a plan (syntax, truncation, wrong type, unknown field).
    #[error("plan JSON: {path}: {message} (line {line}, column {column})")]
    Json {
        path: String,
        message: String,
        line: usize,
        column: usize,
    },
    /// `format` is not the one this version reads.
    #[error("format: expected \"{expected}\", found \"{found}\"")]
    Format {
        expected: &'static str,
        found: String,
    },
    /// A number is NaN or infinite.
    #[error("{field}: must be a finite number, got {value}")]
    NotFinite { field: String, value: f64 },
    /// A length, time, weight or mass that must be strictly positive is not.
    #[error("{field}: must be > 0, got {value}")]
    NotPositive { field: String, value: f64 },
    /// A quantity that may be zero but not negative is negative.
    #[error("{field}: must be >= 0, got {value}")]
    Negative { field: String, value: f64 },
    /// A number outside the range this field allows.
    #[error("{field}: {value} is outside [{min}, {max}]")]
    OutOfRange {
        field: String,
        value: f64,
        min: f64,
        max: f64,
    },
    /// A joint-limit pair is empty.
    #[error("{field}: lower limit {min} must be below upper limit {max}")]
    EmptyRange { field: String, min: f64, max: f64 },
    /// The pelvis is not above the ankle joints.
    #[error(
        "robot.com_height_m: {com_height_m} m must be above robot.ankle_height_m {ankle_height_m} m"
    )]
    ComBelowAnkle {
        com_height_m: f64,
        ankle_height_m: f64,
    },
    /// `export_period_s` is not an integer multiple of `dt_s`.
    #[error(
        "timing.export_period_s: {export_period_s} s is not an integer multiple of timing.dt_s {dt_s} s"
    )]
    ExportPeriod { export_period_s: f64, dt_s: f64 },
    /// The walk would need more samples than the planner allows.
    #[error(
        "plan implies {samples} samples (duration {duration_s} s / dt {dt_s} s), limit is {limit}"
    )]
    TooManySamples {
        samples: f64,
        duration_s: f64,
        dt_s: f64,
        limit: usize,
    },
    /// Fewer footprints than the initial stance needs.
    #[error("footprints: need at least 2 (the initial stance), got {count}")]
    TooFewFootprints { count: usize },
    /// More footprints than the planner allows.
    #[error("footprints: {count} footprints, limit is {limit}")]
    TooManyFootprints { count: usize, limit: usize },
    /// Two consecutive footprints are on the same side.
    #[error(
        "footprints[{index}]: side \"{side}\" repeats footprints[{previous}]; sides must alternate"
    )]
    SidesNotAlternating {
        index: usize,
        previous: usize,
        side: &'static str,
    },
    /// In a stance (two consecutive footprints) the left sole is not left of the right sole.
    #[error(
        "footprints[{left}] (left, y {left_y_m} m) must be left of footprints[{right}] (right, y {right_y_m} m) by at least the foot width {min_gap_m} m (soles would overlap)"
    )]
    FeetCrossed {
        left: usize,
        right: usize,
        left_y_m: f64,
        right_y_m: f64,
        min_gap_m: f64,
    },
    /// The leg cannot reach the ankle target: the hip–ankle distance is outside [|l1 − l2|, l1 + l2].
    #[error(
        "footprints[{footprint}] ({side} leg) at t = {t_s:.3} s: hip-ankle distance {distance_m:.4} m is outside the leg's reach [{min_m:.4}, {max_m:.4}] m"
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
    #[error(
        "controller ({controller}): no stabilising Riccati solution for qe {qe}, r {r}, dt {dt_s} s; choose weights closer to qe 1, r 1e-6"
    )]
    RiccatiFailed {
        controller: &'static str,
        qe: f64,
        r: f64,
        dt_s: f64,
    },
    /// A joint angle leaves its limit.
    #[error(
        "joint {joint} at t = {t_s:.3} s: {value_rad:.4} rad is outside its limit [{min_rad}, {max_rad}] rad"
    )]
    JointLimit {
        joint: &'static str,
        t_s: f64,
        value_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
}
