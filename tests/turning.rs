//! Turning (issue 15): the 12-DOF robot with hip yaw on turned footprints. A turn in place and an
//! arc from the generators, stable by the verdict; the swing foot's and the pelvis's yaw; the
//! 12-joint files; FK of every exported row; the straight walk of the 12-DOF robot against the
//! 10-DOF one's.

#![cfg(not(target_arch = "wasm32"))]

use std::f64::consts::{FRAC_PI_2, PI};
use zmpwalk::error::InputError;
use zmpwalk::export::{Exports, File};
use zmpwalk::footsteps::{self, Turn};
use zmpwalk::robot::Robot;
use zmpwalk::swing::blend;
use zmpwalk::table::JointTable;
use zmpwalk::verify::Verdict;
use zmpwalk::{Plan, Walk};

/// The default robot with hip yaw joints.
fn robot() -> Robot {
    Robot {
        hip_yaw: true,
        ..Robot::default()
    }
}

fn plan_on(footprints: Vec<footsteps::Footprint>) -> Plan {
    Plan {
        robot: robot(),
        footprints,
        ..Plan::default()
    }
}

/// The verdict's margin (the smallest multi-mass margin) and the verdict, printed.
fn report(name: &str, walk: &Walk) {
    let v = &walk.verification;
    println!(
        "{name}: {} footprints, multi-mass margin {:.3} mm (required {:.1} mm), model margin {:.3} mm, worst torque ratio {:.3}, verdict {}",
        walk.plan.footprints.len(),
        v.multibody.min_margin_m * 1e3,
        v.min_margin_m * 1e3,
        walk.metrics.min_support_margin_m * 1e3,
        v.servo.worst_torque_ratio().unwrap_or(0.0),
        if v.verdict.is_stable() {
            "stable"
        } else {
            "UNSTABLE"
        }
    );
}

#[test]
fn a_quarter_turn_in_place_takes_at_most_eight_steps_and_is_stable() {
    let footprints = footsteps::turn_in_place(FRAC_PI_2, Turn::Left, 0.08, &robot()).unwrap();
    let steps = footprints.len() - 2;
    println!("90° left turn in place: {steps} steps");
    assert!(steps <= 8, "{steps} steps");
    let last = &footprints[footprints.len() - 2..];
    for f in last {
        assert!(
            (f.yaw_rad - FRAC_PI_2).abs() < 1e-12,
            "final heading {}",
            f.yaw_rad
        );
    }
    // In place: every footprint on the circle of the stance's half width about the origin.
    for f in &footprints {
        assert!(((f.x_m * f.x_m + f.y_m * f.y_m).sqrt() - 0.04).abs() < 1e-12);
    }
    let walk = zmpwalk::plan(&plan_on(footprints)).unwrap();
    report("90° turn in place", &walk);
    assert_eq!(walk.verification.verdict, Verdict::Stable);
    // The right turn is its mirror image.
    let right = footsteps::turn_in_place(FRAC_PI_2, Turn::Right, 0.08, &robot()).unwrap();
    assert_eq!(right.len(), steps + 2);
    let walk = zmpwalk::plan(&plan_on(right)).unwrap();
    report("90° right turn in place", &walk);
    assert_eq!(walk.verification.verdict, Verdict::Stable);
}

#[test]
fn a_half_turn_in_place_is_stable_and_its_headings_run_on_past_pi() {
    let footprints = footsteps::turn_in_place(PI, Turn::Left, 0.08, &robot()).unwrap();
    let walk = zmpwalk::plan(&plan_on(footprints)).unwrap();
    report("180° turn in place", &walk);
    assert_eq!(walk.verification.verdict, Verdict::Stable);
    let last = walk.poses.last().unwrap();
    assert!(
        (last.pelvis_yaw_rad - PI).abs() < 1e-12,
        "{}",
        last.pelvis_yaw_rad
    );
}

#[test]
fn an_arc_walk_follows_its_circle_and_is_stable() {
    let radius = 0.3;
    let footprints = footsteps::arc(10, 0.04, radius, Turn::Left, 0.08, &robot()).unwrap();
    for f in &footprints {
        // On the circle about (0, r) at r ∓ half the step width, heading along it.
        let d = (f.x_m * f.x_m + (f.y_m - radius) * (f.y_m - radius)).sqrt();
        let side = if f.side == footsteps::Side::Left {
            -1.0
        } else {
            1.0
        };
        assert!((d - (radius + side * 0.04)).abs() < 1e-12, "{f:?}");
        let tangent = f.x_m.atan2(radius - f.y_m);
        assert!(
            footsteps::wrap_angle(f.yaw_rad - tangent).abs() < 1e-12,
            "{f:?}"
        );
    }
    // 9 strides of 4 cm along the path and the closing step: 0.36 m / 0.3 m.
    let turned = footprints.last().unwrap().yaw_rad;
    assert!((turned - 0.36 / radius).abs() < 1e-12, "{turned}");
    let walk = zmpwalk::plan(&plan_on(footprints)).unwrap();
    report("arc r 0.3 m", &walk);
    assert_eq!(walk.verification.verdict, Verdict::Stable);
    // Too tight an arc turns a stance beyond the hip yaw's limit: 5 cm strides on a 4 cm
    // radius turn 1.25 rad a stance, 0.625 rad each hip, against a limit of ±0.5 rad.
    let mut tight = robot();
    tight.joint_limits_rad.hip_yaw = [-0.5, 0.5];
    let e = footsteps::arc(4, 0.05, 0.04, Turn::Right, 0.08, &tight).unwrap_err();
    assert!(
        matches!(e, InputError::HipYawLimit { footprint: 2, relative_rad, .. } if (relative_rad + 1.25).abs() < 1e-12),
        "{e}"
    );
}

#[test]
fn the_swing_foot_turns_with_zero_yaw_rate_at_lift_off_and_touch_down() {
    let footprints = footsteps::turn_in_place(FRAC_PI_2, Turn::Left, 0.08, &robot()).unwrap();
    let walk = zmpwalk::plan(&plan_on(footprints)).unwrap();
    let dt = walk.plan.timing.dt_s;
    let yaw = |k: usize, leg: usize| walk.poses[k].foot_yaw_rad[leg];
    let mut swings = 0;
    for (p, phase) in walk.timeline.phases.iter().enumerate() {
        let footsteps::Support::Single { from, to, .. } = phase.support else {
            continue;
        };
        let leg = usize::from(walk.plan.footprints[to].side == footsteps::Side::Left);
        let samples: Vec<usize> = (0..walk.t_s.len())
            .filter(|&k| walk.phase[k] == p)
            .collect();
        let (first, last) = (samples[0], *samples.last().unwrap());
        let turn = walk.plan.footprints[to].yaw_rad - walk.plan.footprints[from].yaw_rad;
        // The yaw follows the quintic blend, whose rate at each end is 0. The first and the
        // last sample lie within one sample period of the phase's ends, so the step to their
        // neighbours is at most |turn|·s(2τ) with τ = dt/T (s(τ) ≤ 10τ³): against the mean
        // step |turn|·τ at most 80τ² (0.008 at dt 5 ms, T 0.5 s).
        let tau = dt / phase.duration_s();
        for (k, toward) in [(first, first + 1), (last, last - 1)] {
            let step = (yaw(toward, leg) - yaw(k, leg)).abs();
            assert!(
                step <= turn.abs() * blend(2.0 * tau) * (1.0 + 1e-9),
                "{step}"
            );
            assert!(
                step < 0.01 * turn.abs() * tau,
                "{step} vs {}",
                turn.abs() * tau
            );
        }
        // Halfway through, half the turn.
        let mid = walk.poses[samples[samples.len() / 2]].foot_yaw_rad[leg];
        let from_yaw = walk.plan.footprints[from].yaw_rad;
        let s = blend(walk.timeline.phases[p].progress(walk.t_s[samples[samples.len() / 2]]));
        assert!((mid - (from_yaw + turn * s)).abs() < 1e-12);
        swings += 1;
    }
    assert_eq!(swings, walk.plan.footprints.len() - 2);
    // The pelvis follows the mean heading; its yaw rate is continuous (second differences
    // small against the turn per step).
    for pose in &walk.poses {
        let mean = 0.5 * (pose.foot_yaw_rad[0] + pose.foot_yaw_rad[1]);
        assert_eq!(pose.pelvis_yaw_rad, mean);
        // Each hip yaw is the sole's heading relative to the pelvis.
        let [r, l] = [0, 6].map(|j| pose.joints[j]);
        assert!((r - (pose.foot_yaw_rad[0] - mean)).abs() < 1e-12, "{r}");
        assert!((l - (pose.foot_yaw_rad[1] - mean)).abs() < 1e-12, "{l}");
    }
    let max_accel = walk
        .poses
        .windows(3)
        .map(|w| (w[2].pelvis_yaw_rad - 2.0 * w[1].pelvis_yaw_rad + w[0].pelvis_yaw_rad).abs())
        .fold(0.0f64, f64::max);
    let step_yaw = FRAC_PI_2 / 3.0;
    // A quintic blend of Δψ over T has |ψ''| ≤ 5.78·Δψ/T² (10√3/3); the pelvis turns half.
    let bound = 5.78 * step_yaw * (dt / walk.plan.timing.single_support_s).powi(2);
    assert!(max_accel <= bound, "{max_accel} vs {bound}");
}

#[test]
fn every_exported_row_is_checked_by_fk() {
    let footprints = footsteps::turn_in_place(FRAC_PI_2, Turn::Left, 0.08, &robot()).unwrap();
    let walk = zmpwalk::plan(&plan_on(footprints)).unwrap();
    let m = &walk.metrics;
    println!(
        "FK over the exported rows: ankle {:e} m, sole {:e} rad",
        m.fk_max_error_m,
        m.fk_max_sole_error_rad.unwrap()
    );
    assert!(m.fk_max_error_m < 1e-12);
    assert!(m.fk_max_sole_error_rad.unwrap() < 1e-12);
}

#[test]
fn the_twelve_joint_files_have_the_yaws_first_in_each_leg() {
    let footprints = footsteps::turn_in_place(FRAC_PI_2, Turn::Left, 0.08, &robot()).unwrap();
    let walk = zmpwalk::plan(&plan_on(footprints)).unwrap();
    let table = JointTable::new(&walk);
    let exports = Exports::new(&walk, &table).unwrap();
    let csv = exports.file(File::JointsCsv);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(
        header[..8],
        [
            "t_s",
            "r_hip_yaw_rad",
            "r_hip_roll_rad",
            "r_hip_pitch_rad",
            "r_knee_rad",
            "r_ankle_pitch_rad",
            "r_ankle_roll_rad",
            "l_hip_yaw_rad"
        ]
    );
    let at = |name: &str| header.iter().position(|c| *c == name).unwrap();
    assert_eq!(at("pelvis_yaw_rad"), at("pelvis_z_m") + 1);
    assert_eq!(at("r_foot_yaw_rad"), at("l_ankle_z_m") + 1);
    assert_eq!(at("l_foot_yaw_rad"), at("r_foot_yaw_rad") + 1);
    assert_eq!(header.len(), 41);
    assert_eq!(at("r_hip_yaw_cmd_rad"), header.len() - 12);
    for (row, pose) in table
        .rows()
        .zip(walk.export_indices().map(|k| &walk.poses[k]))
    {
        assert_eq!(row[at("pelvis_yaw_rad")], pose.pelvis_yaw_rad);
        assert_eq!(row[at("l_foot_yaw_rad")], pose.foot_yaw_rad[1]);
        assert_eq!(row[1..13], pose.joints[..]);
    }
    let gait_h = exports.file(File::GaitH);
    assert!(
        gait_h.contains("#define ZMPWALK_JOINT_COUNT         12"),
        "{}",
        &gait_h[..3000]
    );
    assert!(gait_h.contains("#define ZMPWALK_J_R_HIP_YAW         0"));
    assert!(gait_h.contains("#define ZMPWALK_J_L_HIP_YAW         6"));
    assert!(gait_h.contains("a walking gait for a 12-DOF biped"));
    let fixed = exports.file(File::JointsFixedCsv);
    let fixed_header: Vec<&str> = fixed.lines().next().unwrap().split(',').collect();
    assert_eq!(fixed_header[1], "r_hip_yaw_cmd_q15");
    assert_eq!(fixed_header[at("pelvis_yaw_rad")], "pelvis_yaw_urad");
    assert_eq!(fixed_header[at("r_foot_yaw_rad")], "r_foot_yaw_urad");
    let loads = exports.file(File::LoadsCsv);
    let loads_header: Vec<&str> = loads.lines().next().unwrap().split(',').collect();
    assert_eq!(loads_header[1], "r_hip_yaw_torque_nm");
    assert_eq!(loads_header[13], "r_hip_yaw_speed_rad_s");
    assert_eq!(loads_header.len(), 25);
    let result: serde_json::Value = serde_json::from_str(&exports.file(File::ResultJson)).unwrap();
    assert_eq!(result["plan"]["robot"]["hip_yaw"], true);
    assert_eq!(
        result["verification"]["servo"]["peak_torque_nm"]
            .as_array()
            .unwrap()
            .len(),
        12
    );
}

#[test]
fn a_straight_walk_of_the_twelve_dof_robot_is_the_ten_dof_walk_with_yaws_at_zero() {
    let ten = zmpwalk::plan(&Plan::default()).unwrap();
    let twelve = zmpwalk::plan(&plan_on(Plan::default().footprints)).unwrap();
    let mut worst = 0.0f64;
    for (a, b) in ten.poses.iter().zip(&twelve.poses) {
        assert_eq!(b.joints[0], 0.0);
        assert_eq!(b.joints[6], 0.0);
        for (i, j) in (1..6).chain(7..12).enumerate() {
            worst = worst.max((a.joints[i] - b.joints[j]).abs());
        }
        for leg in 0..2 {
            for d in 0..3 {
                worst = worst.max((a.knee[leg][d] - b.knee[leg][d]).abs());
            }
        }
    }
    println!("largest difference of an angle or a knee coordinate: {worst:e}");
    assert!(worst < 1e-12, "{worst}");
    assert!(
        (ten.verification.multibody.min_margin_m - twelve.verification.multibody.min_margin_m)
            .abs()
            < 1e-12
    );
}
