//! Checks shared by the property tests (`tests/robustness.rs`) and the fuzz target
//! (`fuzz/fuzz_targets/plan.rs`): a walk's every number is finite, an error is one line.

use serde_json::Value;
use zmpwalk::export::{joints_csv, result_json};
use zmpwalk::table::JointTable;
use zmpwalk::{PlanError, Walk};

/// Every number in a JSON value is present (serde_json writes NaN and ±inf as `null`); `null`
/// is allowed only for the optional keys listed.
pub fn assert_no_null(v: &Value, path: &str, optional: &[&str]) {
    match v {
        Value::Null => panic!("null (a non-finite number?) at {path}"),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                assert_no_null(x, &format!("{path}[{i}]"), optional);
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                if !(x.is_null() && optional.contains(&k.as_str())) {
                    assert_no_null(x, &format!("{path}.{k}"), optional);
                }
            }
        }
        Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{path}: {n}"),
        _ => {}
    }
}

fn all_finite<'a>(values: impl IntoIterator<Item = &'a f64>, what: &str) {
    for (i, v) in values.into_iter().enumerate() {
        assert!(v.is_finite(), "{what}[{i}] = {v}");
    }
}

/// Every number the walk carries, its files and its table are finite.
pub fn check_walk(w: &Walk) {
    let n = w.t_s.len();
    all_finite(&w.t_s, "t_s");
    for a in 0..2 {
        assert_eq!(w.zmp_ref[a].len(), n);
        all_finite(&w.zmp_ref[a], "zmp_ref");
        let c = &w.com[a];
        for v in [&c.com, &c.comd, &c.comdd, &c.zmp] {
            assert_eq!(v.len(), n);
            all_finite(v, "com");
        }
        all_finite(&w.multibody.zmp_m[a], "multibody.zmp_m");
    }
    all_finite(&w.multibody.margin_m, "multibody.margin_m");
    all_finite(&w.multibody.normal_force_n, "multibody.normal_force_n");
    all_finite(&w.support_margin_m, "support_margin_m");
    for pose in &w.poses {
        all_finite(&pose.joints, "joints");
        all_finite(
            pose.hip
                .iter()
                .chain(&pose.knee)
                .chain(&pose.ankle)
                .flatten(),
            "pose",
        );
    }
    for poly in &w.support {
        all_finite(poly.vertices().iter().flatten(), "support vertices");
    }
    let table = JointTable::new(w);
    all_finite(&table.data, "table");
    let csv = joints_csv(&table);
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    let json: Value = serde_json::from_str(&result_json(w, &table)).expect("result.json parses");
    assert_no_null(&json, "result", &["correction"]);
}

pub fn check_error(e: &PlanError) {
    let msg = e.to_string();
    assert!(!msg.is_empty() && !msg.contains('\n'), "{msg:?}");
}

pub fn check(result: Result<Walk, PlanError>) {
    match result {
        Ok(w) => check_walk(&w),
        Err(e) => check_error(&e),
    }
}
