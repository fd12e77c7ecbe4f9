//! The page's physics module in headless Chromium (`wasm-pack test --headless --chrome
//! crate/physics-web`): the default walk's `sim.csv` has the digest the native test pins
//! (tests/physics.rs: the same numbers on both targets), and bad input throws.

#![cfg(target_arch = "wasm32")]

use sha2::{Digest, Sha256};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;
use zmpwalk_physics_web::simulate;

wasm_bindgen_test_configure!(run_in_browser);

/// tests/physics.rs's `DEFAULT_SIM_CSV_SHA256`.
const DEFAULT_SIM_CSV_SHA256: &str =
    "805cc0e31dc695816a07b1078f83c240ab6ebe58b9910c32e0097d39734448a2";

fn get(v: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(v, &key.into()).unwrap()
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
}

#[wasm_bindgen_test]
fn a_bad_plan_and_a_step_the_replay_cannot_take_throw() {
    let e = simulate(r#"{"sim": {"dt_s": 0.002}}"#).unwrap_err();
    let message = js_sys::Error::from(JsValue::from(e)).message();
    assert!(String::from(message).contains("sim.dt_s"));
    let e = simulate(r#"{"sim": {"dt_s": 0.0003}}"#).unwrap_err();
    let message = String::from(js_sys::Error::from(JsValue::from(e)).message());
    assert!(message.contains("integer multiple"), "{message}");
}
