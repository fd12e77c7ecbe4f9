//! `zmpwalk`: plan a biped walk from a plan JSON and write its joint table.
//!
//! ```text
//! zmpwalk plan --example                 print the default plan
//! zmpwalk plan PLAN.json --out DIR       plan it, write DIR/joints.csv, DIR/result.json,
//!                                        DIR/gait.h, DIR/stabilizer.h, DIR/joints_fixed.csv,
//!                                        DIR/loads.csv and the robot models DIR/robot.xml,
//!                                        DIR/robot.urdf
//! zmpwalk plan --example --out DIR       the same for the default plan
//! zmpwalk plan PLAN.json --bundle FILE   also write the firmware bundle (a .zip: gait.h,
//!                                        stabilizer.h, the example program of export.board,
//!                                        a README)
//! zmpwalk frontier PLAN.json             fastest stable single support per controller
//! zmpwalk frontier --example             the same for the default plan
//! zmpwalk simulate PLAN.json [--out DIR] the joint table played in a rigid-body simulation:
//!                                        a summary; with --out DIR/sim.csv and DIR/sim.json
//! zmpwalk simulate --example [--out DIR] the same for the default plan
//! zmpwalk simulate ... --push T,AXIS,IMPULSE
//!                                        the same with the pelvis pushed (repeatable)
//! zmpwalk schema [--json]                the plan's settings (the user guide's table)
//! ```
//! `--board`, `--format`, `--servo-preset` and `--flash-budget` override the plan's `export`
//! section.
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
use zmpwalk::export::{Exports, File, ROBOT_MODELS, board, bundle};
use zmpwalk::frontier::{self, Bracket, Trial};
use zmpwalk::plan::{BoardKind, ExportFormat, ServoPreset};
use zmpwalk::summary::{self, Key};
use zmpwalk::table::JointTable;
use zmpwalk::{Plan, Walk};
use zmpwalk_physics as physics;
use zmpwalk_physics::fix;

/// mimalloc keeps memory freed by one walk for the next (see Cargo.toml).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[derive(Parser)]
#[command(
    name = "zmpwalk",
    version,
    about = "Walking patterns for a 10- or 12-DOF biped (ZMP tracking, closed-form IK)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a walk. With --example and no --out, print the default plan instead.
    Plan {
        #[command(flatten)]
        plan: PlanSource,
        /// Folder to write joints.csv, result.json, gait.h, stabilizer.h, joints_fixed.csv,
        /// loads.csv and the robot models robot.xml (MuJoCo) and robot.urdf into (created if
        /// missing).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write the firmware bundle to this file: a .zip of gait.h, stabilizer.h, the
        /// example program of the plan's board (export.board) and a README of three steps.
        #[arg(long, value_name = "FILE")]
        bundle: Option<PathBuf>,
        #[command(flatten)]
        export: ExportArgs,
    },
    /// Per controller, the shortest single-support time (double support and footprint
    /// overrides scaled in the same ratio) whose multi-mass ZMP verdict is still stable,
    /// found by bisection to 10 ms.
    Frontier {
        #[command(flatten)]
        plan: PlanSource,
        /// Fastest single-support time to try [s].
        #[arg(long, default_value_t = frontier::DEFAULT_BRACKET_S[0])]
        min_s: f64,
        /// Slowest single-support time to try [s].
        #[arg(long, default_value_t = frontier::DEFAULT_BRACKET_S[1])]
        max_s: f64,
        /// Print the results as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Replay the plan's joint table on its servos in a rigid-body simulation (rapier3d) and
    /// say whether the robot walks, falls, rocks or slips (thresholds in the plan's `sim`).
    Simulate {
        #[command(flatten)]
        plan: PlanSource,
        /// Folder to write sim.csv and sim.json into (created if missing).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Push the pelvis: at T [s] of the table, along +x, -x, +y or -y, an impulse [N s]
        /// applied as a constant force over 0.1 s (e.g. 3.0,+x,0.5). Repeatable.
        #[arg(long, value_name = "T,AXIS,IMPULSE", allow_hyphen_values = true)]
        push: Vec<String>,
    },
    /// Find the nearest plan that walks: the smallest change of COM height, step timing,
    /// stride, step height, COM generator or usable torque fraction whose planner checks pass
    /// and whose physics replay walks, also with the pelvis's mass 1 cm ahead of and behind the
    /// plan's.
    Fix {
        #[command(flatten)]
        plan: PlanSource,
        /// Write the plan found to this file.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Print the candidates tried, with their outcomes, as JSON instead of a list.
        #[arg(long)]
        json: bool,
    },
    /// Print the plan's settings (path, unit, default, allowed values, meaning) as the
    /// user guide's Markdown table, or with --json as the page's form reads them.
    Schema {
        /// Print the groups of fields as JSON.
        #[arg(long)]
        json: bool,
    },
}

/// Overrides of the plan's `export` section.
/// The plan a command reads: a file, or `--example`.
#[derive(clap::Args)]
struct PlanSource {
    /// The plan JSON (format zmpwalk-plan/1).
    #[arg(required_unless_present = "example", conflicts_with = "example")]
    plan: Option<PathBuf>,
    /// Use the default plan (9 steps: 8 of 5 cm and the closing step).
    #[arg(long)]
    example: bool,
}

impl PlanSource {
    /// The plan in the file, or the default plan for `--example`.
    fn read(&self) -> Result<Plan, String> {
        match &self.plan {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                Plan::from_json(&text).map_err(refused)
            }
            None => Ok(Plan::default()),
        }
    }
}

#[derive(clap::Args)]
struct ExportArgs {
    /// Board of the firmware bundle and the flash fit: arduino_uno, arduino_mega, generic_c or
    /// dspic30f6014 (export.board).
    #[arg(long, value_name = "NAME")]
    board: Option<BoardKind>,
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
        if let Some(board) = self.board {
            plan.export.board = board;
        }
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
        plan.validate().map_err(refused)
    }
}

fn main() -> ExitCode {
    // SAFETY: called first, before any thread or handler exists; SIG_DFL is a valid disposition.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// A refusal as the CLI prints it, one line: the core's message in words, then the field of the
/// plan JSON it is about in brackets, unless the message names it (the page shows that path on
/// hover).
fn refused(e: impl Into<zmpwalk::error::PlanError>) -> String {
    let e = e.into();
    let message = e.to_string();
    match e.field().map(|f| f.to_string()) {
        Some(field) if !message.contains(&field) => format!("{message} [{field}]"),
        _ => message,
    }
}

fn run(command: Command) -> Result<(), String> {
    match command {
        Command::Schema { json } => {
            if json {
                let groups = zmpwalk::plan::schema::groups();
                println!(
                    "{}",
                    serde_json::to_string_pretty(&groups).map_err(|e| e.to_string())?
                );
            } else {
                print!("{}", zmpwalk::plan::schema::markdown());
            }
            Ok(())
        }
        Command::Plan {
            plan,
            out,
            bundle,
            export,
        } => {
            // `--example` alone prints the default plan (with any export overrides).
            let print_plan = plan.plan.is_none() && out.is_none() && bundle.is_none();
            let mut plan = plan.read()?;
            export.apply(&mut plan)?;
            if print_plan {
                println!("{}", plan.to_json());
                return Ok(());
            }
            run_plan(&plan, out, bundle)
        }
        Command::Frontier {
            plan,
            min_s,
            max_s,
            json,
        } => run_frontier(&plan.read()?, min_s, max_s, json),
        Command::Simulate { plan, out, push } => run_simulate(&plan.read()?, out, &push),
        Command::Fix { plan, out, json } => run_fix(&plan.read()?, out, json),
    }
}

/// The example files of the firmware bundles ([`bundle::examples`] names them), compiled in.
const EXAMPLES: [(&str, &str); 9] = [
    (
        "examples/firmware/arduino/zmpwalk_servo/README.md",
        include_str!("../../../examples/firmware/arduino/zmpwalk_servo/README.md"),
    ),
    (
        "examples/firmware/arm/README.md",
        include_str!("../../../examples/firmware/arm/README.md"),
    ),
    (
        "examples/firmware/dspic/README.md",
        include_str!("../../../examples/firmware/dspic/README.md"),
    ),
    (
        "examples/firmware/arduino/zmpwalk_servo/zmpwalk_servo.ino",
        include_str!("../../../examples/firmware/arduino/zmpwalk_servo/zmpwalk_servo.ino"),
    ),
    (
        "examples/firmware/arduino/zmpwalk_servo/gait_player.h",
        include_str!("../../../examples/firmware/arduino/zmpwalk_servo/gait_player.h"),
    ),
    (
        "examples/firmware/arduino/zmpwalk_servo/Makefile",
        include_str!("../../../examples/firmware/arduino/zmpwalk_servo/Makefile"),
    ),
    (
        "examples/firmware/arm/zmpwalk_arm.c",
        include_str!("../../../examples/firmware/arm/zmpwalk_arm.c"),
    ),
    (
        "examples/firmware/arm/Makefile",
        include_str!("../../../examples/firmware/arm/Makefile"),
    ),
    (
        "examples/firmware/arm/lm3s6965.ld",
        include_str!("../../../examples/firmware/arm/lm3s6965.ld"),
    ),
];

/// The firmware bundle of `exports` for its plan's board.
fn firmware_zip(exports: &Exports) -> Result<Vec<u8>, String> {
    let examples = bundle::examples(exports.firmware().plan.export.board);
    let texts = examples
        .paths()
        .map(|p| {
            EXAMPLES
                .iter()
                .find(|(path, _)| *path == p)
                .map(|(_, text)| *text)
                .ok_or_else(|| format!("{p}: not compiled into this zmpwalk"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    bundle::firmware_zip(exports, &texts).map_err(refused)
}

fn run_plan(plan: &Plan, out: Option<PathBuf>, bundle: Option<PathBuf>) -> Result<(), String> {
    let walk = zmpwalk::plan(plan).map_err(refused)?;
    let table = JointTable::new(&walk);
    // Every file is made before any is written: an export error leaves nothing behind.
    let exports = Exports::new(&walk, &table).map_err(refused)?;
    let files: Vec<(&str, String)> = File::ALL
        .map(|f| (f.name(), exports.file(f)))
        .into_iter()
        .chain(ROBOT_MODELS.map(|(name, model)| (name, model(&walk.plan))))
        .collect();
    let bundle = bundle
        .map(|path| firmware_zip(&exports).map(|zip| (path, zip)))
        .transpose()?;
    if let Some(dir) = &out {
        write_all(dir, &files)?;
    }
    if let Some((path, zip)) = &bundle {
        std::fs::write(path, zip).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    print_summary(&walk, exports.firmware(), out.as_deref(), &files);
    match physics::simulate(&walk, &table) {
        Ok(sim) => print_answer(&physics::Answer::new(&walk, &sim)),
        Err(e) => println!("answer            the physics replay cannot run: {e}"),
    }
    if let Some((path, zip)) = &bundle {
        let board = board::title(plan.export.board);
        println!(
            "wrote {} ({} bytes, for {board})",
            path.display(),
            zip.len()
        );
    }
    Ok(())
}

/// Per joint, the worst first: peak torque against the usable torque, peak speed against the
/// torque-speed line at that sample's torque.
fn print_servo_table(walk: &Walk) {
    let s = &walk.verification.servo;
    let names = walk.plan.robot.joints().names();
    println!(
        "  {:<14} {:>9} {:>9} {:>6}  {:>9} {:>9} {:>6}",
        "joint", "peak_Nm", "usable", "ratio", "peak_rad_s", "limit", "ratio"
    );
    let shown = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
    let ratio = |r: Option<f64>| match r {
        Some(r) if r.is_finite() => format!("{r:.2}"),
        Some(_) => "inf".to_string(),
        None => "-".to_string(),
    };
    for j in s.worst_first() {
        println!(
            "  {:<14} {:>9.3} {:>9} {:>6}  {:>10.3} {:>9} {:>6}",
            names[j],
            s.peak_torque_nm[j],
            shown(s.usable_torque_nm[j]),
            ratio(s.torque_ratio(j)),
            s.peak_speed_rad_s[j],
            shown(s.speed_limit_rad_s[j]),
            ratio(s.speed_ratio(j)),
        );
    }
}

fn run_frontier(plan: &Plan, min_s: f64, max_s: f64, json: bool) -> Result<(), String> {
    let bracket = Bracket::new(min_s, max_s).map_err(refused)?;
    let rows = frontier::frontier(plan, bracket, |_, _| {}).map_err(refused)?;
    if json {
        let text = serde_json::to_string_pretty(&rows).expect("frontier results serialise");
        println!("{text}");
        return Ok(());
    }
    let t = &plan.timing;
    println!(
        "plan: single support {} s, double support {} s; required margin {:.3} mm{}",
        t.single_support_s,
        t.double_support_s,
        plan.verify.min_margin_m * 1e3,
        if plan.verify.multibody_correction {
            format!(", multi-body correction x{}", plan.verify.correction_passes)
        } else {
            String::new()
        }
    );
    println!(
        "searched single support in [{}, {}] s to {} s, double support scaled in the same ratio",
        bracket.min_s,
        bracket.max_s,
        frontier::RESOLUTION_S
    );
    println!();
    println!(
        "{:<10} {:>9} {:>9} {:>11}  faster (not stable)",
        "controller", "single_s", "double_s", "margin_mm"
    );
    for row in &rows {
        let name = row.controller.name();
        let note = row.outcome.note();
        match row.outcome.fastest() {
            Some(fastest) => {
                let margin = match fastest.trial {
                    Trial::Stable { min_margin_m } => format!("{:.3}", min_margin_m * 1e3),
                    _ => unreachable!("the fastest probe of a stable outcome is stable"),
                };
                println!(
                    "{name:<10} {:>9.3} {:>9.3} {margin:>11}  {note}",
                    fastest.single_support_s, fastest.double_support_s
                );
            }
            None => println!("{name:<10} {:>9} {:>9} {:>11}  {note}", "-", "-", "-"),
        }
    }
    Ok(())
}

fn run_simulate(plan: &Plan, out: Option<PathBuf>, pushes: &[String]) -> Result<(), String> {
    let pushes = pushes
        .iter()
        .map(|p| p.parse::<physics::Push>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let walk = zmpwalk::plan(plan).map_err(refused)?;
    let table = JointTable::new(&walk);
    let perturbation = physics::Perturbation {
        pushes,
        ..physics::Perturbation::default()
    };
    let sim = physics::simulate_perturbed(&walk, &table, &perturbation, &mut |_| {}).map_err(
        |e| match e {
            physics::ReplayError::Plan(e) => refused(e),
            physics::ReplayError::Push(e) => e.to_string(),
        },
    )?;
    let files = [
        ("sim.csv", physics::sim_csv(&sim)),
        ("sim.json", physics::sim_json(plan, &sim)),
    ];
    if let Some(dir) = &out {
        write_all(dir, &files)?;
    }
    let s = &plan.sim;
    println!(
        "physics           rapier3d, step {} s, friction {}, command {}, settle {} s",
        s.dt_s,
        s.friction,
        s.command.name(),
        s.settle_s
    );
    println!(
        "replayed          {} of {} rows, {} steps",
        sim.samples.len(),
        table.len(),
        sim.steps
    );
    for p in &sim.pushes {
        println!(
            "push              {} N·s along {} at t = {} s over {} s ({:.1} N)",
            p.impulse_ns,
            p.axis.name(),
            p.t_s,
            physics::PUSH_DURATION_S,
            p.impulse_ns / physics::PUSH_DURATION_S
        );
    }
    let mm = |v: f64| format!("{:.1} mm", v * 1e3);
    let at = |p: [f64; 3]| format!("({:.4}, {:.4}, {:.4}) m", p[0], p[1], p[2]);
    println!(
        "final pelvis      {} (plan {}), {} off horizontally, heading {:.1}° (plan {:.1}°)",
        at(sim.final_pelvis_m),
        at(sim.planned_pelvis_m),
        mm((sim.final_pelvis_m[0] - sim.planned_pelvis_m[0])
            .hypot(sim.final_pelvis_m[1] - sim.planned_pelvis_m[1])),
        sim.final_pelvis_yaw_rad.to_degrees(),
        sim.planned_pelvis_yaw_rad.to_degrees()
    );
    println!("verdict           {}", sim.verdict_text());
    for f in sim
        .failures
        .iter()
        .filter(|f| Some(**f) != sim.first_failure)
    {
        println!("also              {f}");
    }
    println!(
        "  {:<14} {:>9} {:>9} {:>11}",
        "joint", "peak_Nm", "stall_Nm", "at_limit_s"
    );
    for j in &sim.joints {
        println!(
            "  {:<14} {:>9.3} {:>9} {:>11.3}",
            j.name,
            j.peak_torque_nm,
            j.limit_nm.map_or("-".to_string(), |l| format!("{l:.3}")),
            j.time_at_limit_s
        );
    }
    if let Some(dir) = out {
        for (name, text) in &files {
            println!("wrote {} ({} bytes)", dir.join(name).display(), text.len());
        }
    }
    print_answer(&physics::Answer::new(&walk, &sim));
    Ok(())
}

/// The answer to "will it walk?", one line each under the label `answer`, and where it does
/// not walk the way to a plan that does.
fn print_answer(answer: &physics::Answer) {
    for (i, line) in answer.lines().iter().enumerate() {
        println!("{:<18}{line}", if i == 0 { "answer" } else { "" });
    }
    if answer.verdict != physics::Verdict::Walks || answer.advice.is_some() {
        println!(
            "{:<18}zmpwalk fix PLAN --out FIXED.json finds the nearest plan that walks",
            ""
        );
    }
}

fn run_fix(plan: &Plan, out: Option<PathBuf>, json: bool) -> Result<(), String> {
    if !json {
        println!("{}", fix::SEARCHING);
    }
    let mut n = 0;
    let result = fix::fix(plan, |c, total| {
        n += 1;
        if !json {
            println!("{n:>4}/{total} {}", c.line(plan));
        }
    })
    .map_err(refused)?;
    if let (Some(path), Some(found)) = (&out, &result.plan) {
        std::fs::write(path, found.to_json()).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if json {
        let text = serde_json::json!({
            "candidates": result.candidates,
            "tried": result.tried,
            "found": result.found().map(|_| result.tried.len() - 1),
            "plan": result.plan.as_ref().map(|p| serde_json::from_str::<serde_json::Value>(&p.to_json())
                .expect("a plan's JSON reads back")),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&text).expect("the search serialises")
        );
    }
    match result.found() {
        Some(_) => {
            if !json {
                println!("{}", result.conclusion(plan));
                if let Some(path) = &out {
                    println!("wrote {}", path.display());
                }
            }
            Ok(())
        }
        None => Err(result.conclusion(plan)),
    }
}

fn write_all(dir: &Path, files: &[(&str, String)]) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// The summary after planning: the plan's digest, the core's rows ([`summary::rows`]) under the
/// CLI's labels with the walk's distance, the servos' table and the export among them, then the
/// files written.
fn print_summary(walk: &Walk, firmware: &Firmware, out: Option<&Path>, files: &[(&str, String)]) {
    println!("plan sha256       {}", firmware.plan_sha256);
    for row in summary::rows(walk) {
        let label = match row.key {
            Key::Controller => "controller",
            Key::Footprints => "footprints",
            Key::Duration => "duration",
            Key::Samples => "samples",
            Key::ZmpError => "max |ZMP - ref|",
            Key::Margin => "support margin",
            Key::MbError => "multi-mass ZMP",
            Key::MbMargin => "multi-mass margin",
            Key::Verdict => "verdict",
            Key::Correction => "correction",
            // What can help a failed verdict is in the answer, after the replay.
            Key::Hint => continue,
            Key::ComEnd => "COM at the end",
            Key::PeakSpeed => "peak joint speed",
            Key::Servo => "servos",
            Key::Fk => "FK of the table",
            Key::Flash => "flash fit",
        };
        if row.key == Key::Flash {
            print_export(walk, firmware);
        }
        for (i, line) in row.value.lines().enumerate() {
            println!("{:<18}{line}", if i == 0 { label } else { "" });
        }
        match row.key {
            Key::Duration => println!("walk              {}", walk.walked()),
            Key::Servo => print_servo_table(walk),
            _ => {}
        }
    }
    if let Some(dir) = out {
        for (name, text) in files {
            println!("wrote {} ({} bytes)", dir.join(name).display(), text.len());
        }
    }
}

/// The table's number format, size and flash budget.
fn print_export(walk: &Walk, firmware: &Firmware) {
    let export = &walk.plan.export;
    let preset = match export.format {
        ExportFormat::Servo => format!(" ({})", export.servo.preset.name()),
        _ => String::new(),
    };
    println!(
        "export            {}{preset}: {} rows x {} joints, {} bytes of flash (budget {} bytes)",
        export.format,
        firmware.len(),
        firmware.joints.count(),
        firmware.flash_bytes(),
        export.flash_budget_bytes
    );
}
