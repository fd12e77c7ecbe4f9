//! The browser binding, run in headless Chromium by wasm-bindgen-test:
//! `CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner cargo test --target
//! wasm32-unknown-unknown --test web`. Each exported function is called as the page calls it and
//! its numbers are compared with the core's, computed in the same test; the typed arrays'
//! layout is checked against the column names. Natively this file compiles to nothing.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;
use zmpwalk::export::{Exports, File};
use zmpwalk::footsteps::{self, Direction, Footprint};
use zmpwalk::scene::{self, FIGURE_POINTS};
use zmpwalk::table::{COLUMNS, JointTable, WIDTH};
use zmpwalk::wasm::{self, PlannedWalk};
use zmpwalk::{Plan, PlanError};

wasm_bindgen_test_configure!(run_in_browser);

fn get(obj: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(obj, &key.into()).unwrap()
}

fn number(obj: &JsValue, key: &str) -> f64 {
    get(obj, key)
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number"))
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
    assert_eq!(data.len(), table.len() * WIDTH);
    assert_eq!(data, table.data);
    assert_eq!(wasm::table_columns(), COLUMNS.map(String::from).to_vec());
    // Row-major: row k starts with t = k · export_period.
    for (k, row) in data.chunks_exact(WIDTH).enumerate().step_by(50) {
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
    assert_eq!(number(&s, "footprints"), 11.0);
    assert_eq!(number(&s, "min_support_margin_m"), m.min_support_margin_m);
    assert_eq!(get(&s, "controller").as_string().unwrap(), "preview");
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

#[wasm_bindgen_test]
fn figure_margins_phases_and_polygons_have_their_documented_layout() {
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let planned = default_walk();
    let rows = walk.metrics.export_samples;
    let figure = planned.figure();
    assert_eq!(
        wasm::figure_points(),
        FIGURE_POINTS.map(String::from).to_vec()
    );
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
        .zip(scene::support_polygons(&walk))
    {
        assert_eq!([row[0], row[1]], [phase.start_s, phase.end_s]);
        let n = row[2] as usize;
        assert_eq!(n, poly.vertices().len());
        for (i, v) in poly.vertices().iter().enumerate() {
            assert_eq!([row[3 + 2 * i], row[4 + 2 * i]], *v);
        }
    }
}

#[wasm_bindgen_test]
fn export_files_are_the_cli_bytes() {
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let table = JointTable::new(&walk);
    let exports = Exports::new(&walk, &table).unwrap();
    let planned = default_walk();
    let names = wasm::export_file_names();
    assert_eq!(names.len(), File::ALL.len());
    for (name, file) in names.iter().zip(File::ALL) {
        assert_eq!(planned.export_file(name).unwrap(), exports.file(file));
    }
    assert!(planned.export_file("gait.c").is_err());
    assert_eq!(planned.plan_json(), Plan::default().to_json());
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
    assert!(matches!(expected, PlanError::Unreachable { .. }));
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
fn generator_returns_the_core_footprints() {
    let js = wasm::generate_footprints(4, 0.04, 0.09, "left").unwrap();
    let got: Vec<Footprint> = serde_wasm_bindgen::from_value(js).unwrap();
    assert_eq!(got, footsteps::generate(4, 0.04, 0.09, Direction::Left));
    let e = wasm::generate_footprints(4, 0.04, 0.09, "up").unwrap_err();
    assert!(String::from(e.message()).starts_with("direction:"));
    let e = wasm::generate_footprints(20_000, 0.04, 0.09, "forward").unwrap_err();
    assert_eq!(get(&e, "footprint"), JsValue::UNDEFINED);
    assert!(String::from(e.message()).contains("limit is 10000"));
}

#[wasm_bindgen_test]
fn comparison_has_one_row_per_controller() {
    let plan = Plan::default();
    let rows = js_sys::Array::from(&wasm::compare_controllers(&plan.to_json()).unwrap());
    assert_eq!(rows.length(), 3);
    for (row, (kind, metrics)) in rows.iter().zip(zmpwalk::walk::compare(&plan)) {
        assert_eq!(get(&row, "controller").as_string().unwrap(), kind.name());
        let m = metrics.unwrap();
        assert_eq!(number(&row, "min_support_margin_m"), m.min_support_margin_m);
        let peak = m
            .peak_joint_speed_rad_s
            .iter()
            .fold(0.0f64, |a, b| a.max(*b));
        assert_eq!(number(&row, "peak_joint_speed_rad_s"), peak);
        assert!(get(&row, "error").is_null());
    }
    assert!(wasm::compare_controllers(r#"{"footprints": []}"#).is_err());
}

#[wasm_bindgen_test]
fn sole_rectangles_and_axes_come_from_the_core() {
    let soles = wasm::sole_rectangles(&[0.0, -0.04, 0.05, 0.04], 0.09, 0.05);
    assert_eq!(soles.len(), 16);
    let first: Vec<f64> = zmpwalk::support::sole_corners([0.0, -0.04], 0.09, 0.05)
        .into_iter()
        .flatten()
        .collect();
    assert_eq!(soles[..8], first[..]);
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
