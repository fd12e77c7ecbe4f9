//! The stabilizer's C port, `stabilizer.h` ([`zmpwalk::export::stabilizer_h`]), against the
//! Rust law ([`zmpwalk::stabilizer`]): equal codes for random IMU inputs on ten plans (the
//! formats, ten and twelve joints, random gains and IMU mountings, the longest calibration), at
//! least [`STEPS_PER_PLAN`] steps each, so at least 120 000 random inputs in all (the test
//! requires 100 000), through `tests/stabilizer_c/harness.rs`; and the header compiling for the boards (avr-gcc,
//! arm-none-eabi-gcc) without floating point. The physics replay's IMU traces are compared in
//! the physics crate's `tests/stabilizer_c.rs`.

#![cfg(not(target_arch = "wasm32"))]

#[path = "stabilizer_c/harness.rs"]
mod harness;

use harness::{C99_STRICT, Pass, Seen, compare, run, scratch, write_headers};
use std::process::Command;
use zmpwalk::export::firmware::Firmware;
use zmpwalk::plan::{ExportFormat, ServoPreset};
use zmpwalk::random::SplitMix64;
use zmpwalk::stabilizer::{ImuCounts, MAX_CALIBRATION_ROWS, MAX_KD_S, MAX_KP, MAX_TIMING_KD_S};
use zmpwalk::table::JointTable;
use zmpwalk::{Plan, Walk};

/// Steps compared per plan (at least; whole passes).
const STEPS_PER_PLAN: usize = 12_000;

fn planned(plan: &Plan) -> (Walk, Firmware) {
    let walk = zmpwalk::plan(plan).expect("the plan runs");
    let firmware = Firmware::encode(plan, &JointTable::new(&walk)).expect("the table encodes");
    (walk, firmware)
}

fn example(name: &str) -> Plan {
    let path = format!("{}/examples/plans/{name}.json", env!("CARGO_MANIFEST_DIR"));
    Plan::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Uniform in `[lo, hi]`.
fn between(random: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * random.uniform()
}

/// An integer uniform in `[lo, hi]`.
fn int(random: &mut SplitMix64, lo: i32, hi: i32) -> i32 {
    lo + (random.next_u64() % (hi - lo + 1) as u64) as i32
}

/// A count over the whole 16 bits, its ends often.
fn any(random: &mut SplitMix64) -> i16 {
    match random.next_u64() % 8 {
        0 => i16::MIN,
        1 => i16::MAX,
        2 => -i16::MAX,
        _ => random.next_u64() as i16,
    }
}

fn saturate(v: i32) -> i16 {
    v.clamp(i16::MIN.into(), i16::MAX.into()) as i16
}

/// Passes over the table's rows in order (and a few past its end, and the last row number),
/// at least `steps` steps. Each pass has a bias, a tilt and a shaking amplitude of its own; its
/// rows are mostly such readings (a robot standing, leaning, shaken: the filter's accelerometer
/// branch, the estimates at ±1 rad, the corrections at their bounds), some over the whole 16
/// bits, some in free fall (the accelerometer's z below g/2: no accelerometer tilt).
fn passes(random: &mut SplitMix64, rows: usize, steps: usize) -> Vec<Pass> {
    let mut passes = Vec::new();
    let mut total = 0;
    let last = u16::try_from(rows + 3).unwrap();
    while total < steps {
        let bias = [0; 3].map(|_| int(random, -3000, 3000));
        let level = [0; 2].map(|_| int(random, -1000, 1000));
        let lean = between(random, -1.5, 1.5);
        let shake = [30, 300, 3000, 20_000][random.next_u64() as usize % 4];
        // A turn the calibration did not see, over the pass's second half.
        let drift = [0, 0, 2000, -2000][random.next_u64() as usize % 4];
        let mut pass: Pass = Vec::new();
        for row in (0..=last).chain([u16::MAX]) {
            let turn = if usize::from(row) > rows / 2 {
                drift
            } else {
                0
            };
            let imu = match random.next_u64() % 16 {
                0 | 1 => ImuCounts {
                    gyro: [0; 3].map(|_| any(random)),
                    accel: [0; 3].map(|_| any(random)),
                },
                2 => ImuCounts {
                    gyro: bias.map(|b| saturate(b + int(random, -shake, shake) + turn)),
                    accel: [any(random), any(random), int(random, -16_384, 8192) as i16],
                },
                _ => {
                    let (s, c) = libm::sincos(lean + between(random, -0.1, 0.1));
                    let g = 16_384.0;
                    let noise = |random: &mut SplitMix64| int(random, -400, 400);
                    ImuCounts {
                        gyro: bias.map(|b| saturate(b + int(random, -shake, shake) + turn)),
                        accel: [
                            saturate(level[0] + (-g * s) as i32 + noise(random)),
                            saturate(level[1] + (g * s * 0.3) as i32 + noise(random)),
                            saturate((g * c) as i32 + noise(random)),
                        ],
                    }
                }
            };
            pass.push((row, imu));
        }
        total += pass.len();
        passes.push(pass);
    }
    passes
}

/// A plan with every stabilizer setting drawn within the schema's ranges and an IMU mounting
/// drawn over every rotation.
fn random_gains(random: &mut SplitMix64, format: ExportFormat) -> Plan {
    let mut plan = Plan::default();
    let g = &mut plan.stabilizer;
    for kp in [
        &mut g.ankle_pitch_kp,
        &mut g.hip_pitch_kp,
        &mut g.ankle_roll_kp,
        &mut g.hip_roll_kp,
    ] {
        *kp = between(random, -MAX_KP, MAX_KP);
    }
    for kd in [
        &mut g.ankle_pitch_kd_s,
        &mut g.hip_pitch_kd_s,
        &mut g.ankle_roll_kd_s,
        &mut g.hip_roll_kd_s,
    ] {
        *kd = between(random, -MAX_KD_S, MAX_KD_S);
    }
    g.max_correction_rad = between(random, 0.001, 0.5);
    // Log-uniform from one row to the schema's 100 s (the step-out's: 10 s).
    let period = plan.timing.export_period_s;
    g.filter_time_constant_s = period * (100.0 / period).powf(random.uniform());
    g.step_time_constant_s = period * (10.0 / period).powf(random.uniform());
    g.timing_roll_kd_s = between(random, 0.0, MAX_TIMING_KD_S);
    g.timing_pitch_kd_s = between(random, 0.0, MAX_TIMING_KD_S);
    g.timing_deadband_rad_s = between(random, 0.0, 1.0);
    g.timing_max_speedup = between(random, 0.0, 4.0);
    g.step_roll_kd_s = between(random, 0.0, MAX_KD_S);
    let pi = std::f64::consts::PI;
    plan.sim.imu.rpy_rad = [
        between(random, -pi, pi),
        between(random, -pi / 2.0, pi / 2.0),
        between(random, -pi, pi),
    ];
    plan.export.format = format;
    if format == ExportFormat::Servo {
        plan.export.servo.preset = ServoPreset::RcPwmUs;
    }
    plan.validate().unwrap();
    plan
}

#[test]
fn the_c_port_gives_the_rust_laws_codes_for_random_imu_reads() {
    let mut random = SplitMix64::new(29);
    let mut long_calibration = Plan::default();
    long_calibration.timing.start_s = 11.0;
    let mut plans = vec![
        ("default".to_string(), Plan::default()),
        ("mg996r_build".to_string(), example("mg996r_build")),
        ("quarter_turn".to_string(), example("quarter_turn")),
        ("long_calibration".to_string(), long_calibration),
    ];
    for (k, format) in [
        ExportFormat::Q15,
        ExportFormat::Radians { frac_bits: 12 },
        ExportFormat::Servo,
        ExportFormat::Q15,
        ExportFormat::Radians { frac_bits: 14 },
        ExportFormat::Servo,
    ]
    .into_iter()
    .enumerate()
    {
        plans.push((
            format!("random_gains_{k}"),
            random_gains(&mut random, format),
        ));
    }
    let mut total = Seen::default();
    for (name, plan) in &plans {
        let (walk, firmware) = planned(plan);
        let passes = passes(&mut random, firmware.len(), STEPS_PER_PLAN);
        let seen = compare(name, &walk, &firmware, &passes);
        eprintln!("{name}: {seen:?}");
        total.steps += seen.steps;
        total.moved += seen.moved;
        total.clamped += seen.clamped;
        total.saturated += seen.saturated;
    }
    // The long plan calibrates over the most rows the law allows.
    let (walk, firmware) = planned(&plans[3].1);
    assert!(
        firmware.len() > MAX_CALIBRATION_ROWS + 100,
        "{}",
        firmware.len()
    );
    assert!(
        zmpwalk::export::stabilizer_h::stabilizer_h(&walk, &firmware)
            .contains("ZMPWALK_STAB_CALIBRATION_ROWS   1024")
    );
    eprintln!("all: {total:?}");
    // Every branch taken, often: corrections, joints kept within their limits, estimates at
    // their bounds.
    assert!(total.steps >= 100_000, "{total:?}");
    assert!(
        total.moved > total.steps / 2 && total.clamped > 1000 && total.saturated > 1000,
        "{total:?}"
    );
}

#[test]
fn stabilizer_h_compiles_for_the_boards_without_floating_point() {
    // The default walk (Uno, Cortex-M3) and the 75 KB table the Mega reads with far reads.
    let mut mega = Plan::default();
    mega.timing.dt_s = 0.002;
    mega.timing.export_period_s = 0.002;
    let program = "#include \"gait.h\"\n#include \"stabilizer.h\"\n\
                   int16_t zmpwalk_row(uint16_t k, const struct zmpwalk_imu *imu, int16_t *out);\n\
                   int16_t zmpwalk_row(uint16_t k, const struct zmpwalk_imu *imu, int16_t *out)\n\
                   {\n    static struct zmpwalk_stabilizer s;\n\
                   \x20   if (k == 0) {\n        zmpwalk_stabilizer_init(&s);\n    }\n\
                   \x20   zmpwalk_stabilizer_step(&s, k, imu, out);\n    return out[0];\n}\n";
    for (name, plan, compilers) in [
        (
            "default",
            Plan::default(),
            &[
                &["cc"][..],
                &["avr-gcc", "-mmcu=atmega328p", "-Os"],
                &["arm-none-eabi-gcc", "-mcpu=cortex-m3", "-mthumb", "-Os"],
            ][..],
        ),
        ("mega", mega, &[&["avr-gcc", "-mmcu=atmega2560", "-Os"][..]]),
    ] {
        let (walk, firmware) = planned(&plan);
        let dir = scratch(&format!("boards-{name}"));
        write_headers(&dir, &walk, &firmware);
        let text = std::fs::read_to_string(dir.join("stabilizer.h")).unwrap();
        assert!(!text.contains("float") && !text.contains("double"));
        std::fs::write(dir.join("row.c"), program).unwrap();
        for cc in compilers {
            let object = dir.join(format!("row-{}.o", cc[0]));
            run(
                Command::new(cc[0])
                    .args(&cc[1..])
                    .args(C99_STRICT)
                    .arg("-c")
                    .arg(dir.join("row.c"))
                    .arg("-o")
                    .arg(&object),
                &format!(
                    "{} on {name}'s stabilizer.h (scripts/setup.sh firmware)",
                    cc[0]
                ),
            );
            if cc[0] != "cc" {
                // The C library's calls: integer multiplication and division only (a soft
                // float's are __addsf3, __aeabi_fmul, __aeabi_dadd and the like).
                let nm = cc[0].replace("gcc", "nm");
                let symbols = run(Command::new(&nm).arg("-u").arg(&object), &nm);
                let float = ["sf", "df", "__aeabi_f", "__aeabi_d", "2f", "2d"];
                assert!(
                    !float.iter().any(|f| symbols.contains(f)),
                    "{name}, {}: {symbols}",
                    cc[0]
                );
            }
        }
    }
}
