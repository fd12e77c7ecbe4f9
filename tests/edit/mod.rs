//! Plans with one edit, for the error tests (`tests/errors.rs`, `tests/firmware.rs`).

use zmpwalk::{Plan, PlanError};

/// The default plan as JSON with one edit applied to its value tree.
pub fn edited(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value = serde_json::from_str(&Plan::default().to_json()).unwrap();
    edit(&mut v);
    v.to_string()
}

/// The error that parsing `text` must give.
pub fn parse_err(text: &str) -> PlanError {
    Plan::from_json(text).expect_err("plan must be refused")
}
