//! Pushes of the pelvis in the replay (issue 29): each refusal of a push with its numbers, and
//! one pushed replay on each side of the open loop's tolerance, written into `sim.json`.

#![cfg(not(target_arch = "wasm32"))]

use zmpwalk::Plan;
use zmpwalk::table::JointTable;
use zmpwalk_physics::{
    self as physics, Axis, MAX_PUSH_IMPULSE_NS, Perturbation, Push, PushError, ReplayError, Verdict,
};

fn parse(text: &str) -> Result<Push, PushError> {
    text.parse()
}

#[test]
fn a_push_reads_time_axis_and_impulse() {
    assert_eq!(
        parse("3.0,+x,0.5"),
        Ok(Push {
            t_s: 3.0,
            axis: Axis::PlusX,
            impulse_ns: 0.5
        })
    );
    assert_eq!(parse(" 2 , -y , 1e-1 ").unwrap().axis, Axis::MinusY);
    // 0.5 N·s over 0.1 s: 5 N along the axis.
    assert_eq!(parse("3,-x,0.5").unwrap().force_n(), [-5.0, 0.0]);
}

#[test]
fn a_push_that_is_not_three_parts() {
    assert_eq!(
        parse("3.0,+x"),
        Err(PushError::Syntax {
            text: "3.0,+x".into()
        })
    );
    assert!(parse("1,+x,0.1,2").is_err());
}

#[test]
fn a_push_time_or_impulse_that_is_not_a_number() {
    assert_eq!(
        parse("soon,+x,0.5"),
        Err(PushError::Number {
            part: "time",
            text: "soon".into()
        })
    );
    let e = parse("3,+x,hard").unwrap_err();
    assert_eq!(
        e,
        PushError::Number {
            part: "impulse",
            text: "hard".into()
        }
    );
    assert!(e.to_string().contains("`hard`"), "{e}");
}

#[test]
fn a_push_along_an_axis_that_is_not_horizontal() {
    let e = parse("3,+z,0.5").unwrap_err();
    assert_eq!(e, PushError::Axis { text: "+z".into() });
    assert!(e.to_string().contains("+x, -x, +y or -y"), "{e}");
}

#[test]
fn a_push_impulse_outside_its_range() {
    for (text, impulse_ns) in [("3,+x,0", 0.0), ("3,+x,-0.5", -0.5), ("3,+x,50", 50.0)] {
        let e = parse(text).unwrap_err();
        assert_eq!(
            e,
            PushError::Impulse {
                impulse_ns,
                max_ns: MAX_PUSH_IMPULSE_NS
            }
        );
        assert!(e.to_string().contains("(0, 10] N·s"), "{e}");
    }
    assert!(matches!(
        parse("3,+x,NaN"),
        Err(PushError::Impulse { impulse_ns, .. }) if impulse_ns.is_nan()
    ));
}

#[test]
fn a_push_outside_the_walk_is_refused_before_the_replay() {
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let table = JointTable::new(&walk);
    // The default walk's table ends at 7.5 s: a 0.1 s push starts by 7.4 s.
    for t_s in [7.45, -0.1] {
        let perturbation = Perturbation {
            pushes: vec![Push {
                t_s,
                axis: Axis::PlusY,
                impulse_ns: 0.2,
            }],
            ..Perturbation::default()
        };
        let e = physics::simulate_perturbed(&walk, &table, &perturbation, &mut |_| {}).unwrap_err();
        let ReplayError::Push(PushError::Time {
            t_s: t,
            min_s,
            max_s,
        }) = e
        else {
            panic!("{e}");
        };
        assert_eq!((t, min_s), (t_s, 0.0));
        assert!((max_s - 7.4).abs() < 1e-9, "{max_s}");
        assert!(e.to_string().contains("[0, 7.400] s"), "{e}");
    }
}

/// The open loop's tolerance of a push to the right (−y, its weakest direction) at 3.0 s of
/// the default walk, measured once with `cargo run --release -p zmpwalk-cli --example
/// push_tolerance` (bisection to 0.02 N·s: survives 0.375, falls at 0.391).
const OPEN_LOOP_MINUS_Y_NS: f64 = 0.375;

#[test]
fn the_default_walk_survives_below_its_push_tolerance_and_falls_above_it() {
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let table = JointTable::new(&walk);
    let pushed = |ratio: f64| {
        let perturbation = Perturbation {
            pushes: vec![Push {
                t_s: 3.0,
                axis: Axis::MinusY,
                impulse_ns: ratio * OPEN_LOOP_MINUS_Y_NS,
            }],
            ..Perturbation::default()
        };
        physics::simulate_perturbed(&walk, &table, &perturbation, &mut |_| {}).unwrap()
    };
    let survived = pushed(0.8);
    assert_ne!(survived.verdict, Verdict::Falls, "{:?}", survived.failures);
    let fell = pushed(1.2);
    assert_eq!(fell.verdict, Verdict::Falls, "{:?}", fell.failures);
    // Pushed to the right: the pelvis moved right of the plan before it fell.
    let last = fell.samples.last().unwrap();
    assert!(
        last.pelvis_m[1] < fell.planned_pelvis_m[1],
        "{:?}",
        last.pelvis_m
    );
    // sim.json says what the robot was pushed with.
    let json: serde_json::Value =
        serde_json::from_str(&physics::sim_json(&walk.plan, &fell)).unwrap();
    assert_eq!(
        json["pushes"],
        serde_json::json!([{"t_s": 3.0, "axis": "-y", "impulse_ns": 1.2 * OPEN_LOOP_MINUS_Y_NS}])
    );
}
