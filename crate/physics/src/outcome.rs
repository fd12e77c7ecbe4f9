//! What a replay gives: each sample's state ([`Sample`]), the verdict and its cause
//! ([`Verdict`], [`Failure`]), each joint's load, and the whole [`Simulation`]; the replay
//! ([`crate::simulate`]) makes them, the report, the figure and the answer read them.

use serde::Serialize;
use serde::ser::{SerializeStruct, Serializer};

/// A sole's contact with the floor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Contact {
    /// Three or more contact points carry load: the sole stands on its face.
    Flat,
    /// One or two points carry load: the sole stands on an edge or a corner.
    Tilted,
    /// No contact point carries load.
    Off,
}

impl Contact {
    /// Name as in `sim.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Contact::Flat => "flat",
            Contact::Tilted => "tilted",
            Contact::Off => "off",
        }
    }

    /// Code in the page's typed array ([`crate::sample_values`]): 0 flat, 1 tilted, 2 off.
    pub fn code(self) -> f64 {
        match self {
            Contact::Flat => 0.0,
            Contact::Tilted => 1.0,
            Contact::Off => 2.0,
        }
    }
}

/// One sole at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sole {
    /// Centre of the sole's bottom face \[m\].
    pub center_m: [f64; 3],
    /// Roll, pitch, yaw (`R = Rz(yaw)·Ry(pitch)·Rx(roll)`) \[rad\].
    pub rpy_rad: [f64; 3],
    pub contact: Contact,
    /// Centre of pressure on the floor `[x, y]` \[m\]; `None` when off the floor.
    pub cop_m: Option<[f64; 2]>,
    /// Normal force of the floor \[N\].
    pub normal_force_n: f64,
}

/// The simulated robot at one row's time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    pub t_s: f64,
    pub pelvis_m: [f64; 3],
    /// Roll, pitch, yaw of the pelvis \[rad\].
    pub pelvis_rpy_rad: [f64; 3],
    /// `[right, left]`.
    pub soles: [Sole; 2],
    /// Measured joint angles, [`zmpwalk::kinematics::Joints::names`] order \[rad\].
    pub angle_rad: Vec<f64>,
    /// The row's planned angle minus the measured one (not its command) \[rad\].
    pub error_rad: Vec<f64>,
    /// Motor torques \[N·m\].
    pub torque_nm: Vec<f64>,
}

/// The physics verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Walks,
    Falls,
    Rocks,
    Slips,
}

impl Verdict {
    /// Name as in `sim.json`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Walks => "walks",
            Verdict::Falls => "falls",
            Verdict::Rocks => "rocks",
            Verdict::Slips => "slips",
        }
    }
}

/// What failed, each with the plan field of its threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// `sim.max_pelvis_drop_m`.
    PelvisDrop,
    /// `sim.max_pelvis_tilt_rad`.
    PelvisTilt,
    /// `sim.max_sole_tilt_rad`.
    SoleTilt,
    /// `sim.max_sole_slip_m`.
    SoleSlip,
    /// `sim.max_final_error_m`.
    FinalError,
    /// `sim.max_final_heading_error_rad`.
    FinalHeading,
}

impl Cause {
    /// The verdict this failure gives.
    pub fn verdict(self) -> Verdict {
        match self {
            Cause::PelvisDrop | Cause::PelvisTilt => Verdict::Falls,
            Cause::SoleTilt => Verdict::Rocks,
            Cause::SoleSlip | Cause::FinalError | Cause::FinalHeading => Verdict::Slips,
        }
    }

    /// The plan field of its threshold.
    pub fn threshold_field(self) -> &'static str {
        match self {
            Cause::PelvisDrop => "sim.max_pelvis_drop_m",
            Cause::PelvisTilt => "sim.max_pelvis_tilt_rad",
            Cause::SoleTilt => "sim.max_sole_tilt_rad",
            Cause::SoleSlip => "sim.max_sole_slip_m",
            Cause::FinalError => "sim.max_final_error_m",
            Cause::FinalHeading => "sim.max_final_heading_error_rad",
        }
    }

    /// The unit of the measured value and of its threshold: `m` or `rad`.
    pub fn unit(self) -> &'static str {
        match self {
            Cause::PelvisDrop | Cause::SoleSlip | Cause::FinalError => "m",
            Cause::PelvisTilt | Cause::SoleTilt | Cause::FinalHeading => "rad",
        }
    }

    /// In words, for the CLI's summary, sim.json and the page.
    pub fn description(self) -> &'static str {
        match self {
            Cause::PelvisDrop => "the pelvis dropped below the plan's height",
            Cause::PelvisTilt => "the pelvis tilted",
            Cause::SoleTilt => "a standing sole tilted",
            Cause::SoleSlip => "a standing sole slid",
            Cause::FinalError => "the final pelvis is away from the plan's",
            Cause::FinalHeading => "the final heading is away from the plan's",
        }
    }
}

/// A failure: when, why, the value against its threshold, and which sole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    pub t_s: f64,
    pub cause: Cause,
    /// The measured quantity (m or rad, as its threshold).
    pub value: f64,
    pub limit: f64,
    /// `right` or `left` for a sole's failure.
    pub sole: Option<&'static str>,
}

/// As sim.json and the page's worker result hold it: `{ t_s, cause, description, unit, value,
/// limit, sole }`, the cause's words and unit ([`Cause::description`], [`Cause::unit`]) for the
/// reader and the page's verdict text.
impl Serialize for Failure {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Failure", 7)?;
        s.serialize_field("t_s", &self.t_s)?;
        s.serialize_field("cause", &self.cause)?;
        s.serialize_field("description", self.cause.description())?;
        s.serialize_field("unit", self.cause.unit())?;
        s.serialize_field("value", &self.value)?;
        s.serialize_field("limit", &self.limit)?;
        s.serialize_field("sole", &self.sole)?;
        s.end()
    }
}

/// One joint's load over the walk.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointLoad {
    pub name: &'static str,
    /// Largest |τ| \[N·m\].
    pub peak_torque_nm: f64,
    /// Time the servo spent at its stall torque \[s\] (0 for `ideal`).
    pub time_at_limit_s: f64,
    /// The stall torque; `None` for `ideal` \[N·m\].
    pub limit_nm: Option<f64>,
}

/// The replay of a walk.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// One per row up to the end, or up to the fall.
    pub samples: Vec<Sample>,
    pub verdict: Verdict,
    /// The first failure of the verdict's kind.
    pub first_failure: Option<Failure>,
    /// The first failure of each kind that occurred, in time order.
    pub failures: Vec<Failure>,
    /// The last sample's pelvis and the plan's at that time \[m\].
    pub final_pelvis_m: [f64; 3],
    pub planned_pelvis_m: [f64; 3],
    /// The last sample's pelvis heading (in \[−π, π\]) and the plan's at that time (the
    /// planner's, which runs on past ±π through a turn) \[rad\].
    pub final_pelvis_yaw_rad: f64,
    pub planned_pelvis_yaw_rad: f64,
    pub joints: Vec<JointLoad>,
    /// Physics steps taken (settle and walk).
    pub steps: usize,
    /// The pushes of the pelvis the replay applied ([`crate::Perturbation`]).
    pub pushes: Vec<crate::Push>,
    /// With the plan's stabilizer on, what it did.
    pub stabilized: Option<Stabilized>,
}

/// The stabilizer's part in a replay ([`zmpwalk::stabilizer`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stabilized {
    /// The IMU's latency in rows (`sim.imu.latency_s` rounded).
    pub latency_rows: usize,
    /// Joint-rows whose corrected command was kept within the joint's limits.
    pub clamped: usize,
    /// Per row played, the IMU reading the stabilizer's step got: the trace the firmware's C
    /// port is checked on (`tests/stabilizer_c.rs`); not in `sim.json`.
    #[serde(skip)]
    pub readings: Vec<zmpwalk::stabilizer::ImuCounts>,
}
