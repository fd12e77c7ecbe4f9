//! The command-line tool's verification lines and its `frontier` subcommand.

use std::process::{Command, Output};

fn zmpwalk(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_zmpwalk"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn plan_summary_has_the_verdict() {
    let o = zmpwalk(&["plan", "--example", "--out", env!("CARGO_TARGET_TMPDIR")]);
    assert!(o.status.success());
    let text = stdout(&o);
    for line in [
        "multi-mass ZMP ",
        "multi-mass margin ",
        "verdict           STABLE",
    ] {
        assert!(text.contains(line), "{line:?} missing in\n{text}");
    }
}

#[test]
fn frontier_prints_one_row_per_controller() {
    let o = zmpwalk(&["frontier", "--example", "--min-s", "0.1", "--max-s", "0.6"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    assert!(
        text.contains("searched single support in [0.1, 0.6] s"),
        "{text}"
    );
    for name in ["lq_servo", "preview", "exact"] {
        let row = text
            .lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("no {name} row in\n{text}"));
        if name == "lq_servo" {
            assert!(row.contains("none stable in the bracket"), "{row}");
        } else {
            // A stable time inside the bracket, in seconds with three decimals.
            let s: f64 = row.split_whitespace().nth(1).unwrap().parse().unwrap();
            assert!((0.1..=0.6).contains(&s), "{row}");
        }
    }
}

#[test]
fn frontier_json_lists_the_three_controllers() {
    let o = zmpwalk(&[
        "frontier",
        "--example",
        "--min-s",
        "0.3",
        "--max-s",
        "0.6",
        "--json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rows = v.as_array().unwrap();
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["controller"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["lq_servo", "preview", "exact"]);
    assert_eq!(rows[0]["outcome"]["outcome"], "none_stable");
    // 0.3 s is already stable for preview and exact: the bracket's fast end is the answer.
    for row in &rows[1..] {
        assert_eq!(row["outcome"]["outcome"], "stable");
        assert_eq!(row["outcome"]["fastest"]["single_support_s"], 0.3);
        assert!(row["outcome"]["faster_unstable"].is_null());
    }
}

#[test]
fn frontier_with_an_empty_bracket_is_one_error_line() {
    let o = zmpwalk(&["frontier", "--example", "--min-s", "0.5", "--max-s", "0.2"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.starts_with("error: frontier bracket"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(o.stdout.is_empty());
}
