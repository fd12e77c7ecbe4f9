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
//! Pinned again when the plan gained `sim.max_final_heading_error_rad`: every plan.json (+40
//! bytes), result.json (+42) and gait.h (its plan digest) changed, nothing else.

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
            2_482,
            "c580dd034b798d052a3c5df9aac4ec05231f331e67dc3c4d71f0d4ed88f2a966",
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
            463_218,
            "e10968fb1570aefdf5e067012b26306c5a4276855385944742c1b72444e8d0ca",
        ),
        (
            "default",
            "gait.h",
            69_350,
            "8909752058f7a8f3f30a6d92314536c1469933dab15dd42c4272a2ef87bcc85e",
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
            2_482,
            "f5c7c7b1c289a226d34bdad6adb43c6270d5c91eb9cd4ecc8ceb359670180d5a",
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
            463_218,
            "633fd8f42b1d545f5117001f3b155c92bf37000670791202463fce0b9744baba",
        ),
        (
            "q12",
            "gait.h",
            69_399,
            "ad04624c5f4871d6b3ed238a6ebb6746b698f8c59bc24f983b4efd5b9d9fd5da",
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
            2_570,
            "55188355257f0c5227f962e08604ce5a5b69dd50cb85ef435446f7c35b5ed1e6",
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
            463_316,
            "6ef4dfb293f4807a98bd7bfc19c56bea70ad40f49a5633f6c2381441dc3337cb",
        ),
        (
            "servo",
            "gait.h",
            71_474,
            "eb4f2e856b6d08029d94dd2e765309b1f3593f720804a7a4a88460e99597b7a0",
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
            2_483,
            "72f140b897ab352dfd6873450b2034eec0c9519fd3be6167d209dca98d997b92",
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
            446_398,
            "ac623a9b4d6618c26ae3d54b448c8609ddf99a9dfa40b11c3099619e4e10026c",
        ),
        (
            "lq_servo_corrected",
            "gait.h",
            69_354,
            "54f484d755a491c462f5d6e8b7750d614020345275383bd9b123837e287aabeb",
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
            2_128,
            "ef38650458386ec49ff928f9fef9e0c1c9ed9a4a50213220da40aaf2a8e1db4f",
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
            268_157,
            "b1be0646d0400985126462cd4bd77e292c4a570bc873802a5bccc70e30706292",
        ),
        (
            "exact_sideways_own_timing",
            "gait.h",
            45_611,
            "381a959a9f6a1b1523f7ae6b6503847e2df06c86e2ecd98e9d26b0840ce4cfa3",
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
            2_481,
            "5f57f060ed6f9f7695a8a774d2a258a68b385673338ba768c92d566b232464fb",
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
            271_365,
            "e32b75c92b1a3b11398d23554a3d5a19ef5841507773c8a76216601bc7eea32e",
        ),
        (
            "unstable_fast",
            "gait.h",
            41_190,
            "1f43f834fceeecb732caeeb4c904dc887e47db9b3fc6533c5e710e6b3f018a15",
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
            2_466,
            "70b8465676dcd78e01e9f83bd48f3ba5b0f1dc7232bad9558f8adbadd11bffa2",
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
            463_077,
            "c4fe26033b7a0a6ca725771ecdb581dc070fb16ea5eec606a3f0830901c8f3d8",
        ),
        (
            "ideal_servos",
            "gait.h",
            69_395,
            "fb2d34d477440af9efc35d825c7f4df15a71048c6ee651f2c8a0b3c26fda37ea",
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
