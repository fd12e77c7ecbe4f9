//! The browser binding, run in headless Chromium by wasm-bindgen-test:
//! `CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner cargo test -p zmpwalk-web --target
//! wasm32-unknown-unknown --test web`. Each exported function is called as the page calls it and
//! its numbers are compared with the core's, computed in the same test; the typed arrays'
//! layout is checked against the column names. Natively this file compiles to nothing.
#![cfg(target_arch = "wasm32")]

use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;
use zmpwalk::error::WalkError;
use zmpwalk::export::{Exports, File};
use zmpwalk::footsteps::{self, Direction, Turn};
use zmpwalk::frontier::{self, Bracket, Probe, Trial};
use zmpwalk::plan::ControllerKind;
use zmpwalk::robot::Masses;
use zmpwalk::scene::{self, FIGURE_POINTS};
use zmpwalk::servo::Preset;
use zmpwalk::setting::Schema;
use zmpwalk::table::JointTable;
use zmpwalk::verify::Verdict;
use zmpwalk::{Plan, PlanError};
use zmpwalk_web::{self as wasm, PlannedWalk};

wasm_bindgen_test_configure!(run_in_browser);

fn get(obj: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(obj, &key.into()).unwrap()
}

fn number(obj: &JsValue, key: &str) -> f64 {
    get(obj, key)
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number"))
}

/// The value of a summary row ([`zmpwalk::summary::rows`]) by its key (`verdict`).
fn row_value(walk: &PlannedWalk, key: &str) -> String {
    js_sys::Array::from(&get(&walk.summary().unwrap(), "rows"))
        .iter()
        .find(|r| get(r, "key").as_string().as_deref() == Some(key))
        .and_then(|r| get(&r, "value").as_string())
        .unwrap_or_else(|| panic!("no summary row {key}"))
}

/// The strings of a JS array of strings.
fn strings(array: js_sys::Array) -> Vec<String> {
    array.iter().filter_map(|v| v.as_string()).collect()
}

fn default_walk() -> PlannedWalk {
    wasm::plan_walk(&wasm::default_plan_json()).unwrap()
}

/// The plan refused by the binding: its error's message and footprint property.
fn refused(json: &str) -> (String, JsValue) {
    let error = match wasm::plan_walk(json) {
        Ok(_) => panic!("plan must be refused"),
        Err(e) => e,
    };
    assert_eq!(String::from(error.name()), "PlanError");
    (String::from(error.message()), get(&error, "footprint"))
}

#[wasm_bindgen_test]
fn default_plan_is_the_core_default() {
    assert_eq!(
        Plan::from_json(&wasm::default_plan_json()).unwrap(),
        Plan::default()
    );
}

#[wasm_bindgen_test]
fn table_is_the_core_joint_table_bit_for_bit() {
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let table = JointTable::new(&walk);
    let planned = default_walk();
    let data = planned.table();
    let width = table.width();
    assert_eq!(data.len(), table.len() * width);
    assert_eq!(data, table.data);
    assert_eq!(strings(planned.table_columns()), table.columns());
    // Row-major: row k starts with t = k · export_period.
    for (k, row) in data.chunks_exact(width).enumerate().step_by(50) {
        assert!(
            (row[0] - k as f64 * 0.01).abs() < 1e-9,
            "row {k}: t {}",
            row[0]
        );
    }
}

#[wasm_bindgen_test]
fn summary_carries_the_core_metrics() {
    let m = zmpwalk::plan(&Plan::default()).unwrap().metrics;
    let s = default_walk().summary().unwrap();
    assert_eq!(number(&s, "duration_s"), m.duration_s);
    assert_eq!(number(&s, "samples"), m.samples as f64);
    assert_eq!(number(&s, "export_samples"), m.export_samples as f64);
    assert_eq!(number(&s, "steps"), footsteps::steps_of(11) as f64);
    assert_eq!(number(&s, "min_support_margin_m"), m.min_support_margin_m);
    let err = js_sys::Array::from(&get(&s, "max_zmp_error_m"));
    assert_eq!(err.get(0).as_f64().unwrap(), m.max_zmp_error_m[0]);
    assert_eq!(err.get(1).as_f64().unwrap(), m.max_zmp_error_m[1]);
    let speeds = js_sys::Array::from(&get(&s, "peak_joint_speed_rad_s"));
    assert_eq!(speeds.length(), 10);
    for (i, v) in m.peak_joint_speed_rad_s.iter().enumerate() {
        assert_eq!(speeds.get(i as u32).as_f64().unwrap(), *v);
    }
    let ground = js_sys::Array::from(&get(&get(&s, "bounds"), "ground_m"));
    assert_eq!(ground.length(), 4);
}

/// The summary's rows are the core's ([`zmpwalk::summary::rows`]): key, value and mark, in order.
#[wasm_bindgen_test]
fn summary_rows_are_the_cores_rows() {
    let walk = default_walk();
    let planned = zmpwalk::plan(&Plan::default()).unwrap();
    let rows = js_sys::Array::from(&get(&walk.summary().unwrap(), "rows"));
    let core = zmpwalk::summary::rows(&planned);
    assert_eq!(rows.length() as usize, core.len());
    for (row, want) in rows.iter().zip(&core) {
        let want = serde_json::to_value(want).unwrap();
        assert_eq!(get(&row, "key").as_string().unwrap(), want["key"]);
        assert_eq!(get(&row, "value").as_string().unwrap(), want["value"]);
        assert_eq!(
            get(&row, "mark").as_string(),
            want["mark"].as_str().map(String::from)
        );
    }
    assert_eq!(row_value(&walk, "footprints"), "11 (9 steps)");
    assert_eq!(row_value(&walk, "controller"), "look-ahead, preview");
}

#[wasm_bindgen_test]
fn figure_margins_phases_and_polygons_have_their_documented_layout() {
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let planned = default_walk();
    let rows = walk.metrics.export_samples;
    let figure = planned.figure();
    assert_eq!(strings(wasm::figure_points()), FIGURE_POINTS);
    assert_eq!(figure.len(), rows * 3 * FIGURE_POINTS.len());
    assert_eq!(figure, scene::figure_rows(&walk));
    let indices: Vec<usize> = walk.export_indices().collect();
    let margins = planned.margins();
    let phases = planned.phases();
    assert_eq!(margins.len(), rows);
    assert_eq!(phases.len(), rows);
    for (r, &k) in indices.iter().enumerate() {
        assert_eq!(margins[r], walk.support_margin_m[k]);
        assert_eq!(phases[r] as usize, walk.phase[k]);
    }
    let polygons = planned.support_polygons();
    let phase_count = walk.timeline.phases.len();
    assert_eq!(polygons.len(), phase_count * 19);
    for (row, (phase, poly)) in polygons
        .chunks_exact(19)
        .zip(walk.timeline.phases.iter().zip(&walk.support))
    {
        assert_eq!([row[0], row[1]], [phase.start_s, phase.end_s]);
        let n = row[2] as usize;
        assert_eq!(n, poly.vertices().len());
        for (i, v) in poly.vertices().iter().enumerate() {
            assert_eq!([row[3 + 2 * i], row[4 + 2 * i]], *v);
        }
    }
}

/// The files themselves come from the physics module (the page's end-to-end tests check
/// their bytes); this module names them and gives the plan back.
#[wasm_bindgen_test]
fn export_file_names_are_the_cli_files_and_the_plan_comes_back() {
    assert_eq!(
        strings(wasm::export_file_names()),
        File::ALL.map(File::name)
    );
    assert_eq!(default_walk().plan_json(), Plan::default().to_json());
}

#[wasm_bindgen_test]
fn crossed_feet_name_the_footprint() {
    let mut plan = Plan::default();
    plan.footprints[3].y_m = -0.06;
    let expected = plan.validate().unwrap_err();
    let (message, footprint) = refused(&plan.to_json());
    assert_eq!(message, expected.to_string());
    assert_eq!(footprint.as_f64(), Some(3.0));
}

#[wasm_bindgen_test]
fn unreachable_step_names_the_footprint() {
    let mut plan = Plan::default();
    plan.footprints[2].x_m = 0.25;
    let expected = zmpwalk::plan(&plan).unwrap_err();
    assert!(matches!(
        expected,
        PlanError::Walk(WalkError::Unreachable { .. })
    ));
    let (message, footprint) = refused(&plan.to_json());
    assert_eq!(message, expected.to_string());
    assert_eq!(footprint.as_f64(), Some(2.0));
}

#[wasm_bindgen_test]
fn bad_json_names_the_field_and_no_footprint() {
    let (message, footprint) = refused(r#"{"timing": {"dt_s": "fast"}}"#);
    assert!(message.starts_with("plan JSON: timing.dt_s:"), "{message}");
    assert!(footprint.is_undefined());
    let (message, _) = refused("{");
    assert!(message.contains("EOF"), "{message}");
}

#[wasm_bindgen_test]
fn errors_carry_the_field_path() {
    let field = |json: &str| match wasm::plan_walk(json) {
        Ok(_) => panic!("{json} must be refused"),
        Err(e) => get(&e, "field").as_string(),
    };
    assert_eq!(
        field(r#"{"timing": {"dt_s": "fast"}}"#).as_deref(),
        Some("timing.dt_s")
    );
    assert_eq!(
        field(r#"{"robot": {"shank_m": 0}}"#).as_deref(),
        Some("robot.shank_m")
    );
    assert_eq!(
        field(r#"{"robot": {"joint_limits_rad": {"knee": [1, 0]}}}"#).as_deref(),
        Some("robot.joint_limits_rad.knee")
    );
    let mut plan = Plan::default();
    plan.footprints[2].x_m = f64::NAN;
    let json = plan.to_json().replace("NaN", "null");
    assert!(field(&json).is_some());
}

#[wasm_bindgen_test]
fn schema_lists_every_setting_with_its_default() {
    let groups: js_sys::Array = wasm::plan_schema().unwrap().unchecked_into();
    let defaults: serde_json::Value = serde_json::from_str(&wasm::default_plan_json()).unwrap();
    let mut count = 0;
    for g in groups.iter() {
        let fields: js_sys::Array = get(&g, "fields").unchecked_into();
        for f in fields.iter() {
            let path = get(&f, "path").as_string().unwrap();
            let core = zmpwalk::plan::schema::field(&path).unwrap();
            assert_eq!(get(&f, "unit").as_string().unwrap(), core.unit);
            let default = path
                .split('.')
                .fold(&defaults, |v, k| match k.parse::<usize>() {
                    Ok(i) => &v[i],
                    Err(_) => &v[k],
                });
            let js = get(&f, "default");
            if core.optional {
                assert!(js.is_null(), "{path}");
                count += 1;
                continue;
            }
            match default {
                serde_json::Value::Number(n) => assert_eq!(js.as_f64(), n.as_f64(), "{path}"),
                serde_json::Value::Bool(b) => assert_eq!(js.as_bool(), Some(*b), "{path}"),
                serde_json::Value::String(s) => {
                    assert_eq!(js.as_string().as_ref(), Some(s), "{path}")
                }
                // A field the plan's JSON writes only away from its default (robot.hip_yaw, its
                // limits, the sections sim.imu and stabilizer): the default plan's value.
                serde_json::Value::Null => match Plan::default().value_at(&path) {
                    zmpwalk::setting::Value::Bool(b) => {
                        assert_eq!(js.as_bool(), Some(b), "{path}")
                    }
                    zmpwalk::setting::Value::Number(x) => {
                        assert_eq!(js.as_f64(), Some(x), "{path}")
                    }
                    zmpwalk::setting::Value::Integer(n) => {
                        assert_eq!(js.as_f64(), Some(n as f64), "{path}")
                    }
                    other => panic!("{path}: {other:?}"),
                },
                other => panic!("{path}: {other}"),
            }
            count += 1;
        }
    }
    assert_eq!(count, zmpwalk::plan::schema::FIELDS.len());
}

#[wasm_bindgen_test]
fn generator_returns_the_core_footprints() {
    let js = wasm::generate_footprints(4, 0.04, 0.09, "left").unwrap();
    let json = String::from(js_sys::JSON::stringify(&js).unwrap());
    // Read back as the page uses them: in a plan.
    let plan = Plan::from_json(&format!(r#"{{"footprints": {json}}}"#)).unwrap();
    assert_eq!(
        plan.footprints,
        footsteps::generate(4, 0.04, 0.09, Direction::Left)
    );
    let e = wasm::generate_footprints(4, 0.04, 0.09, "up").unwrap_err();
    assert!(String::from(e.message()).starts_with("direction:"));
    let e = wasm::generate_footprints(20_000, 0.04, 0.09, "forward").unwrap_err();
    assert_eq!(get(&e, "footprint"), JsValue::UNDEFINED);
    assert!(String::from(e.message()).contains("more than the 10000 a plan takes"));
}

/// The default plan with hip yaw, turning 90° left in place.
fn turn_in_place() -> Plan {
    let mut p = Plan::default();
    p.robot.hip_yaw = true;
    p.footprints =
        footsteps::turn_in_place(std::f64::consts::FRAC_PI_2, Turn::Left, 0.08, &p.robot).unwrap();
    p
}

#[wasm_bindgen_test]
fn turn_and_arc_generators_return_the_core_footprints_for_the_plans_robot() {
    let robot_plan = turn_in_place();
    let text = robot_plan.to_json();
    let read = |js: JsValue| {
        let json = String::from(js_sys::JSON::stringify(&js).unwrap());
        Plan::from_json(&format!(
            r#"{{"robot": {{"hip_yaw": true}}, "footprints": {json}}}"#
        ))
        .unwrap()
        .footprints
    };
    let js = wasm::turn_footprints(&text, std::f64::consts::FRAC_PI_2, "left", 0.08).unwrap();
    assert_eq!(read(js), robot_plan.footprints);
    let js = wasm::arc_footprints(&text, 10, 0.04, 0.3, "right", 0.08).unwrap();
    assert_eq!(
        read(js),
        footsteps::arc(10, 0.04, 0.3, Turn::Right, 0.08, &robot_plan.robot).unwrap()
    );
    // Bad input: a direction, an angle, a robot without hip yaw (its turned footprints are
    // refused, and the error names the footprint).
    let e = wasm::turn_footprints(&text, 1.0, "up", 0.08).unwrap_err();
    assert!(String::from(e.message()).starts_with("turn:"));
    let e = wasm::turn_footprints(&text, -1.0, "left", 0.08).unwrap_err();
    assert_eq!(get(&e, "field").as_string().unwrap(), "generator.angle_rad");
    let e = wasm::turn_footprints(&Plan::default().to_json(), 1.0, "left", 0.08).unwrap_err();
    assert_eq!(get(&e, "name").as_string().unwrap(), "PlanError");
    assert_eq!(number(&e, "footprint"), 2.0);
    assert!(String::from(e.message()).contains("needs hip yaw joints, and the robot has none"));
}

#[wasm_bindgen_test]
fn the_generator_takes_a_distance_and_says_what_it_walks() {
    // 6 steps of 5 cm forward go 25 cm; 30 cm takes 7 (issue 27).
    let d = wasm::generated_distance_m(6, 0.05, 0.08, "forward").unwrap();
    assert!((d - 0.25).abs() < 1e-12, "{d}");
    assert_eq!(
        wasm::steps_for_distance(0.3, 0.05, 0.08, "forward").unwrap(),
        vec![7.0, 0.3 / 6.0]
    );
    let e = wasm::steps_for_distance(0.0, 0.05, 0.08, "forward").unwrap_err();
    assert_eq!(get(&e, "name").as_string().unwrap(), "PlanError");
    assert_eq!(
        get(&e, "field").as_string().unwrap(),
        "generator.distance_m"
    );
    let e = wasm::generated_distance_m(6, 0.05, 0.08, "up").unwrap_err();
    assert!(String::from(e.message()).starts_with("direction:"));
    let walk = wasm::plan_walk(&Plan::default().to_json()).unwrap();
    let summary = walk.summary().unwrap();
    assert_eq!(
        get(&summary, "walked").as_string().unwrap(),
        "9 steps, 0.400 m in 7.500 s"
    );
    assert!((get(&summary, "walked_m").as_f64().unwrap() - 0.4).abs() < 1e-12);
}

#[wasm_bindgen_test]
fn the_verdict_and_the_flash_fit_are_the_cores_words() {
    let walk = wasm::plan_walk(&Plan::default().to_json()).unwrap();
    let planned = zmpwalk::plan(&Plan::default()).unwrap();
    assert_eq!(
        row_value(&walk, "verdict"),
        planned.verification.verdict.to_string()
    );
    assert_eq!(
        get(&walk.summary().unwrap(), "verdict_headline")
            .as_string()
            .unwrap(),
        "STABLE"
    );
    assert_eq!(
        get(&walk.summary().unwrap(), "flash_text")
            .as_string()
            .unwrap(),
        "Flash: fits the Arduino Uno (ATmega328P): the table takes 15020 of the 28160 bytes free"
    );
}

#[wasm_bindgen_test]
fn a_turn_is_planned_with_twelve_joints() {
    let plan = turn_in_place();
    let planned = wasm::plan_walk(&plan.to_json()).unwrap();
    let columns = strings(planned.table_columns());
    assert_eq!(columns.len(), 41);
    assert_eq!(columns[1], "r_hip_yaw_rad");
    let walk = zmpwalk::plan(&plan).unwrap();
    assert_eq!(planned.table(), JointTable::new(&walk).data);
    let s = planned.summary().unwrap();
    let speeds = js_sys::Array::from(&get(&s, "peak_joint_speed_rad_s"));
    assert_eq!(speeds.length(), 12);
    assert_eq!(
        number(&s, "fk_max_sole_error_rad"),
        walk.metrics.fk_max_sole_error_rad.unwrap()
    );
}

#[wasm_bindgen_test]
fn comparison_has_one_row_per_controller() {
    let plan = Plan::default();
    let rows = js_sys::Array::from(&wasm::compare_controllers(&plan.to_json()).unwrap());
    assert_eq!(rows.length(), 3);
    for (row, (kind, native)) in rows.iter().zip(zmpwalk::compare::compare(&plan)) {
        assert_eq!(get(&row, "controller").as_string().unwrap(), kind.name());
        let native = native.unwrap();
        let m = native.metrics;
        let v = native.verification;
        assert_eq!(number(&row, "multibody_margin_m"), v.multibody.min_margin_m);
        assert_eq!(get(&row, "stable").as_bool(), Some(v.verdict.is_stable()));
        let word = if v.verdict.is_stable() {
            "stable"
        } else {
            "UNSTABLE"
        };
        assert_eq!(
            get(&row, "verdict_text").as_string().unwrap(),
            format!("{word} ({:.1})", v.multibody.min_margin_m * 1e3)
        );
        assert_eq!(number(&row, "min_support_margin_m"), m.min_support_margin_m);
        let peak = m
            .peak_joint_speed_rad_s
            .iter()
            .fold(0.0f64, |a, b| a.max(*b));
        assert_eq!(number(&row, "peak_joint_speed_rad_s"), peak);
        assert_eq!(
            Some(number(&row, "worst_torque_ratio")),
            v.servo.worst_torque_ratio()
        );
        assert!(get(&row, "error").is_null());
    }
    assert!(wasm::compare_controllers(r#"{"footprints": []}"#).is_err());
}

#[wasm_bindgen_test]
fn sole_rectangles_and_axes_come_from_the_core() {
    let soles = wasm::sole_rectangles(&[0.0, -0.04, 0.0, 0.05, 0.04, 0.3], 0.09, 0.05);
    assert_eq!(soles.len(), 16);
    for (i, (centre, yaw)) in [([0.0, -0.04], 0.0), ([0.05, 0.04], 0.3)]
        .into_iter()
        .enumerate()
    {
        let corners: Vec<f64> = zmpwalk::footsteps::sole_corners(centre, yaw, 0.09, 0.05)
            .into_iter()
            .flatten()
            .collect();
        assert_eq!(soles[8 * i..8 * i + 8], corners[..]);
    }
    let axis = wasm::nice_axis(0.0, 7.5, 8);
    let a = scene::nice_axis(0.0, 7.5, 8);
    assert_eq!(axis, vec![a.min, a.max, a.step]);
}

#[wasm_bindgen_test]
fn errors_are_js_errors() {
    let e = match wasm::plan_walk("{\"format\": \"x\"}") {
        Ok(_) => panic!("refused"),
        Err(e) => e,
    };
    let value: JsValue = e.into();
    assert!(value.is_instance_of::<js_sys::Error>());
    assert!(value.dyn_ref::<js_sys::Error>().is_some());
}

#[wasm_bindgen_test]
fn read_number_is_the_cores_and_throws_its_refusal() {
    assert_eq!(wasm::read_number("10cm", "m").unwrap(), 0.1);
    assert_eq!(
        wasm::read_number("5°", "rad").unwrap(),
        zmpwalk::plan::schema::read_number("5°", "rad").unwrap()
    );
    assert_eq!(wasm::shown_number(0.05 + 0.05 + 0.05, "m"), "0.15");
    let e = wasm::read_number("10 kg", "m").unwrap_err();
    assert_eq!(String::from(e.name()), "TypedError");
    assert_eq!(
        String::from(e.message()),
        zmpwalk::plan::schema::read_number("10 kg", "m")
            .unwrap_err()
            .to_string()
    );
}

#[wasm_bindgen_test]
fn total_mass_is_the_core_sum_of_the_plans_masses() {
    let m = heavy_legs().robot.mass_kg;
    let js = js_sys::JSON::parse(&serde_json::to_string(&m).unwrap()).unwrap();
    let total = wasm::total_mass(js).unwrap();
    assert_eq!(number(&total, "kg"), m.total_kg());
    assert_eq!(get(&total, "shown").as_string().unwrap(), "2.400");
    // An absent mass is at its default, as in a plan.
    let total = wasm::total_mass(js_sys::JSON::parse(r#"{"pelvis": 1}"#).unwrap()).unwrap();
    let d = Masses::default();
    assert_eq!(number(&total, "kg"), 1.0 + 2.0 * (d.hip + d.knee + d.ankle));
}

/// The default walk with legs heavy enough to fail the verdict (user guide, "Will it stay up?"), on
/// ideal servos: its verdict is about the ZMP alone.
fn heavy_legs() -> Plan {
    let mut p = Plan::default();
    p.robot.mass_kg = Masses {
        pelvis: 0.6,
        hip: 0.1,
        knee: 0.4,
        ankle: 0.4,
    };
    p.robot.servo.preset = zmpwalk::servo::Preset::Ideal;
    p
}

/// Four steps (three strides and the closing step) of the default robot: a frontier search in a debug build stays quick.
fn short_plan() -> Plan {
    Plan {
        footprints: footsteps::generate(4, 0.05, 0.08, Direction::Forward),
        ..Plan::default()
    }
}

fn pair(obj: &JsValue, key: &str) -> [f64; 2] {
    let a = js_sys::Array::from(&get(obj, key));
    assert_eq!(a.length(), 2, "{key}");
    [a.get(0).as_f64().unwrap(), a.get(1).as_f64().unwrap()]
}

/// A plain object's multi-mass ZMP summary equals the core's.
fn assert_zmp_summary(js: &JsValue, core: &zmpwalk::verify::ZmpSummary) {
    assert_eq!(pair(js, "max_zmp_error_m"), core.max_zmp_error_m);
    assert_eq!(pair(js, "max_model_error_m"), core.max_model_error_m);
    assert_eq!(number(js, "min_margin_m"), core.min_margin_m);
    assert_eq!(number(js, "min_margin_t_s"), core.min_margin_t_s);
    assert_eq!(number(js, "min_normal_force_n"), core.min_normal_force_n);
}

#[wasm_bindgen_test]
fn verification_is_the_core_verification() {
    let mut corrected = heavy_legs();
    corrected.verify.multibody_correction = true;
    for plan in [Plan::default(), heavy_legs(), corrected] {
        let walk = zmpwalk::plan(&plan).unwrap();
        let core = &walk.verification;
        let planned = wasm::plan_walk(&plan.to_json()).unwrap();
        let v = planned.verification().unwrap();
        assert_eq!(number(&v, "min_margin_m"), core.min_margin_m);
        assert_zmp_summary(&get(&v, "multibody"), &core.multibody);
        match &core.verdict {
            Verdict::Stable => {
                assert_eq!(get(&v, "verdict").as_string().unwrap(), "stable");
                for key in ["first_failure", "cause_text", "failure_phase"] {
                    assert!(get(&v, key).is_undefined(), "{key}");
                }
            }
            Verdict::Unstable(f) => {
                assert_eq!(get(&v, "verdict").as_string().unwrap(), "unstable");
                let ff = get(&v, "first_failure");
                assert_eq!(get(&ff, "cause").as_string().unwrap(), "near_edge");
                assert_eq!(number(&ff, "t_s"), f.t_s);
                assert_eq!(number(&ff, "sample"), f.sample as f64);
                assert_eq!(number(&ff, "footprint"), f.footprint as f64);
                assert_eq!(get(&ff, "side").as_string().unwrap(), f.side.name());
                assert_eq!(number(&ff, "margin_m"), f.margin_m);
                assert_eq!(pair(&ff, "zmp_m"), f.zmp_m);
                assert_eq!(
                    row_value(&planned, "verdict"),
                    walk.verification.verdict.to_string()
                );
                assert_eq!(number(&v, "failure_phase"), walk.phase[f.sample] as f64);
            }
        }
        match &core.correction {
            None => assert!(get(&v, "correction").is_null()),
            Some(c) => {
                let js = get(&v, "correction");
                assert_eq!(number(&js, "passes"), f64::from(c.passes));
                assert_eq!(get(&js, "before_stable").as_bool(), Some(c.before_stable));
                assert_zmp_summary(&get(&js, "before"), &c.before);
                assert_zmp_summary(&get(&js, "after"), &c.after);
            }
        }
    }
    // The heavy legs fail, and the correction brings them back (user guide, Will it stay up?).
    let heavy = zmpwalk::plan(&heavy_legs()).unwrap();
    assert!(!heavy.verification.verdict.is_stable());
}

#[wasm_bindgen_test]
fn multibody_rows_are_the_core_multi_mass_zmp_at_the_export_samples() {
    let plan = heavy_legs();
    let walk = zmpwalk::plan(&plan).unwrap();
    let planned = wasm::plan_walk(&plan.to_json()).unwrap();
    let rows = planned.multibody();
    assert_eq!(rows.len(), 3 * walk.metrics.export_samples);
    for (row, k) in rows.chunks_exact(3).zip(walk.export_indices()) {
        let mb = &walk.multibody;
        assert_eq!(row, [mb.zmp_m[0][k], mb.zmp_m[1][k], mb.margin_m[k]]);
    }
    // The plots' ranges cover both margins and the required one.
    let bounds = get(&planned.summary().unwrap(), "bounds");
    let b = scene::Bounds::new(&walk);
    assert_eq!(pair(&bounds, "margin_m"), b.margin_m);
    assert_eq!(pair(&bounds, "x_m"), b.x_m);
    // The torque and speed plots' ranges: symmetric, over every peak and limit.
    let servo = &walk.verification.servo;
    for (key, range, values) in [
        (
            "torque_nm",
            b.torque_nm,
            servo
                .peak_torque_nm
                .iter()
                .chain(servo.usable_torque_nm.iter().flatten()),
        ),
        (
            "speed_rad_s",
            b.speed_rad_s,
            servo
                .peak_speed_rad_s
                .iter()
                .chain(servo.speed_limit_rad_s.iter().flatten()),
        ),
    ] {
        assert_eq!(pair(&bounds, key), range);
        assert_eq!(range[0], -range[1]);
        assert!(
            values
                .filter(|v| v.is_finite())
                .all(|v| v.abs() <= range[1]),
            "{key}"
        );
    }
}

/// A probe object equals the core's probe.
fn assert_probe(js: &JsValue, core: &Probe) {
    assert_eq!(number(js, "single_support_s"), core.single_support_s);
    assert_eq!(number(js, "double_support_s"), core.double_support_s);
    let result = get(js, "result").as_string().unwrap();
    match &core.trial {
        Trial::Stable { min_margin_m } => {
            assert_eq!(result, "stable");
            assert_eq!(number(js, "min_margin_m"), *min_margin_m);
        }
        Trial::Unstable {
            min_margin_m,
            first_failure_t_s,
            ..
        } => {
            assert_eq!(result, "unstable");
            assert_eq!(number(js, "min_margin_m"), *min_margin_m);
            assert_eq!(number(js, "first_failure_t_s"), *first_failure_t_s);
        }
        Trial::Refused { error } => {
            assert_eq!(result, "refused");
            assert_eq!(get(js, "error").as_string().unwrap(), *error);
        }
    }
}

#[wasm_bindgen_test]
fn frontier_rows_are_the_core_frontier() {
    let plan = short_plan();
    let bracket = Bracket::new(0.1, 0.6).unwrap();
    let core = frontier::frontier(&plan, bracket, |_, _| {}).unwrap();
    let rows = js_sys::Array::from(&wasm::frontier(&plan.to_json(), 0.1, 0.6, None).unwrap());
    assert_eq!(rows.length(), 3);
    for (row, f) in rows.iter().zip(&core) {
        assert_eq!(
            get(&row, "controller").as_string().unwrap(),
            f.controller.name()
        );
        assert_eq!(number(&row, "trials"), f.trials as f64);
        assert_eq!(get(&row, "note").as_string().unwrap(), f.outcome.note());
        match f.outcome.fastest() {
            Some(p) => assert_probe(&get(&row, "fastest"), p),
            None => assert!(get(&row, "fastest").is_null()),
        }
        match f.outcome.nearest_not_stable() {
            Some(p) => assert_probe(&get(&row, "nearest_not_stable"), p),
            None => assert!(get(&row, "nearest_not_stable").is_null()),
        }
    }
    // lq_servo finds nothing at these speeds; exact does.
    assert!(get(&rows.get(0), "fastest").is_null());
    assert!(!get(&rows.get(2), "fastest").is_null());
    assert_eq!(
        wasm::frontier_bracket(),
        frontier::DEFAULT_BRACKET_S.to_vec()
    );
}

/// The error `frontier` or `frontier_plan` threw: its name, message and footprint property.
fn thrown(e: impl Into<JsValue>) -> (String, String, JsValue) {
    let e: js_sys::Error = e.into().unchecked_into();
    let footprint = get(&e, "footprint");
    (String::from(e.name()), String::from(e.message()), footprint)
}

#[wasm_bindgen_test]
fn frontier_reports_each_trial_as_the_core_judges_it() {
    let plan = short_plan();
    let bracket = Bracket::new(0.1, 0.6).unwrap();
    let mut core = Vec::new();
    let rows = frontier::frontier(&plan, bracket, |kind, probe| {
        core.push((kind, probe.clone()))
    })
    .unwrap();
    let seen = Rc::new(RefCell::new(Vec::new()));
    let sink = seen.clone();
    let on_trial = Closure::<dyn FnMut(JsValue)>::new(move |p| sink.borrow_mut().push(p));
    wasm::frontier(
        &plan.to_json(),
        0.1,
        0.6,
        Some(on_trial.as_ref().clone().unchecked_into()),
    )
    .unwrap();
    let seen = seen.borrow();
    assert_eq!(seen.len(), core.len());
    assert_eq!(core.len(), rows.iter().map(|f| f.trials).sum::<usize>());
    let mut trial = 0;
    for (i, (p, (kind, probe))) in seen.iter().zip(&core).enumerate() {
        let index = ControllerKind::ALL.iter().position(|k| k == kind).unwrap();
        trial = if i > 0 && core[i - 1].0 == *kind {
            trial + 1
        } else {
            1
        };
        assert_eq!(get(p, "controller").as_string().unwrap(), kind.name());
        assert_eq!(number(p, "index"), index as f64);
        assert_eq!(number(p, "controllers"), ControllerKind::ALL.len() as f64);
        assert_eq!(number(p, "trial"), trial as f64);
        assert_eq!(number(p, "trials_max"), bracket.max_trials() as f64);
        assert!(trial <= bracket.max_trials());
        assert_probe(&get(p, "probe"), probe);
    }
    // An exception thrown by the callback ends the search with that exception.
    let stop = Closure::<dyn FnMut(JsValue) -> Result<(), JsValue>>::new(|_| {
        Err(JsValue::from_str("stop"))
    });
    let e = wasm::frontier(
        &plan.to_json(),
        0.1,
        0.6,
        Some(stop.as_ref().clone().unchecked_into()),
    )
    .unwrap_err();
    assert_eq!(e.as_string().as_deref(), Some("stop"));
}

#[wasm_bindgen_test]
fn frontier_refuses_a_bad_bracket_or_plan() {
    let json = short_plan().to_json();
    let (name, message, _) = thrown(wasm::frontier(&json, 0.5, 0.2, None).unwrap_err());
    assert_eq!(name, "PlanError");
    assert_eq!(message, Bracket::new(0.5, 0.2).unwrap_err().to_string());
    let (_, message, _) = thrown(wasm::frontier(&json, f64::NAN, 1.0, None).unwrap_err());
    assert!(message.contains("frontier.min_s"), "{message}");
    let (name, message, _) = thrown(wasm::frontier("{\"timing\": 1}", 0.1, 0.6, None).unwrap_err());
    assert_eq!(name, "PlanError");
    assert!(message.starts_with("plan JSON: timing:"), "{message}");
    let mut crossed = Plan::default();
    crossed.footprints[3].y_m = -0.06;
    let (_, message, footprint) =
        thrown(wasm::frontier(&crossed.to_json(), 0.1, 0.6, None).unwrap_err());
    assert_eq!(message, crossed.validate().unwrap_err().to_string());
    assert_eq!(footprint.as_f64(), Some(3.0));
}

#[wasm_bindgen_test]
fn frontier_plan_is_the_core_candidate() {
    let mut plan = Plan::default();
    plan.footprints[4].single_support_s = Some(0.8);
    let json = wasm::frontier_plan(&plan.to_json(), "exact", 0.25).unwrap();
    let expected = frontier::candidate(&plan, ControllerKind::Exact, 0.25);
    assert_eq!(json, expected.to_json());
    let applied = Plan::from_json(&json).unwrap();
    assert_eq!(applied.controller.kind, ControllerKind::Exact);
    assert_eq!(applied.timing.single_support_s, 0.25);
    assert_eq!(applied.footprints[4].single_support_s, Some(0.4));
    // The page's plan goes back in as it came out.
    assert_eq!(
        wasm::plan_walk(&json).unwrap().plan_json(),
        expected.to_json()
    );
}

#[wasm_bindgen_test]
fn frontier_plan_refuses_bad_input() {
    let json = Plan::default().to_json();
    let (name, message, _) = thrown(wasm::frontier_plan(&json, "fastest", 0.2).unwrap_err());
    assert_eq!(name, "Error");
    assert!(
        message.starts_with("controller: unknown variant `fastest`"),
        "{message}"
    );
    // A time that makes no plan is the plan's own error, never a NaN in the JSON.
    for s in [f64::NAN, 0.0, -0.1] {
        let expected = frontier::candidate(&Plan::default(), ControllerKind::Preview, s)
            .validate()
            .unwrap_err();
        let (name, message, _) = thrown(wasm::frontier_plan(&json, "preview", s).unwrap_err());
        assert_eq!(name, "PlanError");
        assert_eq!(message, expected.to_string());
    }
    let mut crossed = Plan::default();
    crossed.footprints[3].y_m = -0.06;
    let (_, _, footprint) =
        thrown(wasm::frontier_plan(&crossed.to_json(), "exact", 0.2).unwrap_err());
    assert_eq!(footprint.as_f64(), Some(3.0));
}

#[wasm_bindgen_test]
fn servo_preset_is_the_core_preset() {
    for preset in Preset::ALL {
        let js = wasm::servo_preset(preset.name()).unwrap();
        let p = preset.params();
        let fields = [
            ("stall_torque_nm", p.stall_torque_nm),
            ("no_load_speed_rad_s", p.no_load_speed_rad_s),
            ("rotor_inertia_kg_m2", p.rotor_inertia_kg_m2),
            ("stiffness_nm_per_rad", p.stiffness_nm_per_rad),
            ("damping_nm_s_per_rad", p.damping_nm_s_per_rad),
            ("backlash_rad", p.backlash_rad),
            ("coulomb_friction_nm", p.coulomb_friction_nm),
            ("command_delay_s", p.command_delay_s),
        ];
        for (key, value) in fields {
            // No limit (ideal) is null, never Infinity.
            if value.is_finite() {
                assert_eq!(number(&js, key), value, "{} {key}", preset.name());
            } else {
                assert!(get(&js, key).is_null(), "{} {key}", preset.name());
            }
        }
    }
    let e = wasm::servo_preset("sg91").unwrap_err();
    assert!(
        String::from(e.message()).starts_with("robot.servo.preset: unknown variant `sg91`"),
        "{}",
        String::from(e.message())
    );
}

/// The default robot, ZMP-stable, too heavy for AX-12A servos (user guide, "Can the servos carry
/// it?").
fn overloaded_servos() -> Plan {
    let mut p = Plan::default();
    p.robot.mass_kg.pelvis = 2.8;
    p.robot.servo.preset = Preset::DynamixelAx12a;
    p
}

#[wasm_bindgen_test]
fn loads_are_loads_csv_with_the_speed_line() {
    let mut ideal = Plan::default();
    ideal.robot.servo.preset = Preset::Ideal;
    for plan in [Plan::default(), overloaded_servos(), ideal, turn_in_place()] {
        let walk = zmpwalk::plan(&plan).unwrap();
        let planned = wasm::plan_walk(&plan.to_json()).unwrap();
        let loads = planned.loads();
        let n = plan.robot.joints().count();
        assert_eq!(loads.len(), walk.metrics.export_samples * 3 * n);
        // The first 2n values of a row are loads.csv's columns after t_s, to the printed digit.
        let table = JointTable::new(&walk);
        let csv = Exports::new(&walk, &table).unwrap().file(File::LoadsCsv);
        let params = plan.robot.servo.params(plan.robot.joints());
        for ((row, k), line) in loads
            .chunks_exact(3 * n)
            .zip(walk.export_indices())
            .zip(csv.lines().skip(1))
        {
            assert_eq!(row[..n], walk.loads.torque_nm[k][..]);
            assert_eq!(row[n..2 * n], walk.loads.speed_rad_s[k][..]);
            let printed: Vec<f64> = line
                .split(',')
                .skip(1)
                .map(|v| v.parse().unwrap())
                .collect();
            for (a, b) in row[..2 * n].iter().zip(&printed) {
                assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{a} vs {b}");
            }
            for j in 0..n {
                let limit = params[j].speed_limit_rad_s(row[j]);
                assert_eq!(row[2 * n + j], limit);
                assert_eq!(
                    limit.is_infinite(),
                    plan.robot.servo.preset == Preset::Ideal
                );
            }
        }
    }
}

#[wasm_bindgen_test]
fn a_servo_failure_names_its_joint_and_the_joints_come_worst_first() {
    let plan = overloaded_servos();
    let walk = zmpwalk::plan(&plan).unwrap();
    let Verdict::Unstable(f) = &walk.verification.verdict else {
        panic!("the AX-12A cannot carry 2.8 kg")
    };
    let o = f.servo.expect("a servo failure");
    let planned = wasm::plan_walk(&plan.to_json()).unwrap();
    let v = planned.verification().unwrap();
    let ff = get(&v, "first_failure");
    assert_eq!(get(&ff, "cause").as_string().unwrap(), f.cause.name());
    assert_eq!(get(&ff, "joint").as_string().unwrap(), o.joint);
    assert_eq!(number(&ff, "torque_nm"), o.torque_nm);
    assert_eq!(number(&ff, "speed_rad_s"), o.speed_rad_s);
    assert_eq!(
        row_value(&planned, "verdict"),
        walk.verification.verdict.to_string()
    );
    let s = &walk.verification.servo;
    let rows = js_sys::Array::from(&get(&v, "servo_worst_first"));
    assert_eq!(rows.length(), 10);
    for (row, j) in rows.iter().zip(s.worst_first()) {
        assert_eq!(
            get(&row, "joint").as_string().unwrap(),
            plan.robot.joints().names()[j]
        );
        assert_eq!(number(&row, "peak_torque_nm"), s.peak_torque_nm[j]);
        assert_eq!(number(&row, "rms_torque_nm"), s.rms_torque_nm[j]);
        assert_eq!(
            Some(number(&row, "usable_torque_nm")),
            s.usable_torque_nm[j]
        );
        assert_eq!(Some(number(&row, "torque_ratio")), s.torque_ratio(j));
        assert_eq!(number(&row, "peak_speed_rad_s"), s.peak_speed_rad_s[j]);
        assert_eq!(
            Some(number(&row, "speed_limit_rad_s")),
            s.speed_limit_rad_s[j]
        );
        assert_eq!(Some(number(&row, "speed_ratio")), s.speed_ratio(j));
    }
    // The worst joint is over its limit; an ideal servo has no limits and no ratios.
    let worst = s.worst_first()[0];
    assert!(s.load_ratios()[worst] > 1.0);
    let mut ideal = plan;
    ideal.robot.servo.preset = Preset::Ideal;
    let v = wasm::plan_walk(&ideal.to_json())
        .unwrap()
        .verification()
        .unwrap();
    let first = js_sys::Array::from(&get(&v, "servo_worst_first")).get(0);
    for key in [
        "usable_torque_nm",
        "torque_ratio",
        "speed_limit_rad_s",
        "speed_ratio",
    ] {
        assert!(get(&first, key).is_null(), "{key}");
    }
}

// ---- step 4: the calibration check, the export's refusal, the firmware bundle ----

/// The default plan with the `servo` format and `edit`, planned by the binding.
fn servo_walk(edit: impl FnOnce(&mut Plan)) -> (Plan, PlannedWalk) {
    let mut plan = Plan::default();
    plan.export.format = zmpwalk::plan::ExportFormat::Servo;
    edit(&mut plan);
    let planned = wasm::plan_walk(&plan.to_json()).unwrap();
    (plan, planned)
}

#[wasm_bindgen_test]
fn calibration_rows_are_the_core_servo_ranges() {
    let (plan, planned) = servo_walk(|p| {
        *p.export.servo.joints.get_mut("r_knee").unwrap() = Some(zmpwalk::plan::ServoOverride {
            zero: Some(1800.0),
            ..Default::default()
        })
    });
    let table = JointTable::new(&zmpwalk::plan(&plan).unwrap());
    let ranges = zmpwalk::export::firmware::servo_ranges(&plan.export.servo, &table);
    let rows = planned.calibration();
    assert_eq!(rows.len(), 10 * 10);
    for ((row, r), m) in rows
        .chunks_exact(10)
        .zip(&ranges)
        .zip(&plan.export.servo.maps(plan.robot.joints()))
    {
        assert_eq!(
            row,
            [
                r.lowest,
                r.lowest_t_s,
                r.highest,
                r.highest_t_s,
                r.min as f64,
                r.max as f64,
                f64::from(u8::from(r.lowest_fits)),
                f64::from(u8::from(r.highest_fits)),
                m.zero,
                f64::from(m.sign),
            ]
        );
    }
    // The knee's row says its highest command fails, as the core's export refuses it.
    assert_eq!(rows[2 * 10 + 7], 0.0);
    let error = planned.export_error().expect("the export is refused");
    assert_eq!(String::from(error.name()), "PlanError");
    let core = Exports::new(&zmpwalk::plan(&plan).unwrap(), &table).unwrap_err();
    assert_eq!(String::from(error.message()), core.to_string());
    assert_eq!(get(&error, "field").as_string().unwrap(), "export.format");
    // Without the override nothing is refused.
    assert!(servo_walk(|_| {}).1.export_error().is_none());
}

#[wasm_bindgen_test]
fn firmware_examples_are_the_boards_and_exports_are_refused_by_field() {
    let mut plan = Plan::default();
    plan.export.board = zmpwalk::plan::BoardKind::GenericC;
    let planned = wasm::plan_walk(&plan.to_json()).unwrap();
    assert_eq!(
        strings(planned.firmware_examples()),
        zmpwalk::export::bundle::examples(plan.export.board)
            .paths()
            .collect::<Vec<_>>()
    );
    // Dynamixel servos for the Arduino sketch: refused, naming the preset's field.
    let (_, dynamixel) =
        servo_walk(|p| p.export.servo.preset = zmpwalk::plan::ServoPreset::DynamixelX);
    let e = dynamixel.export_error().expect("refused");
    assert_eq!(get(&e, "field").as_string().unwrap(), "export.servo.preset");
    // The summary names the board's row of the flash fit (none for generic C).
    assert!(get(&planned.summary().unwrap(), "board_flash").is_null());
    assert_eq!(
        number(&default_walk().summary().unwrap(), "board_flash"),
        0.0
    );
}

#[wasm_bindgen_test]
fn page_texts_are_one_object_per_module_of_named_templates() {
    let texts = wasm::page_texts().unwrap();
    let groups: Vec<String> = js_sys::Object::keys(texts.unchecked_ref::<js_sys::Object>())
        .iter()
        .filter_map(|k| k.as_string())
        .collect();
    let mut expected = [
        "downloads",
        "legend",
        "figure",
        "plots",
        "export",
        "sim",
        "panels",
        "summary",
        "settings",
        "state",
        "start",
    ]
    .map(String::from)
    .to_vec();
    expected.sort();
    assert_eq!(groups, expected);
    for group in &groups {
        let words = get(&texts, group);
        for entry in js_sys::Object::entries(words.unchecked_ref::<js_sys::Object>()).iter() {
            let entry = entry.unchecked_into::<js_sys::Array>();
            let (name, text) = (
                entry.get(0).as_string().unwrap(),
                entry.get(1).as_string().unwrap(),
            );
            assert!(!text.trim().is_empty(), "{group}.{name} is empty");
            // Every brace opens a `{name}` placeholder the page fills (web/words.js fill).
            let mut rest = text.as_str();
            while let Some(open) = rest.find('{') {
                let close = rest[open..].find('}').map(|c| open + c);
                let close = close.unwrap_or_else(|| panic!("{group}.{name}: an unclosed {{"));
                let key = &rest[open + 1..close];
                assert!(
                    !key.is_empty() && key.chars().all(|c| c.is_ascii_lowercase() || c == '_'),
                    "{group}.{name}: {{{key}}} is no placeholder name"
                );
                rest = &rest[close + 1..];
            }
            assert!(!rest.contains('}'), "{group}.{name}: a stray }}");
        }
    }
    // A template as the page fills it.
    let sim = get(&texts, "sim");
    assert_eq!(
        get(&sim, "progress").as_string().unwrap(),
        "Simulating: {percent} % of the walk …"
    );
}

#[wasm_bindgen_test]
fn layout_is_the_arrays_real_shape() {
    let layout = wasm::layout().unwrap();
    let size = |key: &str| number(&layout, key) as usize;
    let names = |key: &str| strings(get(&layout, key).unchecked_into());
    let planned = default_walk();
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let rows = walk.metrics.export_samples;
    let joints = walk.plan.robot.joints().count();
    assert_eq!(
        planned.support_polygons().len(),
        walk.support.len() * size("polygon_stride")
    );
    assert_eq!(size("polygon_stride"), 3 + 2 * size("polygon_vertices"));
    let most = walk.support.iter().map(|p| p.vertices().len()).max();
    assert!(most.unwrap() <= size("polygon_vertices"));
    assert_eq!(
        names("multibody"),
        ["multibody_x_m", "multibody_y_m", "multibody_margin_m"]
    );
    let mb = planned.multibody();
    assert_eq!(mb.len(), rows * 3);
    // The margin column is the multi-mass margin of the first exported sample.
    assert_eq!(mb[2], walk.multibody.margin_m[0]);
    assert_eq!(planned.loads().len(), rows * names("loads").len() * joints);
    assert_eq!(
        planned.calibration().len(),
        joints * names("calibration").len()
    );
    assert_eq!(
        planned.figure().len(),
        rows * FIGURE_POINTS.len() * size("point")
    );
    let poses = [0.0, 0.05, 0.0, 0.1, -0.05, 0.3];
    assert_eq!(
        wasm::sole_rectangles(&poses, 0.1, 0.05).len(),
        poses.len() / size("pose") * size("sole_corners") * 2
    );
}

#[wasm_bindgen_test]
fn joint_words_are_the_cores_for_every_joint_name() {
    let names = strings(wasm::all_joint_names());
    let words = strings(wasm::all_joint_words());
    assert_eq!(names.len(), words.len());
    for (name, words) in names.iter().zip(&words) {
        assert_eq!(*words, zmpwalk::kinematics::joint_words(name));
    }
    assert_eq!(
        words[names.iter().position(|n| n == "r_knee").unwrap()],
        "right knee"
    );
}
