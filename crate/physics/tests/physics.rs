//! The physics replay ([`zmpwalk_physics`]): the verdicts of the four plans of the MuJoCo
//! cross-check (issue 12), standing identities, the servo's torque limit, the files, and the
//! digest that pins the default walk's `sim.csv` on every target.
//!
//! Native only (thousands of physics steps per test); the page's physics module checks the
//! digest in wasm32.

#![cfg(not(target_arch = "wasm32"))]

use sha2::{Digest, Sha256};
use zmpwalk::plan::ControllerKind;
use zmpwalk::servo::{Overrides, Preset};
use zmpwalk::table::JointTable;
use zmpwalk::{Plan, Walk};
use zmpwalk_physics::{self as physics, Cause, Contact, Simulation, Verdict};

/// sha256 of the default walk's `sim.csv`. It changes with any change to the replay, the
/// robot or the planner: check the new numbers (`zmpwalk simulate --example --out DIR`), then
/// update it. The wasm32 build of the page's physics module checks the same digest.
const DEFAULT_SIM_CSV_SHA256: &str =
    "8305960a616aec24ca197897915cdbda63e980d70b28afe075dd0f4bd4d33e9b";

fn run(plan: &Plan) -> (Walk, Simulation) {
    let walk = zmpwalk::plan(plan).unwrap();
    let table = JointTable::new(&walk);
    let sim = physics::simulate(&walk, &table).unwrap();
    (walk, sim)
}

/// The paper's controller on the default walk.
fn lq_servo() -> Plan {
    let mut p = Plan::default();
    p.controller.kind = ControllerKind::LqServo;
    p
}

/// A 3 kg pelvis on AX-12A servos: the planner already finds the knees over a fifth of stall.
fn heavy_on_ax12a() -> Plan {
    let mut p = Plan::default();
    p.robot.servo.preset = Preset::DynamixelAx12a;
    p.robot.mass_kg.pelvis = 3.0;
    p
}

#[test]
fn the_default_walk_walks() {
    let (_, sim) = run(&Plan::default());
    assert_eq!(sim.verdict, Verdict::Walks, "{:?}", sim.failures);
    assert_eq!(sim.first_failure, None);
    // Every row replayed; the final pelvis within the threshold of the plan's.
    assert_eq!(sim.samples.len(), 751);
    let error = (sim.final_pelvis_m[0] - sim.planned_pelvis_m[0])
        .hypot(sim.final_pelvis_m[1] - sim.planned_pelvis_m[1]);
    assert!(error <= Plan::default().sim.max_final_error_m, "{error}");
}

#[test]
fn the_ideal_servos_walk_the_default_walk() {
    // The ideal preset has no rotor inertia; its stand-in gets the default servo's as armature
    // (crate/src/body.rs), where without it a sole flipped over at t = 0.
    let mut p = Plan::default();
    p.robot.servo.preset = Preset::Ideal;
    let robot = zmpwalk::body::Robot::new(&p);
    for j in &robot.joints {
        assert_eq!(
            j.position_servo().armature_kg_m2,
            zmpwalk::body::IDEAL_ARMATURE_KG_M2
        );
    }
    let (_, sim) = run(&p);
    assert_eq!(sim.verdict, Verdict::Walks, "{:?}", sim.failures);
    assert_eq!(sim.samples.len(), 751);
    // No torque limit: no time at it.
    assert!(
        sim.joints
            .iter()
            .all(|j| j.limit_nm.is_none() && j.time_at_limit_s == 0.0)
    );
}

#[test]
fn the_papers_lq_servo_falls_on_the_default_walk() {
    let (walk, sim) = run(&lq_servo());
    assert_eq!(sim.verdict, Verdict::Falls);
    let f = sim.first_failure.unwrap();
    assert!(matches!(f.cause, Cause::PelvisDrop | Cause::PelvisTilt));
    assert!(f.value > f.limit);
    // The replay stops at the fall: its last sample is the failure's.
    assert_eq!(sim.samples.last().unwrap().t_s, f.t_s);
    assert!(sim.samples.len() < JointTable::new(&walk).len());
}

#[test]
fn a_slow_lq_servo_gait_walks() {
    let mut p = lq_servo();
    p.timing.single_support_s = 2.0;
    p.timing.double_support_s = 0.8;
    let (_, sim) = run(&p);
    assert_eq!(sim.verdict, Verdict::Walks, "{:?}", sim.failures);
}

#[test]
fn a_robot_too_heavy_for_ax12a_servos_falls_with_its_knees_at_stall() {
    let p = heavy_on_ax12a();
    let (_, sim) = run(&p);
    assert_eq!(sim.verdict, Verdict::Falls);
    let stall = Preset::DynamixelAx12a.params().stall_torque_nm;
    for knee in [2, 7] {
        let j = &sim.joints[knee];
        assert_eq!(j.limit_nm, Some(stall));
        assert!(j.time_at_limit_s > 0.0, "{j:?}");
        assert!((j.peak_torque_nm - stall).abs() < 1e-12, "{j:?}");
    }
}

#[test]
fn motor_torques_stay_within_stall_and_peaks_are_the_samples_largest() {
    let p = heavy_on_ax12a();
    let (_, sim) = run(&p);
    let stall = Preset::DynamixelAx12a.params().stall_torque_nm;
    for s in &sim.samples {
        for (j, t) in s.torque_nm.iter().enumerate() {
            assert!(t.abs() <= stall, "{} at {} s: {t}", j, s.t_s);
            // The peak is over every step, the samples are every tenth of them.
            assert!(t.abs() <= sim.joints[j].peak_torque_nm);
        }
    }
}

/// The default walk's table with its first row held for `rows` rows (1 s at 100).
fn standing(rows: usize) -> (Walk, JointTable) {
    standing_with(&Plan::default(), rows)
}

/// `plan`'s table with its first row held for `rows` rows.
fn standing_with(plan: &Plan, rows: usize) -> (Walk, JointTable) {
    let walk = zmpwalk::plan(plan).unwrap();
    let table = JointTable::new(&walk);
    let period_s = walk.plan.timing.export_period_s;
    let first = &table.data[..table.width()];
    let mut data = Vec::with_capacity(rows * first.len());
    for k in 0..rows {
        data.extend_from_slice(first);
        let at = data.len() - first.len();
        data[at] = k as f64 * period_s;
    }
    (
        walk,
        JointTable {
            joints: table.joints,
            data,
        },
    )
}

#[test]
fn standing_still_the_robot_stays_where_planned_on_flat_soles_carrying_its_weight() {
    // The default walk stands for its first second (timing.start_s): hold row 0 for it.
    let (walk, table) = standing(100);
    let sim = physics::simulate(&walk, &table).unwrap();
    assert_eq!(sim.verdict, Verdict::Walks, "{:?}", sim.failures);
    let plan = &walk.plan;
    let weight_n = zmpwalk::body::Robot::new(plan).mass_kg() * 9.81;
    let planned = &table.data[11..14];
    for s in &sim.samples {
        // The servos sag under the load by about a millimetre: within 2 mm of the plan.
        for (got, want) in s.pelvis_m.iter().zip(planned) {
            assert!((got - want).abs() < 2e-3, "{s:?}");
        }
        for sole in &s.soles {
            assert_eq!(sole.contact, Contact::Flat, "{s:?}");
        }
        // At rest the floor carries the weight: the normal impulses over a step are m·g·dt
        // (f32 arithmetic: within 0.5 %).
        let normal_n: f64 = s.soles.iter().map(|s| s.normal_force_n).sum();
        assert!(
            (normal_n - weight_n).abs() < 5e-3 * weight_n,
            "{normal_n} vs {weight_n}"
        );
    }
}

#[test]
fn standing_knee_torques_are_the_planners_inverse_dynamics() {
    // Both the planner ([`zmpwalk::dynamics`]) and the replay hold the robot in row 0's pose
    // with half its weight on each sole (symmetric stance): the knee carries the same moment.
    // Tolerance 5 %: the servos' sag (about 0.017 rad at the knee) and the 7 g links the planner
    // does not have change the lever arms by a few per cent.
    let (walk, table) = standing(50);
    let sim = physics::simulate(&walk, &table).unwrap();
    let last = sim.samples.last().unwrap();
    for knee in [2, 7] {
        let planned = walk.loads.torque_nm[0][knee];
        let simulated = last.torque_nm[knee];
        assert!(
            (simulated - planned).abs() < 0.05 * planned.abs(),
            "joint {knee}: {simulated} vs {planned}"
        );
    }
}

#[test]
fn standing_compensated_servos_land_on_the_planned_angles() {
    // Held in row 0's pose a position servo carries its load τ on its spring: commanded the
    // planned angle it sits τ/kp short of it, commanded the compensated angle it lands on the
    // plan (at rest the damper carries nothing). The knees, whose loads are largest: the sag
    // uncompensated is τ/kp within 10 % (the links' 7 g the planner does not have), and what is
    // left compensated is under a tenth of it. (The other joints of the closed chain of two feet
    // on the floor share their sag, joint by joint it is not their own τ/kp.)
    for compensate in [false, true] {
        let mut plan = Plan::default();
        plan.export.compensate_compliance = compensate;
        let (walk, table) = standing_with(&plan, 50);
        let sim = physics::simulate(&walk, &table).unwrap();
        let last = sim.samples.last().unwrap();
        let servos = plan.robot.servo.params(plan.robot.joints());
        for j in [2, 7] {
            let give_rad = walk.loads.torque_nm[0][j] / servos[j].stiffness_nm_per_rad;
            let error_rad = last.error_rad[j];
            let left_rad = if compensate {
                error_rad
            } else {
                error_rad - give_rad
            };
            assert!(
                left_rad.abs() < 0.1 * give_rad.abs(),
                "compensate {compensate}, joint {j}: error {error_rad} rad, give {give_rad} rad"
            );
        }
    }
}

#[test]
fn friction_zero_slips() {
    let mut p = Plan::default();
    p.sim.friction = 0.0;
    let (_, sim) = run(&p);
    // On ice, the stance feet slide (or the robot falls first).
    assert!(
        sim.failures.iter().any(|f| f.cause == Cause::SoleSlip) || sim.verdict == Verdict::Falls,
        "{:?}",
        sim.failures
    );
    assert_ne!(sim.verdict, Verdict::Walks);
}

#[test]
fn the_files_carry_the_samples_and_the_verdict() {
    let plan = lq_servo();
    let (_, sim) = run(&plan);
    let csv = physics::sim_csv(&sim);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 6 + 2 * 10 + 3 * 10);
    assert_eq!(lines.clone().count(), sim.samples.len());
    for line in lines {
        assert_eq!(line.split(',').count(), header.len(), "{line}");
    }
    let json: serde_json::Value = serde_json::from_str(&physics::sim_json(&plan, &sim)).unwrap();
    assert_eq!(json["format"], physics::SIM_FORMAT);
    assert_eq!(json["verdict"], "falls");
    let f = sim.first_failure.unwrap();
    assert_eq!(json["first_failure"]["t_s"], f.t_s);
    assert_eq!(json["joints"].as_array().unwrap().len(), 10);
    assert_eq!(json["joints"][2]["name"], "r_knee");
    assert_eq!(
        json["thresholds"]["max_pelvis_tilt_rad"],
        plan.sim.max_pelvis_tilt_rad
    );
    assert_eq!(json["settings"]["command"], "hold");
}

#[test]
fn the_default_walks_sim_csv_is_pinned() {
    let (_, sim) = run(&Plan::default());
    let digest: String = Sha256::digest(physics::sim_csv(&sim).as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(digest, DEFAULT_SIM_CSV_SHA256);
}

#[test]
fn linear_commands_also_walk_the_default_walk() {
    let mut p = Plan::default();
    p.sim.command = zmpwalk::plan::SimCommand::Linear;
    let (_, linear) = run(&p);
    assert_eq!(linear.verdict, Verdict::Walks, "{:?}", linear.failures);
    let (_, hold) = run(&Plan::default());
    // Not the same replay: the command differs between rows.
    assert_ne!(linear.samples[300].angle_rad, hold.samples[300].angle_rad);
}

/// The default robot standing with both knees limp (a servo of next to no stiffness, 10⁻⁶
/// N·m/rad, and no damping) and dry friction F on them, commanded the planned angles (a limp
/// servo's give, τ/kp, is no command): the knees' largest |row's angle − measured angle| over
/// the replay, and their largest motion after the settle, \[rad\].
fn limp_knees_with_friction(friction_nm: f64) -> (f64, f64) {
    let mut p = Plan::default();
    p.export.compensate_compliance = false;
    for knee in ["r_knee", "l_knee"] {
        *p.robot.servo.joints.get_mut(knee).unwrap() = Some(Overrides {
            stiffness_nm_per_rad: Some(1e-6),
            damping_nm_s_per_rad: Some(0.0),
            coulomb_friction_nm: Some(friction_nm),
            ..Overrides::default()
        });
    }
    let (walk, table) = standing_with(&p, 100);
    let sim = physics::simulate(&walk, &table).unwrap();
    let knees = |s: &physics::Sample| [s.angle_rad[2], s.angle_rad[7]];
    let first = knees(&sim.samples[0]);
    let (mut error, mut moved) = (0.0f64, 0.0f64);
    for s in &sim.samples {
        for (k, (now, then)) in knees(s).iter().zip(first).enumerate() {
            error = error.max(s.error_rad[[2, 7][k]].abs());
            moved = moved.max((now - then).abs());
        }
    }
    (error, moved)
}

#[test]
fn dry_friction_above_a_joints_load_holds_it_and_below_gives_way() {
    // Standing, each knee carries the planner's torque τ (5 %, the test above). Dry friction
    // holds a joint whose other torques stay within F: with F = 1.5·|τ| the limp knees give
    // less than 10⁻² rad as the robot lands on its soles at the start of the settle, then stay
    // within 2·10⁻³ rad for the second standing (rapier's friction is a soft velocity
    // constraint: a held joint creeps, here about 10⁻³ rad/s at the right knee, the same for
    // any F above the load); with F = 0.5·|τ| nothing holds them and they fold (more than
    // 0.1 rad).
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let tau = walk.loads.torque_nm[0][2]
        .abs()
        .max(walk.loads.torque_nm[0][7].abs());
    let (error, moved) = limp_knees_with_friction(1.5 * tau);
    assert!(
        error < 1e-2 && moved < 2e-3,
        "{error} rad, then {moved} rad"
    );
    let (bent, _) = limp_knees_with_friction(0.5 * tau);
    assert!(bent > 0.1, "{bent} rad");
}

#[test]
fn the_command_delay_shifts_the_servos_response_by_it() {
    // Both replays start from the same settled pose; a delay d of every command then replays
    // the same motion d later: the delayed replay at row k + d/period is the prompt one at row
    // k. Compared over the first 1.5 s (the weight shift and most of the first swing; its
    // landing at 1.6 s amplifies the small differences), to 10⁻⁴ rad: the robot has not quite
    // come to rest at the end of the settle, where the prompt replay starts to move (about
    // 10⁻⁵ rad apart at first, 2·10⁻⁵ rad as the swing foot lifts).
    let delay_rows = 5;
    let mut delayed = Plan::default();
    let period_s = delayed.timing.export_period_s;
    delayed.robot.servo.command_delay_s = Some(delay_rows as f64 * period_s);
    let (_, prompt) = run(&Plan::default());
    let (_, late) = run(&delayed);
    let mut unshifted = 0.0f64;
    for k in 0..150 {
        for (j, (a, b)) in prompt.samples[k]
            .angle_rad
            .iter()
            .zip(&late.samples[k + delay_rows].angle_rad)
            .enumerate()
        {
            assert!((a - b).abs() < 1e-4, "row {k} joint {j}: {a} vs {b}");
        }
        for (a, b) in prompt.samples[k]
            .angle_rad
            .iter()
            .zip(&late.samples[k].angle_rad)
        {
            unshifted = unshifted.max((a - b).abs());
        }
    }
    // Not the same replay: unshifted, the two differ by ten times the tolerance and more.
    assert!(unshifted > 1e-3, "{unshifted}");
}
