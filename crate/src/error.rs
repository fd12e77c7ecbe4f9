//! Errors for bad input: each variant carries the numbers that explain it.
//!
//! A plan that is malformed, inconsistent or asks the robot for a pose it cannot take is a
//! [`PlanError`]. A plan that runs but whose ZMP leaves the support area is *not* an error: that
//! outcome is reported in [`crate::walk::Metrics`] and [`crate::verify::Verification`].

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
    #[error("format: expected \"{expected}\", found {found:?}")]
    Format {
        expected: &'static str,
        found: String,
    },
    /// A number is NaN or infinite.
    #[error("{field}: must be a finite number, got {}", Num(*.value))]
    NotFinite { field: String, value: f64 },
    /// A length, time, weight or mass that must be strictly positive is not.
    #[error("{field}: must be > 0, got {}", Num(*.value))]
    NotPositive { field: String, value: f64 },
    /// A quantity that may be zero but not negative is negative.
    #[error("{field}: must be >= 0, got {}", Num(*.value))]
    Negative { field: String, value: f64 },
    /// A number outside the range this field allows.
    #[error("{field}: {} is outside [{}, {}]", Num(*.value), Num(*.min), Num(*.max))]
    OutOfRange {
        field: String,
        value: f64,
        min: f64,
        max: f64,
    },
    /// A joint-limit pair is empty.
    #[error("{field}: lower limit {} must be below upper limit {}", Num(*.min), Num(*.max))]
    EmptyRange { field: String, min: f64, max: f64 },
    /// The pelvis is not above the ankle joints.
    #[error("robot.com_height_m: {} m must be above robot.ankle_height_m {} m", Num(*.com_height_m), Num(*.ankle_height_m))]
    ComBelowAnkle {
        com_height_m: f64,
        ankle_height_m: f64,
    },
    /// `export_period_s` is not an integer multiple of `dt_s`.
    #[error("timing.export_period_s: {} s is not an integer multiple of timing.dt_s {} s", Num(*.export_period_s), Num(*.dt_s))]
    ExportPeriod { export_period_s: f64, dt_s: f64 },
    /// The walk would need more samples than the planner allows.
    #[error("plan implies {} samples (duration {} s / dt {} s), limit is {limit}", Num(*.samples), Num(*.duration_s), Num(*.dt_s))]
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
    #[error("footprints[{left}] (left, y {} m) must be left of footprints[{right}] (right, y {} m) by at least the foot width {} m (soles would overlap)", Num(*.left_y_m), Num(*.right_y_m), Num(*.min_gap_m))]
    FeetCrossed {
        left: usize,
        right: usize,
        left_y_m: f64,
        right_y_m: f64,
        min_gap_m: f64,
    },
    /// The leg cannot reach the ankle target: the hip–ankle distance is outside [|l1 − l2|, l1 + l2].
    #[error(
        "footprints[{footprint}] ({side} leg) at t = {t_s:.3} s: hip-ankle distance {distance_m:.6} m is outside the leg's reach [{min_m:.6}, {max_m:.6}] m"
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
    #[error("controller ({controller}): no stabilising Riccati solution for qe {}, r {}, dt {} s; choose weights closer to qe 1, r 1e-6", Num(*.qe), Num(*.r), Num(*.dt_s))]
    RiccatiFailed {
        controller: &'static str,
        qe: f64,
        r: f64,
        dt_s: f64,
    },
    /// A joint angle leaves its limit.
    #[error("joint {joint} at t = {t_s:.3} s: {value_rad:.4} rad is outside its limit [{}, {}] rad", Num(*.min_rad), Num(*.max_rad))]
    JointLimit {
        joint: &'static str,
        t_s: f64,
        value_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
}
