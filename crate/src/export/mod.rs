//! Files written for a planned walk: `joints.csv`, `result.json` and `loads.csv` here, `gait.h`
//! and `joints_fixed.csv` in [`firmware`], `stabilizer.h` (the stabilizer's C, after `gait.h`) in
//! [`stabilizer_h`]. The CLI writes them and the page offers them for download; both go through
//! [`Exports`], so the bytes are the same. The robot models,
//! `robot.xml` in [`mjcf`] and `robot.urdf` in [`urdf`], are files of the plan's robot rather
//! than of its walk ([`ROBOT_MODELS`]): the CLI's `plan --out` writes them too, and the page
//! serves them from its physics module, so that the planner's module does not carry them
//! (4 459 bytes gzipped). [`board`] says which boards' flash the table
//! fits; [`bundle`] zips `gait.h` and `stabilizer.h` with the example program of the plan's board.

pub mod board;
pub mod bundle;
pub mod firmware;
pub mod mjcf;
pub mod stabilizer_h;
pub mod urdf;

use crate::com::Gains;
use crate::error::PlanError;
use crate::plan::Plan;
use crate::table::JointTable;
use crate::verify::Verification;
use crate::walk::{Metrics, Walk};
use firmware::Firmware;
use serde::Serialize;
use std::fmt::Write;

/// `format` of `result.json`.
pub const RESULT_FORMAT: &str = "zmpwalk-result/1";

/// The files of a planned walk. [`File::ALL`] is the one list the CLI writes and the page offers
/// for download; a new export format is a new variant here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum File {
    JointsCsv,
    ResultJson,
    GaitH,
    StabilizerH,
    JointsFixedCsv,
    LoadsCsv,
}

impl File {
    pub const ALL: [File; 6] = [
        File::JointsCsv,
        File::ResultJson,
        File::GaitH,
        File::StabilizerH,
        File::JointsFixedCsv,
        File::LoadsCsv,
    ];

    /// File name.
    pub fn name(self) -> &'static str {
        match self {
            File::JointsCsv => "joints.csv",
            File::ResultJson => "result.json",
            File::GaitH => "gait.h",
            File::StabilizerH => "stabilizer.h",
            File::JointsFixedCsv => "joints_fixed.csv",
            File::LoadsCsv => "loads.csv",
        }
    }

    /// The file with this name, if there is one.
    pub fn from_name(name: &str) -> Option<File> {
        File::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// A robot model's file name and its writer (for a validated plan).
pub type RobotModel = (&'static str, fn(&Plan) -> String);

/// The robot models of a plan: `robot.xml` and `robot.urdf`.
pub const ROBOT_MODELS: [RobotModel; 2] = [
    ("robot.xml", mjcf::robot_xml),
    ("robot.urdf", urdf::robot_urdf),
];

/// Everything the files of a walk are made from. Encoding the firmware table is the one step
/// that can fail (a value outside the format's range, a table over the flash budget), so it
/// happens here, once, and making any [`File`] afterwards cannot fail.
#[derive(Debug, Clone, PartialEq)]
pub struct Exports<'a> {
    walk: &'a Walk,
    table: &'a JointTable,
    firmware: Firmware,
}

impl<'a> Exports<'a> {
    /// Encodes the firmware table of `walk` (its plan's `export` section).
    pub fn new(walk: &'a Walk, table: &'a JointTable) -> Result<Self, PlanError> {
        let firmware = Firmware::encode(&walk.plan, table)?;
        Ok(Exports {
            walk,
            table,
            firmware,
        })
    }

    /// The encoded firmware table.
    pub fn firmware(&self) -> &Firmware {
        &self.firmware
    }

    /// The text of one file.
    pub fn file(&self, file: File) -> String {
        match file {
            File::JointsCsv => joints_csv(self.table),
            File::ResultJson => result_json(self.walk, self.table),
            File::GaitH => self.firmware.gait_h(),
            File::StabilizerH => stabilizer_h::stabilizer_h(self.walk, &self.firmware),
            File::JointsFixedCsv => self.firmware.joints_fixed_csv(),
            File::LoadsCsv => loads_csv(self.walk),
        }
    }
}

/// Writes `v` with 9 decimals (nanometres, nanoradians, nanoseconds), never as `-0`.
pub fn push_number(out: &mut String, v: f64) {
    let start = out.len();
    write!(out, "{v:.9}").expect("writing to a String cannot fail");
    // Bytes, not a `str` slice (as in the plan reader's `Reader::error`).
    if out.as_bytes()[start..]
        .iter()
        .all(|&b| matches!(b, b'-' | b'0' | b'.'))
    {
        out.truncate(start);
        out.push_str("0.000000000");
    }
}

/// Whether joint `i` of `robot`'s joints moves a foot, the link that carries a sole box (the
/// last joint of each leg, the ankle roll).
fn moves_a_foot(robot: &crate::body::Robot, i: usize) -> bool {
    let per_leg = robot.joints.len() / 2;
    i % per_leg == per_leg - 1
}

/// Writes ` name="v₁ v₂ …"`, an XML attribute of numbers, each as [`push_number`] writes it (the
/// robot models).
fn push_attribute(out: &mut String, name: &str, values: &[f64]) {
    write!(out, " {name}=\"").expect("writing to a String cannot fail");
    for (i, &v) in values.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        push_number(out, v);
    }
    out.push('"');
}

/// `joints.csv`: a header row of the table's columns ([`crate::table::columns`]) and one row
/// per export sample.
pub fn joints_csv(table: &JointTable) -> String {
    let mut out = String::with_capacity((table.len() + 1) * table.width() * 13);
    out.push_str(&table.columns().join(","));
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

/// `loads.csv`: per export sample `t_s`, the joints' torques `{joint}_torque_nm` and then
/// their speeds `{joint}_speed_rad_s` ([`crate::dynamics`]), joints in `joints.csv` order.
pub fn loads_csv(walk: &Walk) -> String {
    let rows = walk.metrics.export_samples;
    let names = walk.plan.robot.joints().names();
    let mut out = String::with_capacity((rows + 1) * (2 * names.len() + 1) * 13);
    out.push_str("t_s");
    for suffix in ["torque_nm", "speed_rad_s"] {
        for name in names {
            write!(out, ",{name}_{suffix}").expect("writing to a String cannot fail");
        }
    }
    out.push('\n');
    for k in walk.export_indices() {
        push_number(&mut out, walk.t_s[k]);
        for &v in walk.loads.torque_nm[k]
            .iter()
            .chain(&walk.loads.speed_rad_s[k])
        {
            out.push(',');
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
            columns: table.columns(),
            rows: table.rows().collect(),
        },
    };
    // Not `expect`, as in `Plan::to_json`.
    let mut s = serde_json::to_string_pretty(&result)
        .unwrap_or_else(|e| unreachable!("a result always serialises: {e}"));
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

    #[test]
    fn files_are_found_by_name() {
        for f in File::ALL {
            assert_eq!(File::from_name(f.name()), Some(f));
        }
        assert_eq!(File::from_name("gait.c"), None);
    }
}
