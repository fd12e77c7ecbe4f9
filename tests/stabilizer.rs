//! The stabilizer's law ([`zmpwalk::stabilizer`]): level and still, the table's row unchanged;
//! every output within the joint's limits, whatever the IMU says; a tilt and a tilt rate
//! corrected against themselves; its settings' refusals.

use zmpwalk::error::{FieldPath, InputError};
use zmpwalk::export::firmware::Firmware;
use zmpwalk::random::SplitMix64;
use zmpwalk::stabilizer::{ACCEL_LSB_PER_G, GYRO_LSB_PER_DEG_S, ImuCounts, Stabilizer};
use zmpwalk::table::JointTable;
use zmpwalk::{Plan, PlanError};

/// The default walk with the stabilizer on (its default gains), its integer table and a fresh
/// stabilizer.
fn stabilizer(edit: impl FnOnce(&mut Plan)) -> (Firmware, Stabilizer) {
    let mut plan = Plan::default();
    plan.stabilizer.enabled = true;
    edit(&mut plan);
    let walk = zmpwalk::plan(&plan).unwrap();
    let firmware = Firmware::encode(&plan, &JointTable::new(&walk)).unwrap();
    let s = Stabilizer::new(&walk, &firmware);
    (firmware, s)
}

const LEVEL: ImuCounts = ImuCounts {
    gyro: [0; 3],
    accel: [0, 0, ACCEL_LSB_PER_G as i16],
};

/// Level, rolling about the pelvis's x at `rad_s` (positive rolls right).
fn rolling(rad_s: f64) -> ImuCounts {
    ImuCounts {
        gyro: [
            (rad_s.to_degrees() * GYRO_LSB_PER_DEG_S).round() as i16,
            0,
            0,
        ],
        accel: LEVEL.accel,
    }
}

fn codes(firmware: &Firmware, row: usize) -> Vec<i32> {
    let row = firmware.rows().nth(row).unwrap();
    row[1..=firmware.joints.count()]
        .iter()
        .map(|&c| c as i32)
        .collect()
}

#[test]
fn level_and_still_every_row_is_the_tables() {
    let (firmware, mut s) = stabilizer(|_| {});
    let mut out = vec![0; firmware.joints.count()];
    for row in 0..s.rows() {
        let c = s.step(row, &LEVEL, &mut out);
        assert_eq!(out, codes(&firmware, row), "row {row}");
        assert_eq!(c.clamped, 0);
    }
}

#[test]
fn the_standing_rows_calibrate_the_bias_away() {
    // A gyro bias of 20 °/s (2620 counts) and a level error of 50 mg on the standing rows of
    // the start (1 s): removed, so that level and still with the same offsets is unchanged.
    let (firmware, mut s) = stabilizer(|_| {});
    let biased = ImuCounts {
        gyro: [2620, -2620, 2620],
        accel: [819, -819, ACCEL_LSB_PER_G as i16 + 1311],
    };
    let mut out = vec![0; firmware.joints.count()];
    for row in 0..s.rows() {
        s.step(row, &biased, &mut out);
        assert_eq!(out, codes(&firmware, row), "row {row}");
    }
}

/// The joints' indices in gait.h's order, by name.
fn joint(firmware: &Firmware, name: &str) -> usize {
    firmware.joints.index(name).unwrap()
}

#[test]
fn a_forward_tilt_and_rate_turn_the_standing_ankles_back() {
    // After the 100 standing rows of calibration, still in double support (rows 100–109): the
    // pelvis pitched forward by 0.1 rad (the accelerometer's x reads −g·sin θ) and pitching
    // forward at 10 °/s. REP-103: a standing leg's ankle pitch up turns its shank back over the
    // foot, and its q15 code grows with the angle.
    let (firmware, mut s) = stabilizer(|p| {
        p.stabilizer.ankle_pitch_kp = 1.0;
        p.stabilizer.filter_time_constant_s = 0.05;
    });
    let mut out = vec![0; firmware.joints.count()];
    for row in 0..100 {
        s.step(row, &LEVEL, &mut out);
    }
    let g = f64::from(ACCEL_LSB_PER_G);
    let tilted = ImuCounts {
        gyro: [0, 1310, 0],
        accel: [
            (-g * 0.1f64.sin()).round() as i16,
            0,
            (g * 0.1f64.cos()).round() as i16,
        ],
    };
    for row in 100..106 {
        s.step(row, &tilted, &mut out);
    }
    let [roll, pitch] = s.tilt_rad();
    assert!(pitch > 0.05 && roll.abs() < 1e-3, "{pitch} {roll}");
    for name in ["r_ankle_pitch", "l_ankle_pitch"] {
        let j = joint(&firmware, name);
        assert!(out[j] > codes(&firmware, 105)[j], "{name}: {out:?}");
    }
    // The knees are not the law's.
    let k = joint(&firmware, "r_knee");
    assert_eq!(out[k], codes(&firmware, 105)[k]);
}

#[test]
fn a_right_lean_rolls_the_standing_ankles_and_hips_left() {
    let (firmware, mut s) = stabilizer(|p| {
        p.stabilizer.ankle_roll_kp = 1.0;
        p.stabilizer.filter_time_constant_s = 0.05;
    });
    let mut out = vec![0; firmware.joints.count()];
    for row in 0..100 {
        s.step(row, &LEVEL, &mut out);
    }
    // Rolled right by 0.1 rad: the accelerometer's y reads +g·sin φ.
    let g = f64::from(ACCEL_LSB_PER_G);
    let leaning = ImuCounts {
        gyro: [655, 0, 0],
        accel: [
            0,
            (g * 0.1f64.sin()).round() as i16,
            (g * 0.1f64.cos()).round() as i16,
        ],
    };
    for row in 100..106 {
        s.step(row, &leaning, &mut out);
    }
    assert!(s.tilt_rad()[0] > 0.05, "{:?}", s.tilt_rad());
    let base = codes(&firmware, 105);
    for name in ["r_ankle_roll", "l_ankle_roll", "r_hip_roll", "l_hip_roll"] {
        let j = joint(&firmware, name);
        assert!(out[j] > base[j], "{name}: {out:?} vs {base:?}");
    }
}

#[test]
fn a_fall_towards_the_swing_foot_plays_the_table_ahead() {
    // The first single support with the left leg swinging, after the calibration: rolling left
    // (towards the swing foot) at 2 rad/s, beyond the 0.3 rad/s deadband by 1.7 rad/s, asks for
    // 6 · 1.7 extra rows per row; the default caps it at 2. Falling right, away from the swing
    // foot, keeps the table's pace. The corrections and the step-out off, to see the rows whole.
    let timing_only = |p: &mut Plan| {
        let g = &mut p.stabilizer;
        (g.ankle_pitch_kd_s, g.ankle_roll_kd_s, g.hip_roll_kp) = (0.0, 0.0, 0.0);
        g.step_roll_kd_s = 0.0;
    };
    let mut plan = Plan::default();
    plan.stabilizer.enabled = true;
    let walk = zmpwalk::plan(&plan).unwrap();
    let stride = plan.export_stride();
    let (firmware, _) = stabilizer(|_| {});
    let first = (100..firmware.len())
        .find(|&k| (0..8).all(|i| walk.standing((k + i * 3) * stride) == [true, false]))
        .unwrap();
    for (rad_s, ahead) in [(-2.0, 8), (2.0, 0)] {
        let (_, mut s) = stabilizer(timing_only);
        let mut out = vec![0; firmware.joints.count()];
        for row in 0..first {
            s.step(row, &LEVEL, &mut out);
        }
        for row in first..first + 4 {
            s.step(row, &rolling(rad_s), &mut out);
        }
        let row = first + 4;
        assert_eq!(s.table_row(row), row + ahead, "{rad_s} rad/s");
        s.step(row, &LEVEL, &mut out);
        assert_eq!(out, codes(&firmware, row + ahead));
    }
}

#[test]
fn a_fall_towards_the_swing_foot_steps_it_out() {
    // As above, the step timing and the corrections off: rolling left at 2 rad/s while the left
    // leg swings turns its hip roll out (up, REP-103: the foot to the left) and its ankle roll
    // back by as much (a code of rounding), the standing right leg as the table has it. Falling
    // right, away from the swing foot, leaves the rows as they are.
    let step_out_only = |p: &mut Plan| {
        let g = &mut p.stabilizer;
        (g.ankle_pitch_kd_s, g.ankle_roll_kd_s, g.hip_roll_kp) = (0.0, 0.0, 0.0);
        g.timing_max_speedup = 0.0;
    };
    let mut plan = Plan::default();
    plan.stabilizer.enabled = true;
    let walk = zmpwalk::plan(&plan).unwrap();
    let stride = plan.export_stride();
    let (firmware, _) = stabilizer(step_out_only);
    let first = (100..firmware.len())
        .find(|&k| (0..5).all(|i| walk.standing((k + i) * stride) == [true, false]))
        .unwrap();
    for rad_s in [-2.0, 2.0] {
        let (_, mut s) = stabilizer(step_out_only);
        let mut out = vec![0; firmware.joints.count()];
        for row in 0..first {
            s.step(row, &LEVEL, &mut out);
        }
        for row in first..first + 5 {
            s.step(row, &rolling(rad_s), &mut out);
        }
        let base = codes(&firmware, first + 4);
        let moved = |name: &str| out[joint(&firmware, name)] - base[joint(&firmware, name)];
        let (hip, ankle) = (moved("l_hip_roll"), moved("l_ankle_roll"));
        if rad_s < 0.0 {
            assert!(hip > 0 && (hip + ankle).abs() <= 1, "{hip} {ankle}");
        } else {
            assert_eq!((hip, ankle), (0, 0));
        }
        for name in ["r_hip_roll", "r_ankle_roll", "l_hip_pitch", "l_knee"] {
            assert_eq!(moved(name), 0, "{name}");
        }
    }
}

#[test]
fn a_step_out_time_constant_of_a_row_or_less_follows_within_the_row() {
    // The default rows are 10 ms apart: 5 ms and 10 ms give the same law, step for step, on a
    // trace that rolls and pitches the pelvis both ways.
    let time_constant = |tau_s: f64| {
        move |p: &mut Plan| {
            p.stabilizer.step_time_constant_s = tau_s;
            p.stabilizer.step_roll_kd_s = 1.0;
        }
    };
    let (firmware, mut a) = stabilizer(time_constant(0.005));
    let (_, mut b) = stabilizer(time_constant(0.01));
    let mut random = SplitMix64::new(31);
    let n = firmware.joints.count();
    let (mut out_a, mut out_b) = (vec![0; n], vec![0; n]);
    let mut moved = 0;
    for row in 0..firmware.len() {
        let rate = |r: &mut SplitMix64| (4000.0 * (2.0 * r.uniform() - 1.0)) as i16;
        let imu = ImuCounts {
            gyro: [rate(&mut random), rate(&mut random), 0],
            accel: LEVEL.accel,
        };
        a.step(row, &imu, &mut out_a);
        b.step(row, &imu, &mut out_b);
        assert_eq!(out_a, out_b, "row {row}");
        moved += usize::from(out_a != codes(&firmware, a.table_row(row)));
    }
    assert!(moved > firmware.len() / 4, "{moved} rows corrected");
}

#[test]
fn whatever_the_imu_reads_every_joint_stays_within_its_limits() {
    // The largest gains the schema allows, and inputs from the whole i16 range (with its ends
    // often): no overflow (debug builds check every operation), every code within the joint's
    // limits or at the table's own, every correction within max_correction_rad (half a code of
    // rounding), and the clamps counted.
    let (firmware, mut s) = stabilizer(|p| {
        let g = &mut p.stabilizer;
        (
            g.ankle_pitch_kp,
            g.hip_pitch_kp,
            g.ankle_roll_kp,
            g.hip_roll_kp,
        ) = (4.0, -4.0, 4.0, 4.0);
        (g.ankle_pitch_kd_s, g.hip_pitch_kd_s) = (1.0, -1.0);
        (g.ankle_roll_kd_s, g.hip_roll_kd_s) = (1.0, 1.0);
        g.max_correction_rad = 0.5;
        g.filter_time_constant_s = 0.01;
        (g.timing_roll_kd_s, g.timing_pitch_kd_s) = (10.0, 10.0);
        (g.timing_deadband_rad_s, g.timing_max_speedup) = (0.0, 4.0);
        (g.step_roll_kd_s, g.step_time_constant_s) = (1.0, 0.01);
    });
    let plan = &firmware.plan;
    let names = firmware.joints.names();
    let limits = plan.robot.joint_limits_rad.as_array();
    let limit = |name: &str| {
        let kind = zmpwalk::kinematics::ALL_JOINT_NAMES
            .iter()
            .position(|&n| n == name)
            .unwrap()
            % (zmpwalk::kinematics::ALL_JOINT_NAMES.len() / 2);
        limits[kind]
    };
    let lsb = std::f64::consts::PI / 32768.0;
    let mut random = SplitMix64::new(29);
    let mut value = || -> i16 {
        let r = random.next_u64();
        match r % 8 {
            0 => i16::MIN,
            1 => i16::MAX,
            _ => (r >> 16) as i16,
        }
    };
    let mut out = vec![0; names.len()];
    let (mut clamped, mut moved) = (0, 0);
    for pass in 0..20 {
        for row in 0..s.rows() {
            let imu = ImuCounts {
                gyro: [value(), value(), value()],
                accel: [value(), value(), value()],
            };
            let base = codes(&firmware, s.table_row(row));
            let c = s.step(row, &imu, &mut out);
            clamped += c.clamped;
            for (j, name) in names.iter().enumerate() {
                let [lo, hi] = limit(name);
                let angle = f64::from(out[j]) * lsb;
                let within = angle >= lo - lsb && angle <= hi + lsb;
                assert!(
                    within || out[j] == base[j],
                    "pass {pass} row {row} {name}: {angle}"
                );
                let delta = f64::from(out[j] - base[j]) * lsb;
                assert!(delta.abs() <= 0.5 + lsb, "{name}: {delta}");
                moved += usize::from(out[j] != base[j]);
            }
        }
    }
    // The law did act, and ran into the limits.
    assert!(moved > 10_000 && clamped > 0, "{moved} {clamped}");
}

#[test]
fn a_gain_outside_its_range_and_a_filter_faster_than_a_row_are_refused() {
    let mut plan = Plan::default();
    plan.stabilizer.hip_roll_kd_s = 1.5;
    assert_eq!(
        plan.validate(),
        Err(PlanError::Input(InputError::OutOfRange {
            field: FieldPath::new("stabilizer.hip_roll_kd_s"),
            value: 1.5,
            min: -1.0,
            max: 1.0,
        }))
    );
    let e = Plan::from_json(r#"{"stabilizer": {"ankle_pitch_kp": 5}}"#).unwrap_err();
    assert_eq!(e.field().unwrap(), "stabilizer.ankle_pitch_kp");
    let e = Plan::from_json(r#"{"stabilizer": {"timing_roll_kd_s": 11}}"#).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::OutOfRange {
            field: FieldPath::new("stabilizer.timing_roll_kd_s"),
            value: 11.0,
            min: 0.0,
            max: 10.0,
        })
    );
    let e = Plan::from_json(r#"{"stabilizer": {"filter_time_constant_s": 0.005}}"#).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::OutOfRange {
            field: FieldPath::new("stabilizer.filter_time_constant_s"),
            value: 0.005,
            min: 0.01,
            max: 100.0,
        })
    );
    let e = Plan::from_json(r#"{"stabilizer": {"step_time_constant_s": 0}}"#).unwrap_err();
    assert_eq!(e.field().unwrap(), "stabilizer.step_time_constant_s");
    let e = Plan::from_json(r#"{"sim": {"imu": {"latency_s": -0.01}}}"#).unwrap_err();
    assert_eq!(e.field().unwrap(), "sim.imu.latency_s");
}

#[test]
fn the_stabilizer_and_the_imu_are_written_only_when_not_their_defaults() {
    let text = Plan::default().to_json();
    assert!(
        !text.contains("stabilizer") && !text.contains("imu"),
        "{text}"
    );
    let mut plan = Plan::default();
    plan.stabilizer.enabled = true;
    plan.sim.imu.latency_s = 0.02;
    let text = plan.to_json();
    assert!(
        text.contains("\"stabilizer\"") && text.contains("\"imu\""),
        "{text}"
    );
    assert_eq!(Plan::from_json(&text).unwrap(), plan);
}
