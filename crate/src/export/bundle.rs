//! The firmware bundle: one `.zip` with `gait.h`, `stabilizer.h` and, from `examples/firmware/`,
//! the example program of the plan's board (`export.board`) and its `README.md` of three steps,
//! all in one folder.
//! The CLI (`zmpwalk plan --bundle FILE`) and the page make it here from the same example texts
//! (the CLI holds them compiled in, the page fetches them), so both give the same bytes.
//!
//! | board | folder | the example |
//! |---|---|---|
//! | `arduino_uno`, `arduino_mega` | `zmpwalk_servo/` | the Arduino sketch with `gait_player.h` and its Makefile |
//! | `generic_c` | `zmpwalk_arm/` | the Cortex-M3 program for qemu, its Makefile and linker script |
//! | `dspic30f6014` | `zmpwalk_dspic/` | none: the README says how to read `gait.h` under XC16 |
//!
//! The READMEs are files of the examples rather than text made here: the page's module stays
//! small, and the repository's example folders carry the same three steps.
//!
//! The zip is written here, store-only (no compression; PKWARE's APPNOTE 6.3.10, sections 4.3
//! and 4.4): a local header and the data per file, then the central directory and its end
//! record. Every time stamp is 1980-01-01 00:00 (the first DOS date), so that the same files give
//! the same bytes. Written by hand rather than with the `zip` crate: this is the one archive the
//! project writes, a few dozen lines with its CRC-32, and the page's module has a size budget.

use super::Exports;
use super::board;
use crate::error::{ExportError, PlanError};
use crate::kinematics::Joints;
use crate::plan::{BoardKind, Export, ExportFormat, ServoPreset};

/// The example files of a bundle: their folder in the repository (and under the page's folder,
/// where `build-web.sh` copies `examples/`), the bundle's folder, and the files' names in both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Examples {
    pub dir: &'static str,
    pub folder: &'static str,
    pub names: &'static [&'static str],
}

impl Examples {
    /// The repository path of each file, in order.
    pub fn paths(&self) -> impl Iterator<Item = String> + '_ {
        self.names.iter().map(|n| format!("{}/{n}", self.dir))
    }
}

/// The examples of `board`, in the order [`firmware_zip`] wants their texts.
pub fn examples(board: BoardKind) -> Examples {
    match board {
        BoardKind::ArduinoUno | BoardKind::ArduinoMega => Examples {
            dir: "examples/firmware/arduino/zmpwalk_servo",
            folder: "zmpwalk_servo",
            names: &[
                "README.md",
                "zmpwalk_servo.ino",
                "gait_player.h",
                "Makefile",
            ],
        },
        BoardKind::GenericC => Examples {
            dir: "examples/firmware/arm",
            folder: "zmpwalk_arm",
            names: &["README.md", "zmpwalk_arm.c", "Makefile", "lm3s6965.ld"],
        },
        BoardKind::Dspic30f6014 => Examples {
            dir: "examples/firmware/dspic",
            folder: "zmpwalk_dspic",
            names: &["README.md"],
        },
    }
}

/// The board takes the Arduino sketch.
fn arduino(board: BoardKind) -> bool {
    matches!(board, BoardKind::ArduinoUno | BoardKind::ArduinoMega)
}

/// Whether the example of the plan's board can play its format: the Arduino sketch drives RC
/// servos, so with the `servo` format it needs the preset `rc_pwm_us`.
pub fn check(export: &Export) -> Result<(), ExportError> {
    if arduino(export.board)
        && export.format == ExportFormat::Servo
        && export.servo.preset != ServoPreset::RcPwmUs
    {
        return Err(ExportError::BoardServo {
            board: board::title(export.board),
            preset: export.servo.preset.name(),
        });
    }
    Ok(())
}

/// The Arduino sketch's pulse at angle 0 \[µs\]: its trims are the calibration's zero minus this.
const SKETCH_CENTRE_US: f64 = 1500.0;

/// The sketch `ino` (`zmpwalk_servo.ino`) with its `JOINTS` table's `trim_us` and `sign` from the
/// plan's calibration (`export.servo.joints`), so that what the user calibrated reaches the
/// servos in every format: with `q15` or `qN` gait.h holds angles and the sketch applies the trim
/// (the zero minus 1500 µs, to the µs) and the sign; with `servo` gait.h's pulse widths hold them
/// already and the sketch's stay 0 and +1. The sketch plays angles at 2000 µs per π rad, so in an
/// angle format a calibration it cannot apply (another preset's units, a `units_per_rad`) is an
/// error, never dropped; `min` and `max` are the calibration check's
/// ([`crate::export::firmware::servo_ranges`]).
pub fn sketch(ino: &str, export: &Export, joints: Joints) -> Result<String, ExportError> {
    let names = joints.names();
    let overrides = joints.select(export.servo.joints.as_array());
    let angles = export.format != ExportFormat::Servo;
    let mut out = String::with_capacity(ino.len());
    for line in ino.split_inclusive('\n') {
        let joint = names.iter().enumerate().find(|(_, n)| {
            let tag = format!("// {n}");
            let body = line.trim_end();
            body.ends_with(&tag) || body.ends_with(&format!("{tag} (12 joints only)"))
        });
        let (j, o) = match joint {
            Some((j, _)) if angles => (j, overrides[j].cloned().unwrap_or_default()),
            _ => {
                out.push_str(line);
                continue;
            }
        };
        let name = names[j];
        if o.units_per_rad.is_some() {
            return Err(ExportError::SketchCalibration {
                joint: name,
                field: "units_per_rad",
                preset: export.servo.preset.name(),
            });
        }
        if (o.zero.is_some() || o.sign.is_some()) && export.servo.preset != ServoPreset::RcPwmUs {
            return Err(ExportError::SketchCalibration {
                joint: name,
                field: if o.zero.is_some() { "zero" } else { "sign" },
                preset: export.servo.preset.name(),
            });
        }
        let trim_us = o.zero.map_or(0.0, |z| (z - SKETCH_CENTRE_US).round());
        let sign = o.sign.unwrap_or(1);
        out.push_str(&with_trim(line, trim_us as i64, sign));
    }
    Ok(out)
}

/// A `JOINTS` line (`{2, 22, 0, +1},  // r_hip_roll` or `HIP_YAW(A0, 32, 0, +1)  // r_hip_yaw …`)
/// with its third and fourth fields `trim_us` and `sign`.
fn with_trim(line: &str, trim_us: i64, sign: i8) -> String {
    let open = line.find(['{', '(']).unwrap_or(0);
    let close = line[open..]
        .find(['}', ')'])
        .map_or(line.len(), |c| open + c);
    let fields: Vec<&str> = line[open + 1..close].split(", ").collect();
    let mut fields: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
    if fields.len() == 4 {
        fields[2] = trim_us.to_string();
        fields[3] = format!("{sign:+}");
    }
    format!("{}{}{}", &line[..=open], fields.join(", "), &line[close..])
}

/// The bundle of `exports` for its plan's board: `texts` are the files of [`examples`], in
/// order; the Arduino sketch gets the plan's calibration ([`sketch`]). Errors: another number
/// of texts, and those of [`check`] and [`sketch`].
pub fn firmware_zip(exports: &Exports, texts: &[&str]) -> Result<Vec<u8>, PlanError> {
    let export = &exports.walk.plan.export;
    let examples = examples(export.board);
    if texts.len() != examples.names.len() {
        return Err(ExportError::Examples {
            board: export.board.name(),
            expected: examples.names.len(),
            given: texts.len(),
        }
        .into());
    }
    check(export)?;
    let [gait_h, stabilizer_h] =
        [super::File::GaitH, super::File::StabilizerH].map(|f| exports.file(f));
    let joints = exports.walk.plan.robot.joints();
    let texts: Vec<String> = examples
        .names
        .iter()
        .zip(texts)
        .map(|(&n, &t)| {
            if n == "zmpwalk_servo.ino" {
                sketch(t, export, joints)
            } else {
                Ok(t.to_string())
            }
        })
        .collect::<Result<_, _>>()?;
    let path = |name: &str| format!("{}/{name}", examples.folder);
    let mut entries = vec![
        (path("gait.h"), gait_h.as_bytes()),
        (path("stabilizer.h"), stabilizer_h.as_bytes()),
    ];
    entries.extend(
        examples
            .names
            .iter()
            .zip(&texts)
            .map(|(n, t)| (path(n), t.as_bytes())),
    );
    Ok(zip(&entries))
}

/// CRC-32 of the zip format (IEEE 802.3, reflected, polynomial 0xEDB88320), a bit at a time:
/// no table in the module, and fast enough for a header of a few hundred kilobytes.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = (crc >> 1) ^ (0xEDB8_8320 & (crc & 1).wrapping_neg());
        }
    }
    !crc
}

/// A store-only zip of `files` (name, bytes) in order. Sizes and offsets are 32-bit: a bundle
/// holds a table of at most [`crate::plan::MAX_SAMPLES`] rows, far below 4 GB.
fn zip(files: &[(String, &[u8])]) -> Vec<u8> {
    /// Version 1.0 (stored files), no flags, method 0 (stored), time 00:00, date 1980-01-01.
    const HEAD: [u16; 5] = [10, 0, 0, 0, (1 << 5) | 1];
    let u16s = |out: &mut Vec<u8>, vs: &[u16]| vs.iter().for_each(|v| out.extend(v.to_le_bytes()));
    let u32s = |out: &mut Vec<u8>, vs: &[u32]| vs.iter().for_each(|v| out.extend(v.to_le_bytes()));
    let mut out = Vec::with_capacity(files.iter().map(|(n, d)| 100 + n.len() + d.len()).sum());
    let mut central = Vec::new();
    for (name, data) in files {
        let offset = out.len() as u32;
        let sizes = [crc32(data), data.len() as u32, data.len() as u32];
        // Local file header: signature, HEAD, CRC and sizes, name length, no extra field.
        u32s(&mut out, &[0x0403_4b50]);
        u16s(&mut out, &HEAD);
        u32s(&mut out, &sizes);
        u16s(&mut out, &[name.len() as u16, 0]);
        out.extend(name.as_bytes());
        out.extend_from_slice(data);
        // Central directory entry: made by version 2.0 (MS-DOS attributes, none set), HEAD,
        // CRC and sizes, name length, no extra field, comment or disk, the local header's offset.
        u32s(&mut central, &[0x0201_4b50]);
        u16s(&mut central, &[20]);
        u16s(&mut central, &HEAD);
        u32s(&mut central, &sizes);
        u16s(&mut central, &[name.len() as u16, 0, 0, 0, 0]);
        u32s(&mut central, &[0, offset]);
        central.extend(name.as_bytes());
    }
    let (start, size, count) = (out.len() as u32, central.len() as u32, files.len() as u16);
    out.extend(central);
    // End of central directory: one disk, the entry count twice, its size and offset.
    u32s(&mut out, &[0x0605_4b50]);
    u16s(&mut out, &[0, 0, count, count]);
    u32s(&mut out, &[size, start]);
    u16s(&mut out, &[0]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Plan;
    use crate::table::JointTable;

    #[test]
    fn crc32_of_the_check_string() {
        // The CRC-32 check value of "123456789" (the IEEE polynomial, reflected).
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    #[test]
    fn an_empty_zip_is_its_end_record() {
        let z = zip(&[]);
        assert_eq!(z.len(), 22);
        assert_eq!(z[..4], 0x0605_4b50u32.to_le_bytes());
    }

    #[test]
    fn a_zip_holds_each_file_after_its_header_and_lists_it_once() {
        let files = [
            ("a/x.txt".to_string(), &b"hello"[..]),
            ("b".to_string(), &b""[..]),
        ];
        let z = zip(&files);
        // Local headers of 30 bytes and the name, the data; central entries of 46 and the
        // name; the end record of 22.
        assert_eq!(z.len(), (30 + 7 + 5) + (30 + 1) + (46 + 7) + (46 + 1) + 22);
        assert_eq!(&z[30..37], b"a/x.txt");
        assert_eq!(&z[37..42], b"hello");
        assert_eq!(z[14..18], crc32(b"hello").to_le_bytes());
        let end = &z[z.len() - 22..];
        assert_eq!(end[10..12], 2u16.to_le_bytes());
    }

    /// The bundle of `plan`, with one text per example file (the file's own name).
    fn bundle(plan: &Plan, extra: usize) -> Result<Vec<u8>, PlanError> {
        let walk = crate::walk::plan(plan).unwrap();
        let table = JointTable::new(&walk);
        let exports = Exports::new(&walk, &table).unwrap();
        let names = examples(plan.export.board).names;
        let texts: Vec<&str> = names
            .iter()
            .copied()
            .chain(["extra"; 2].into_iter().take(extra))
            .collect();
        firmware_zip(&exports, &texts)
    }

    #[test]
    fn the_bundle_takes_exactly_the_boards_example_files() {
        let mut plan = Plan::default();
        plan.export.board = BoardKind::GenericC;
        assert!(bundle(&plan, 0).is_ok());
        assert_eq!(
            bundle(&plan, 1).unwrap_err(),
            PlanError::Export(ExportError::Examples {
                board: "generic_c",
                expected: 4,
                given: 5
            })
        );
    }

    #[test]
    fn an_arduino_bundle_refuses_servos_that_are_not_rc() {
        let mut plan = Plan::default();
        plan.export.format = ExportFormat::Servo;
        plan.export.servo.preset = ServoPreset::DynamixelAx;
        let e = bundle(&plan, 0).unwrap_err();
        assert_eq!(
            e,
            PlanError::Export(ExportError::BoardServo {
                board: "Arduino Uno (ATmega328P)",
                preset: "dynamixel_ax"
            })
        );
        assert_eq!(e.field().unwrap().to_string(), "export.servo.preset");
        // The same servos in angles (q15), or on a board of the user's own: no refusal.
        plan.export.format = ExportFormat::Q15;
        assert!(check(&plan.export).is_ok());
        plan.export.format = ExportFormat::Servo;
        plan.export.board = BoardKind::GenericC;
        assert!(check(&plan.export).is_ok());
    }
}
