//! One test per bad-input path: each is a typed `PlanError` carrying the numbers that explain it,
//! and its message names the field or footprint.

use zmpwalk::error::{FieldPath, Holds, InputError, WalkError};
use zmpwalk::footsteps::MAX_FOOTPRINTS;
use zmpwalk::footsteps::{self, Footprint, Side};
use zmpwalk::plan::MAX_SAMPLES;
use zmpwalk::{Plan, PlanError};

mod edit;
use edit::{edited, parse_err};

fn plan_err(plan: &Plan) -> PlanError {
    zmpwalk::plan(plan).expect_err("plan must be refused")
}

#[test]
fn bad_json_syntax() {
    let e = parse_err("{\"robot\": {\"shank_m\": 0.1,, }}");
    assert!(
        matches!(e, PlanError::Input(InputError::Json { line: 1, .. })),
        "{e}"
    );
}

#[test]
fn truncated_json() {
    let text = Plan::default().to_json();
    let e = parse_err(&text[..text.len() / 2]);
    assert!(
        matches!(e, PlanError::Input(InputError::Json { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("EOF"), "{e}");
}

#[test]
fn unknown_field_is_named_with_its_path() {
    let e = parse_err(r#"{"robot": {"shin_m": 0.1}}"#);
    let msg = e.to_string();
    assert!(msg.contains("shin_m") && msg.contains("robot"), "{msg}");
}

#[test]
fn wrong_type_is_named_with_its_path() {
    let e = parse_err(r#"{"timing": {"dt_s": "fast"}}"#);
    match e {
        PlanError::Input(InputError::Json { path, .. }) => assert_eq!(path, "timing.dt_s"),
        other => panic!("{other}"),
    }
}

/// The path of a JSON error is the value serde_json was reading where it stopped, on any line.
#[test]
fn json_error_paths() {
    let cases = [
        // A value of the wrong type, read whole, on the third line.
        (
            "{\n  \"robot\": {\n    \"mass_kg\": {\"knee\": true}}}",
            "robot.mass_kg.knee",
            3,
        ),
        // A struct given as a number.
        (r#"{"timing": 5}"#, "timing", 1),
        // A footprint without `y_m` (refused at its closing brace).
        (
            r#"{"footprints": [{"side": "left", "x_m": 0, "y_m": 0}, {"side": "right", "x_m": 0}]}"#,
            "footprints[1]",
            1,
        ),
        // The second number of a pair; an unknown name.
        (
            r#"{"robot": {"joint_limits_rad": {"knee": [0, "a"]}}}"#,
            "robot.joint_limits_rad.knee[1]",
            1,
        ),
        (r#"{"controller": {"kind": "pid"}}"#, "controller.kind", 1),
        // A key read with its escapes (`shank_m`), then an unknown one with a newline, escaped.
        (
            "{\"robot\": {\"sh\\u0061nk_m\": 0.1, \"a\\nb\": 1}}",
            "robot.a\\nb",
            1,
        ),
    ];
    for (text, want, want_line) in cases {
        match parse_err(text) {
            PlanError::Input(InputError::Json { path, line, .. }) => {
                assert_eq!(path.to_string(), want, "{text}");
                assert_eq!(line, want_line, "{text}");
            }
            other => panic!("{text}: {other}"),
        }
    }
}

#[test]
fn wrong_format() {
    let e = parse_err(r#"{"format": "zmpwalk-plan/9"}"#);
    assert_eq!(
        e,
        PlanError::Input(InputError::Format {
            expected: "zmpwalk-plan/1",
            found: "zmpwalk-plan/9".into()
        })
    );
}

#[test]
fn out_of_range_number_in_json() {
    // JSON has no NaN or infinity; an overflowing literal is refused by the parser.
    let e = parse_err(r#"{"robot": {"shank_m": 1e999}}"#);
    assert!(
        matches!(e, PlanError::Input(InputError::Json { ref path, .. }) if path == "robot.shank_m"),
        "{e}"
    );
}

#[test]
fn non_finite_value() {
    let mut p = Plan::default();
    p.robot.foot_length_m = f64::NAN;
    let e = plan_err(&p);
    assert!(
        matches!(e, PlanError::Input(InputError::NotFinite { ref field, .. }) if field == "robot.foot_length_m"),
        "{e}"
    );
    let mut p = Plan::default();
    p.footprints[3].y_m = f64::INFINITY;
    let e = plan_err(&p);
    assert!(
        matches!(e, PlanError::Input(InputError::NotFinite { ref field, .. }) if field == "footprints[3].y_m"),
        "{e}"
    );
}

#[test]
fn zero_length() {
    let e = parse_err(&edited(|v| v["robot"]["shank_m"] = 0.0.into()));
    assert_eq!(
        e,
        PlanError::Input(InputError::NotPositive {
            field: "robot.shank_m".into(),
            value: 0.0
        })
    );
}

#[test]
fn negative_time() {
    let e = parse_err(&edited(|v| v["timing"]["single_support_s"] = (-0.5).into()));
    assert_eq!(
        e,
        PlanError::Input(InputError::NotPositive {
            field: "timing.single_support_s".into(),
            value: -0.5
        })
    );
}

#[test]
fn non_positive_footprint_timing() {
    let e = parse_err(&edited(|v| {
        v["footprints"][4]["double_support_s"] = 0.0.into()
    }));
    assert!(
        matches!(e, PlanError::Input(InputError::NotPositive { ref field, .. }) if field == "footprints[4].double_support_s"),
        "{e}"
    );
}

#[test]
fn negative_mass() {
    let e = parse_err(&edited(|v| v["robot"]["mass_kg"]["knee"] = (-0.1).into()));
    assert_eq!(
        e,
        PlanError::Input(InputError::Negative {
            field: "robot.mass_kg.knee".into(),
            value: -0.1
        })
    );
}

#[test]
fn zero_leg_mass_is_allowed_but_pelvis_mass_must_be_positive() {
    assert!(Plan::from_json(&edited(|v| v["robot"]["mass_kg"]["ankle"] = 0.0.into())).is_ok());
    let e = parse_err(&edited(|v| v["robot"]["mass_kg"]["pelvis"] = 0.0.into()));
    assert!(
        matches!(e, PlanError::Input(InputError::NotPositive { ref field, .. }) if field == "robot.mass_kg.pelvis"),
        "{e}"
    );
}

#[test]
fn pelvis_below_ankle() {
    let e = parse_err(&edited(|v| v["robot"]["com_height_m"] = 0.02.into()));
    assert!(
        matches!(e, PlanError::Input(InputError::ComBelowAnkle { .. })),
        "{e}"
    );
}

#[test]
fn empty_joint_range() {
    let e = parse_err(&edited(|v| {
        v["robot"]["joint_limits_rad"]["knee"] = serde_json::json!([1.0, 0.5])
    }));
    assert!(
        matches!(e, PlanError::Input(InputError::EmptyRange { ref field, .. }) if field == "robot.joint_limits_rad.knee"),
        "{e}"
    );
}

#[test]
fn preview_horizon_out_of_range() {
    let e = parse_err(&edited(|v| v["controller"]["preview_s"] = 60.0.into()));
    assert!(
        matches!(e, PlanError::Input(InputError::OutOfRange { ref field, value: 60.0, .. }) if field == "controller.preview_s"),
        "{e}"
    );
}

#[test]
fn too_many_samples() {
    let e = parse_err(&edited(|v| {
        v["timing"]["dt_s"] = 1e-6.into();
        v["timing"]["export_period_s"] = 1e-6.into();
    }));
    match e {
        PlanError::Input(InputError::TooManySamples { samples, limit, .. }) => {
            assert_eq!(limit, MAX_SAMPLES);
            assert!(samples > 7e6, "{samples}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn export_period_not_a_multiple_of_dt() {
    let e = parse_err(&edited(|v| v["timing"]["export_period_s"] = 0.0125.into()));
    assert_eq!(
        e,
        PlanError::Input(InputError::ExportPeriod {
            export_period_s: 0.0125,
            dt_s: 0.005
        })
    );
}

#[test]
fn fewer_than_two_footprints() {
    let e = parse_err(r#"{"footprints": [{"side": "right", "x_m": 0, "y_m": -0.04}]}"#);
    assert_eq!(
        e,
        PlanError::Input(InputError::TooFewFootprints { count: 1 })
    );
}

#[test]
fn too_many_footprints() {
    let p = Plan {
        footprints: (0..=MAX_FOOTPRINTS)
            .map(|i| {
                let side = if i % 2 == 0 { Side::Right } else { Side::Left };
                Footprint::new(side, 0.0, if i % 2 == 0 { -0.04 } else { 0.04 })
            })
            .collect(),
        ..Plan::default()
    };
    let e = plan_err(&p);
    assert_eq!(
        e,
        PlanError::Input(InputError::TooManyFootprints {
            count: MAX_FOOTPRINTS + 1,
            limit: MAX_FOOTPRINTS
        })
    );
}

#[test]
fn sides_not_alternating() {
    let e = parse_err(&edited(|v| v["footprints"][5]["side"] = "right".into()));
    assert_eq!(
        e,
        PlanError::Input(InputError::SidesNotAlternating {
            index: 5,
            previous: 4,
            side: "right"
        })
    );
}

#[test]
fn left_foot_not_left_of_right_foot() {
    let e = parse_err(&edited(|v| v["footprints"][3]["y_m"] = (-0.06).into()));
    match e {
        PlanError::Input(InputError::FeetCrossed { left, right, .. }) => {
            assert_eq!((left, right), (3, 2))
        }
        other => panic!("{other}"),
    }
}

#[test]
fn step_beyond_reach_names_footprint_time_and_distance() {
    let mut p = Plan::default();
    p.footprints[2].x_m = 0.25;
    let e = plan_err(&p);
    match e {
        PlanError::Walk(WalkError::Unreachable {
            footprint,
            t_s,
            distance_m,
            max_m,
            ..
        }) => {
            assert_eq!(footprint, 2);
            assert!(distance_m > max_m && (max_m - 0.2).abs() < 1e-12);
            assert!(t_s > 1.0 && t_s < 2.0, "{t_s}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn leg_too_short_for_the_pose() {
    // A pelvis so low that the ankle comes closer to the hip than |l1 − l2| as the robot stands:
    // the robot's sizes are at fault, not a footprint.
    let mut p = Plan::default();
    p.robot.shank_m = 0.05;
    p.robot.thigh_m = 0.2;
    p.robot.com_height_m = 0.1;
    let e = plan_err(&p);
    assert!(
        matches!(e, PlanError::Walk(WalkError::CannotStand { height_m, min_m, .. }) if height_m < min_m),
        "{e}"
    );
    assert_eq!(e.footprint(), None);
}

#[test]
fn com_height_beyond_the_legs_names_the_robot() {
    let mut p = Plan::default();
    p.robot.com_height_m = 0.5;
    let e = plan_err(&p);
    match &e {
        PlanError::Walk(WalkError::CannotStand {
            com_height_m,
            height_m,
            max_m,
            ..
        }) => {
            assert_eq!(*com_height_m, 0.5);
            assert!((max_m - (p.robot.thigh_m + p.robot.shank_m)).abs() < 1e-12);
            assert!((height_m - (0.5 - p.robot.ankle_height_m)).abs() < 1e-12);
        }
        other => panic!("{other}"),
    }
    assert_eq!(e.field().unwrap(), "robot.com_height_m");
    assert_eq!(e.footprint(), None);
    let msg = e.to_string();
    assert!(
        msg.starts_with("the robot cannot stand: at a pelvis height of 0.5 m")
            && msg.contains("(thigh 0.1 m, shank 0.1 m)")
            && !msg.contains("footprints"),
        "{msg}"
    );
}

#[test]
fn a_field_error_says_the_label_the_unit_and_the_range() {
    let e = parse_err(&edited(|v| v["robot"]["shank_m"] = 0.0.into()));
    assert_eq!(
        e.to_string(),
        "shank length (ankle to knee), l1 must be more than 0 m and at most 100 m, got 0"
    );
    let e = parse_err(&edited(|v| v["verify"]["correction_passes"] = 0.into()));
    assert_eq!(
        e.to_string(),
        "correction passes must be between 1 and 10, got 0"
    );
    // A field the schema does not list: the unit of its name.
    let e = parse_err(&edited(|v| {
        v["footprints"][3]["single_support_s"] = 0.0.into()
    }));
    assert_eq!(
        e.to_string(),
        "footprint 4, single support must be more than 0 s, got 0"
    );
}

#[test]
fn empty_number_is_said_in_words() {
    let e = parse_err(&edited(|v| v["robot"]["shank_m"] = serde_json::Value::Null));
    assert_eq!(
        e,
        PlanError::Input(InputError::Empty {
            field: "robot.shank_m".into(),
            holds: Holds::Number,
        })
    );
    assert_eq!(
        e.to_string(),
        "shank length (ankle to knee), l1 is empty; type a number, which must be more than 0 m and at most 100 m"
    );
}

/// A field that is not a number, left empty: the message says what it is (issue 27: the
/// footprints were "value is empty; type a number").
#[test]
fn empty_field_that_is_not_a_number_says_what_it_holds() {
    // (the field, its JSON pointer, what it holds, the words said)
    let cases: [(&str, &str, Holds, &str); 8] = [
        (
            "footprints",
            "/footprints",
            Holds::List,
            "it is a list of footprints, [{\"side\": \"left\", \"x_m\": 0, \"y_m\": 0.04}, …], at least 2",
        ),
        (
            "footprints[2]",
            "/footprints/2",
            Holds::Object,
            "it is a footprint, {\"side\": \"left\", \"x_m\": 0, \"y_m\": 0.04}",
        ),
        (
            "robot",
            "/robot",
            Holds::Object,
            "it is a group of settings, an object { … } (write {} for the defaults, or leave it out)",
        ),
        (
            "export.servo.joints",
            "/export/servo/joints",
            Holds::Object,
            "it is a group of settings",
        ),
        (
            "robot.joint_limits_rad.knee",
            "/robot/joint_limits_rad/knee",
            Holds::Pair,
            "it is a pair of numbers, [lower, upper]",
        ),
        (
            "verify.multibody_correction",
            "/verify/multibody_correction",
            Holds::Boolean,
            "it is true or false",
        ),
        (
            "controller.kind",
            "/controller/kind",
            Holds::Name,
            "it is one of the names \"lq_servo\", \"preview\", \"exact\"",
        ),
        (
            "footprints[1].side",
            "/footprints/1/side",
            Holds::Name,
            "it is one of the names \"left\", \"right\"",
        ),
    ];
    for (path, pointer, holds, words) in cases {
        let e = parse_err(&edited(|v| {
            *v.pointer_mut(pointer).unwrap() = serde_json::Value::Null
        }));
        match &e {
            PlanError::Input(InputError::Empty { field, holds: h }) => {
                assert_eq!((field.to_string().as_str(), *h), (path, holds), "{e}")
            }
            other => panic!("{path}: {other}"),
        }
        let msg = e.to_string();
        assert!(
            msg.contains(words) && !msg.contains("number,"),
            "{path}: {msg}"
        );
    }
    let e = parse_err(r#"{"format": null}"#);
    assert!(
        e.to_string().ends_with("it is the name \"zmpwalk-plan/1\""),
        "{e}"
    );
}

/// A plan is an object: any other JSON text is refused as such, before it is read (serde's
/// derived structs would read an array positionally), however deep it nests.
#[test]
fn a_plan_that_is_not_an_object() {
    let deep = format!("{}{}", "[".repeat(200_000), "]".repeat(200_000));
    for (text, found) in [
        (deep.as_str(), "a list"),
        (r#"["zmpwalk-plan/1"]"#, "a list"),
        ("\n 5", "a number"),
        (r#""plan""#, "a string"),
        ("null", "null"),
        ("true", "true or false"),
    ] {
        let e = parse_err(text);
        assert_eq!(
            e,
            PlanError::Input(InputError::NotAnObject { found }),
            "{text:.20}"
        );
        assert_eq!(
            e.to_string(),
            format!("plan JSON: a plan is a JSON object {{ … }}, and this text holds {found}")
        );
    }
    // Text that is not JSON, or is cut off, is serde_json's to place (line and column).
    for text in ["", "plan", "[1, 2", "\"abc"] {
        let e = parse_err(text);
        assert!(
            matches!(e, PlanError::Input(InputError::Json { .. })),
            "{text}: {e}"
        );
    }
    // Nested as deep inside a plan: serde_json's depth limit refuses it, without a stack overflow.
    let nested = format!(
        "{{\"robot\": {{\"shank_m\": {}{}}}}}",
        "[".repeat(200_000),
        "]".repeat(200_000)
    );
    let e = parse_err(&nested);
    assert!(
        matches!(e, PlanError::Input(InputError::Json { .. })),
        "{e}"
    );
}

/// A byte-order mark before the plan (Windows Notepad's UTF-8) is not part of the JSON.
#[test]
fn a_byte_order_mark_is_ignored() {
    let text = Plan::default().to_json();
    assert_eq!(
        Plan::from_json(&format!("\u{feff}{text}")).unwrap(),
        Plan::default()
    );
    // Only at the start: anywhere else it is a character that JSON does not allow there.
    let e = parse_err(&format!("{text}\u{feff}"));
    assert!(
        matches!(e, PlanError::Input(InputError::Json { .. })),
        "{e}"
    );
}

#[test]
fn joint_outside_its_limit() {
    let mut p = Plan::default();
    p.robot.joint_limits_rad.knee = [0.0, 1.0];
    let e = plan_err(&p);
    match e {
        PlanError::Walk(WalkError::JointLimit {
            joint,
            t_s,
            value_rad,
            max_rad,
            ..
        }) => {
            assert_eq!(joint, "r_knee");
            assert_eq!(t_s, 0.0);
            assert!(value_rad > max_rad);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn command_outside_its_limit() {
    // A servo so soft that its give under the standing load takes the command past the knee's
    // limit, while every planned angle is inside it: the command is refused, not clamped.
    let mut p = Plan::default();
    p.robot.servo.stiffness_nm_per_rad = Some(0.05);
    let e = plan_err(&p);
    let text = e.to_string();
    let field = e.field().map(|f| f.to_string());
    match e {
        PlanError::Walk(WalkError::CommandLimit {
            joint,
            t_s,
            value_rad,
            planned_rad,
            load_nm,
            min_rad,
            max_rad,
        }) => {
            assert!((min_rad..=max_rad).contains(&planned_rad), "{text}");
            assert!(!(min_rad..=max_rad).contains(&value_rad), "{text}");
            assert!(
                (value_rad - (planned_rad + load_nm / 0.05)).abs() < 1e-12,
                "{text}"
            );
            assert!(
                text.contains(&zmpwalk::kinematics::joint_words(joint))
                    && text.contains(&format!("{t_s:.3} s")),
                "{text}"
            );
            // The page outlines the joint's limit pair.
            let (_, limit) = joint.split_once('_').unwrap();
            assert_eq!(field, Some(format!("robot.joint_limits_rad.{limit}")));
        }
        other => panic!("{other}"),
    }
    // With the compensation off, the same robot plans (its commands are the planned angles).
    p.export.compensate_compliance = false;
    assert!(zmpwalk::plan(&p).is_ok());
}

#[test]
fn riccati_without_solution() {
    let mut p = Plan::default();
    p.controller.qe = 1e300;
    let e = plan_err(&p);
    assert!(
        matches!(
            e,
            PlanError::Walk(WalkError::RiccatiFailed {
                controller: "preview",
                ..
            })
        ),
        "{e}"
    );
}

#[test]
fn every_message_is_one_line() {
    let texts = [
        "{",
        r#"{"robot": {"x": 1}}"#,
        r#"{"format": "x"}"#,
        r#"{"footprints": []}"#,
    ];
    for t in texts {
        let msg = parse_err(t).to_string();
        assert!(!msg.contains('\n'), "{msg}");
    }
}

#[test]
fn physics_step_longer_than_a_millisecond() {
    let mut p = Plan::default();
    p.sim.dt_s = 0.002;
    let e = plan_err(&p);
    assert!(
        matches!(&e, PlanError::Input(InputError::OutOfRange { field, value, max, .. })
            if field == "sim.dt_s" && *value == 0.002 && *max == zmpwalk::plan::MAX_SIM_DT_S),
        "{e}"
    );
    assert!(e.to_string().contains("physics step"), "{e}");
}

#[test]
fn negative_servo_friction() {
    let mut p = Plan::default();
    p.robot.servo.coulomb_friction_nm = Some(-0.01);
    let e = plan_err(&p);
    assert_eq!(
        e,
        PlanError::Input(InputError::Negative {
            field: FieldPath::new("robot.servo.coulomb_friction_nm"),
            value: -0.01,
        })
    );
    assert!(e.to_string().starts_with("Coulomb friction must be"), "{e}");
}

#[test]
fn a_command_delay_above_its_most() {
    // One joint's override: that joint's field, with the range.
    let mut p = Plan::default();
    *p.robot.servo.joints.get_mut("r_ankle_roll").unwrap() = Some(zmpwalk::servo::Overrides {
        command_delay_s: Some(2.0),
        ..Default::default()
    });
    let e = plan_err(&p);
    assert_eq!(
        e,
        PlanError::Input(InputError::OutOfRange {
            field: FieldPath::new("robot.servo.joints.r_ankle_roll.command_delay_s"),
            value: 2.0,
            min: 0.0,
            max: zmpwalk::servo::MAX_COMMAND_DELAY_S,
        })
    );
    assert!(e.to_string().ends_with("between 0 s and 1 s, got 2"), "{e}");
}

#[test]
fn negative_floor_friction() {
    let mut p = Plan::default();
    p.sim.friction = -0.1;
    let e = plan_err(&p);
    assert!(
        matches!(&e, PlanError::Input(InputError::Negative { field, value })
            if field == "sim.friction" && *value == -0.1),
        "{e}"
    );
}

// ---- Turning (hip yaw, issue 15) ------------------------------------------------------------

/// The default plan with hip yaw joints, as JSON with one edit applied.
fn with_hip_yaw(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    edited(|v| {
        v["robot"]["hip_yaw"] = true.into();
        edit(v)
    })
}

#[test]
fn a_turned_footprint_needs_hip_yaw_joints() {
    let e = parse_err(&edited(|v| v["footprints"][4]["yaw_rad"] = 0.2.into()));
    assert_eq!(
        e,
        PlanError::Input(InputError::YawWithoutHipYaw {
            footprint: 4,
            yaw_rad: 0.2
        })
    );
    assert_eq!(e.footprint(), Some(4));
    assert_eq!(
        e.to_string(),
        "footprint 5: a heading of 0.2 rad turns the sole, which needs hip yaw joints, and the robot has none (without them, 10 joints, it cannot turn its feet)"
    );
    // With them the same footprint plans.
    let text = with_hip_yaw(|v| v["footprints"][4]["yaw_rad"] = 0.2.into());
    assert!(zmpwalk::plan(&Plan::from_json(&text).unwrap()).is_ok());
}

#[test]
fn a_heading_beyond_pi_is_out_of_range() {
    let e = parse_err(&with_hip_yaw(|v| {
        v["footprints"][3]["yaw_rad"] = 3.5.into()
    }));
    assert!(
        matches!(&e, PlanError::Input(InputError::OutOfRange { field, value, .. })
            if *field == FieldPath::footprint(3, "yaw_rad") && *value == 3.5),
        "{e}"
    );
}

#[test]
fn a_hip_yaw_override_on_a_robot_without_hip_yaw() {
    for path in ["robot", "export"] {
        let e = parse_err(&edited(|v| {
            v[path]["servo"]["joints"]["l_hip_yaw"] = serde_json::json!({});
        }));
        assert_eq!(
            e,
            PlanError::Input(InputError::AbsentJoint {
                field: FieldPath::new(path)
                    .key("servo")
                    .key("joints")
                    .key("l_hip_yaw"),
                joint: "l_hip_yaw"
            }),
            "{e}"
        );
    }
}

#[test]
fn soles_that_overlap_in_a_stance() {
    // Footprint 3 (left) turned by 1.4 rad (80°) beside footprint 2, 6 cm from it: the turned
    // sole reaches 0.045·sin 1.4 + 0.025·cos 1.4 = 4.87 cm below its centre, 1.37 cm into the
    // right sole (the depth is the smallest overlap over the four edge normals: at most that).
    let e = parse_err(&with_hip_yaw(|v| {
        v["footprints"][3] =
            serde_json::json!({"side": "left", "x_m": 0.05, "y_m": 0.02, "yaw_rad": 1.4});
    }));
    match &e {
        PlanError::Input(InputError::SolesOverlap { a, b, depth_m }) => {
            assert_eq!((*a, *b), (2, 3));
            let along_y = 0.045 * 1.4f64.sin() + 0.025 * 1.4f64.cos() - 0.035;
            assert!(
                *depth_m > 0.013 && *depth_m <= along_y + 1e-12,
                "{depth_m} {along_y}"
            );
        }
        other => panic!("{other}"),
    }
    assert_eq!(e.footprint(), Some(3));
    assert!(e.to_string().contains("the soles overlap by"), "{e}");
}

#[test]
fn a_swing_sole_that_passes_through_the_stance_sole() {
    // The right foot crosses behind the left one to land on its left side: each stance's soles
    // are apart (the robot with hip yaw has no "left of" rule), but the swing sole's straight
    // path from footprint 2 to 4 runs through footprint 3's sole.
    let e = parse_err(&with_hip_yaw(|v| {
        let f = v["footprints"].as_array_mut().unwrap();
        f.truncate(5);
        f[2] = serde_json::json!({"side": "right", "x_m": 0.05, "y_m": -0.04});
        f[3] = serde_json::json!({"side": "left", "x_m": 0.05, "y_m": 0.04});
        f[4] = serde_json::json!({"side": "right", "x_m": 0.05, "y_m": 0.12});
    }));
    match &e {
        PlanError::Input(InputError::SwingCollision {
            from,
            to,
            stance,
            depth_m,
            progress,
        }) => {
            assert_eq!((*from, *to, *stance), (2, 4, 3));
            // Halfway the two soles lie on each other: the deepest overlap is the sole's width.
            assert!((depth_m - 0.05).abs() < 1e-3, "{depth_m}");
            assert!((progress - 0.5).abs() < 0.01, "{progress}");
        }
        other => panic!("{other}"),
    }
    assert_eq!(e.footprint(), Some(4));
}

#[test]
fn a_stance_turned_beyond_the_hip_yaws_limit() {
    // 1.2 rad between footprints 2 and 3 turns each hip yaw by 0.6 rad, past ±0.5.
    let e = parse_err(&with_hip_yaw(|v| {
        v["robot"]["joint_limits_rad"]["hip_yaw"] = serde_json::json!([-0.5, 0.5]);
        v["footprints"][3]["yaw_rad"] = 1.2.into();
        v["footprints"][3]["y_m"] = 0.15.into();
    }));
    assert_eq!(
        e,
        PlanError::Input(InputError::HipYawLimit {
            footprint: 3,
            previous: 2,
            relative_rad: 1.2,
            min_rad: -0.5,
            max_rad: 0.5
        }),
        "{e}"
    );
    assert_eq!(e.field(), Some(FieldPath::footprint(3, "yaw_rad")));
}

#[test]
fn the_turn_generators_refuse_bad_numbers() {
    let robot = zmpwalk::robot::Robot {
        hip_yaw: true,
        ..Default::default()
    };
    let e = footsteps::turn_in_place(7.0, footsteps::Turn::Left, 0.08, &robot).unwrap_err();
    assert!(
        matches!(&e, InputError::OutOfRange { field, value: 7.0, .. } if field == "generator.angle_rad"),
        "{e}"
    );
    let e = footsteps::arc(4, 0.05, 0.0, footsteps::Turn::Left, 0.08, &robot).unwrap_err();
    assert!(
        matches!(&e, InputError::NotPositive { field, .. } if field == "generator.radius_m"),
        "{e}"
    );
    // Step width below the foot width: the stance's soles overlap at every number of steps.
    let e = footsteps::turn_in_place(1.0, footsteps::Turn::Right, 0.03, &robot).unwrap_err();
    assert!(
        matches!(e, InputError::SolesOverlap { a: 0, b: 1, .. }),
        "{e}"
    );
}
