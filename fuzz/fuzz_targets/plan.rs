//! Any bytes → `Plan::from_json` → `walk::plan`: never a panic; a typed error with a one-line
//! message, or a walk (and its `joints.csv` and `result.json`) whose every number is finite.
#![no_main]

#[path = "../../tests/common/mod.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use zmpwalk::Plan;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Plan::from_json(text) {
        Ok(plan) => common::check(zmpwalk::plan(&plan)),
        Err(e) => common::check_error(&e),
    }
});
