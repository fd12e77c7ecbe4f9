//! Firmware export: the joint table as 16-bit integers, in a C99 header (`gait.h`) and a CSV
//! (`joints_fixed.csv`). The CLI writes both and the page offers them; both call
//! [`Firmware::encode`], so the bytes are the same.
//!
//! The paper plays the sampled joint trajectory back from a PIC18F4431 / dsPIC30F6014 (Huy et
//! al. 2013). Here each joint angle θ \[rad\] becomes an integer code by an affine map per joint
//! (a [`Quantizer`]):
//!
//! ```text
//! code = round(zero + units_per_rad · θ)      must lie in [min, max]
//! θ    ≈ (code − zero) / units_per_rad          within ½ LSB = 1 / (2·|units_per_rad|)
//!
//! q15    zero 0, units_per_rad 32768/π,   [−32768, 32767]   Q15 of θ/π, 1 LSB = π/32768 rad
//! qN     zero 0, units_per_rad 2^N,       [−32768, 32767]   1 LSB = 2^−N rad
//! servo  zero, sign · units_per_rad,      [min, max]        the joint's ServoMap, unsigned
//! ```
//!
//! Rounding is to nearest, halves away from zero, as Microchip's `Q15()` macro does (that macro
//! scales values ≥ 0 by 32767 rather than 32768, so for positive angles it can be one below the
//! code here; the dsPIC's fractional arithmetic reads a Q15 code as code/32768, as written here).
//! A code outside the range is a [`ExportError::Range`], never clamped or wrapped.

use crate::error::{ExportError, Num, PlanError};
use crate::kinematics::{Joints, PerJoint};
use crate::plan::{Export, ExportFormat, Plan, Servo, ServoMap, ServoPreset};
use crate::table::{FIRST_JOINT, JointTable, first_command};
use sha2::{Digest, Sha256};
use std::fmt::Write;

/// Bytes per table entry (16-bit integers).
const ENTRY_BYTES: u64 = 2;
/// Largest object the dsPIC's program-space-visibility window shows at once \[bytes\]; a larger
/// table is placed with `space(prog)` instead of `space(psv)`.
const PSV_PAGE_BYTES: u64 = 32_768;
/// Largest object avr-gcc accepts \[bytes\] (its `size_t` is 16 bits: "size of array is too
/// large" above `PTRDIFF_MAX` = 32 767). A larger table is split for AVR into parts of
/// [`avr_part_rows`] rows, placed after the program and read with far reads.
pub const AVR_OBJECT_MAX_BYTES: u64 = 32_767;

/// Rows of one AVR part: the most whole rows of `joints` entries under
/// [`AVR_OBJECT_MAX_BYTES`] (1638 rows, 32 760 bytes, of ten joints; 1365 rows, 32 760 bytes, of
/// twelve).
pub fn avr_part_rows(joints: Joints) -> usize {
    (AVR_OBJECT_MAX_BYTES / (joints.count() as u64 * ENTRY_BYTES)) as usize
}

/// Bytes of a `gait.h` table of `rows` rows: one 16-bit entry per joint a row.
pub fn table_bytes(rows: usize, joints: Joints) -> u64 {
    rows as u64 * joints.count() as u64 * ENTRY_BYTES
}

/// How one joint's angle becomes an integer code (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantizer {
    /// Code at angle 0 (straight leg, foot flat).
    pub zero: f64,
    /// Codes per radian; negative for a servo mounted the other way \[1/rad\].
    pub units_per_rad: f64,
    /// Smallest and largest code the format holds.
    pub min: i64,
    pub max: i64,
}

impl Quantizer {
    /// The map of every joint of `joints` for an export section, in [`Joints::names`] order.
    pub fn for_export(export: &Export, joints: Joints) -> PerJoint<Quantizer> {
        let signed = |units_per_rad: f64| Quantizer {
            zero: 0.0,
            units_per_rad,
            min: i16::MIN.into(),
            max: i16::MAX.into(),
        };
        match export.format {
            ExportFormat::Q15 => PerJoint::splat(joints, signed(32768.0 / std::f64::consts::PI)),
            ExportFormat::Radians { frac_bits } => {
                PerJoint::splat(joints, signed(f64::from(1u32 << frac_bits)))
            }
            ExportFormat::Servo => export.servo.maps(joints).map(Quantizer::of_servo),
        }
    }

    /// The map of a joint's servo in the `servo` format.
    pub fn of_servo(m: ServoMap) -> Quantizer {
        Quantizer {
            zero: m.zero,
            units_per_rad: f64::from(m.sign) * m.units_per_rad,
            min: m.min.into(),
            max: m.max.into(),
        }
    }

    /// The code of an angle before rounding.
    pub fn scaled(&self, angle_rad: f64) -> f64 {
        self.zero + self.units_per_rad * angle_rad
    }

    /// The code of an angle, or `None` when it falls outside `[min, max]`.
    pub fn encode(&self, angle_rad: f64) -> Option<i64> {
        self.encode_scaled(self.scaled(angle_rad))
    }

    /// A [`Quantizer::scaled`] code rounded, or `None` when it falls outside `[min, max]`.
    fn encode_scaled(&self, scaled: f64) -> Option<i64> {
        let code = scaled.round();
        (code >= self.min as f64 && code <= self.max as f64).then_some(code as i64)
    }

    /// The angle of a code \[rad\].
    pub fn decode(&self, code: i64) -> f64 {
        (code as f64 - self.zero) / self.units_per_rad
    }

    /// One code step \[rad\]; `decode(encode(θ))` is within half of it.
    pub fn lsb_rad(&self) -> f64 {
        1.0 / self.units_per_rad.abs()
    }
}

/// The commands one joint's servo gets over a walk, against the servo's range: the calibration
/// check the page shows per joint, whatever the number format (in the `servo` format a command
/// outside `[min, max]` is the [`ExportError::Range`] that [`Firmware::encode`] refuses, at the
/// first row that has one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoRange {
    /// The lowest and the highest command before rounding, and when \[s\].
    pub lowest: f64,
    pub lowest_t_s: f64,
    pub highest: f64,
    pub highest_t_s: f64,
    /// The servo's smallest and largest command.
    pub min: i64,
    pub max: i64,
    /// The lowest command rounds to `min` or above, the highest to `max` or below.
    pub lowest_fits: bool,
    pub highest_fits: bool,
}

impl ServoRange {
    /// Every command of the joint rounds into `[min, max]`.
    pub fn fits(&self) -> bool {
        self.lowest_fits && self.highest_fits
    }
}

/// `lines` as one C block comment, the first after `/* `, the others after ` * `, no trailing
/// blanks (`gait.h`'s and `stabilizer.h`'s heads).
pub(crate) fn c_comment(h: &mut String, lines: &[String]) {
    h.push_str("/*");
    for (i, line) in lines.iter().enumerate() {
        h.push_str(if i == 0 { " " } else { " * " });
        h.push_str(line);
        h.truncate(h.trim_end().len());
        h.push('\n');
    }
    h.push_str(" */\n");
}

/// Per joint of the table's robot, in [`Joints::names`] order, the codes of `servo`'s maps for
/// the table's commands (`*_cmd_rad`) (rounding keeps the order of commands, so the extremes decide whether all fit).
pub fn servo_ranges(servo: &Servo, table: &JointTable) -> Vec<ServoRange> {
    let quantizers = servo.maps(table.joints).map(Quantizer::of_servo);
    (0..table.joints.count())
        .map(|j| {
            let q = &quantizers[j];
            let mut r = ServoRange {
                lowest: f64::INFINITY,
                lowest_t_s: 0.0,
                highest: f64::NEG_INFINITY,
                highest_t_s: 0.0,
                min: q.min,
                max: q.max,
                lowest_fits: false,
                highest_fits: false,
            };
            let command = first_command(table.joints) + j;
            for row in table.rows() {
                let code = q.scaled(row[command]);
                if code < r.lowest {
                    (r.lowest, r.lowest_t_s) = (code, row[0]);
                }
                if code > r.highest {
                    (r.highest, r.highest_t_s) = (code, row[0]);
                }
            }
            r.lowest_fits = q.encode_scaled(r.lowest).is_some();
            r.highest_fits = q.encode_scaled(r.highest).is_some();
            r
        })
        .collect()
}

/// The joint table in integers, ready to be written as `gait.h` and `joints_fixed.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Firmware {
    /// The plan as used.
    pub plan: Plan,
    /// SHA-256 of [`Plan::to_json`] of the plan, lower-case hex.
    pub plan_sha256: String,
    /// The robot's joints.
    pub joints: Joints,
    /// Per joint, in [`Joints::names`] order.
    pub quantizers: PerJoint<Quantizer>,
    /// Time between rows \[µs\].
    pub period_us: u64,
    /// Rows of integers in the table's column order ([`crate::table::columns`]) up to the
    /// commands: the time \[µs\], the joint codes of the servos' commands (the `*_cmd_rad`
    /// columns, in the joint columns' place), the positions of the pelvis, the ankles and the
    /// ZMP \[µm\] and (with hip yaw) the headings \[µrad\]. `gait.h` holds the joint codes.
    pub data: Vec<i64>,
}

impl Firmware {
    /// Encodes a planned walk's table with the plan's `export` section. Errors: an export period
    /// that is not a whole number of microseconds, a table over the flash budget, an angle that
    /// does not fit the format (naming joint, time, value and range).
    pub fn encode(plan: &Plan, table: &JointTable) -> Result<Firmware, PlanError> {
        let export_period_s = plan.timing.export_period_s;
        let period_us = (export_period_s * 1e6).round();
        if period_us < 1.0 || (export_period_s * 1e6 - period_us).abs() > 1e-6 {
            return Err(PlanError::Export(ExportError::PeriodMicroseconds {
                export_period_s,
            }));
        }
        let joints = table.joints;
        let bytes = table_bytes(table.len(), joints);
        if bytes > plan.export.flash_budget_bytes {
            return Err(PlanError::Export(ExportError::FlashBudget {
                bytes,
                samples: table.len(),
                joints: joints.count(),
                budget_bytes: plan.export.flash_budget_bytes,
            }));
        }
        let quantizers = Quantizer::for_export(&plan.export, joints);
        let names = joints.names();
        let micro = |v: f64| (v * 1e6).round() as i64;
        let commands = first_command(joints);
        let mut data = Vec::with_capacity(table.len() * commands);
        for row in table.rows() {
            data.push(micro(row[0]));
            for (j, q) in quantizers.iter().enumerate() {
                let angle = row[commands + j];
                let code = q.encode(angle).ok_or_else(|| {
                    PlanError::Export(ExportError::Range {
                        format: plan.export.format.to_string(),
                        joint: names[j],
                        t_s: row[0],
                        value_rad: angle,
                        code: q.scaled(angle),
                        min: q.min,
                        max: q.max,
                    })
                })?;
                data.push(code);
            }
            data.extend(
                row[FIRST_JOINT + joints.count()..commands]
                    .iter()
                    .map(|&v| micro(v)),
            );
        }
        let mut plan_sha256 = String::with_capacity(64);
        for b in Sha256::digest(plan.to_json().as_bytes()) {
            write!(plan_sha256, "{b:02x}").expect("writing to a String cannot fail");
        }
        Ok(Firmware {
            plan: plan.clone(),
            plan_sha256,
            joints,
            quantizers,
            period_us: period_us as u64,
            data,
        })
    }

    /// Integers per row: the table's columns up to the commands.
    pub fn width(&self) -> usize {
        first_command(self.joints)
    }

    /// Rows of [`Firmware::width`] integers.
    pub fn rows(&self) -> std::slice::ChunksExact<'_, i64> {
        self.data.chunks_exact(self.width())
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / self.width()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The joint codes of a row.
    fn codes<'r>(&self, row: &'r [i64]) -> &'r [i64] {
        &row[FIRST_JOINT..FIRST_JOINT + self.joints.count()]
    }

    /// The joint angles back from the codes, row-major, one per joint a row \[rad\].
    pub fn decode(&self) -> Vec<f64> {
        self.rows()
            .flat_map(|row| {
                self.codes(row)
                    .iter()
                    .zip(&self.quantizers)
                    .map(|(&c, q)| q.decode(c))
            })
            .collect()
    }

    /// Flash taken by the table in `gait.h` \[bytes\].
    pub fn flash_bytes(&self) -> u64 {
        table_bytes(self.len(), self.joints)
    }

    /// The C type of a table entry.
    fn c_type(&self) -> &'static str {
        match self.plan.export.format {
            ExportFormat::Servo => "uint16_t",
            ExportFormat::Q15 | ExportFormat::Radians { .. } => "int16_t",
        }
    }

    /// `joints_fixed.csv`: the columns of `joints.csv` up to the commands in integers, `t_us`,
    /// the servos' commands as codes in the joints' place (`r_knee_cmd_q15`: the codes `gait.h`
    /// holds), the positions in micrometres (`_um`) and (with hip yaw) the headings in
    /// microradians (`_urad`).
    pub fn joints_fixed_csv(&self) -> String {
        let tag = format!("_{}", self.plan.export.format);
        let joint_columns = FIRST_JOINT..FIRST_JOINT + self.joints.count();
        let header: Vec<String> = crate::table::columns(self.joints)[..self.width()]
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if let Some(base) = c.strip_suffix("_rad") {
                    if joint_columns.contains(&i) {
                        format!("{base}_cmd{tag}")
                    } else {
                        format!("{base}_urad")
                    }
                } else if let Some(base) = c.strip_suffix("_s") {
                    format!("{base}_us")
                } else if let Some(base) = c.strip_suffix("_m") {
                    format!("{base}_um")
                } else {
                    unreachable!("column {c} has a unit suffix")
                }
            })
            .collect();
        let mut out = String::with_capacity((self.len() + 1) * self.width() * 8);
        out.push_str(&header.join(","));
        out.push('\n');
        for row in self.rows() {
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write!(out, "{v}").expect("writing to a String cannot fail");
            }
            out.push('\n');
        }
        out
    }

    /// `gait.h`: a self-contained C99 header (only `<stdint.h>`, and `<avr/pgmspace.h>` on AVR)
    /// with the plan's settings and digest, the units, the `#define`s and the table.
    pub fn gait_h(&self) -> String {
        let mut h = String::with_capacity(self.len() * self.joints.count() * 8 + 8192);
        self.write_comment(&mut h);
        self.write_defines(&mut h);
        self.write_table(&mut h);
        h
    }

    fn write_comment(&self, h: &mut String) {
        let p = &self.plan;
        let (r, t, c) = (&p.robot, &p.timing, &p.controller);
        let own_timing = p
            .footprints
            .iter()
            .filter(|f| f.single_support_s.is_some() || f.double_support_s.is_some())
            .count();
        let joint_count = self.joints.count();
        let mut lines = vec![
            format!(
                "gait.h: a walking gait for a {joint_count}-DOF biped, planned by zmpwalk. Generated; do not edit."
            ),
            String::new(),
            format!("Plan     sha256 {}", self.plan_sha256),
            "         of the plan JSON as used, every default filled in (zmpwalk prints it)."
                .to_string(),
            format!(
                "Robot    shank_m {}, thigh_m {}, hip_width_m {}, ankle_height_m {},",
                Num(r.shank_m),
                Num(r.thigh_m),
                Num(r.hip_width_m),
                Num(r.ankle_height_m)
            ),
            format!(
                "         foot_length_m {}, foot_width_m {}, com_height_m {}",
                Num(r.foot_length_m),
                Num(r.foot_width_m),
                Num(r.com_height_m)
            ),
            format!(
                "Steps    {} footprints ({} steps{}), single_support_s {},",
                p.footprints.len(),
                p.footprints.len() - 2,
                if own_timing > 0 {
                    format!(", {own_timing} with their own timing")
                } else {
                    String::new()
                },
                Num(t.single_support_s)
            ),
            format!(
                "         double_support_s {}, start_s {}, end_s {}, step_height_m {}: {:.3} s",
                Num(t.double_support_s),
                Num(t.start_s),
                Num(t.end_s),
                Num(t.step_height_m),
                p.duration_s()
            ),
            format!(
                "Planner  {}: qe {}, r {}, preview_s {}, lead_s {}; dt_s {}",
                c.kind.name(),
                Num(c.qe),
                Num(c.r),
                Num(c.preview_s),
                Num(c.lead_s),
                Num(t.dt_s)
            ),
            format!(
                "Table    {} rows every {} us x {joint_count} joints x 2 bytes = {} bytes of flash",
                self.len(),
                self.period_us,
                self.flash_bytes()
            ),
            format!(
                "         (export.flash_budget_bytes {})",
                p.export.flash_budget_bytes
            ),
        ];
        lines.extend(if p.export.compensate_compliance {
            [
                "Commands each value is a servo's command: the planned angle plus what the servo",
                "         gives way under its load, (torque + damping * speed) / stiffness, so that",
                "         it lands on the plan (export.compensate_compliance true)",
            ]
            .map(String::from)
            .to_vec()
        } else {
            vec!["Commands each value is the planned angle (export.compensate_compliance false)".to_string()]
        });
        let half_lsb_deg = (self.quantizers[0].lsb_rad() / 2.0).to_degrees();
        match p.export.format {
            ExportFormat::Q15 => lines.extend([
                "Format   q15: each value is the joint angle divided by pi, as a signed Q15 fraction:"
                    .to_string(),
                "           angle [rad] = value * ZMPWALK_RAD_PER_LSB   (pi / 32768)".to_string(),
                format!("         rounded to nearest: within {half_lsb_deg:.4} deg (half an LSB) of the plan."),
            ]),
            ExportFormat::Radians { frac_bits } => lines.extend([
                format!(
                    "Format   q{frac_bits}: each value is the joint angle in radians with {frac_bits} fraction bits:"
                ),
                format!("           angle [rad] = value * ZMPWALK_RAD_PER_LSB   (2^-{frac_bits})"),
                format!("         rounded to nearest: within {half_lsb_deg:.4} deg (half an LSB) of the plan."),
            ]),
            ExportFormat::Servo => {
                lines.extend([
                    format!(
                        "Format   servo (preset {}): unsigned servo units, per joint",
                        p.export.servo.preset.name()
                    ),
                    "           value = zero + sign * units_per_rad * angle [rad], in [min, max]"
                        .to_string(),
                    "           angle [rad] = (value - zero) / (sign * units_per_rad)".to_string(),
                    "         rounded to nearest: within half a unit of the plan's angle.".to_string(),
                    "           joint          zero       sign  units_per_rad        min    max"
                        .to_string(),
                ]);
                for (name, m) in self.joints.names().iter().zip(&p.export.servo.maps(self.joints)) {
                    lines.push(format!(
                        "           {name:<14} {:<10} {:<+5} {:<20} {:<6} {}",
                        Num(m.zero).to_string(),
                        m.sign,
                        Num(m.units_per_rad).to_string(),
                        m.min,
                        m.max
                    ));
                }
            }
        }
        // The signs in plain words (the right-hand rule), not by the name of ROS's REP-103.
        let signs: &[&str] = if self.joints.hip_yaw {
            &[
                "Joints   a positive angle turns counter-clockwise seen from the tip of its axis:",
                "         hip yaws about +z (up), rolls about +x (forward), pitches and knees about",
                "         +y (left); zero is the straight leg with the foot flat, facing the pelvis's",
                "         way. Columns in ZMPWALK_J_* order.",
            ]
        } else {
            &[
                "Joints   a positive angle turns counter-clockwise seen from the tip of its axis:",
                "         rolls about +x (forward), pitches and knees about +y (left); zero is the",
                "         straight leg with the foot flat. Columns in ZMPWALK_J_* order.",
            ]
        };
        lines.extend(signs.iter().map(|l| l.to_string()));
        lines.extend([
            String::new(),
            "Use: include this file in one .c file only. Every ZMPWALK_PERIOD_US microseconds"
                .to_string(),
            "send row k = 0 ... ZMPWALK_SAMPLES - 1 to the joints; ZMPWALK_READ(k, j) reads an"
                .to_string(),
            "entry from program memory on every compiler.".to_string(),
        ]);
        c_comment(h, &lines);
    }

    fn write_defines(&self, h: &mut String) {
        /// `#define NAME VALUE /* NOTE */`, aligned.
        fn define(h: &mut String, name: &str, value: String, note: &str) {
            let line = if note.is_empty() {
                format!("#define {name:<27} {value}\n")
            } else {
                format!("#define {name:<27} {value:<21} /* {note} */\n")
            };
            h.push_str(&line);
        }
        h.push_str("#ifndef ZMPWALK_GAIT_H\n#define ZMPWALK_GAIT_H\n\n#include <stdint.h>\n\n");
        for (name, value, note) in [
            ("SAMPLES", self.len().to_string(), "rows of ZMPWALK_JOINTS"),
            (
                "PERIOD_US",
                self.period_us.to_string(),
                "time between rows [us]",
            ),
            (
                "JOINT_COUNT",
                self.joints.count().to_string(),
                "columns of ZMPWALK_JOINTS",
            ),
            (
                "TABLE_BYTES",
                self.flash_bytes().to_string(),
                "flash taken by ZMPWALK_JOINTS",
            ),
            (
                "PLAN_SHA256",
                format!("\"{}\"", self.plan_sha256),
                "SHA-256 of the plan JSON",
            ),
        ] {
            define(h, &format!("ZMPWALK_{name}"), value, note);
        }
        h.push_str("\n/* Column of each joint in a row. */\n");
        for (j, name) in self.joints.names().iter().enumerate() {
            define(
                h,
                &format!("ZMPWALK_J_{}", name.to_ascii_uppercase()),
                j.to_string(),
                "",
            );
        }
        h.push_str("\n/* Number format. */\n");
        let rad_per_lsb = format!("{:?}", 1.0 / self.quantizers[0].units_per_rad);
        match self.plan.export.format {
            ExportFormat::Q15 => {
                define(
                    h,
                    "ZMPWALK_FORMAT_Q15",
                    "1".into(),
                    "value = angle / pi in Q15",
                );
                define(h, "ZMPWALK_RAD_PER_LSB", rad_per_lsb, "pi / 32768");
            }
            ExportFormat::Radians { frac_bits } => {
                define(
                    h,
                    "ZMPWALK_FORMAT_QN",
                    "1".into(),
                    "value = angle [rad] * 2^N",
                );
                define(h, "ZMPWALK_FRAC_BITS", frac_bits.to_string(), "N");
                define(
                    h,
                    "ZMPWALK_RAD_PER_LSB",
                    rad_per_lsb,
                    &format!("2^-{frac_bits}"),
                );
            }
            ExportFormat::Servo => {
                define(
                    h,
                    "ZMPWALK_FORMAT_SERVO",
                    "1".into(),
                    "value in servo units",
                );
                if self.plan.export.servo.preset == ServoPreset::RcPwmUs {
                    define(
                        h,
                        "ZMPWALK_SERVO_RC_PWM_US",
                        "1".into(),
                        "servo units are RC pulse widths [us]",
                    );
                }
                h.push_str(
                    "/* Initialisers, one number per joint in ZMPWALK_J_* order, e.g.\n\
                     \x20  static const double zero[ZMPWALK_JOINT_COUNT] = ZMPWALK_SERVO_ZERO;\n\
                     \x20  angle [rad] = (value - zero[j]) * rad_per_unit[j]\n\
                     \x20  with rad_per_unit = sign / units_per_rad. */\n",
                );
                for (name, f) in [
                    ("ZMPWALK_SERVO_ZERO", (|q| q.zero) as fn(&Quantizer) -> f64),
                    ("ZMPWALK_SERVO_RAD_PER_UNIT", |q| 1.0 / q.units_per_rad),
                ] {
                    h.push_str(&format!("#define {name} {{ \\\n"));
                    let names = self.joints.names();
                    for (j, (joint, q)) in names.iter().zip(&self.quantizers).enumerate() {
                        let sep = if j + 1 < names.len() { "," } else { "" };
                        let value = format!("{:?}{sep}", f(q));
                        h.push_str(&format!("    {value:<24} /* {joint} */ \\\n"));
                    }
                    h.push_str("}\n");
                }
            }
        }
        let ty = self.c_type();
        let xc16 = if self.flash_bytes() <= PSV_PAGE_BYTES {
            "__psv__ __attribute__((space(psv)))"
        } else {
            "__prog__ __attribute__((space(prog)))"
        };
        let avr = if self.avr_parts() == 1 {
            format!(
                "#define ZMPWALK_ROM PROGMEM\n\
                 #define ZMPWALK_READ(k, j) (({ty})pgm_read_word(&ZMPWALK_JOINTS[(k)][(j)]))\n"
            )
        } else {
            let bytes = self.flash_bytes();
            format!(
                "/* The table is larger than one AVR object (32767 bytes): here it is {parts} arrays of\n\
                 \x20  at most ZMPWALK_AVR_PART_ROWS rows, placed after the program (in .text, so that the\n\
                 \x20  C library's PROGMEM data stays in the lowest 64 KB) and read with far reads. */\n\
                 #if !defined(__AVR_HAVE_ELPM__) || FLASHEND < {last}UL\n\
                 #error \"gait.h: the table takes {bytes} bytes of flash, more than this AVR holds: far reads of a table over 32 KB need an AVR with more than 64 KB of flash, such as the ATmega2560 (Arduino Mega, 256 KB). An ATmega328P (Arduino Uno) has 32 KB with its bootloader: export a shorter walk or a longer export period.\"\n\
                 #endif\n\
                 #define ZMPWALK_AVR_PARTS {parts}\n\
                 #define ZMPWALK_AVR_PART_ROWS {part_rows}\n\
                 #define ZMPWALK_ROM __attribute__((__section__(\".text.zmpwalk\")))\n\
                 #define ZMPWALK_READ(k, j) (({ty})pgm_read_word_far(zmpwalk_far((k), (j))))\n",
                parts = self.avr_parts(),
                part_rows = avr_part_rows(self.joints),
                last = bytes - 1,
            )
        };
        write!(
            h,
            "\n/* Placement in program memory: dsPIC (XC16) space(psv) for a table that fits one\n\
             \x20  32 KB PSV page, space(prog) for a larger one; AVR PROGMEM; elsewhere plain const\n\
             \x20  (which XC8 puts in program memory on a PIC18). */\n\
             #if defined(__XC16__)\n\
             #define ZMPWALK_ROM {xc16}\n\
             #define ZMPWALK_READ(k, j) (ZMPWALK_JOINTS[(k)][(j)])\n\
             #elif defined(__AVR__)\n\
             #include <avr/pgmspace.h>\n\
             {avr}\
             #else\n\
             #define ZMPWALK_ROM\n\
             #define ZMPWALK_READ(k, j) (ZMPWALK_JOINTS[(k)][(j)])\n\
             #endif\n\n"
        )
        .expect("writing to a String cannot fail");
    }

    /// Arrays the table is split into for AVR: 1, or one per [`avr_part_rows`] rows when the
    /// table is over [`AVR_OBJECT_MAX_BYTES`].
    pub fn avr_parts(&self) -> usize {
        if self.flash_bytes() <= AVR_OBJECT_MAX_BYTES {
            1
        } else {
            self.len().div_ceil(avr_part_rows(self.joints))
        }
    }

    /// The table: one array, and for a table split for AVR the same rows with the part
    /// boundaries between `#if defined(ZMPWALK_AVR_PARTS)` lines, then `zmpwalk_far`.
    fn write_table(&self, h: &mut String) {
        let ty = self.c_type();
        let part_rows = avr_part_rows(self.joints);
        let joint_count = self.joints.count();
        let whole = format!(
            "static const ZMPWALK_ROM {ty} ZMPWALK_JOINTS[ZMPWALK_SAMPLES][ZMPWALK_JOINT_COUNT] = {{\n"
        );
        let parts = self.avr_parts();
        let part = |p: usize| {
            let rows = part_rows.min(self.len() - p * part_rows);
            format!(
                "static const ZMPWALK_ROM {ty} ZMPWALK_JOINTS_{p}[{rows}][ZMPWALK_JOINT_COUNT] = {{\n"
            )
        };
        if parts == 1 {
            h.push_str(&whole);
        } else {
            write!(
                h,
                "#if defined(ZMPWALK_AVR_PARTS)\n{}#else\n{whole}#endif\n",
                part(0)
            )
            .expect("writing to a String cannot fail");
        }
        for (k, row) in self.rows().enumerate() {
            if parts > 1 && k > 0 && k % part_rows == 0 {
                write!(
                    h,
                    "#if defined(ZMPWALK_AVR_PARTS)\n}};\n{}#endif\n",
                    part(k / part_rows)
                )
                .expect("writing to a String cannot fail");
            }
            h.push_str("    {");
            for (j, code) in self.codes(row).iter().enumerate() {
                let sep = if j + 1 < joint_count { "," } else { "" };
                write!(h, " {code:>6}{sep}").expect("writing to a String cannot fail");
            }
            h.push_str(if k + 1 < self.len() { " },\n" } else { " }\n" });
        }
        h.push_str("};\n");
        if parts > 1 {
            h.push_str(
                "\n#if defined(ZMPWALK_AVR_PARTS)\n\
                 /* Far address of entry (k, j) (what ZMPWALK_READ reads on AVR). */\n\
                 static inline uint_farptr_t zmpwalk_far(uint16_t k, uint8_t j)\n{\n",
            );
            for p in (1..parts).rev() {
                let first = p * part_rows;
                writeln!(
                    h,
                    "    if (k >= {first}u) {{\n        return pgm_get_far_address(ZMPWALK_JOINTS_{p}) + 2ul * ((uint32_t)(k - {first}u) * ZMPWALK_JOINT_COUNT + j);\n    }}"
                )
                .expect("writing to a String cannot fail");
            }
            h.push_str(
                "    return pgm_get_far_address(ZMPWALK_JOINTS_0) + 2ul * ((uint32_t)k * ZMPWALK_JOINT_COUNT + j);\n}\n#endif\n",
            );
        }
        h.push_str("\n#endif /* ZMPWALK_GAIT_H */\n");
    }
}
