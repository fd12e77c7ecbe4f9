//! The binding layer of the page's two WebAssembly modules, the planner's (crate/web) and the
//! physics replay's (crate/physics-web): their allocator, the one shape of every error they throw,
//! and how a result crosses into JS. Neither module writes its own.
//!
//! Every thrown value is a JS `Error` with
//!
//! - `name`: `PlanError` for a plan that is refused (its text, its numbers, its export or its
//!   replay), `TypedError` for text typed into a field that is no value of it, `Error` for
//!   anything else (a file the module has no such name for);
//! - `message`: the CLI's text of it;
//! - `field`: the dotted path of the plan field it is about, when there is one
//!   ([`PlanError::field`]);
//! - `footprint`: the index of the footprint it is about, when there is one
//!   ([`PlanError::footprint`]).

#![cfg(target_arch = "wasm32")]

use serde::Serialize;
use serde::de::DeserializeOwned;
use wasm_bindgen::JsValue;
use zmpwalk::PlanError;

/// talc: smaller in the `.wasm` than the standard library's dlmalloc, and as fast for the page's
/// plans (docs/engineering.md, Module size).
#[global_allocator]
static ALLOCATOR: talc::wasm::WasmDynamicTalc = talc::wasm::new_wasm_dynamic_allocator();

/// A refused plan as the page reads it: named `PlanError`, with its `field` and `footprint`.
pub fn plan_error(e: &PlanError) -> js_sys::Error {
    let error = js_sys::Error::new(&e.to_string());
    error.set_name("PlanError");
    let set = |key: &str, value: JsValue| {
        js_sys::Reflect::set(&error, &key.into(), &value)
            .unwrap_or_else(|_| unreachable!("an Error object takes new properties"));
    };
    if let Some(field) = e.field() {
        set("field", field.to_string().into());
    }
    if let Some(i) = e.footprint() {
        set("footprint", (i as f64).into());
    }
    error
}

/// Text typed into a field that is no value of it: named `TypedError`.
pub fn typed_error(message: &str) -> js_sys::Error {
    let error = js_sys::Error::new(message);
    error.set_name("TypedError");
    error
}

/// An error that is no plan's: a plain `Error` with `message`.
pub fn error(message: &str) -> js_sys::Error {
    js_sys::Error::new(message)
}

/// A plain JS object (maps as objects, `None` as `null`), by serde-wasm-bindgen.
pub fn to_js<T: Serialize>(value: &T) -> Result<JsValue, js_sys::Error> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| error(&e.to_string()))
}

/// A JS value read as `T` (the inverse of [`to_js`]); the error names `what` it was to be (a
/// plan path, `footprints`).
pub fn from_js<T: DeserializeOwned>(value: JsValue, what: &str) -> Result<T, js_sys::Error> {
    serde_wasm_bindgen::from_value(value).map_err(|e| error(&format!("{what}: {e}")))
}
