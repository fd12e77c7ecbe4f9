//! Files written for a planned walk: `joints.csv` and `result.json`. The CLI writes them and the
//! page offers them for download; both call these functions, so the bytes are the same.

use crate::com::Gains;
use crate::plan::Plan;
use crate::table::{COLUMNS, JointTable};
use crate::verify::Verification;
use crate::walk::{Metrics, Walk};
use serde::Serialize;
use std::fmt::Write;

/// `format` of `result.json`.
pub const RESULT_FORMAT: &str = "zmpwalk-result/1";

/// Writes `v` with 9 decimals (nanometres, nanoradians, nanoseconds), never as `-0`.
fn push_number(out: &mut String, v: f64) {
    let start = out.len();
    write!(out, "{v:.9}").expect("writing to a String cannot fail");
    if out[start..]
        .trim_start_matches('-')
        .bytes()
        .all(|b| b == b'0' || b == b'.')
    {
        out.truncate(start);
        out.push_str("0.000000000");
    }
}

/// `joints.csv`: a header row of [`COLUMNS`] and one row per export sample.
pub fn joints_csv(table: &JointTable) -> String {
    let mut out = String::with_capacity((table.len() + 1) * COLUMNS.len() * 13);
    out.push_str(&COLUMNS.join(","));
    out.push('\n');
    for row in table.rows() {
        for (i, &v) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            push_number(&mut out, v);
        }
        out.push('\n');
    }
    out
}

#[derive(Serialize)]
struct TableJson<'a> {
    columns: &'a [&'a str],
    rows: Vec<&'a [f64]>,
}

#[derive(Serialize)]
struct ResultJson<'a> {
    format: &'static str,
    plan: &'a Plan,
    gains: &'a Gains,
    metrics: &'a Metrics,
    verification: &'a Verification,
    table: TableJson<'a>,
}

/// `result.json`: the plan as used (defaults filled in), the gains, the metrics, the
/// verification (multi-mass ZMP, verdict, correction) and the table.
pub fn result_json(walk: &Walk, table: &JointTable) -> String {
    let result = ResultJson {
        format: RESULT_FORMAT,
        plan: &walk.plan,
        gains: &walk.gains,
        metrics: &walk.metrics,
        verification: &walk.verification,
        table: TableJson {
            columns: &COLUMNS,
            rows: table.rows().collect(),
        },
    };
    let mut s = serde_json::to_string_pretty(&result).expect("a result always serialises");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_fixed_decimals_and_no_negative_zero() {
        let mut s = String::new();
        for v in [-0.0, -1e-12, 0.5, -0.25] {
            push_number(&mut s, v);
            s.push(' ');
        }
        assert_eq!(s, "0.000000000 0.000000000 0.500000000 -0.250000000 ");
    }
}
