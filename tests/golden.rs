//! Golden outputs of 10-DOF plans: every file `zmpwalk plan` writes, and the plan JSON it prints,
//! for plans that cover the formats, the controllers, the correction, per-footprint timing,
//! sideways steps, an unstable walk and ideal servos. They pin the robot without hip yaw, so that a
//! feature that adds joints or fields leaves its outputs as they were.
//!
//! Each output is an insta snapshot, `tests/snapshots/golden__<plan>__<file>.snap`, of its
//! fingerprint (`tests/fingerprint`): the length and SHA-256 of the whole file, so that any changed
//! byte fails, then the lines that show what changed. A failing run prints every snapshot's diff
//! and, outside CI, writes each new one beside the old as `.snap.new`; under `CI=true` it only
//! fails. Find why an output changed (the planner's numerics, a default, a new plan field) before
//! accepting it: `cargo insta review` (cargo-insta), or `INSTA_UPDATE=always cargo test --test
//! golden` writes them in place for `git diff` to review.

#![cfg(not(target_arch = "wasm32"))]

mod fingerprint;

use fingerprint::fingerprint;
use zmpwalk::Plan;
use zmpwalk::export::{Exports, File};
use zmpwalk::table::JointTable;

/// The plans, by name, as plan JSON.
const PLANS: [(&str, &str); 7] = [
    ("default", "{}"),
    ("q12", r#"{"export": {"format": "q12"}}"#),
    (
        "servo",
        r#"{"export": {"format": "servo", "servo": {"preset": "dynamixel_x",
            "joints": {"r_knee": {"sign": -1, "zero": 2000}}}}}"#,
    ),
    (
        "lq_servo_corrected",
        r#"{"controller": {"kind": "lq_servo", "lead_s": 0.05},
            "robot": {"mass_kg": {"knee": 0.15, "ankle": 0.2, "hip": 0.05}},
            "verify": {"multibody_correction": true, "correction_passes": 2}}"#,
    ),
    (
        "exact_sideways_own_timing",
        r#"{"controller": {"kind": "exact"}, "footprints": [
            {"side": "left", "x_m": 0, "y_m": 0.04}, {"side": "right", "x_m": 0, "y_m": -0.04},
            {"side": "left", "x_m": 0, "y_m": 0.06, "single_support_s": 0.7},
            {"side": "right", "x_m": 0, "y_m": -0.02, "double_support_s": 0.2},
            {"side": "left", "x_m": 0, "y_m": 0.08},
            {"side": "right", "x_m": 0, "y_m": 0.0}]}"#,
    ),
    (
        "unstable_fast",
        r#"{"timing": {"single_support_s": 0.2, "double_support_s": 0.05},
            "robot": {"mass_kg": {"knee": 0.3, "ankle": 0.3}}}"#,
    ),
    (
        "ideal_servos",
        r#"{"robot": {"servo": {"preset": "ideal"}}, "export": {"format": "q8"}}"#,
    ),
];

#[test]
fn ten_dof_outputs_are_unchanged() {
    let mut failed = Vec::new();
    for (name, json) in PLANS {
        let plan = Plan::from_json(json).unwrap();
        let walk = zmpwalk::plan(&plan).unwrap();
        let table = JointTable::new(&walk);
        let exports = Exports::new(&walk, &table).unwrap();
        let files = File::ALL.map(|file| (file.name(), exports.file(file)));
        for (file, text) in [("plan.json", plan.to_json())].into_iter().chain(files) {
            // Each snapshot checked, so that one run shows every diff (and writes every .snap.new).
            let check =
                || insta::assert_snapshot!(format!("{name}__{file}"), fingerprint(file, &text));
            if std::panic::catch_unwind(check).is_err() {
                failed.push(format!("{name}/{file}"));
            }
        }
    }
    assert!(failed.is_empty(), "changed: {}", failed.join(", "));
}
