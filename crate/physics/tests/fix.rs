//! The nearest plan that walks (`zmpwalk_physics::fix`): the candidates' order, what each change does to
//! the plan, the search on a plan that walks and on issue 26's MG996R build, and its errors.

use zmpwalk::error::InputError;
use zmpwalk::table::JointTable;
use zmpwalk::{Plan, PlanError, verify};
use zmpwalk_physics::fix::{self, Change, Outcome, Setting};
use zmpwalk_physics::{self as physics, Cause, Verdict};

/// Issue 26's first build: 3D-printed legs on ten MG996R, the default usable torque fraction.
fn mg996r_build() -> Plan {
    Plan::from_json(include_str!("../../../examples/plans/mg996r_build.json"))
        .expect("example plan")
}

#[test]
fn candidates_are_the_plan_then_every_single_and_pair_change_smallest_first() {
    let plan = Plan::default();
    let all = fix::candidates(&plan);
    assert!(all[0].is_empty(), "the plan as it is comes first");
    let singles: usize = Setting::ALL
        .iter()
        .map(|s| s.factors().len())
        .sum::<usize>()
        + 2;
    // Pairs of two singles, less those that change one setting twice.
    let same: usize = Setting::ALL
        .iter()
        .map(|s| s.factors().len() * (s.factors().len() - 1) / 2)
        .sum::<usize>()
        + 1;
    assert_eq!(all.len(), 1 + singles + singles * (singles - 1) / 2 - same);
    let size = |c: &[Change]| c.iter().map(Change::size).sum::<f64>();
    for pair in all.windows(2) {
        assert!(size(&pair[0]) <= size(&pair[1]), "{pair:?}");
    }
    for c in &all {
        if let [
            Change::Scale { setting: a, .. },
            Change::Scale { setting: b, .. },
        ] = c[..]
        {
            assert_ne!(a, b, "{c:?}");
        }
        assert!(c.len() <= 2);
    }
    // The preview controller's alternatives, each counted as a 20 % change.
    let controllers: Vec<_> = all
        .iter()
        .filter_map(|c| match c[..] {
            [Change::Controller { from, to }] => Some((from.name(), to.name(), size(c))),
            _ => None,
        })
        .collect();
    assert_eq!(
        controllers,
        [
            ("preview", "lq_servo", fix::CONTROLLER_CHANGE),
            ("preview", "exact", fix::CONTROLLER_CHANGE)
        ]
    );
}

#[test]
fn a_change_says_its_field_and_values() {
    let plan = Plan::default();
    let com = Change::Scale {
        setting: Setting::ComHeight,
        factor: 1.1,
    };
    assert_eq!(
        com.describe(&plan),
        "pelvis height (the centre of mass), zc: 0.2 → 0.22 (+10.0 %)"
    );
    assert!((com.size() - 0.1).abs() < 1e-12);
    let stride = Change::Scale {
        setting: Setting::Stride,
        factor: 0.75,
    };
    assert_eq!(
        stride.describe(&plan),
        "every step of the footprints -25.0 %"
    );
    let controller = Change::Controller {
        from: zmpwalk::plan::ControllerKind::Preview,
        to: zmpwalk::plan::ControllerKind::Exact,
    };
    assert_eq!(
        controller.describe(&plan),
        "body path generator (COM): look-ahead, preview → exact solution, exact"
    );
}

#[test]
fn a_plan_that_walks_is_its_own_answer() {
    let plan = Plan::default();
    let mut seen = 0;
    let result = fix::fix(&plan, |_, _| seen += 1).unwrap();
    assert_eq!(seen, 1);
    let found = result.found().expect("the default walk walks");
    assert!(found.changes.is_empty());
    assert!(
        matches!(found.outcome, Outcome::Walks { min_margin_m, final_error_m }
            if min_margin_m >= plan.verify.min_margin_m && final_error_m < 0.01),
        "{:?}",
        found.outcome
    );
    assert_eq!(result.plan.as_ref(), Some(&plan));
}

#[test]
fn the_mg996r_build_is_fixed_with_the_smallest_change_that_walks() {
    // Issue 26: UNSTABLE at t = 0 (a standing knee over its usable torque) with the default
    // usable fraction; the fix is a plan the planner calls stable and the replay walks, also
    // with the pelvis's mass 1 cm ahead and behind.
    let plan = mg996r_build();
    let walk = zmpwalk::plan(&plan).unwrap();
    assert!(matches!(
        walk.verification.verdict,
        verify::Verdict::Unstable(f) if f.t_s == 0.0
    ));
    let result = fix::fix(&plan, |_, _| {}).unwrap();
    let found = result.found().expect("a plan that walks");
    let fixed = result.plan.clone().unwrap();
    assert!(
        found.changes.iter().any(|c| matches!(
            c,
            Change::Scale {
                setting: Setting::ComHeight,
                factor
            } if *factor > 1.0
        )),
        "a standing overload needs less knee bend: {:?}",
        found.changes
    );
    // Every candidate tried before it is no smaller, and none of them walked.
    for c in &result.tried[..result.tried.len() - 1] {
        assert!(c.size <= found.size);
        assert!(!matches!(c.outcome, Outcome::Walks { .. }), "{c:?}");
    }
    // The found plan, planned and replayed again: stable, walks.
    let walk = zmpwalk::plan(&fixed).unwrap();
    assert_eq!(walk.verification.verdict, verify::Verdict::Stable);
    let sim = physics::simulate(&walk, &JointTable::new(&walk)).unwrap();
    assert_eq!(sim.verdict, Verdict::Walks);
    for offset_m in [fix::ROBUST_COM_OFFSET_M, -fix::ROBUST_COM_OFFSET_M] {
        let sim = physics::simulate_offset(
            &walk,
            &JointTable::new(&walk),
            [offset_m, 0.0, 0.0],
            &mut |_| {},
        )
        .unwrap();
        // Up, on flat feet that hold: only where it ends may differ.
        assert!(
            sim.failures
                .iter()
                .all(|f| matches!(f.cause, Cause::FinalError | Cause::FinalHeading)),
            "offset {offset_m} m: {:?}",
            sim.failures
        );
    }
}

#[test]
fn a_stride_change_scales_each_step_and_keeps_the_width() {
    let plan = Plan::default();
    let all = fix::candidates(&plan);
    let stride = all
        .iter()
        .find(|c| {
            matches!(
                c[..],
                [Change::Scale {
                    setting: Setting::Stride,
                    factor: 0.5
                }]
            )
        })
        .unwrap();
    let mut changed = plan.clone();
    fix::apply(&stride[..], &mut changed);
    let (old, new) = (&plan.footprints, &changed.footprints);
    assert_eq!(new[..2], old[..2]);
    for i in 2..old.len() {
        let step = |f: &[zmpwalk::footsteps::Footprint]| {
            [f[i].x_m - f[i - 2].x_m, f[i].y_m - f[i - 2].y_m]
        };
        let (a, b) = (step(old), step(new));
        assert!((b[0] - 0.5 * a[0]).abs() < 1e-12 && (b[1] - 0.5 * a[1]).abs() < 1e-12);
        assert!((new[i].y_m - old[i].y_m).abs() < 1e-12, "the width is kept");
    }
}

#[test]
fn a_plan_the_replay_cannot_step_is_refused() {
    let mut plan = Plan::default();
    plan.sim.dt_s = 0.0003;
    let e = fix::fix(&plan, |_, _| {}).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::SimStep { .. })),
        "{e}"
    );
}

#[test]
fn an_invalid_plan_is_refused() {
    let mut plan = Plan::default();
    plan.robot.thigh_m = -0.1;
    let e = fix::fix(&plan, |_, _| {}).unwrap_err();
    assert!(
        e.to_string().starts_with("thigh length (knee to hip), l2 "),
        "{e}"
    );
    assert_eq!(e.field().unwrap(), "robot.thigh_m");
}
