//! A setting of the plan as the schema lists it ([`Field`]), and [`Schema`], by which each section
//! of the plan lists its settings: written by `#[derive(Schema)]` (crate `zmpwalk-derive`) from
//! the struct's fields, their types, doc comments and `#[schema(...)]` attributes.
//!
//! Below the plan's sections (`plan.rs`, `robot.rs`, `servo.rs`), which derive it, and below
//! [`crate::plan::schema`], which gathers their rows into its table and checks, groups and
//! prints them.

use crate::error::{POSITIVE, Range};
use serde::Serialize;
use std::borrow::Cow;

pub use zmpwalk_derive::Schema;

/// A section of the plan: its settings as rows, and a setting's value by its path.
pub trait Schema {
    /// The section's rows, in the page's order within the section (data, not code: the page's
    /// module stays small).
    const ROWS: &'static [Row];

    /// The value of the setting at `path` below this section (`"mass_kg.pelvis"` of the robot;
    /// `Null` for an absent optional one). `path` is one of the rows' paths.
    fn value_at(&self, path: &str) -> Value;
}

/// A row of a section ([`Schema::ROWS`]).
pub enum Row {
    /// A setting, its path the one within the section (`shank_m`, `knee.0`).
    Setting(Field),
    /// A section within the section, at `key`, and its rows.
    Section(&'static str, &'static [Row]),
}

/// Appends every setting of `rows` to `out`, each path after `prefix` (`"robot."`), the rows of
/// a section within them at its place.
pub fn settings(prefix: &str, rows: &[Row], out: &mut Vec<Field>) {
    for row in rows {
        match row {
            Row::Setting(f) => out.push(Field {
                path: format!("{prefix}{}", f.path).into(),
                ..f.clone()
            }),
            Row::Section(key, rows) => settings(&format!("{prefix}{key}."), rows, out),
        }
    }
}

/// What a field holds, as the page edits it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Number,
    Integer,
    Boolean,
    /// One of the names of `options`.
    Enum,
}

/// A field's value: its default, or one another field must hold for this one to apply
/// (`controller.qe` only for `lq_servo` and `preview`). Serialised as the plain JSON value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    Name(&'static str),
    Bool(bool),
    Number(f64),
    Integer(u64),
    /// Absent: the preset's value.
    Null,
}

/// When a field applies: the value at `path` is one of `values`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Applies {
    pub path: &'static str,
    pub values: &'static [Value],
}

/// A group of settings, as the page shows them (their order on the page and their texts:
/// [`crate::plan::schema`]). The schema's table lists the groups in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Group {
    Geometry,
    Masses,
    Timing,
    Controller,
    Servo,
    Verification,
    Export,
    Simulation,
    Stabilizer,
    JointLimits,
}

/// One setting of the plan.
#[derive(Debug, Clone)]
pub struct Field {
    /// Dotted JSON path; an array element by its index (`robot.joint_limits_rad.knee.0`).
    pub path: Cow<'static, str>,
    pub group: Group,
    /// Short label for a form.
    pub label: &'static str,
    /// `m`, `s`, `kg`, `rad`, `bytes`, or empty.
    pub unit: &'static str,
    pub kind: Kind,
    /// The names an `Enum` takes.
    pub options: &'static [&'static str],
    /// The range a number must lie in (always finite).
    pub range: Range,
    /// Step of the page's number input.
    pub step: Option<f64>,
    pub applies: Option<Applies>,
    /// What it means, one line (the user guide's table).
    pub doc: &'static str,
    /// The field may be absent (`null`): then a preset gives its value. Its range is checked
    /// where the preset is applied ([`crate::plan::schema::check`]).
    pub optional: bool,
}

/// `>= 0`.
pub const NON_NEGATIVE: Range = Range {
    min: Some(0.0),
    min_exclusive: false,
    max: None,
};

/// `range` with the upper bound `max`.
pub const fn at_most(range: Range, max: f64) -> Range {
    Range {
        max: Some(max),
        ..range
    }
}

/// Largest robot dimension or step height \[m\]: far beyond any biped, and small enough that
/// squares and sums of lengths stay exact to well below a nanometre.
pub const MAX_LENGTH_M: f64 = 100.0;

/// A robot length: `(0, 100 m]`.
pub const LENGTH: Range = at_most(POSITIVE, MAX_LENGTH_M);
