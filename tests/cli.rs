//! The command-line tool end to end on the example plan and on bad input.

use std::path::PathBuf;
use std::process::{Command, Output};
use zmpwalk::Plan;
use zmpwalk::table::COLUMNS;

fn zmpwalk(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_zmpwalk"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("zmpwalk-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn example_prints_the_default_plan() {
    let out = zmpwalk(&["plan", "--example"]);
    assert!(out.status.success());
    let plan = Plan::from_json(std::str::from_utf8(&out.stdout).unwrap()).unwrap();
    assert_eq!(plan, Plan::default());
    assert_eq!(plan.footprints.len(), 11);
}

#[test]
fn example_walk_writes_table_result_and_summary() {
    let dir = scratch("example");
    let out_dir = dir.join("out");
    let out = zmpwalk(&["plan", "--example", "--out", out_dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "duration          7.500 s",
        "max |ZMP - ref|",
        "support margin",
        "inside the support area",
    ] {
        assert!(summary.contains(needle), "missing {needle:?} in\n{summary}");
    }
    for joint in zmpwalk::kinematics::ALL_JOINT_NAMES {
        assert!(summary.contains(joint), "{joint}");
    }
    let csv = std::fs::read_to_string(out_dir.join("joints.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap().split(',').collect::<Vec<_>>(),
        COLUMNS
    );
    assert_eq!(lines.clone().count(), 751);
    assert!(lines.all(|l| l.split(',').count() == COLUMNS.len()));
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("result.json")).unwrap())
            .unwrap();
    assert_eq!(result["metrics"]["export_samples"], 751);

    // The same plan from a file gives the same bytes.
    let plan_path = dir.join("plan.json");
    std::fs::write(&plan_path, Plan::default().to_json()).unwrap();
    let again = dir.join("again");
    let out = zmpwalk(&[
        "plan",
        plan_path.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    for name in ["joints.csv", "result.json"] {
        assert_eq!(
            std::fs::read(out_dir.join(name)).unwrap(),
            std::fs::read(again.join(name)).unwrap(),
            "{name}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs a bad plan: exit code 1, one `error:` line naming `needle`, and no output folder.
fn assert_refused(name: &str, plan_text: &str, needle: &str) {
    let dir = scratch(name);
    let plan_path = dir.join("plan.json");
    std::fs::write(&plan_path, plan_text).unwrap();
    let out_dir = dir.join("out");
    let out = zmpwalk(&[
        "plan",
        plan_path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("error: ") && stderr.contains(needle),
        "{stderr}"
    );
    assert!(out.stdout.is_empty());
    assert!(!out_dir.exists(), "nothing may be written");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unknown_field_is_refused_and_nothing_written() {
    assert_refused("unknown", r#"{"robot": {"shin_m": 0.1}}"#, "robot.shin_m");
}

#[test]
fn truncated_json_is_refused() {
    let text = Plan::default().to_json();
    assert_refused("truncated", &text[..text.len() - 40], "EOF");
}

#[test]
fn unreachable_step_is_refused_with_footprint_and_time() {
    let mut plan = Plan::default();
    plan.footprints[2].x_m = 0.25;
    assert_refused(
        "reach",
        &plan.to_json(),
        "footprints[2] (right leg) at t = 1.",
    );
}

#[test]
fn missing_plan_file_is_an_error() {
    let out = zmpwalk(&["plan", "/nonexistent/plan.json"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/plan.json"));
}

#[test]
fn usage_errors_exit_with_2() {
    assert_eq!(zmpwalk(&[]).status.code(), Some(2));
    assert_eq!(zmpwalk(&["plan"]).status.code(), Some(2));
    assert_eq!(
        zmpwalk(&["plan", "a.json", "--example"]).status.code(),
        Some(2)
    );
}
