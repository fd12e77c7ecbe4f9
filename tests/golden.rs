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
//! Pinned again when the plan gained `export.compensate_compliance` and the table its command
//! columns (`*_cmd_rad`): every plan.json, joints.csv, result.json, gait.h and joints_fixed.csv
//! changed (the firmware files hold the commands); no loads.csv did.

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
            2_517,
            "f08f50298abd196b2e955cc0c705df663631a0adc43056899c4fd618c91b860e",
        ),
        (
            "default",
            "joints.csv",
            317_556,
            "bc9681e03a5960d3c02bb246aebffa4ad2b0d4db601388fbfc9fcfd40e97ec1d",
        ),
        (
            "default",
            "result.json",
            681_824,
            "ee8a04fbddacaa8f3e0cb744512c0211bdc3d9022f79cec2fe5cc5421031ae4e",
        ),
        (
            "default",
            "gait.h",
            69_657,
            "f3273783d60da451c09922873ba0c236269d647cbcaa6bc9688d3cbcbc8b13c9",
        ),
        (
            "default",
            "joints_fixed.csv",
            105_944,
            "5c38075f2e3d88d2697bd70b2a2125bbb8c9e171589d379da1e9dc1aa332f1f0",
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
            2_517,
            "d331dda2b1e1a030a3d221064d5fb67833f79d74a359aa11fbad1ad67284d2a0",
        ),
        (
            "q12",
            "joints.csv",
            317_556,
            "bc9681e03a5960d3c02bb246aebffa4ad2b0d4db601388fbfc9fcfd40e97ec1d",
        ),
        (
            "q12",
            "result.json",
            681_824,
            "86d9a6cc271b3592b1bfd65219cb5729c3ab1d78f756e2b717ff75c3f9f530c8",
        ),
        (
            "q12",
            "gait.h",
            69_706,
            "4e9f36a58e678adec6a8fe4fe514505d606c134ed3e239a88dfedab778999c44",
        ),
        (
            "q12",
            "joints_fixed.csv",
            102_511,
            "d3a31084475c7836a9ee7e9d71f5a25815e7a21ff355d6b76f17462a9d01b06b",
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
            2_605,
            "75260000e5a056086f872a87bb1cfb7d821e5bdb1adeef2105d807c589a153c6",
        ),
        (
            "servo",
            "joints.csv",
            317_556,
            "bc9681e03a5960d3c02bb246aebffa4ad2b0d4db601388fbfc9fcfd40e97ec1d",
        ),
        (
            "servo",
            "result.json",
            681_922,
            "296dff2ed9d20541cef1f9915cf5c41154a82746a188c147f05f1cede2a07f99",
        ),
        (
            "servo",
            "gait.h",
            71_781,
            "b3b6ea290e4da1f3b5e03720ba9ad4ca2bba7ea20426c9253722c8e1ed839808",
        ),
        (
            "servo",
            "joints_fixed.csv",
            102_244,
            "1166d0dc80566a93633fbdef771f674abfdf9d0428a90f9d5bea3134971a47c3",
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
            2_518,
            "dee0bd39696be519bc6ed6049bfa27d2a0ec372e40a9b619ad2ba830a2f07d31",
        ),
        (
            "lq_servo_corrected",
            "joints.csv",
            316_833,
            "17c5474dd0957cd70b01a3bb71876d24afb5b19645eeb522ce08eccd6f31ac32",
        ),
        (
            "lq_servo_corrected",
            "result.json",
            658_474,
            "8ff269939cea046541014523bfb356c5bf745de55194028daaee773017d1fb50",
        ),
        (
            "lq_servo_corrected",
            "gait.h",
            69_661,
            "89a1c65cfe8a29d4058708d20cddd3e3741defa32ab33d91f68da156eb84edab",
        ),
        (
            "lq_servo_corrected",
            "joints_fixed.csv",
            105_434,
            "71bea23c0f530a75310b09a50ef612242f078a2806878851a42450706b441287",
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
            2_163,
            "88cdcfa46aee78a7db38231f8eed4675cd983c99a04a0ee0b5d96a6dbd1e64b3",
        ),
        (
            "exact_sideways_own_timing",
            "joints.csv",
            203_391,
            "f4bcee88aa64b6b3236a8d71c2594eefafe07076837a057b0068b2c98286f1b3",
        ),
        (
            "exact_sideways_own_timing",
            "result.json",
            408_349,
            "6494d2aa0db687debd792fba1b4bf93804068a82ebd7b6e7b74a5ebd13d07827",
        ),
        (
            "exact_sideways_own_timing",
            "gait.h",
            45_918,
            "0c5123a47ec3db0ffa80ed8e68a0c7aaf49e87da87def4556035e8b367fc8e99",
        ),
        (
            "exact_sideways_own_timing",
            "joints_fixed.csv",
            57_785,
            "c78d13f646243e21f45f704752d43fa956ebfc48b559eec9c4880128165fb42b",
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
            2_516,
            "ae462971902f0555fd4795d9a1096654a433f5784f06c51cb0ca8fdebd20458d",
        ),
        (
            "unstable_fast",
            "joints.csv",
            182_342,
            "6702515e92a43b6bf7894a45389d298962d0d0f03aad674050cfcf47027e72ad",
        ),
        (
            "unstable_fast",
            "result.json",
            397_914,
            "41c42654169293f66fff69066a233fc5db7e1052fadcbf04e3989a3b9a8c22db",
        ),
        (
            "unstable_fast",
            "gait.h",
            41_497,
            "3dd3bbba6456c7bfc15e6bf39c7a6e9c03462ba1969a388ccbabf1f6f956bffb",
        ),
        (
            "unstable_fast",
            "joints_fixed.csv",
            58_018,
            "344aabf6632bfaac1cf2013e8e1bc667678d3e7b8544b240b5deae98f0e4f82d",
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
            2_501,
            "00c790f35ab46f02fc12737ab127bcf35cbdeb94336ab7b74c8fbb1f09c9a0af",
        ),
        (
            "ideal_servos",
            "joints.csv",
            317_554,
            "75d183c44837e074d1c73446ed993cf695cdaa20b135b9317c252c9a2b71a51d",
        ),
        (
            "ideal_servos",
            "result.json",
            681_571,
            "cf65141363fa907905b43ddc6685ed8267e3f44fa79656d1b66474a409371c8e",
        ),
        (
            "ideal_servos",
            "gait.h",
            69_702,
            "bf74e82420a5da320c15806e6f62314cb8b7f78b9547e4880abdf361423f5efd",
        ),
        (
            "ideal_servos",
            "joints_fixed.csv",
            94_850,
            "d36a73bfc6f5afb180445439cc7e0373af587a748a535bb7c4c6c3a6923ccd71",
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
