//! The 12-DOF robot's quarter turn in place (`examples/plans/quarter_turn.json`) in the physics
//! replay: with its commands compensated it turns as planned; without, its soles slip.

#![cfg(not(target_arch = "wasm32"))]

use zmpwalk::Plan;
use zmpwalk::table::JointTable;

#[test]
fn the_quarter_turn_in_place_walks_in_the_physics_replay() {
    let walk = zmpwalk::plan(&quarter_turn()).unwrap();
    let table = JointTable::new(&walk);
    let sim = zmpwalk_physics::simulate(&walk, &table).unwrap();
    let last = sim.samples.last().unwrap();
    let planned = walk.poses.last().unwrap().pelvis_yaw_rad;
    println!(
        "physics replay of the 90° turn: {}, {} joints, final pelvis {:.1} mm from the plan's, heading {:.2}° (planned {:.2}°), first failure {:?}",
        sim.verdict.name(),
        sim.joints.len(),
        1e3 * (sim.final_pelvis_m[0] - sim.planned_pelvis_m[0])
            .hypot(sim.final_pelvis_m[1] - sim.planned_pelvis_m[1]),
        last.pelvis_rpy_rad[2].to_degrees(),
        planned.to_degrees(),
        sim.first_failure
    );
    assert_eq!(sim.verdict, zmpwalk_physics::Verdict::Walks);
    assert_eq!(sim.joints[0].name, "r_hip_yaw");
    // The robot turns as planned: its commands take up the hip yaws' give under the yaw moment
    // of the turn (the compliance compensation), which uncompensated twists the standing soles
    // on the floor (the next test). Asserted within 2°.
    assert!((last.pelvis_rpy_rad[2] - planned).abs() < 2f64.to_radians());
}

#[test]
fn a_turn_the_soles_did_not_follow_slips_on_its_final_heading() {
    // The quarter turn without compliance compensation, judged against a heading error of
    // 0.05 rad (2.9°): the hip yaws give way under the turn's yaw moment and the standing soles
    // twist, it ends degrees short, which is a slip at the last row, with the measured error
    // against that limit.
    let mut plan = quarter_turn();
    plan.export.compensate_compliance = false;
    plan.sim.max_final_heading_error_rad = 0.05;
    let walk = zmpwalk::plan(&plan).unwrap();
    let sim = zmpwalk_physics::simulate(&walk, &JointTable::new(&walk)).unwrap();
    let last = sim.samples.last().unwrap();
    let short = walk.poses.last().unwrap().pelvis_yaw_rad - last.pelvis_rpy_rad[2];
    assert_eq!(sim.verdict, zmpwalk_physics::Verdict::Slips);
    let failure = sim.first_failure.unwrap();
    assert_eq!(failure.cause, zmpwalk_physics::Cause::FinalHeading);
    assert_eq!(
        failure.cause.threshold_field(),
        "sim.max_final_heading_error_rad"
    );
    assert_eq!(failure.t_s, last.t_s);
    assert_eq!(failure.limit, 0.05);
    assert!(
        (failure.value - short.abs()).abs() < 1e-12,
        "{failure:?}, short by {short}"
    );
    assert!(short > 0.05 && short < 10f64.to_radians(), "{short}");
}

/// The 90° left turn in place, as the generator makes it for the default robot with hip yaw
/// (`tests/generated.rs` keeps the file the generator's).
fn quarter_turn() -> Plan {
    Plan::from_json(include_str!("../../../examples/plans/quarter_turn.json")).unwrap()
}
