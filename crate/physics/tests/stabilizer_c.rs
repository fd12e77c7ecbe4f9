//! The stabilizer's C port (`stabilizer.h`) on whole walks: the IMU readings the replay's IMU
//! model (the plan's default noise, bias and latency) gave the stabilizer row by row, fed to the
//! C and to the Rust law, which must give the same codes. The default walk and the quarter turn
//! (`examples/plans/quarter_turn.json`), stabilized, are compared on every row of their tables;
//! a pushed walk and a tilted IMU mounting on every row played (up to a fall). The core's
//! `tests/stabilizer_c.rs` has the random inputs; both go through its
//! `tests/stabilizer_c/harness.rs`.

#![cfg(not(target_arch = "wasm32"))]

#[path = "../../../tests/stabilizer_c/harness.rs"]
mod harness;

use zmpwalk::Plan;
use zmpwalk::export::firmware::Firmware;
use zmpwalk::table::JointTable;
use zmpwalk_physics::{self as physics, Axis, Perturbation, Push};

fn quarter_turn() -> Plan {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/plans/quarter_turn.json"
    );
    Plan::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_c_port_gives_the_rust_laws_codes_on_the_replays_imu_traces() {
    let stabilized = |mut plan: Plan| {
        plan.stabilizer.enabled = true;
        plan
    };
    let mut mounted = stabilized(Plan::default());
    mounted.sim.imu.rpy_rad = [0.3, -0.2, 1.5];
    mounted.stabilizer.ankle_pitch_kp = 0.8;
    mounted.stabilizer.hip_pitch_kd_s = -0.05;
    let push = Push {
        t_s: 3.0,
        axis: Axis::MinusY,
        impulse_ns: 0.3,
    };
    // (name, plan, pushes, whether every row of the table must be played)
    let cases = [
        ("default", stabilized(Plan::default()), vec![], true),
        (
            "default_pushed",
            stabilized(Plan::default()),
            vec![push],
            false,
        ),
        ("quarter_turn", stabilized(quarter_turn()), vec![], true),
        ("mounted", mounted, vec![push], false),
    ];
    for (name, plan, pushes, whole) in cases {
        let walk = zmpwalk::plan(&plan).unwrap();
        let table = JointTable::new(&walk);
        let perturbation = Perturbation {
            pushes,
            ..Perturbation::default()
        };
        let sim = physics::simulate_perturbed(&walk, &table, &perturbation, &mut |_| {}).unwrap();
        let readings = sim.stabilized.unwrap().readings;
        let firmware = Firmware::encode(&plan, &table).unwrap();
        if whole {
            assert_eq!(readings.len(), firmware.len(), "{name}: {:?}", sim.verdict);
        } else {
            // A step per row played (none at the row it fell at).
            assert!(sim.samples.len() - readings.len() <= 1, "{name}");
        }
        let pass: harness::Pass = readings
            .iter()
            .enumerate()
            .map(|(k, &imu)| (u16::try_from(k).unwrap(), imu))
            .collect();
        let seen = harness::compare(name, &walk, &firmware, &[pass]);
        eprintln!("{name}: {:?}, {seen:?}", sim.verdict);
        // The law did act on the walk.
        assert!(
            seen.steps == readings.len() && seen.moved > 0,
            "{name}: {seen:?}"
        );
        assert!(
            seen.clamped + seen.saturated < seen.steps,
            "{name}: {seen:?}"
        );
    }
}
