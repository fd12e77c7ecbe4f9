//! Identities of the planned walk, on the default plan and each COM generator.

use nalgebra::Vector3;
use zmpwalk::com::{ComAxis, GRAVITY_M_S2, Gains};
use zmpwalk::export::{joints_csv, result_json};
use zmpwalk::footsteps::Support;
use zmpwalk::kinematics::{Leg, LegAngles};
use zmpwalk::plan::ControllerKind;
use zmpwalk::table::{FIRST_JOINT, JointTable};
use zmpwalk::{Plan, Walk};

fn walk_with(kind: ControllerKind) -> Walk {
    let mut plan = Plan::default();
    plan.controller.kind = kind;
    zmpwalk::plan(&plan).expect("the default walk plans")
}

#[test]
fn preview_tracks_the_default_walk_within_5_mm() {
    let w = walk_with(ControllerKind::Preview);
    let [ex, ey] = w.metrics.max_zmp_error_m;
    assert!(ex <= 0.005 && ey <= 0.005, "preview error x {ex} y {ey}");
    assert!(w.metrics.min_support_margin_m > 0.0);
}

#[test]
fn exact_tracks_the_default_walk_to_rounding() {
    let w = walk_with(ControllerKind::Exact);
    let [ex, ey] = w.metrics.max_zmp_error_m;
    assert!(ex <= 1e-9 && ey <= 1e-9, "exact error x {ex} y {ey}");
    // The boundary puts the COM at rest on the first and last ZMP one sample outside the walk; what
    // is left at t = 0 and at the end is the unstable mode, decayed over the standing time by
    // e^(−start_s/Tc), Tc = √(zc/g), from the size of the sway.
    let tc = (w.plan.robot.com_height_m / GRAVITY_M_S2).sqrt();
    let decay = (-w.plan.timing.start_s / tc).exp();
    for axis in &w.com {
        let sway = axis.comd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (first, last) = (axis.comd[0], *axis.comd.last().unwrap());
        assert!(
            first.abs() <= decay * sway && last.abs() <= decay * sway,
            "{first} {last} vs {}",
            decay * sway
        );
    }
}

#[test]
fn lq_servo_is_reported_not_refused() {
    let w = walk_with(ControllerKind::LqServo);
    let m = &w.metrics;
    // The paper's controller has no preview: it lags by centimetres on this gait, and says so.
    assert!(
        m.max_zmp_error_m
            .iter()
            .all(|e| e.is_finite() && *e > 0.005)
    );
    assert!(m.min_support_margin_m.is_finite() && m.min_support_margin_m < 0.0);
    match w.gains {
        Gains::LqServo {
            k2,
            riccati_residual,
            ..
        } => {
            assert!(k2.is_finite());
            assert!(riccati_residual < 1e-9, "CARE residual {riccati_residual}");
        }
        ref g => panic!("{g:?}"),
    }
}

#[test]
fn preview_riccati_residual_is_small() {
    match walk_with(ControllerKind::Preview).gains {
        Gains::Preview {
            riccati_residual,
            ref gp,
            gi,
            ..
        } => {
            assert!(riccati_residual < 1e-10, "DARE residual {riccati_residual}");
            assert_eq!(gp.len(), 320);
            assert_eq!(gp[0], -gi);
        }
        ref g => panic!("{g:?}"),
    }
}

/// The model ZMP recomputed from the COM positions alone (central second differences) equals the
/// ZMP the generator reports, within the finite-difference error of its input.
fn assert_zmp_from_com_path(axis: &ComAxis, dt: f64, zc: f64, tolerance: impl Fn(usize) -> f64) {
    let c = zc / GRAVITY_M_S2;
    for k in 1..axis.com.len() - 1 {
        let comdd = (axis.com[k + 1] - 2.0 * axis.com[k] + axis.com[k - 1]) / (dt * dt);
        let zmp = axis.com[k] - c * comdd;
        let err = (zmp - axis.zmp[k]).abs();
        assert!(
            err <= tolerance(k),
            "k {k}: {zmp} vs {} (tolerance {})",
            axis.zmp[k],
            tolerance(k)
        );
    }
}

#[test]
fn model_zmp_from_the_com_path_equals_the_reported_zmp() {
    let plan = Plan::default();
    let (dt, zc) = (plan.timing.dt_s, plan.robot.com_height_m);
    let c = zc / GRAVITY_M_S2;
    // Preview: jerk u_k is held over [k, k+1], so the central difference of x is
    // ẍ_k + (u_k − u_{k−1})·dt/6 exactly; the ZMP differs by (zc/g)·|Δu|·dt/6.
    for axis in &walk_with(ControllerKind::Preview).com {
        let jerk = |k: usize| (axis.comdd[k + 1] - axis.comdd[k]) / dt;
        assert_zmp_from_com_path(axis, dt, zc, |k| {
            c * (jerk(k) - jerk(k - 1)).abs() * dt / 6.0 + 1e-12
        });
    }
    // Exact: the ZMP is defined by the central difference itself.
    for axis in &walk_with(ControllerKind::Exact).com {
        assert_zmp_from_com_path(axis, dt, zc, |_| 1e-12);
    }
    // LQ servo: a smooth (C⁴) path; the central difference errs by dt²/12·|x⁗|, with x⁗ taken
    // from the second difference of the reported acceleration (a factor 2 for its own error).
    for axis in &walk_with(ControllerKind::LqServo).com {
        assert_zmp_from_com_path(axis, dt, zc, |k| {
            let snap = (axis.comdd[k + 1] - 2.0 * axis.comdd[k] + axis.comdd[k - 1]) / (dt * dt);
            2.0 * c * dt * dt / 12.0 * snap.abs() + 1e-12
        });
    }
}

#[test]
fn forward_kinematics_returns_every_ik_target() {
    for kind in ControllerKind::ALL {
        let w = walk_with(kind);
        assert!(
            w.metrics.fk_max_error_m < 1e-9,
            "{kind:?}: {}",
            w.metrics.fk_max_error_m
        );
        // The pipeline checks the exported rows; here every sample: FK of the joint angles puts
        // the knee where the IK placed it and the ankle on its target.
        let leg = Leg {
            shank_m: w.plan.robot.shank_m,
            thigh_m: w.plan.robot.thigh_m,
        };
        for (k, pose) in w.poses.iter().enumerate() {
            for i in 0..2 {
                let j = &pose.joints[5 * i..5 * i + 5];
                let q = LegAngles {
                    hip_roll: j[0],
                    hip_pitch: j[1],
                    knee: j[2],
                    ankle_pitch: j[3],
                    ankle_roll: j[4],
                };
                let fk = leg.fk(&q);
                let hip = Vector3::from(pose.hip[i]);
                for (what, fk, planned) in [
                    ("knee", fk.knee, pose.knee[i]),
                    ("ankle", fk.ankle, pose.ankle[i]),
                ] {
                    let e = (hip + Vector3::from(fk) - Vector3::from(planned)).norm();
                    assert!(e < 1e-9, "{kind:?} sample {k} leg {i} {what}: {e}");
                }
            }
        }
    }
}

#[test]
fn stance_ankles_stay_on_their_footprints_and_swing_feet_land() {
    let w = walk_with(ControllerKind::Preview);
    let ankle_h = w.plan.robot.ankle_height_m;
    let mut peak_lift: f64 = 0.0;
    for (k, pose) in w.poses.iter().enumerate() {
        let phase = &w.timeline.phases[w.phase[k]];
        let (a, b) = phase.support.contacts();
        for i in std::iter::once(a).chain(b) {
            let f = &w.plan.footprints[i];
            let leg = if f.side == zmpwalk::footsteps::Side::Right {
                0
            } else {
                1
            };
            let p = pose.ankle[leg];
            let d =
                ((p[0] - f.x_m).powi(2) + (p[1] - f.y_m).powi(2) + (p[2] - ankle_h).powi(2)).sqrt();
            assert!(d < 1e-9, "sample {k} footprint {i}: {d}");
        }
        if let Support::Single { .. } = phase.support {
            peak_lift = peak_lift.max(pose.ankle[0][2].max(pose.ankle[1][2]) - ankle_h);
        }
    }
    // Mid-swing falls on a sample (0.25 s is a multiple of dt): the lift reaches step_height_m.
    assert!(
        (peak_lift - w.plan.timing.step_height_m).abs() < 1e-12,
        "{peak_lift}"
    );
}

#[test]
fn zmp_reference_rests_on_the_stance_foot_in_single_support() {
    let w = walk_with(ControllerKind::Preview);
    for (k, &ph) in w.phase.iter().enumerate() {
        if let Support::Single { stance, .. } = w.timeline.phases[ph].support {
            let f = &w.plan.footprints[stance];
            assert_eq!(
                [w.zmp_ref[0][k], w.zmp_ref[1][k]],
                [f.x_m, f.y_m],
                "sample {k}"
            );
        }
    }
}

#[test]
fn table_rows_keep_feet_flat_torso_upright_and_pelvis_at_zc() {
    let w = walk_with(ControllerKind::Preview);
    let table = JointTable::new(&w);
    assert_eq!(table.len(), w.metrics.export_samples);
    assert_eq!(table.len(), 751);
    let col = |name: &str| table.columns().iter().position(|c| *c == name).unwrap();
    for (i, row) in table.rows().enumerate() {
        assert!((row[0] - i as f64 * 0.01).abs() < 1e-12);
        for leg in 0..2 {
            let q = &row[FIRST_JOINT + 5 * leg..FIRST_JOINT + 5 * leg + 5];
            assert!((q[3] + q[1] + q[2]).abs() < 1e-12, "foot flat, row {i}");
            assert!((q[4] + q[0]).abs() < 1e-12, "torso upright, row {i}");
        }
        assert_eq!(row[col("pelvis_z_m")], 0.2);
        assert_eq!(row[col("pelvis_x_m")], w.com[0].com[2 * i]);
        assert!(row.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn exports_carry_the_same_table() {
    let w = walk_with(ControllerKind::Preview);
    let table = JointTable::new(&w);
    let csv = joints_csv(&table);
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), table.columns().join(","));
    for (line, row) in lines.zip(table.rows()) {
        for (text, v) in line.split(',').zip(row) {
            let parsed: f64 = text.parse().unwrap();
            assert!((parsed - v).abs() <= 0.5e-9, "{text} vs {v}");
        }
    }
    let json: serde_json::Value = serde_json::from_str(&result_json(&w, &table)).unwrap();
    assert_eq!(json["format"], "zmpwalk-result/1");
    let plan = Plan::from_json(&json["plan"].to_string()).unwrap();
    assert_eq!(plan, w.plan);
    assert_eq!(json["gains"]["kind"], "preview");
    assert_eq!(json["table"]["rows"].as_array().unwrap().len(), table.len());
    assert_eq!(json["metrics"]["samples"], 1501);
    let first_row: Vec<f64> = serde_json::from_value(json["table"]["rows"][10].clone()).unwrap();
    assert_eq!(first_row, table.rows().nth(10).unwrap());
}

#[test]
fn lead_feeds_the_lq_servo_earlier() {
    let mut plan = Plan::default();
    plan.controller.kind = ControllerKind::LqServo;
    let base = zmpwalk::plan(&plan).unwrap();
    plan.controller.lead_s = 0.2;
    let led = zmpwalk::plan(&plan).unwrap();
    // The reported reference is the true one; the ZMP moves earlier, so it is nearer the reference
    // where the reference moves (x is a ramp-like walk forward).
    assert_eq!(base.zmp_ref, led.zmp_ref);
    let mean_err = |w: &Walk| {
        w.com[0]
            .zmp
            .iter()
            .zip(&w.zmp_ref[0])
            .map(|(z, r)| (z - r).abs())
            .sum::<f64>()
            / w.t_s.len() as f64
    };
    assert!(
        mean_err(&led) < mean_err(&base),
        "{} vs {}",
        mean_err(&led),
        mean_err(&base)
    );
}
