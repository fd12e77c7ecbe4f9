//! The replay's refusals: a plan that plans, but that the physics replay cannot step, is a typed
//! `InputError` naming the field and the numbers (`check_plan`), as a `PlanError`.

#![cfg(not(target_arch = "wasm32"))]

use zmpwalk::error::{FieldPath, InputError};
use zmpwalk::{Plan, PlanError};

/// The replay's refusal of a plan that plans (the table's period is the planner's business
/// until the plan is simulated).
fn sim_err(plan: &Plan) -> PlanError {
    let walk = zmpwalk::plan(plan).expect("the plan plans");
    let table = zmpwalk::table::JointTable::new(&walk);
    zmpwalk_physics::simulate(&walk, &table).expect_err("the replay must refuse it")
}

#[test]
fn export_period_not_a_multiple_of_the_physics_step() {
    let mut p = Plan::default();
    p.sim.dt_s = 0.0003;
    let e = sim_err(&p);
    assert_eq!(
        e,
        PlanError::Input(InputError::SimStep {
            export_period_s: 0.01,
            dt_s: 0.0003,
        })
    );
    assert_eq!(e.field().unwrap(), "sim.dt_s");
    assert!(e.to_string().contains("0.0003"), "{e}");
}

#[test]
fn too_many_physics_steps() {
    // Settle 0.5 s and the 7.5 s walk at a 0.1 µs step: 8·10⁷ steps.
    let mut p = Plan::default();
    p.sim.dt_s = 1e-7;
    let e = sim_err(&p);
    match e {
        PlanError::Input(InputError::TooManySimSteps {
            steps, dt_s, limit, ..
        }) => {
            assert_eq!(dt_s, 1e-7);
            assert_eq!(limit, zmpwalk::plan::MAX_SIM_STEPS);
            assert!(steps > limit as f64, "{steps}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_rotor_inertia_below_the_replays_least_armature() {
    use zmpwalk::body::MIN_ARMATURE_KG_M2;
    // For all joints: the field for all joints, the first joint named.
    let mut p = Plan::default();
    p.robot.servo.rotor_inertia_kg_m2 = Some(0.0);
    let e = sim_err(&p);
    assert_eq!(
        e,
        PlanError::Input(InputError::SimArmature {
            field: FieldPath::new("robot.servo.rotor_inertia_kg_m2"),
            joint: "r_hip_roll",
            value: 0.0,
            limit: MIN_ARMATURE_KG_M2,
        })
    );
    assert_eq!(e.field().unwrap(), "robot.servo.rotor_inertia_kg_m2");
    assert!(e.to_string().contains("0.0005"), "{e}");
    // One joint's override: that joint's field.
    let mut p = Plan::default();
    *p.robot.servo.joints.get_mut("l_knee").unwrap() = Some(zmpwalk::servo::Overrides {
        rotor_inertia_kg_m2: Some(1e-4),
        ..Default::default()
    });
    let e = sim_err(&p);
    assert_eq!(
        e.field().unwrap(),
        "robot.servo.joints.l_knee.rotor_inertia_kg_m2"
    );
    assert!(
        e.to_string().starts_with("left knee rotor inertia: "),
        "{e}"
    );
}
