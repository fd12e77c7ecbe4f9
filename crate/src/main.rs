//! `zmpwalk`: plan a biped walk from a plan JSON and write its joint table.
//!
//! ```text
//! zmpwalk plan --example                 print the default plan
//! zmpwalk plan PLAN.json --out DIR       plan it, write DIR/joints.csv, DIR/result.json,
//!                                        DIR/gait.h and DIR/joints_fixed.csv
//! zmpwalk plan --example --out DIR       the same for the default plan
//! ```
//! `--format`, `--servo-preset` and `--flash-budget` override the plan's `export` section.
//! Errors are one line on stderr and exit code 1; nothing is written.
//!
//! Native only: `cargo test --target wasm32-unknown-unknown` builds every binary of the package,
//! and there this one is empty.
#![cfg_attr(target_arch = "wasm32", no_main)]
#![cfg(not(target_arch = "wasm32"))]

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use zmpwalk::export::firmware::Firmware;
use zmpwalk::export::{Exports, File};
use zmpwalk::kinematics::ALL_JOINT_NAMES;
use zmpwalk::plan::{ExportFormat, ServoPreset};
use zmpwalk::table::JointTable;
use zmpwalk::{Plan, Walk};

#[derive(Parser)]
#[command(
    name = "zmpwalk",
    version,
    about = "Walking patterns for a 10-DOF biped (ZMP tracking, closed-form IK)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a walk. With --example and no --out, print the default plan instead.
    Plan {
        /// The plan JSON (format zmpwalk-plan/1).
        #[arg(required_unless_present = "example", conflicts_with = "example")]
        plan: Option<PathBuf>,
        /// Use the default plan (8 steps of 5 cm).
        #[arg(long)]
        example: bool,
        /// Folder to write joints.csv, result.json, gait.h and joints_fixed.csv into (created
        /// if missing).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        export: ExportArgs,
    },
}

/// Overrides of the plan's `export` section.
#[derive(clap::Args)]
struct ExportArgs {
    /// Number format of gait.h: q15 (angle/pi), q0 ... q14 (radians with N fraction bits) or
    /// servo (export.format).
    #[arg(long, value_name = "FORMAT")]
    format: Option<ExportFormat>,
    /// Servo preset: rc_pwm_us, dynamixel_ax, dynamixel_x or kondo_ics
    /// (export.servo.preset); implies --format servo.
    #[arg(long, value_name = "NAME")]
    servo_preset: Option<ServoPreset>,
    /// Largest table gait.h may hold, in bytes (export.flash_budget_bytes).
    #[arg(long, value_name = "BYTES")]
    flash_budget: Option<u64>,
}

impl ExportArgs {
    /// Puts the overrides into the plan and checks it again.
    fn apply(&self, plan: &mut Plan) -> Result<(), String> {
        if let Some(preset) = self.servo_preset {
            match self.format {
                Some(ExportFormat::Servo) | None => {}
                Some(other) => {
                    return Err(format!("--servo-preset needs --format servo, got {other}"));
                }
            }
            plan.export.format = ExportFormat::Servo;
            plan.export.servo.preset = preset;
        }
        if let Some(format) = self.format {
            plan.export.format = format;
        }
        if let Some(bytes) = self.flash_budget {
            plan.export.flash_budget_bytes = bytes;
        }
        plan.validate().map_err(|e| e.to_string())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(command: Command) -> Result<(), String> {
    let Command::Plan {
        plan,
        example,
        out,
        export,
    } = command;
    // `--example` alone prints the default plan (with any export overrides).
    let print_plan = plan.is_none() && out.is_none();
    let mut plan = match plan {
        Some(path) => {
            let text =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            Plan::from_json(&text).map_err(|e| e.to_string())?
        }
        None => {
            debug_assert!(example);
            Plan::default()
        }
    };
    export.apply(&mut plan)?;
    if print_plan {
        println!("{}", plan.to_json());
        return Ok(());
    }
    let walk = zmpwalk::plan(&plan).map_err(|e| e.to_string())?;
    let table = JointTable::new(&walk);
    // Every file is made before any is written: an export error leaves nothing behind.
    let exports = Exports::new(&walk, &table).map_err(|e| e.to_string())?;
    let files = File::ALL.map(|f| (f.name(), exports.file(f)));
    if let Some(dir) = &out {
        write_all(dir, &files)?;
    }
    print_summary(&walk, exports.firmware(), out.as_deref(), &files);
    Ok(())
}

fn write_all(dir: &Path, files: &[(&str, String)]) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

fn print_summary(walk: &Walk, firmware: &Firmware, out: Option<&Path>, files: &[(&str, String)]) {
    let m = &walk.metrics;
    println!("plan sha256       {}", firmware.plan_sha256);
    println!("controller        {}", walk.plan.controller.kind.name());
    println!("duration          {:.3} s", m.duration_s);
    println!(
        "samples           {} at dt {} s, {} exported every {} s",
        m.samples, walk.plan.timing.dt_s, m.export_samples, walk.plan.timing.export_period_s
    );
    println!(
        "max |ZMP - ref|   x {:.3} mm, y {:.3} mm",
        m.max_zmp_error_m[0] * 1e3,
        m.max_zmp_error_m[1] * 1e3
    );
    let where_ = if m.min_support_margin_m < 0.0 {
        "OUTSIDE the support area"
    } else {
        "inside the support area"
    };
    println!(
        "support margin    {:.3} mm at t = {:.3} s ({where_})",
        m.min_support_margin_m * 1e3,
        m.min_support_margin_t_s
    );
    println!("peak joint speed  [rad/s]");
    for (name, v) in ALL_JOINT_NAMES.iter().zip(m.peak_joint_speed_rad_s) {
        println!("  {name:<14} {v:.3}");
    }
    let export = &walk.plan.export;
    let preset = match export.format {
        ExportFormat::Servo => format!(" ({})", export.servo.preset.name()),
        _ => String::new(),
    };
    println!(
        "export            {}{preset}: {} rows x 10 joints, {} bytes of flash (budget {} bytes)",
        export.format,
        firmware.len(),
        firmware.flash_bytes(),
        export.flash_budget_bytes
    );
    if let Some(dir) = out {
        for (name, text) in files {
            println!("wrote {} ({} bytes)", dir.join(name).display(), text.len());
        }
    }
}
