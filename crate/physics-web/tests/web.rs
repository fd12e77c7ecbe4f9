//! The page's second module in headless Chromium (`wasm-pack test --headless --chrome
//! crate/physics-web`): the default walk's `sim.csv` has the digest the native test pins
//! (tests/physics.rs: the same numbers on both targets), the export files and the firmware
//! bundle are the core's bytes, `fix` finds the default walk as planned, and bad input throws.

#![cfg(target_arch = "wasm32")]

use sha2::{Digest, Sha256};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;
use zmpwalk::Plan;
use zmpwalk::export::{Exports, File, bundle};
use zmpwalk::plan::{BoardKind, ExportFormat, ServoOverride};
use zmpwalk::table::JointTable;
use zmpwalk_physics_web::{export_file, firmware_bundle, fix, simulate};

wasm_bindgen_test_configure!(run_in_browser);

/// tests/physics.rs's `DEFAULT_SIM_CSV_SHA256`.
const DEFAULT_SIM_CSV_SHA256: &str =
    "8305960a616aec24ca197897915cdbda63e980d70b28afe075dd0f4bd4d33e9b";

fn get(v: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(v, &key.into()).unwrap()
}

/// The message of a thrown error.
fn message(e: js_sys::Error) -> String {
    String::from(e.message())
}

#[wasm_bindgen_test]
fn the_default_walk_walks_with_the_native_digest() {
    let result = simulate("{}").unwrap();
    assert_eq!(get(&result, "verdict").as_string().unwrap(), "walks");
    let csv = get(&result, "sim_csv").as_string().unwrap();
    let digest: String = Sha256::digest(csv.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(digest, DEFAULT_SIM_CSV_SHA256);
    // The typed array holds the same samples: one row per line of the CSV after its header.
    let columns = js_sys::Array::from(&get(&result, "columns")).length();
    let samples = js_sys::Float64Array::from(get(&result, "samples"));
    assert_eq!(samples.length(), columns * (csv.lines().count() as u32 - 1));
    // The layouts the result gives: `point` values per figure point, and the contact code of a
    // sole off the floor, which the swing foot's column takes.
    let rows = samples.length() / columns;
    let points = js_sys::Array::from(&get(&result, "figure_points")).length();
    let point = get(&result, "point").as_f64().unwrap() as u32;
    let figure = js_sys::Float64Array::from(get(&result, "figure"));
    assert_eq!(figure.length(), rows * points * point);
    let off = get(&result, "contact_off").as_f64().unwrap();
    let names = js_sys::Array::from(&get(&result, "columns"));
    let contact = names.index_of(&"r_contact".into(), 0) as u32;
    assert!((0..rows).any(|k| samples.get_index(k * columns + contact) == off));
    assert!((0..rows).any(|k| samples.get_index(k * columns + contact) != off));
}

#[wasm_bindgen_test]
fn a_bad_plan_and_a_step_the_replay_cannot_take_throw() {
    let refused = simulate(r#"{"sim": {"dt_s": 0.002}}"#).unwrap_err();
    let unstepped = simulate(r#"{"sim": {"dt_s": 0.0003}}"#).unwrap_err();
    // Both in the planner module's error shape: named PlanError, with the field's path.
    for e in [&refused, &unstepped] {
        assert_eq!(String::from(e.name()), "PlanError");
        assert_eq!(get(e, "field").as_string().unwrap(), "sim.dt_s");
    }
    // The field in words (its label), as the planner's module says it.
    let e = message(refused);
    assert!(e.starts_with("physics step must be "), "{e}");
    let e = message(unstepped);
    assert!(e.contains("does not divide the table period"), "{e}");
}

#[wasm_bindgen_test]
fn export_files_are_the_cli_bytes() {
    let plan = Plan::default();
    let walk = zmpwalk::plan(&plan).unwrap();
    let table = JointTable::new(&walk);
    let exports = Exports::new(&walk, &table).unwrap();
    for file in File::ALL {
        assert_eq!(
            export_file(&plan.to_json(), file.name()).unwrap(),
            exports.file(file)
        );
    }
    assert_eq!(
        message(export_file("{}", "gait.c").unwrap_err()),
        "no export file named \"gait.c\""
    );
    let e = export_file(r#"{"timing": {"dt_s": -1}}"#, "gait.h").unwrap_err();
    assert!(message(e).starts_with("planner time step, dt must be"));
}

#[wasm_bindgen_test]
fn firmware_bundle_is_the_core_zip_and_refuses_bad_input() {
    let mut plan = Plan::default();
    plan.export.board = BoardKind::GenericC;
    let examples = bundle::examples(plan.export.board);
    // Any texts, one per file, each ended by a NUL.
    let texts: Vec<String> = examples
        .names
        .iter()
        .map(|n| format!("the text of {n}"))
        .collect();
    let joined: String = texts.iter().map(|t| format!("{t}\0")).collect();
    let walk = zmpwalk::plan(&plan).unwrap();
    let table = JointTable::new(&walk);
    let exports = Exports::new(&walk, &table).unwrap();
    let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
    assert_eq!(
        firmware_bundle(&plan.to_json(), &joined).unwrap(),
        bundle::firmware_zip(&exports, &refs).unwrap()
    );
    // One text short: refused with the counts.
    let short: String = texts[1..].iter().map(|t| format!("{t}\0")).collect();
    assert_eq!(
        message(firmware_bundle(&plan.to_json(), &short).unwrap_err()),
        "firmware bundle for generic_c: 3 example files given, the board takes 4"
    );
}

/// A walk the export refuses (the right knee's servo zero at 1800 µs takes its highest command
/// past the servo's max): both calls throw the core's message.
#[wasm_bindgen_test]
fn a_refused_export_throws_the_cores_message() {
    let mut plan = Plan::default();
    plan.export.format = ExportFormat::Servo;
    *plan.export.servo.joints.get_mut("r_knee").unwrap() = Some(ServoOverride {
        zero: Some(1800.0),
        ..Default::default()
    });
    let walk = zmpwalk::plan(&plan).unwrap();
    let table = JointTable::new(&walk);
    let core = Exports::new(&walk, &table).unwrap_err().to_string();
    assert_eq!(
        message(export_file(&plan.to_json(), "gait.h").unwrap_err()),
        core
    );
    assert_eq!(
        message(firmware_bundle(&plan.to_json(), "").unwrap_err()),
        core
    );
}

#[wasm_bindgen_test]
fn fix_finds_a_plan_that_walks_as_planned_and_throws_for_a_bad_one() {
    // The default walk walks with margin: the first candidate, the plan as it is.
    let result = fix("{}").unwrap();
    assert_eq!(get(&result, "found").as_f64(), Some(0.0));
    let tried = js_sys::Array::from(&get(&result, "tried"));
    assert_eq!(tried.length(), 1);
    let line = get(&tried.get(0), "text").as_string().unwrap();
    assert!(line.starts_with("as planned (size 0.000): walks"), "{line}");
    assert_eq!(
        get(&result, "plan_json").as_string().unwrap(),
        Plan::default().to_json()
    );
    let text = get(&result, "text").as_string().unwrap();
    assert_eq!(text, "found as planned (size 0.000)");
    let e = message(fix(r#"{"timing": {"dt_s": -1}}"#).unwrap_err());
    assert!(e.starts_with("planner time step, dt must be"), "{e}");
}
