//! The firmware export: decode(encode(θ)) within ½ LSB for every format (on the default walk and
//! on random angles), one test per error path, `gait.h` compiled and decoded by the system C
//! compiler, a golden snapshot of the default walk's header, and the CLI writing the same bytes.

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use zmpwalk::error::{ExportError, InputError};
use zmpwalk::export::bundle;
use zmpwalk::export::firmware::{Firmware, Quantizer, servo_ranges};
use zmpwalk::export::joints_csv;
use zmpwalk::plan::{ExportFormat, ServoOverride, ServoPreset};
use zmpwalk::table::{FIRST_JOINT, JointTable, first_command};
use zmpwalk::{Plan, PlanError};

mod edit;
use edit::{edited, parse_err};

/// Slack on top of ½ LSB for the floating-point decode itself \[rad\].
const DECODE_EPS_RAD: f64 = 1e-12;

/// Every format on the default walk: q15, each qN whose range holds the knee (|θ| < 2^(15−N)),
/// and each servo preset.
fn formats() -> Vec<(String, Plan)> {
    let mut out = Vec::new();
    let mut push = |name: String, edit: &dyn Fn(&mut Plan)| {
        let mut p = Plan::default();
        edit(&mut p);
        out.push((name, p));
    };
    push("q15".into(), &|p| p.export.format = ExportFormat::Q15);
    for frac_bits in [0, 8, 12, 13, 14] {
        push(format!("q{frac_bits}"), &|p| {
            p.export.format = ExportFormat::Radians { frac_bits }
        });
    }
    for preset in ServoPreset::ALL {
        push(format!("servo {}", preset.name()), &|p| {
            p.export.format = ExportFormat::Servo;
            p.export.servo.preset = preset;
        });
    }
    out
}

fn table(plan: &Plan) -> JointTable {
    JointTable::new(&zmpwalk::plan(plan).expect("the plan runs"))
}

fn encode(plan: &Plan) -> Result<Firmware, PlanError> {
    Firmware::encode(plan, &table(plan))
}

/// Largest |decode(encode(θ)) − θ| over a table, in LSB of each joint.
fn max_error_lsb(fw: &Firmware, table: &JointTable) -> f64 {
    let decoded = fw.decode();
    let command = first_command(fw.joints);
    let mut worst: f64 = 0.0;
    for (row, got) in table.rows().zip(decoded.chunks_exact(fw.joints.count())) {
        for (j, q) in fw.quantizers.iter().enumerate() {
            let err = (got[j] - row[command + j]).abs();
            assert!(
                err <= 0.5 * q.lsb_rad() + DECODE_EPS_RAD,
                "{}: t = {} s: {} rad decodes to {} rad",
                fw.joints.names()[j],
                row[0],
                row[command + j],
                got[j]
            );
            worst = worst.max(err / q.lsb_rad());
        }
    }
    worst
}

#[test]
fn default_walk_round_trips_within_half_an_lsb_in_every_format() {
    for (name, plan) in formats() {
        let table = table(&plan);
        let fw = Firmware::encode(&plan, &table).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(fw.len(), table.len());
        assert_eq!(fw.flash_bytes(), table.len() as u64 * 10 * 2);
        let worst = max_error_lsb(&fw, &table);
        println!(
            "{name:<22} flash {} bytes, max error {worst:.4} LSB",
            fw.flash_bytes()
        );
    }
}

/// Random angles drawn per format, over its whole range, by proptest with a fixed seed (CI is
/// reproducible; `PROPTEST_RNG_SEED` is not read here).
const CASES_ANGLES: u32 = 20_000;

#[test]
fn random_angles_round_trip_within_half_an_lsb_and_the_range_edges_hold() {
    let mut runner = TestRunner::new(Config {
        cases: CASES_ANGLES,
        rng_seed: RngSeed::Fixed(0x9E37_79B9_7F4A_7C15),
        failure_persistence: None,
        ..Config::default()
    });
    let mut quantizers: Vec<(String, Quantizer)> = formats()
        .into_iter()
        .map(|(name, plan)| {
            (
                name,
                Quantizer::for_export(&plan.export, plan.robot.joints())[0],
            )
        })
        .collect();
    // A joint mounted the other way, with an assembly offset.
    let mut flipped = Plan::default();
    flipped.export.format = ExportFormat::Servo;
    flipped.export.servo.preset = ServoPreset::DynamixelAx;
    *flipped.export.servo.joints.get_mut("l_knee").unwrap() = Some(ServoOverride {
        zero: Some(530.25),
        sign: Some(-1),
        ..ServoOverride::default()
    });
    flipped.validate().unwrap();
    quantizers.push((
        "servo flipped".into(),
        Quantizer::for_export(&flipped.export, flipped.robot.joints())[7],
    ));
    for (name, q) in quantizers {
        let (a, b) = (q.decode(q.min), q.decode(q.max));
        let (lo, hi) = (a.min(b), a.max(b));
        runner
            .run(&(lo..=hi), |angle| {
                let Some(code) = q.encode(angle) else {
                    return Err(TestCaseError::fail(format!("{angle} rad out of range")));
                };
                let err = (q.decode(code) - angle).abs();
                prop_assert!(
                    err <= 0.5 * q.lsb_rad() + DECODE_EPS_RAD,
                    "{} rad -> {} -> error {}",
                    angle,
                    code,
                    err
                );
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        // The decoded ends are codes min and max; half an LSB beyond them is out of range.
        assert_eq!(q.encode(q.decode(q.min)), Some(q.min), "{name}");
        assert_eq!(q.encode(q.decode(q.max)), Some(q.max), "{name}");
        let beyond = 0.5 * q.lsb_rad() * (1.0 + 1e-9);
        assert_eq!(q.encode(lo - beyond), None, "{name}");
        assert_eq!(q.encode(hi + beyond), None, "{name}");
    }
}

#[test]
fn q15_is_angle_over_pi_rounded_to_nearest() {
    let q = Quantizer::for_export(&Plan::default().export, Plan::default().robot.joints())[0];
    let pi = std::f64::consts::PI;
    assert_eq!(q.encode(pi / 2.0), Some(16384));
    assert_eq!(q.encode(-pi), Some(-32768));
    assert_eq!(q.encode(pi * 1.5 / 32768.0), Some(2)); // 1.5 LSB: halves round away from zero
    assert_eq!(q.encode(-pi * 1.5 / 32768.0), Some(-2));
    assert_eq!(q.encode(pi * 32767.0 / 32768.0), Some(32767));
    assert_eq!(q.encode(pi), None, "angle/pi = 1.0 does not fit Q15");
}

// ---- Errors: one test per path -------------------------------------------------------------

/// The default walk's table with one joint's command replaced.
fn table_with(plan: &Plan, row: usize, joint: usize, angle_rad: f64) -> JointTable {
    let mut t = table(plan);
    let width = t.width();
    t.data[row * width + first_command(t.joints) + joint] = angle_rad;
    t
}

#[test]
fn q15_angle_of_pi_is_out_of_range() {
    let plan = Plan::default();
    let t = table_with(&plan, 100, 2, std::f64::consts::PI);
    let e = Firmware::encode(&plan, &t).unwrap_err();
    match e {
        PlanError::Export(ExportError::Range {
            ref format,
            joint,
            t_s,
            value_rad,
            code,
            min,
            max,
        }) => {
            assert_eq!((format.as_str(), joint), ("q15", "r_knee"));
            assert!((t_s - 1.0).abs() < 1e-12, "{t_s}");
            assert_eq!(value_rad, std::f64::consts::PI);
            assert!((code - 32768.0).abs() < 1e-9, "{code}");
            assert_eq!((min, max), (-32768, 32767));
        }
        other => panic!("{other}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("the right knee") && msg.contains("t = 1.000 s") && msg.contains("32767"),
        "{msg}"
    );
}

#[test]
fn qn_overflow_of_int16_is_an_error() {
    // A low pelvis bends the knee past 2 rad, the range of q14 (±2 rad).
    let mut plan = Plan::default();
    plan.robot.com_height_m = 0.14;
    plan.robot.joint_limits_rad.ankle_pitch = [-1.6, 1.6];
    plan.export.format = ExportFormat::Radians { frac_bits: 14 };
    let e = encode(&plan).unwrap_err();
    match e {
        PlanError::Export(ExportError::Range {
            ref format,
            joint,
            value_rad,
            code,
            max,
            ..
        }) => {
            assert_eq!(format, "q14");
            assert!(joint.ends_with("knee"), "{joint}");
            assert!(value_rad >= 2.0 && code > max as f64 && max == 32767, "{e}");
        }
        other => panic!("{other}"),
    }
    // The same walk fits q13 (±4 rad).
    plan.export.format = ExportFormat::Radians { frac_bits: 13 };
    assert!(encode(&plan).is_ok());
}

#[test]
fn servo_value_outside_its_min_max_is_an_error_never_clamped() {
    // The RC knee stands at 1500 + 636.6 · 1.11 ≈ 2206 µs at the start of the walk.
    let mut plan = Plan::default();
    plan.export.format = ExportFormat::Servo;
    *plan.export.servo.joints.get_mut("r_knee").unwrap() = Some(ServoOverride {
        max: Some(2000),
        ..ServoOverride::default()
    });
    let e = encode(&plan).unwrap_err();
    match e {
        PlanError::Export(ExportError::Range {
            ref format,
            joint,
            t_s,
            code,
            min,
            max,
            ..
        }) => {
            assert_eq!((format.as_str(), joint, t_s), ("servo", "r_knee", 0.0));
            assert_eq!((min, max), (500, 2000));
            assert!(code > 2000.5, "{code}");
        }
        other => panic!("{other}"),
    }
    // Flipped, the same knee goes below the minimum.
    *plan.export.servo.joints.get_mut("r_knee").unwrap() = Some(ServoOverride {
        sign: Some(-1),
        min: Some(900),
        ..ServoOverride::default()
    });
    let e = encode(&plan).unwrap_err();
    assert!(
        matches!(e, PlanError::Export(ExportError::Range { joint: "r_knee", code, min: 900, .. }) if code < 899.5),
        "{e}"
    );
}

#[test]
fn servo_ranges_are_the_extremes_of_the_commands_whatever_the_format() {
    let plan = Plan::default();
    let t = table(&plan);
    let ranges = servo_ranges(&plan.export.servo, &t);
    for (j, (r, m)) in ranges
        .iter()
        .zip(&plan.export.servo.maps(plan.robot.joints()))
        .enumerate()
    {
        let q = Quantizer::of_servo(*m);
        // The first row of the lowest and of the highest command, as written row by row.
        let (mut lowest, mut highest) = ((f64::INFINITY, 0.0), (f64::NEG_INFINITY, 0.0));
        for row in t.rows() {
            let c = q.scaled(row[first_command(t.joints) + j]);
            if c < lowest.0 {
                lowest = (c, row[0]);
            }
            if c > highest.0 {
                highest = (c, row[0]);
            }
        }
        let name = plan.robot.joints().names()[j];
        assert_eq!((r.lowest, r.lowest_t_s), lowest, "{name}");
        assert_eq!((r.highest, r.highest_t_s), highest, "{name}");
        assert_eq!((r.min, r.max), (500, 2500), "{name}");
        assert!(r.fits(), "{name}");
    }
    // The default format is q15: the servo's check does not depend on it.
    let mut servo = plan.clone();
    servo.export.format = ExportFormat::Servo;
    assert_eq!(servo_ranges(&servo.export.servo, &t), ranges);
    assert!(encode(&servo).is_ok());
    // The knee's zero 300 us up: its highest command goes over 2500 us, the end the servo
    // format refuses; the other joints keep theirs.
    *servo.export.servo.joints.get_mut("r_knee").unwrap() = Some(ServoOverride {
        zero: Some(1800.0),
        ..ServoOverride::default()
    });
    let moved = servo_ranges(&servo.export.servo, &t);
    let knee = plan.robot.joints().index("r_knee").unwrap();
    assert!(moved[knee].lowest_fits && !moved[knee].highest_fits);
    assert!((moved[knee].highest - (ranges[knee].highest + 300.0)).abs() < 1e-9);
    assert_eq!(moved[knee].highest_t_s, ranges[knee].highest_t_s);
    for (j, r) in moved.iter().enumerate().filter(|&(j, _)| j != knee) {
        assert_eq!(*r, ranges[j]);
    }
    assert!(matches!(
        encode(&servo),
        Err(PlanError::Export(ExportError::Range { joint: "r_knee", code, max: 2500, .. })) if code > 2500.5
    ));
}

#[test]
fn table_over_the_flash_budget() {
    let mut plan = Plan::default();
    plan.export.flash_budget_bytes = 751 * 20 - 1;
    let e = encode(&plan).unwrap_err();
    assert_eq!(
        e,
        PlanError::Export(ExportError::FlashBudget {
            bytes: 15_020,
            samples: 751,
            joints: 10,
            budget_bytes: 15_019
        })
    );
    plan.export.flash_budget_bytes = 751 * 20;
    assert_eq!(encode(&plan).unwrap().flash_bytes(), 15_020);
}

#[test]
fn export_period_not_whole_microseconds() {
    let mut plan = Plan::default();
    plan.timing.dt_s = 0.0012345;
    plan.timing.export_period_s = 0.0012345;
    let e = encode(&plan).unwrap_err();
    assert_eq!(
        e,
        PlanError::Export(ExportError::PeriodMicroseconds {
            export_period_s: 0.0012345
        })
    );
}

/// The repository's Arduino sketch.
const SKETCH: &str = include_str!("../examples/firmware/arduino/zmpwalk_servo/zmpwalk_servo.ino");

#[test]
fn the_sketch_takes_no_zero_in_another_presets_units() {
    // A zero in Dynamixel units (2100 of 4096) is no pulse width: refused, naming the field.
    let mut plan = Plan::default();
    plan.export.servo.preset = ServoPreset::DynamixelX;
    *plan.export.servo.joints.get_mut("l_hip_pitch").unwrap() = Some(ServoOverride {
        zero: Some(2100.0),
        ..ServoOverride::default()
    });
    let e = bundle::sketch(SKETCH, &plan.export, plan.robot.joints()).unwrap_err();
    assert_eq!(
        e,
        ExportError::SketchCalibration {
            joint: "l_hip_pitch",
            field: "zero",
            preset: "dynamixel_x"
        }
    );
    assert_eq!(
        PlanError::Export(e).field().unwrap().to_string(),
        "export.servo.joints.l_hip_pitch.zero"
    );
}

#[test]
fn the_sketch_of_a_robot_with_hip_yaw_trims_its_hip_yaws() {
    let mut plan = Plan::from_json(include_str!("../examples/plans/quarter_turn.json")).unwrap();
    *plan.export.servo.joints.get_mut("r_hip_yaw").unwrap() = Some(ServoOverride {
        zero: Some(1440.0),
        sign: Some(-1),
        ..ServoOverride::default()
    });
    let ino = bundle::sketch(SKETCH, &plan.export, plan.robot.joints()).unwrap();
    assert!(
        ino.contains("    HIP_YAW(A0, 32, -60, -1)  // r_hip_yaw (12 joints only)\n"),
        "{ino}"
    );
    assert!(ino.contains("    HIP_YAW(A1, 33, 0, +1)  // l_hip_yaw (12 joints only)\n"));
    // Only the trims and signs change.
    assert_eq!(ino.len(), SKETCH.len() + 2);
}

#[test]
fn export_section_defaults_and_round_trips() {
    let p = Plan::from_json(r#"{"export": {"format": "q12"}}"#).unwrap();
    assert_eq!(p.export.format, ExportFormat::Radians { frac_bits: 12 });
    assert_eq!(p.export.flash_budget_bytes, 131_072);
    assert_eq!(p.export.servo.preset, ServoPreset::RcPwmUs);
    let mut q = Plan::default();
    q.export.format = ExportFormat::Servo;
    *q.export.servo.joints.get_mut("r_ankle_roll").unwrap() = Some(ServoOverride {
        zero: Some(1480.0),
        sign: Some(-1),
        units_per_rad: Some(600.0),
        min: Some(900),
        max: Some(2100),
    });
    assert_eq!(Plan::from_json(&q.to_json()).unwrap(), q);
}

#[test]
fn unknown_export_format() {
    for bad in ["q16", "q015", "Q15", "float"] {
        let e = parse_err(&edited(|v| v["export"]["format"] = bad.into()));
        match e {
            PlanError::Input(InputError::Json {
                ref path,
                ref message,
                ..
            }) => {
                assert_eq!(path, "export.format");
                assert!(
                    message.contains(bad) && message.contains("q14"),
                    "{message}"
                );
            }
            other => panic!("{other}"),
        }
    }
}

#[test]
fn unknown_servo_preset() {
    let e = parse_err(&edited(|v| {
        v["export"]["servo"]["preset"] = "futaba".into()
    }));
    assert!(
        matches!(e, PlanError::Input(InputError::Json { ref path, .. }) if path == "export.servo.preset"),
        "{e}"
    );
}

#[test]
fn unknown_servo_joint() {
    let e = parse_err(r#"{"export": {"servo": {"joints": {"r_hip_twist": {"zero": 1500}}}}}"#);
    let msg = e.to_string();
    assert!(
        msg.contains("r_hip_twist") && msg.contains("r_hip_roll"),
        "{msg}"
    );
}

#[test]
fn zero_flash_budget() {
    let e = parse_err(r#"{"export": {"flash_budget_bytes": 0}}"#);
    assert_eq!(
        e,
        PlanError::Input(InputError::NotPositive {
            field: "export.flash_budget_bytes".into(),
            value: 0.0
        })
    );
}

#[test]
fn servo_sign_must_be_plus_or_minus_one() {
    let e = parse_err(r#"{"export": {"servo": {"joints": {"l_knee": {"sign": 0}}}}}"#);
    assert_eq!(
        e,
        PlanError::Input(InputError::ServoSign {
            field: "export.servo.joints.l_knee.sign".into(),
            value: 0
        })
    );
}

#[test]
fn servo_units_per_rad_must_be_positive() {
    let e =
        parse_err(r#"{"export": {"servo": {"joints": {"r_hip_pitch": {"units_per_rad": -600}}}}}"#);
    assert_eq!(
        e,
        PlanError::Input(InputError::NotPositive {
            field: "export.servo.joints.r_hip_pitch.units_per_rad".into(),
            value: -600.0
        })
    );
}

#[test]
fn servo_zero_must_be_finite() {
    let mut p = Plan::default();
    *p.export.servo.joints.get_mut("l_ankle_roll").unwrap() = Some(ServoOverride {
        zero: Some(f64::NAN),
        ..ServoOverride::default()
    });
    let e = p.validate().unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::NotFinite { ref field, .. }) if field == "export.servo.joints.l_ankle_roll.zero"),
        "{e}"
    );
}

#[test]
fn servo_min_must_be_below_max() {
    // An override of min alone can cross the preset's max (RC: 2500 µs).
    let e = parse_err(r#"{"export": {"servo": {"joints": {"r_knee": {"min": 2600}}}}}"#);
    assert_eq!(
        e,
        PlanError::Input(InputError::EmptyRange {
            field: "export.servo.joints.r_knee".into(),
            min: 2600.0,
            max: 2500.0
        })
    );
}

#[test]
fn servo_limit_beyond_uint16() {
    let e = parse_err(r#"{"export": {"servo": {"joints": {"r_knee": {"max": 70000}}}}}"#);
    assert!(
        matches!(e, PlanError::Input(InputError::Json { ref path, .. }) if path == "export.servo.joints.r_knee.max"),
        "{e}"
    );
}

// ---- gait.h in a C compiler ----------------------------------------------------------------

/// A fresh folder under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let n = COUNT.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("zmpwalk-firmware-{}-{tag}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Reads `joints.csv` and decodes every entry of `gait.h` through its own macros
/// (`ZMPWALK_READ`, `ZMPWALK_RAD_PER_LSB` or the servo initialisers); fails when a row count
/// differs or an angle misses the CSV's command columns (from the column index given second)
/// by more than ½ LSB + 1e-9 rad (the CSV's 9 decimals).
const CHECK_C: &str = r#"#include <stdio.h>
#include <stdlib.h>
#include "gait.h"

int main(int argc, char **argv) {
#ifdef ZMPWALK_FORMAT_SERVO
    static const double zero[ZMPWALK_JOINT_COUNT] = ZMPWALK_SERVO_ZERO;
    static const double rad_per_unit[ZMPWALK_JOINT_COUNT] = ZMPWALK_SERVO_RAD_PER_UNIT;
#endif
    char line[8192];
    long rows = 0;
    long first_command, c;
    double worst_lsb = 0.0;
    int failed = 0;
    FILE *f;
    if (argc != 3 || (first_command = strtol(argv[2], NULL, 10)) < 1
        || (f = fopen(argv[1], "r")) == NULL || fgets(line, sizeof line, f) == NULL) {
        fprintf(stderr, "usage: check joints.csv FIRST_COMMAND_COLUMN\n");
        return 2;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *p = line;
        int j;
        if (rows >= ZMPWALK_SAMPLES) {
            fprintf(stderr, "joints.csv has more rows than ZMPWALK_SAMPLES\n");
            return 1;
        }
        (void)strtod(p, &p); /* t_s, then the columns before the commands */
        for (c = 1; c < first_command; c++) {
            (void)strtod(p + 1, &p);
        }
        for (j = 0; j < ZMPWALK_JOINT_COUNT; j++) {
            double csv, angle, lsb, err;
            if (*p != ',') {
                fprintf(stderr, "row %ld: bad CSV\n", rows);
                return 2;
            }
            csv = strtod(p + 1, &p);
#ifdef ZMPWALK_FORMAT_SERVO
            angle = (ZMPWALK_READ(rows, j) - zero[j]) * rad_per_unit[j];
            lsb = rad_per_unit[j] < 0.0 ? -rad_per_unit[j] : rad_per_unit[j];
#else
            angle = ZMPWALK_READ(rows, j) * ZMPWALK_RAD_PER_LSB;
            lsb = ZMPWALK_RAD_PER_LSB;
#endif
            err = angle > csv ? angle - csv : csv - angle;
            if (err > 0.5 * lsb + 1e-9) {
                fprintf(stderr, "row %ld joint %d: %.9f rad decodes to %.9f\n", rows, j, csv, angle);
                failed = 1;
            }
            if (err / lsb > worst_lsb) {
                worst_lsb = err / lsb;
            }
        }
        rows++;
    }
    fclose(f);
    printf("rows %ld max_error_lsb %.6f\n", rows, worst_lsb);
    return failed || rows != ZMPWALK_SAMPLES;
}
"#;

#[test]
fn gait_h_compiles_with_the_c_compiler_and_decodes_to_joints_csv() {
    let mut servo = Plan::default();
    servo.export.format = ExportFormat::Servo;
    servo.export.servo.preset = ServoPreset::DynamixelX;
    *servo.export.servo.joints.get_mut("l_hip_pitch").unwrap() = Some(ServoOverride {
        zero: Some(2100.0),
        sign: Some(-1),
        ..ServoOverride::default()
    });
    let mut q12 = Plan::default();
    q12.export.format = ExportFormat::Radians { frac_bits: 12 };
    // 2401 rows, 48 020 bytes: split for AVR, one array here.
    let mut slow = Plan::default();
    slow.timing.single_support_s = 2.0;
    slow.timing.double_support_s = 0.4;
    // Twelve joints: the quarter turn in place with hip yaw (examples/plans, the generator's:
    // tests/turning.rs), in servo units, a hip yaw mounted the other way.
    let mut turn = Plan::from_json(include_str!("../examples/plans/quarter_turn.json")).unwrap();
    turn.export.format = ExportFormat::Servo;
    turn.export.servo.preset = ServoPreset::KondoIcs;
    *turn.export.servo.joints.get_mut("r_hip_yaw").unwrap() = Some(ServoOverride {
        zero: Some(7400.0),
        sign: Some(-1),
        ..ServoOverride::default()
    });
    for (name, plan) in [
        ("q15", Plan::default()),
        ("q12", q12),
        ("servo", servo),
        ("q15-48kb", slow),
        ("servo-12-joints", turn),
    ] {
        let table = table(&plan);
        let fw = Firmware::encode(&plan, &table).unwrap();
        let dir = TempDir::new(name);
        std::fs::write(dir.path().join("gait.h"), fw.gait_h()).unwrap();
        std::fs::write(dir.path().join("joints.csv"), joints_csv(&table)).unwrap();
        std::fs::write(dir.path().join("check.c"), CHECK_C).unwrap();
        let compiled = Command::new("cc")
            .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"])
            .args(["-o", "check", "check.c"])
            .current_dir(dir.path())
            .output()
            .expect("no C compiler `cc` on PATH (scripts/setup.sh installs gcc)");
        assert!(
            compiled.status.success(),
            "{name}: cc failed:\n{}",
            String::from_utf8_lossy(&compiled.stderr)
        );
        let run = Command::new(dir.path().join("check"))
            .args(["joints.csv", &first_command(table.joints).to_string()])
            .current_dir(dir.path())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert!(
            run.status.success(),
            "{name}: {stdout}{}",
            String::from_utf8_lossy(&run.stderr)
        );
        assert!(
            stdout.starts_with(&format!("rows {} ", table.len())),
            "{stdout}"
        );
        println!("{name}: C decode {}", stdout.trim());
    }
}

#[test]
fn joints_fixed_csv_holds_the_same_integers_with_units_in_the_header() {
    let mut plan = Plan::default();
    plan.export.format = ExportFormat::Radians { frac_bits: 12 };
    let table = table(&plan);
    let fw = Firmware::encode(&plan, &table).unwrap();
    let csv = fw.joints_fixed_csv();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), fw.width());
    assert_eq!(
        &header[..3],
        ["t_us", "r_hip_roll_cmd_q12", "r_hip_pitch_cmd_q12"]
    );
    assert_eq!(header[11], "pelvis_x_um");
    assert_eq!(header[fw.width() - 1], "zmp_y_um");
    let mut n = 0;
    for ((line, fixed), row) in lines.zip(fw.rows()).zip(table.rows()) {
        let values: Vec<i64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values, fixed);
        assert_eq!(values[0], (row[0] * 1e6).round() as i64);
        for (i, (&v, &x)) in values.iter().zip(row).enumerate().skip(FIRST_JOINT + 10) {
            assert!((v as f64 * 1e-6 - x).abs() <= 0.5e-6 + 1e-15, "column {i}");
        }
        n += 1;
    }
    assert_eq!(n, table.len());
}

// ---- The CLI -------------------------------------------------------------------------------

#[test]
fn export_format_names_read_back() {
    for name in (0..=14)
        .map(|n| format!("q{n}"))
        .chain(["q15".into(), "servo".into()])
    {
        let format: ExportFormat = name.parse().unwrap();
        assert_eq!(format.to_string(), name);
    }
    for preset in ServoPreset::ALL {
        assert_eq!(preset.name().parse::<ServoPreset>(), Ok(preset));
    }
}
