//! The replay's files: `sim.csv` (one row per sample) and `sim.json` (the verdict, the
//! thresholds and settings used, the per-joint loads), the same bytes from the CLI and the page.

use crate::outcome::{Failure, JointLoad, Sample, Simulation};
use serde::Serialize;
use zmpwalk::export::push_number;
use zmpwalk::plan::Plan;

/// `format` of `sim.json`.
pub const SIM_FORMAT: &str = "zmpwalk-sim/1";

/// Per sole (`r_`, `l_`), the names of its columns after the prefix.
const SOLE_COLUMNS: [&str; 10] = [
    "sole_x_m",
    "sole_y_m",
    "sole_z_m",
    "sole_roll_rad",
    "sole_pitch_rad",
    "sole_yaw_rad",
    "contact",
    "cop_x_m",
    "cop_y_m",
    "force_n",
];

/// The columns of a sample, in `sim.csv`'s order: `t_s`; the pelvis's position and roll,
/// pitch, yaw; per sole (`r_`, `l_`) the centre of its bottom face, its roll, pitch, yaw, its
/// contact, centre of pressure and normal force; per joint of the replayed robot (`sim.joints`)
/// its measured angle (`{joint}_rad`), then every joint's tracking error, then every joint's
/// motor torque.
pub fn sample_columns(sim: &Simulation) -> Vec<String> {
    let mut columns: Vec<String> = [
        "t_s",
        "pelvis_x_m",
        "pelvis_y_m",
        "pelvis_z_m",
        "pelvis_roll_rad",
        "pelvis_pitch_rad",
        "pelvis_yaw_rad",
    ]
    .map(String::from)
    .to_vec();
    for s in ["r", "l"] {
        columns.extend(SOLE_COLUMNS.iter().map(|c| format!("{s}_{c}")));
    }
    for suffix in ["rad", "error_rad", "torque_nm"] {
        columns.extend(sim.joints.iter().map(|j| format!("{}_{suffix}", j.name)));
    }
    columns
}

/// A sample's values in [`sample_columns`] order, all numbers: each contact as its code
/// ([`crate::Contact::code`]) and a centre of pressure of 0 where the sole is off the floor (its
/// contact says so). The page's typed array.
pub fn sample_values(s: &Sample, out: &mut Vec<f64>) {
    out.push(s.t_s);
    out.extend(s.pelvis_m.iter().chain(&s.pelvis_rpy_rad));
    for sole in &s.soles {
        out.extend(sole.center_m.iter().chain(&sole.rpy_rad));
        out.push(sole.contact.code());
        out.extend(sole.cop_m.unwrap_or([0.0; 2]));
        out.push(sole.normal_force_n);
    }
    out.extend(s.angle_rad.iter().chain(&s.error_rad).chain(&s.torque_nm));
}

/// `sim.csv`: a header of [`sample_columns`] and one row per sample; the contact as its name
/// (`flat`, `tilted`, `off`), the centre of pressure empty when off. Nine decimals.
pub fn sim_csv(sim: &Simulation) -> String {
    let columns = sample_columns(sim);
    let mut out = String::with_capacity((sim.samples.len() + 1) * columns.len() * 13);
    out.push_str(&columns.join(","));
    out.push('\n');
    let contact = |side: usize| 7 + SOLE_COLUMNS.len() * side + 6;
    let mut values = Vec::with_capacity(columns.len());
    for s in &sim.samples {
        values.clear();
        sample_values(s, &mut values);
        for (i, &v) in values.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            match (0..2).find(|&side| i >= contact(side) && i < contact(side) + 3) {
                Some(side) if i == contact(side) => out.push_str(s.soles[side].contact.name()),
                // The centre of pressure of a sole off the floor: none.
                Some(side) if s.soles[side].cop_m.is_none() => {}
                _ => push_number(&mut out, v),
            }
        }
        out.push('\n');
    }
    out
}

#[derive(Serialize)]
struct Thresholds {
    max_pelvis_drop_m: f64,
    max_pelvis_tilt_rad: f64,
    max_sole_tilt_rad: f64,
    max_sole_slip_m: f64,
    max_final_error_m: f64,
    max_final_heading_error_rad: f64,
}

#[derive(Serialize)]
struct Settings {
    dt_s: f64,
    friction: f64,
    command: &'static str,
    settle_s: f64,
}

#[derive(Serialize)]
struct SimJson<'a> {
    format: &'static str,
    verdict: &'static str,
    first_failure: Option<&'a Failure>,
    failures: &'a [Failure],
    final_pelvis_m: [f64; 3],
    planned_pelvis_m: [f64; 3],
    final_pelvis_yaw_rad: f64,
    planned_pelvis_yaw_rad: f64,
    joints: &'a [JointLoad],
    thresholds: Thresholds,
    settings: Settings,
    samples: usize,
    steps: usize,
    /// Written only when the replay pushed the robot, so that an unpushed replay's file reads
    /// as before pushes.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    pushes: &'a [crate::Push],
    /// Written only with the stabilizer on: its gains and the IMU's settings, and what it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    stabilizer: Option<StabilizerJson<'a>>,
}

#[derive(Serialize)]
struct StabilizerJson<'a> {
    settings: &'a zmpwalk::plan::StabilizerSettings,
    imu: &'a zmpwalk::plan::Imu,
    #[serde(flatten)]
    stabilized: &'a crate::Stabilized,
}

/// `sim.json` (format [`SIM_FORMAT`]): the verdict and its first failure, the first failure
/// of each kind, final and planned pelvis (position and heading), per joint the peak torque
/// and the time at the torque limit, the plan's `sim` thresholds and settings used, and the
/// pushes of the pelvis, if any (`{ t_s, axis, impulse_ns }`).
pub fn sim_json(plan: &Plan, sim: &Simulation) -> String {
    let p = &plan.sim;
    let json = SimJson {
        format: SIM_FORMAT,
        verdict: sim.verdict.name(),
        first_failure: sim.first_failure.as_ref(),
        failures: &sim.failures,
        final_pelvis_m: sim.final_pelvis_m,
        planned_pelvis_m: sim.planned_pelvis_m,
        final_pelvis_yaw_rad: sim.final_pelvis_yaw_rad,
        planned_pelvis_yaw_rad: sim.planned_pelvis_yaw_rad,
        joints: &sim.joints,
        thresholds: Thresholds {
            max_pelvis_drop_m: p.max_pelvis_drop_m,
            max_pelvis_tilt_rad: p.max_pelvis_tilt_rad,
            max_sole_tilt_rad: p.max_sole_tilt_rad,
            max_sole_slip_m: p.max_sole_slip_m,
            max_final_error_m: p.max_final_error_m,
            max_final_heading_error_rad: p.max_final_heading_error_rad,
        },
        settings: Settings {
            dt_s: p.dt_s,
            friction: p.friction,
            command: p.command.name(),
            settle_s: p.settle_s,
        },
        samples: sim.samples.len(),
        steps: sim.steps,
        pushes: &sim.pushes,
        stabilizer: sim.stabilized.as_ref().map(|stabilized| StabilizerJson {
            settings: &plan.stabilizer,
            imu: &p.imu,
            stabilized,
        }),
    };
    let mut text = serde_json::to_string_pretty(&json)
        .unwrap_or_else(|e| unreachable!("the replay's summary always serialises: {e}"));
    text.push('\n');
    text
}
