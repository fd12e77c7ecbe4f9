//! Golden outputs of 10-DOF plans: the length and SHA-256 of every file `zmpwalk plan` writes
//! (and of the plan JSON it prints), for plans that cover the formats, the controllers, the
//! correction, per-footprint timing, sideways steps, an unstable walk and ideal servos.
//!
//! These pin the bytes of the robot without hip yaw, so that a feature that adds joints or
//! fields (issue 15: the hip yaw) leaves its files exactly as they were. A digest that changes
//! means a 10-DOF output changed: find why before updating it (a change of the planner's
//! numerics, a default, or a field that now shows in the plan JSON).
//!
//! Pinned before the hip yaw (b2da9bd); pinned again on main at d7c5fc1, whose plan JSON gained
//! the `sim` section and `export.board` (every plan.json, result.json and gait.h changed with
//! them, nothing else): with the hip yaw merged the 42 outputs equal main's there, byte for byte.

#![cfg(not(target_arch = "wasm32"))]

use sha2::{Digest, Sha256};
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

/// `(plan, file, bytes, sha256)` of each plan's JSON and files.
fn outputs() -> Vec<(&'static str, &'static str, usize, String)> {
    let hex = |text: &str| -> String {
        Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    };
    let mut out = Vec::new();
    for (name, json) in PLANS {
        let plan = Plan::from_json(json).unwrap();
        let text = plan.to_json();
        out.push((name, "plan.json", text.len(), hex(&text)));
        let walk = zmpwalk::plan(&plan).unwrap();
        let table = JointTable::new(&walk);
        let exports = Exports::new(&walk, &table).unwrap();
        for file in File::ALL {
            let text = exports.file(file);
            out.push((name, file.name(), text.len(), hex(&text)));
        }
    }
    out
}

#[test]
fn ten_dof_outputs_are_unchanged() {
    let want: &[(&str, &str, usize, &str)] = &[
        (
            "default",
            "plan.json",
            2_442,
            "8288f6456e1e22bbfd9f6407283856f9bf3332ef43c69965a0205f23e088dc5d",
        ),
        (
            "default",
            "joints.csv",
            222_736,
            "ccdf8fbc6606e3c79f5047a1b174562018533a723f3c07e2a470cae93857268c",
        ),
        (
            "default",
            "result.json",
            463_176,
            "4f9b5e948281a135593ca07b6e3302779c46f98bf2b97e73579c9d92e2b43082",
        ),
        (
            "default",
            "gait.h",
            69_350,
            "92d75d7b8ee453ae20384356541a3678566b93a97ea04512ae317fd418f0084c",
        ),
        (
            "default",
            "joints_fixed.csv",
            105_906,
            "d8fc40f7437d43a2d51d68c4e7f50ccbb56fce39538bbe2b762a29cfc92ba1e4",
        ),
        (
            "default",
            "loads.csv",
            197_016,
            "bbcf361a7c786dfc9592291ca277ea920ceab41db324a220d2cbfbec2ff7cb1b",
        ),
        (
            "q12",
            "plan.json",
            2_442,
            "f6818b256f27a8438cd2c82e7d2d2b344b104372c97a948c233d3815ab58576f",
        ),
        (
            "q12",
            "joints.csv",
            222_736,
            "ccdf8fbc6606e3c79f5047a1b174562018533a723f3c07e2a470cae93857268c",
        ),
        (
            "q12",
            "result.json",
            463_176,
            "5b7f5337909405140c9edd0a539be24403992629208c0679a23be9c1cdbe1f21",
        ),
        (
            "q12",
            "gait.h",
            69_399,
            "886d4003f6a5b76909a32886bff7683806d699fe3355ce5b785df6422421e34f",
        ),
        (
            "q12",
            "joints_fixed.csv",
            102_452,
            "3182f17511e762dfa5426d922d4c3772726652f7050451a0d5fea553b2825405",
        ),
        (
            "q12",
            "loads.csv",
            197_016,
            "bbcf361a7c786dfc9592291ca277ea920ceab41db324a220d2cbfbec2ff7cb1b",
        ),
        (
            "servo",
            "plan.json",
            2_530,
            "bf552c6a035d9efa002bc6fb4cfcbe5675580104f46a185932ea50a420487b08",
        ),
        (
            "servo",
            "joints.csv",
            222_736,
            "ccdf8fbc6606e3c79f5047a1b174562018533a723f3c07e2a470cae93857268c",
        ),
        (
            "servo",
            "result.json",
            463_274,
            "146021b4794ca64854edd75d9be115cc80d385fa5366e74fe551a7d21d82ea3b",
        ),
        (
            "servo",
            "gait.h",
            71_474,
            "9fef23531112a8c4a9c1cbe53a697f6e256a87b54248d19a5c66ceeeb278efbb",
        ),
        (
            "servo",
            "joints_fixed.csv",
            102_204,
            "9fdc25ed197984993b9bdc22af4773ebe80dd43c9dd0fcbea37b4f564a7266b1",
        ),
        (
            "servo",
            "loads.csv",
            197_016,
            "bbcf361a7c786dfc9592291ca277ea920ceab41db324a220d2cbfbec2ff7cb1b",
        ),
        (
            "lq_servo_corrected",
            "plan.json",
            2_443,
            "2bac6a7afac35a3cbfeee0d108ae07ee0df12fb9e61f6f9e9c938f037c7815d6",
        ),
        (
            "lq_servo_corrected",
            "joints.csv",
            222_489,
            "698a28ebab8e999693ba4c6422e4da6bc59036520ceff0e5e6c1e15f54d7911b",
        ),
        (
            "lq_servo_corrected",
            "result.json",
            446_356,
            "fe303bc5c7a2bfb02741020615d42f828bc19979c0438f106ad56a71ed45dd11",
        ),
        (
            "lq_servo_corrected",
            "gait.h",
            69_354,
            "ebf1cf86372b595407ad2bda32e0cb1d8b5d48836c04719d70297ad7064d8782",
        ),
        (
            "lq_servo_corrected",
            "joints_fixed.csv",
            105_474,
            "b5caead223655f25f4e07f8dd19146bf28777c70f347f68ad8dd6563bcb8b9f5",
        ),
        (
            "lq_servo_corrected",
            "loads.csv",
            196_760,
            "b748ffa904a3b9e616f509ea6832bb56e214fd8afee47fddb1b95a447d4cfd0a",
        ),
        (
            "exact_sideways_own_timing",
            "plan.json",
            2_088,
            "7fe7c78dc5ad02d58b0b58004df1fb71d3f18de78f3e8699be5b29c17f445e58",
        ),
        (
            "exact_sideways_own_timing",
            "joints.csv",
            142_590,
            "15facaa7b324bf8c70b4a90f7050475310782cb9eb6d96e80b33381d4ba6ebeb",
        ),
        (
            "exact_sideways_own_timing",
            "result.json",
            268_115,
            "8dbad8009f95cde4dfaefe775ee090407ed3ff79542f3bf88938042d9f75265c",
        ),
        (
            "exact_sideways_own_timing",
            "gait.h",
            45_611,
            "2a9ede815b79a48929cbfd6108c06e579a92612b29403534ee002090f3154361",
        ),
        (
            "exact_sideways_own_timing",
            "joints_fixed.csv",
            57_775,
            "53d17cd6443734cfbb0d2c0a3ef58932782c071fe02ecde54b1fef7722d6916a",
        ),
        (
            "exact_sideways_own_timing",
            "loads.csv",
            126_287,
            "1c35da8607ceb804d23f0e9608129fccfbbcad35cff11c3d595944fa6b02a41d",
        ),
        (
            "unstable_fast",
            "plan.json",
            2_441,
            "f9e05d8766ccdea62b70a2d9feaebcc7fb2269a2682f9e18eabff975d0bcc0d7",
        ),
        (
            "unstable_fast",
            "joints.csv",
            127_835,
            "9b0a75c45e9743442e792837cbf02434f2fab3e59f754dc98bc1beb60ef00258",
        ),
        (
            "unstable_fast",
            "result.json",
            271_323,
            "3e30ad4f64aaa2496ddeb27e9f2ef295e99994ff3c4bdac6154e952e131d9e59",
        ),
        (
            "unstable_fast",
            "gait.h",
            41_190,
            "c90d854beaebef85ef43c1eea31d23a9567637aea9d2f353b1b6cf4111c93c6d",
        ),
        (
            "unstable_fast",
            "joints_fixed.csv",
            57_963,
            "ed223c7a2e8bb1ab3c562c194dc5276b795a5d6bfdce09328da54bf20e3aa48d",
        ),
        (
            "unstable_fast",
            "loads.csv",
            113_741,
            "571af95a7848541d6be4b86b600fde284949932072676261faf5c13645e9c966",
        ),
        (
            "ideal_servos",
            "plan.json",
            2_426,
            "331de843bb9cce9efe0f9fe91e499f9c57d0c862e526e5dfee47312af2f828e0",
        ),
        (
            "ideal_servos",
            "joints.csv",
            222_736,
            "ccdf8fbc6606e3c79f5047a1b174562018533a723f3c07e2a470cae93857268c",
        ),
        (
            "ideal_servos",
            "result.json",
            463_035,
            "e51eb4eab0b2c9a8bf0a73957f75842e8a839ee90e54e8a54aa7bc2eb48f1765",
        ),
        (
            "ideal_servos",
            "gait.h",
            69_395,
            "04b2e7236aa1f6dd9366edb7d530fc11c15cf47eceb03f8116ae6d800c8fe333",
        ),
        (
            "ideal_servos",
            "joints_fixed.csv",
            94_810,
            "97ee2a514b5605fdf32bb6196d0f4f46a49dd3e0f0672e2b29d955ccdb729369",
        ),
        (
            "ideal_servos",
            "loads.csv",
            196_602,
            "f5a055cde835096ff35c49d277945e8a0ebe32d146dc36ed569789c94804764a",
        ),
    ];
    let have = outputs();
    let have: Vec<(&str, &str, usize, &str)> = have
        .iter()
        .map(|(p, f, n, d)| (*p, *f, *n, d.as_str()))
        .collect();
    assert_eq!(have, want);
}
