//! The replay's files: `sim.csv` (one row per sample) and `sim.json` (the verdict, the
//! thresholds and settings used, the per-joint loads), the same bytes from the CLI and the page.

use super::{Failure, JointLoad, Simulation};
use crate::export::push_number;
use crate::kinematics::ALL_JOINT_NAMES;
use crate::plan::Plan;
use serde::Serialize;
use std::fmt::Write;

/// `format` of `sim.json`.
pub const SIM_FORMAT: &str = "zmpwalk-sim/1";

/// `sim.csv`: per sample `t_s`; the pelvis's position and roll, pitch, yaw; per sole (`r_`,
/// `l_`) the centre of its bottom face, its roll, pitch, yaw, its contact (`flat`, `tilted`,
/// `off`), centre of pressure (empty when off) and normal force; per joint its measured angle,
/// tracking error and motor torque.
pub fn sim_csv(sim: &Simulation) -> String {
    let mut out = String::with_capacity((sim.samples.len() + 1) * 57 * 13);
    out.push_str(
        "t_s,pelvis_x_m,pelvis_y_m,pelvis_z_m,pelvis_roll_rad,pelvis_pitch_rad,pelvis_yaw_rad",
    );
    for s in ["r", "l"] {
        for c in [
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
        ] {
            write!(out, ",{s}_{c}").expect("writing to a String cannot fail");
        }
    }
    for suffix in ["rad", "error_rad", "torque_nm"] {
        for name in ALL_JOINT_NAMES {
            write!(out, ",{name}_{suffix}").expect("writing to a String cannot fail");
        }
    }
    out.push('\n');
    for s in &sim.samples {
        push_number(&mut out, s.t_s);
        for &v in s.pelvis_m.iter().chain(&s.pelvis_rpy_rad) {
            out.push(',');
            push_number(&mut out, v);
        }
        for sole in &s.soles {
            for &v in sole.center_m.iter().chain(&sole.rpy_rad) {
                out.push(',');
                push_number(&mut out, v);
            }
            out.push(',');
            out.push_str(sole.contact.name());
            match sole.cop_m {
                Some(cop) => {
                    for v in cop {
                        out.push(',');
                        push_number(&mut out, v);
                    }
                }
                None => out.push_str(",,"),
            }
            out.push(',');
            push_number(&mut out, sole.normal_force_n);
        }
        for &v in s.angle_rad.iter().chain(&s.error_rad).chain(&s.torque_nm) {
            out.push(',');
            push_number(&mut out, v);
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
    joints: &'a [JointLoad; 10],
    thresholds: Thresholds,
    settings: Settings,
    samples: usize,
    steps: usize,
}

/// `sim.json` (format [`SIM_FORMAT`]): the verdict and its first failure, the first failure
/// of each kind, final and planned pelvis, per joint the peak torque and the time at the
/// torque limit, and the plan's `sim` thresholds and settings used.
pub fn sim_json(plan: &Plan, sim: &Simulation) -> String {
    let p = &plan.sim;
    let json = SimJson {
        format: SIM_FORMAT,
        verdict: sim.verdict.name(),
        first_failure: sim.first_failure.as_ref(),
        failures: &sim.failures,
        final_pelvis_m: sim.final_pelvis_m,
        planned_pelvis_m: sim.planned_pelvis_m,
        joints: &sim.joints,
        thresholds: Thresholds {
            max_pelvis_drop_m: p.max_pelvis_drop_m,
            max_pelvis_tilt_rad: p.max_pelvis_tilt_rad,
            max_sole_tilt_rad: p.max_sole_tilt_rad,
            max_sole_slip_m: p.max_sole_slip_m,
            max_final_error_m: p.max_final_error_m,
        },
        settings: Settings {
            dt_s: p.dt_s,
            friction: p.friction,
            command: p.command.name(),
            settle_s: p.settle_s,
        },
        samples: sim.samples.len(),
        steps: sim.steps,
    };
    let mut text = serde_json::to_string_pretty(&json)
        .unwrap_or_else(|e| unreachable!("the replay's summary always serialises: {e}"));
    text.push('\n');
    text
}
