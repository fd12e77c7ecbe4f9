//! Golden outputs of 10-DOF plans: the length and SHA-256 of every file `zmpwalk plan` writes
//! (and of the plan JSON it prints), for plans that cover the formats, the controllers, the
//! correction, per-footprint timing, sideways steps, an unstable walk and ideal servos.
//!
//! These pin the bytes of the robot without hip yaw, so that a feature that adds joints or
//! fields (issue 15: the hip yaw) leaves its files exactly as they were. A digest that changes
//! means a 10-DOF output changed: find why before updating it (a change of the planner's
//! numerics, a default, or a field that now shows in the plan JSON).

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
            2_162,
            "1cc7e94b752893a593fc00b8c7c72eb8c08ecdf8a09f49f932b0633b97bd5fcd",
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
            462_872,
            "a5fc5c8a989df8118bd1e291fbf49a894cb2a8bade49b45b6ecf7a38163e6176",
        ),
        (
            "default",
            "gait.h",
            69_350,
            "6b126d6181f658a3fcac5dce2e56b3dc685b805383dfbf403c3f908100ecc019",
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
            2_162,
            "03c04b26720603c5b89debe8b69dbcf3df16610d0bb1ddd281bb2988ca407202",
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
            462_872,
            "794763d9e7c0b7b0029741bc9fad59f1de611ae512bfda2f0c5c0050663660e9",
        ),
        (
            "q12",
            "gait.h",
            69_399,
            "93126cd0f6c9d52b2f00d9f1441e6dccf2cf64dc60856d11197f3b7e6c9dd68d",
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
            2_250,
            "d7f2fc5fd086509417a3b1cfd2663c8f9eef2e114188da7a5949a5c3961a8196",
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
            462_970,
            "3dc3601e507344f0aa9963ad3e2c90cc153d7e6f833b853d626c4c0a4e4c5939",
        ),
        (
            "servo",
            "gait.h",
            71_474,
            "01674d4c2c658e0cdbc237dd5f1fa56ee8bbaff67b9f8ee9dca4f1e0ddb57c8a",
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
            2_163,
            "673ed7a56ddcb3800300a10c031e289f7328681b8e8233edd69ce6fe0f3fa3ad",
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
            446_052,
            "d3402170c91ce0c2ba7fedf211491c8ddca8d9b44cc07afe4c39309593f53b4a",
        ),
        (
            "lq_servo_corrected",
            "gait.h",
            69_354,
            "db16ff46ff5ffe944efaa2b2dfa4b781ec6132274b06d81f42cead78839cbc0e",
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
            1_808,
            "ad6fd2946366de662ee751c9517b8f18cf00e001715713f7a9a9d16455e12563",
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
            267_811,
            "d392a8b0258f9589656ca859ed368d1beebf425aa613d2826b1ef471adec0288",
        ),
        (
            "exact_sideways_own_timing",
            "gait.h",
            45_611,
            "b58c76a903f257ffe92ec14f6f4aa8bff6044ed27f837df2cf42aa3d4b7a1f3f",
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
            2_161,
            "17377860e17b0ca6be31b7c938054d1c728287bfb0b192dc1850583b808ada2d",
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
            271_019,
            "0f340a14517bd621dcbfcac0f8d6d6f3e278e0db83945d9edee53bbdcb5598c7",
        ),
        (
            "unstable_fast",
            "gait.h",
            41_190,
            "0c5cb2168be528ed6ac82072836747a86d717db0d81edff34d2c62a721e8bcd3",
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
            2_146,
            "06f798c3545ecea98163a8775c2f59d2be603438758f3ddaff7ccab5a859ff6b",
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
            462_731,
            "ed6ebe3b4cff2698c224bdef38aed4dedc3f352cf5fdd851c672a6bd543bd80b",
        ),
        (
            "ideal_servos",
            "gait.h",
            69_395,
            "9982b7abb45e0c08b0915f596733da158198460c18620425e3a35e7db8919172",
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
