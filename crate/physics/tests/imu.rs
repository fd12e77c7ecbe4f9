//! The replay's IMU (`zmpwalk_physics::imu`) and the stabilizer in the replay: counts per unit,
//! saturation, latency in rows, the noise's spread and seed; the default walk stabilized walks
//! where the open loop does and survives the pushes it is measured to.

#![cfg(not(target_arch = "wasm32"))]

use zmpwalk::Plan;
use zmpwalk::plan::Imu;
use zmpwalk::table::JointTable;
use zmpwalk_physics::imu::{ImuModel, accel_per_m_s2, gyro_per_rad_s};
use zmpwalk_physics::{self as physics, Axis, Perturbation, Push, Verdict};

const UPRIGHT: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
const T: f64 = 0.01;

/// An ideal part: no noise, no bias, no latency.
fn ideal() -> Imu {
    Imu {
        gyro_noise_rad_s_rthz: 0.0,
        accel_noise_m_s2_rthz: 0.0,
        gyro_bias_rad_s: [0.0; 3],
        accel_bias_m_s2: [0.0; 3],
        latency_s: 0.0,
        ..Imu::default()
    }
}

/// One period turning at `omega` (world) and accelerating the sensor by `accel` (world).
fn reading(imu: &mut ImuModel, omega: [f64; 3], accel: [f64; 3]) {
    for _ in 0..10 {
        imu.accumulate(omega);
    }
    imu.read(&UPRIGHT, accel.map(|a| a * T), T);
}

#[test]
fn counts_are_131_per_degree_per_second_and_16384_per_g_saturated_at_16_bits() {
    // Still and level: +1 g on z. Turning at 1 rad/s about x: 131·180/π = 7505.7 counts.
    let mut imu = ImuModel::new(&ideal(), T, [0.0; 3]);
    reading(&mut imu, [1.0, -0.5, 0.0], [0.0; 3]);
    let r = imu.delivered();
    assert_eq!(r.gyro, [7506, -3753, 0]);
    assert_eq!(r.accel, [0, 0, 16384]);
    assert!((gyro_per_rad_s() - 7505.747).abs() < 1e-3);
    assert!((accel_per_m_s2() * 9.81 - 16384.0).abs() < 1e-9);
    // Beyond ±250 °/s and ±2 g: the part's ends, 32767 and −32768.
    let mut imu = ImuModel::new(&ideal(), T, [0.0; 3]);
    reading(&mut imu, [5.0, -5.0, 0.0], [30.0, -30.0, 0.0]);
    let r = imu.delivered();
    assert_eq!(r.gyro[..2], [32767, -32768]);
    assert_eq!(r.accel[..2], [32767, -32768]);
}

#[test]
fn the_latency_delivers_the_reading_whole_rows_before() {
    // 30 ms at 10 ms rows: the reading three rows before the last (the first before there are
    // three).
    let mut imu = ImuModel::new(
        &Imu {
            latency_s: 0.03,
            ..ideal()
        },
        T,
        [0.0; 3],
    );
    assert_eq!(imu.latency_rows(), 3);
    let per_rad_s = gyro_per_rad_s();
    for k in 0..8 {
        reading(&mut imu, [k as f64 / per_rad_s, 0.0, 0.0], [0.0; 3]);
        assert_eq!(
            i32::from(imu.delivered().gyro[0]),
            (k - 3).max(0),
            "row {k}"
        );
    }
}

#[test]
fn the_noise_has_the_datasheets_spread_and_its_seed_repeats_it() {
    // 0.005 °/s/√Hz over the 50 Hz of a 10 ms mean: σ = 0.035 °/s = 4.6 counts; 400 µg/√Hz:
    // 2.83 mg = 46.3 counts. 20 000 readings: the sample σ within 3 % (its standard error is
    // 0.5 %), the mean within 0.1 count of the bias-free zero (gyro) and of 1 g.
    let run = |seed: u32| {
        let params = Imu {
            seed,
            gyro_bias_rad_s: [0.0; 3],
            accel_bias_m_s2: [0.0; 3],
            latency_s: 0.0,
            ..Imu::default()
        };
        let mut imu = ImuModel::new(&params, T, [0.0; 3]);
        (0..20_000)
            .map(|_| {
                reading(&mut imu, [0.0; 3], [0.0; 3]);
                imu.delivered()
            })
            .collect::<Vec<_>>()
    };
    let readings = run(7);
    let stats = |v: Vec<f64>| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
        (mean, var.sqrt())
    };
    let (gm, gs) = stats(readings.iter().map(|r| f64::from(r.gyro[1])).collect());
    let (am, as_) = stats(readings.iter().map(|r| f64::from(r.accel[0])).collect());
    let sigma_gyro = 0.005 * 50f64.sqrt() * 131.0;
    let sigma_accel = 400e-6 * 9.80665 * 50f64.sqrt() * accel_per_m_s2();
    assert!((gs / sigma_gyro - 1.0).abs() < 0.03, "{gs} vs {sigma_gyro}");
    assert!(
        (as_ / sigma_accel - 1.0).abs() < 0.03,
        "{as_} vs {sigma_accel}"
    );
    assert!(gm.abs() < 0.1 && am.abs() < 0.5, "{gm} {am}");
    assert_eq!(run(7), readings);
    assert_ne!(run(8), readings);
}

/// The stabilized default walk's push tolerances at 3.0 s (default gains, the IMU's noise,
/// bias and 10 ms latency on), measured once with `cargo run --release -p zmpwalk-cli
/// --example push_tolerance` on a plan with `stabilizer.enabled`: the push to the right, and
/// the push to the left, which the step timing and the step-out take to twice the open loop's
/// 0.406 N·s.
const STABILIZED_MINUS_Y_NS: f64 = 0.406;
const STABILIZED_PLUS_Y_NS: f64 = 0.828;

#[test]
fn stabilized_the_default_walk_walks_ends_by_the_open_loop_and_takes_its_pushes() {
    let open = Plan::default();
    let mut plan = open.clone();
    plan.stabilizer.enabled = true;
    let end = |plan: &Plan, pushes: Vec<Push>| {
        let walk = zmpwalk::plan(plan).unwrap();
        let perturbation = Perturbation {
            pushes,
            ..Perturbation::default()
        };
        physics::simulate_perturbed(&walk, &JointTable::new(&walk), &perturbation, &mut |_| {})
            .unwrap()
    };
    let (a, b) = (end(&open, vec![]), end(&plan, vec![]));
    assert_eq!(b.verdict, Verdict::Walks, "{:?}", b.failures);
    // Within 2 cm of the open loop's end (issue 29; measured: 1.8 mm), no joint clamped.
    let apart = (a.final_pelvis_m[0] - b.final_pelvis_m[0])
        .hypot(a.final_pelvis_m[1] - b.final_pelvis_m[1]);
    assert!(apart < 0.02, "{apart}");
    let stabilized = b.stabilized.unwrap();
    assert_eq!((stabilized.latency_rows, stabilized.clamped), (1, 0));
    assert_eq!(a.stabilized, None);
    for (axis, tolerance_ns) in [
        (Axis::MinusY, STABILIZED_MINUS_Y_NS),
        (Axis::PlusY, STABILIZED_PLUS_Y_NS),
    ] {
        let push = |ratio: f64| Push {
            t_s: 3.0,
            axis,
            impulse_ns: ratio * tolerance_ns,
        };
        let survived = end(&plan, vec![push(0.8)]);
        assert_ne!(survived.verdict, Verdict::Falls, "{:?}", survived.failures);
        let fell = end(&plan, vec![push(1.2)]);
        assert_eq!(fell.verdict, Verdict::Falls, "{:?}", fell.failures);
    }
}
