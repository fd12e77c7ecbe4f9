//! Servo checks on planned walks: the verdict's torque and speed causes, `verification.servo`,
//! `loads.csv` and the frontier's servo limit.

use zmpwalk::error::InputError;
use zmpwalk::export::loads_csv;
use zmpwalk::footsteps::{Direction, generate};
use zmpwalk::frontier::{self, Bracket, Outcome, Trial};
use zmpwalk::plan::ControllerKind;
use zmpwalk::servo::{Overrides, Preset};
use zmpwalk::verify::{Cause, Verdict};
use zmpwalk::{Plan, PlanError};

fn short_plan() -> Plan {
    Plan {
        footprints: generate(4, 0.05, 0.08, Direction::Forward),
        ..Plan::default()
    }
}

#[test]
fn the_default_walk_is_stable_on_its_default_servo() {
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    assert_eq!(walk.plan.robot.servo.preset, Preset::DynamixelXm430W350);
    assert_eq!(walk.verification.verdict, Verdict::Stable);
    let s = &walk.verification.servo;
    for j in 0..10 {
        let usable = s.usable_torque_nm[j].unwrap();
        assert!((usable - 0.2 * 4.1).abs() < 1e-12);
        assert!(
            s.peak_torque_nm[j] < usable && s.peak_speed_rad_s[j] < s.speed_limit_rad_s[j].unwrap()
        );
        assert!(s.rms_torque_nm[j] <= s.peak_torque_nm[j]);
        // The summary is the per-sample loads' maximum.
        let peak = walk
            .loads
            .torque_nm
            .iter()
            .fold(0.0f64, |m, t| m.max(t[j].abs()));
        assert_eq!(peak, s.peak_torque_nm[j]);
    }
}

#[test]
fn a_heavy_robot_on_ax12a_fails_its_servos_but_not_its_zmp() {
    let mut p = short_plan();
    p.robot.mass_kg.pelvis = 2.8;
    p.robot.servo.preset = Preset::DynamixelAx12a;
    let w = zmpwalk::plan(&p).unwrap();
    assert!(w.verification.multibody.min_margin_m > p.verify.min_margin_m);
    let Verdict::Unstable(f) = w.verification.verdict else {
        panic!("{:?}", w.verification)
    };
    assert_eq!(f.cause, Cause::TorqueLimit);
    let o = f.servo.unwrap();
    let j = p.robot.joints().index(o.joint).unwrap();
    assert_eq!(o.torque_nm, w.loads.torque_nm[f.sample][j]);
    assert_eq!(o.usable_torque_nm, Some(0.2 * 1.5));
    assert!(o.torque_nm.abs() > 0.3);
    // The first sample over any joint's usable torque.
    let first = w
        .loads
        .torque_nm
        .iter()
        .position(|t| t.iter().any(|v| v.abs() > 0.3))
        .unwrap();
    assert_eq!(f.sample, first);
    // In result.json: the cause and the joint, and today's ZMP fields.
    let json: serde_json::Value = serde_json::from_str(&zmpwalk::export::result_json(
        &w,
        &zmpwalk::table::JointTable::new(&w),
    ))
    .unwrap();
    let ff = &json["verification"]["first_failure"];
    assert_eq!(ff["cause"], "torque_limit");
    assert_eq!(ff["joint"], o.joint);
    assert_eq!(ff["usable_torque_nm"], 0.2 * 1.5);
    assert!(ff["margin_m"].is_number() && ff["footprint"].is_number());
    for key in [
        "peak_torque_nm",
        "rms_torque_nm",
        "usable_torque_nm",
        "peak_speed_rad_s",
        "speed_limit_rad_s",
    ] {
        assert_eq!(
            json["verification"]["servo"][key].as_array().unwrap().len(),
            10,
            "{key}"
        );
    }
}

#[test]
fn a_slow_servo_fails_the_speed_check_on_the_torque_speed_line() {
    let mut p = short_plan();
    p.robot.servo.preset = Preset::Ideal;
    p.robot.servo.stall_torque_nm = Some(100.0);
    p.robot.servo.no_load_speed_rad_s = Some(1.0);
    let w = zmpwalk::plan(&p).unwrap();
    let Verdict::Unstable(f) = w.verification.verdict else {
        panic!("{:?}", w.verification)
    };
    assert_eq!(f.cause, Cause::SpeedLimit);
    let o = f.servo.unwrap();
    let limit = 1.0 * (1.0 - o.torque_nm.abs() / 100.0);
    assert!((o.speed_limit_rad_s.unwrap() - limit).abs() < 1e-15);
    assert!(o.speed_rad_s.abs() > limit);
}

#[test]
fn ideal_servos_keep_todays_verdict() {
    let mut p = short_plan();
    p.robot.servo.preset = Preset::Ideal;
    p.robot.mass_kg.pelvis = 30.0;
    let w = zmpwalk::plan(&p).unwrap();
    assert_eq!(w.verification.verdict, Verdict::Stable);
    assert_eq!(*w.verification.servo.usable_torque_nm, [None; 10]);
    let json = zmpwalk::export::result_json(&w, &zmpwalk::table::JointTable::new(&w));
    assert!(
        json.contains("\"usable_torque_nm\": [\n        null,"),
        "{}",
        &json[..200]
    );
}

#[test]
fn a_per_joint_override_moves_the_failure_to_that_joint() {
    let mut p = short_plan();
    *p.robot.servo.joints.get_mut("l_ankle_roll").unwrap() = Some(Overrides {
        stall_torque_nm: Some(0.05),
        ..Overrides::default()
    });
    let Verdict::Unstable(f) = zmpwalk::plan(&p).unwrap().verification.verdict else {
        panic!()
    };
    assert_eq!(
        (f.cause, f.servo.unwrap().joint),
        (Cause::TorqueLimit, "l_ankle_roll")
    );
}

#[test]
fn loads_csv_has_a_row_per_export_sample() {
    let w = zmpwalk::plan(&short_plan()).unwrap();
    let csv = loads_csv(&w);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 21);
    assert_eq!(
        (header[0], header[1], header[11], header[20]),
        (
            "t_s",
            "r_hip_roll_torque_nm",
            "r_hip_roll_speed_rad_s",
            "l_ankle_roll_speed_rad_s"
        )
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), w.metrics.export_samples);
    let k = w.plan.export_stride() * 7;
    let row: Vec<f64> = rows[7].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(row[0], w.t_s[k]);
    for j in 0..10 {
        // Nine decimals: within half a nano-unit.
        assert!((row[1 + j] - w.loads.torque_nm[k][j]).abs() <= 5e-10);
        assert!((row[11 + j] - w.loads.speed_rad_s[k][j]).abs() <= 5e-10);
    }
}

#[test]
fn the_frontier_names_the_servo_limit_that_stops_it() {
    let rows =
        frontier::frontier(&short_plan(), Bracket::new(0.1, 0.6).unwrap(), |_, _| {}).unwrap();
    let preview = rows
        .iter()
        .find(|r| r.controller == ControllerKind::Preview)
        .unwrap();
    let Outcome::Stable {
        faster_unstable: Some(p),
        ..
    } = &preview.outcome
    else {
        panic!("{:?}", preview.outcome)
    };
    let Trial::Unstable { cause, joint, .. } = &p.trial else {
        panic!("{p:?}")
    };
    assert!(
        matches!(cause, Cause::SpeedLimit | Cause::TorqueLimit),
        "{cause:?}"
    );
    assert!(joint.is_some());
    let words = zmpwalk::kinematics::joint_words(joint.unwrap());
    assert!(preview.outcome.note().contains(&words), "{words}");
}

#[test]
fn bad_servo_fields_are_errors_naming_the_path() {
    let e = Plan::from_json(r#"{"robot": {"servo": {"no_load_speed_rad_s": -1}}}"#).unwrap_err();
    assert_eq!(
        e.to_string(),
        "no-load speed must be more than 0 rad/s and at most 1e9 rad/s, got -1"
    );
    let e = Plan::from_json(r#"{"verify": {"torque_fraction": 1.5}}"#).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::OutOfRange { ref field, .. }) if field == "verify.torque_fraction"),
        "{e}"
    );
    let e = Plan::from_json(r#"{"verify": {"torque_fraction": 0}}"#).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::NotPositive { .. })),
        "{e}"
    );
    let e = Plan::from_json(r#"{"robot": {"servo": {"preset": "sg91"}}}"#).unwrap_err();
    assert!(
        e.to_string().starts_with("plan JSON: robot.servo.preset:"),
        "{e}"
    );
}

#[test]
fn at_the_same_sample_the_zmp_failure_is_reported() {
    // Heavy legs on the default servo: the knees' first overload falls on the very sample at
    // which the multi-mass ZMP first comes too close to the edge (t = 1.100 s, user guide, Will it stay up?).
    let mut p = Plan::default();
    p.robot.mass_kg = zmpwalk::robot::Masses {
        pelvis: 0.6,
        hip: 0.1,
        knee: 0.4,
        ankle: 0.4,
    };
    let w = zmpwalk::plan(&p).unwrap();
    let params = p.robot.servo.params(p.robot.joints());
    let (_, overload) = zmpwalk::servo::check(
        p.robot.joints(),
        &params,
        p.verify.torque_fraction,
        &w.loads.torque_nm,
        &w.loads.speed_rad_s,
    );
    let Verdict::Unstable(f) = w.verification.verdict else {
        panic!()
    };
    assert_eq!(overload.unwrap().sample, f.sample);
    assert_eq!((f.cause, f.servo), (Cause::NearEdge, None));
    assert!((f.t_s - 1.1).abs() < 1e-9);
}

/// A BAM fit (Rhoban/bam, `bam/params/<servo>/m1.json`) as that file writes it, with its
/// actuator class's error gain (g, times `error_gain_ratio` where the fit has one) and the
/// supply V of the preset.
struct M1 {
    kt: f64,
    r: f64,
    gain: f64,
    v: f64,
    armature: f64,
    friction_base: f64,
    friction_viscous: f64,
    command_delay: f64,
}

#[test]
fn the_bam_presets_are_their_m1_fits() {
    // BAM's servo: duty = g·K·(q_target − q) with the firmware's K = 32, τ = kt·(V·duty −
    // kt·q̇)/R − friction_viscous·q̇: kp = g·K·V·kt/R, kv = kt²/R + friction_viscous; the dry
    // friction friction_base, the armature and the delay as fitted. To 10⁻¹² relative.
    let cases = [
        (
            Preset::FeetechSts3215At7v4,
            // feetech_sts3215_7_4V/m1.json; STS3215Actuator: g 0.166, V 7.4.
            M1 {
                kt: 1.1776311631627974,
                r: 2.478681934101461,
                gain: 0.166 * 1.0049367060648848,
                v: 7.4,
                armature: 0.02608291141307205,
                friction_base: 0.05152047758105413,
                friction_viscous: 0.05989161871380604,
                command_delay: 0.0010469000118575051,
            },
        ),
        (
            Preset::FeetechSts3215At12v,
            // feetech_sts3215_12V/m1.json; the same class at 12 V.
            M1 {
                kt: 2.2261708626710552,
                r: 4.061801280762969,
                gain: 0.166 * 1.0438063094224284,
                v: 12.0,
                armature: 0.027981751468093476,
                friction_base: 0.19999999999986195,
                friction_viscous: 0.03853392354141533,
                command_delay: 0.004074305535195527,
            },
        ),
        (
            Preset::DynamixelMx106,
            // mx106/m1.json; MXActuator: g 0.158; at 12 V. No delay in the fit.
            M1 {
                kt: 2.1913757006745245,
                r: 2.9649903987776804,
                gain: 0.158,
                v: 12.0,
                armature: 0.026609234235148084,
                friction_base: 0.10352026623606064,
                friction_viscous: 0.03520238029013507,
                command_delay: 0.0,
            },
        ),
        (
            Preset::DynamixelXl320,
            // xl320/m1.json; XL320Actuator: g 0.05048199; at 7.4 V. No delay in the fit.
            M1 {
                kt: 0.38234149640304893,
                r: 6.939970321202013,
                gain: 0.05048199,
                v: 7.4,
                armature: 0.001102777708135709,
                friction_base: 0.017508851112988427,
                friction_viscous: 0.009348146314835298,
                command_delay: 0.0,
            },
        ),
    ];
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    for (preset, m) in cases {
        let p = preset.params();
        let kp = m.gain * 32.0 * m.v * m.kt / m.r;
        let kv = m.kt * m.kt / m.r + m.friction_viscous;
        assert!(
            close(p.stiffness_nm_per_rad, kp),
            "{preset:?}: {p:?} kp {kp}"
        );
        assert!(
            close(p.damping_nm_s_per_rad, kv),
            "{preset:?}: {p:?} kv {kv}"
        );
        assert_eq!(p.rotor_inertia_kg_m2, m.armature, "{preset:?}");
        assert_eq!(p.coulomb_friction_nm, m.friction_base, "{preset:?}");
        assert_eq!(p.command_delay_s, m.command_delay, "{preset:?}");
    }
}

#[test]
fn the_op3_xm430_is_menageries() {
    // MuJoCo Menagerie, robotis_op3/op3.xml: joint damping 1.084, armature 0.045,
    // frictionloss 0.03; position kp 21.1. The datasheet's 4.1 N·m at 12 V.
    let p = Preset::DynamixelXm430W350Op3.params();
    assert_eq!(p.stiffness_nm_per_rad, 21.1);
    assert_eq!(p.damping_nm_s_per_rad, 1.084);
    assert_eq!(p.rotor_inertia_kg_m2, 0.045);
    assert_eq!(p.coulomb_friction_nm, 0.03);
    assert_eq!(p.command_delay_s, 0.0);
    assert_eq!(p.stall_torque_nm, 4.1);
}
