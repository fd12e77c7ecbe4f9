//! The command-line tool end to end: the example plan, bad input, the verification lines and the
//! `frontier` subcommand.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use zmpwalk::Plan;
use zmpwalk::export::firmware::Firmware;
use zmpwalk::export::{Exports, File, ROBOT_MODELS};
use zmpwalk::plan::{ExportFormat, ServoPreset};
use zmpwalk::table::JointTable;

fn zmpwalk(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_zmpwalk"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// `zmpwalk plan --example --out OUT`, then `flags`.
fn plan_example(out: &Path, flags: &[&str]) -> Output {
    let mut args = vec!["plan", "--example", "--out", out.to_str().unwrap()];
    args.extend_from_slice(flags);
    zmpwalk(&args)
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

/// A reader that leaves after the first line (`zmpwalk plan … | head -1`): the CLI ends by the
/// signal, as a Unix filter does, without a panic's message.
#[cfg(unix)]
#[test]
fn a_reader_that_leaves_early_ends_the_cli_quietly() {
    use std::io::{BufRead, BufReader};
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    let dir = scratch("pipe");
    let mut child = Command::new(env!("CARGO_BIN_EXE_zmpwalk"))
        .args(["plan", "--example", "--out", dir.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("plan sha256"), "{first}");
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "{:?}", out.status);
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
}

#[test]
fn example_walk_writes_table_result_and_summary() {
    let dir = scratch("example");
    let out_dir = dir.join("out");
    let out = plan_example(&out_dir, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "duration          7.500 s",
        "walk              9 steps, 0.400 m in 7.500 s",
        "max |ZMP - ref|",
        "support margin",
        "inside the support area",
    ] {
        assert!(summary.contains(needle), "missing {needle:?} in\n{summary}");
    }
    let joints = Plan::default().robot.joints();
    for joint in joints.names() {
        assert!(summary.contains(joint), "{joint}");
    }
    let csv = std::fs::read_to_string(out_dir.join("joints.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap().split(',').collect::<Vec<_>>(),
        zmpwalk::table::columns(joints)
    );
    assert_eq!(lines.clone().count(), 751);
    assert!(lines.all(|l| l.split(',').count() == zmpwalk::table::columns(joints).len()));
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

/// Windows Notepad saves UTF-8 with a byte-order mark: the plan reads as without it.
#[test]
fn a_plan_saved_with_a_byte_order_mark_is_read() {
    let dir = scratch("bom");
    let plan_path = dir.join("plan.json");
    let text = Plan::default().to_json();
    std::fs::write(&plan_path, format!("\u{feff}{text}")).unwrap();
    let out = zmpwalk(&[
        "plan",
        plan_path.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(dir.join("out/result.json")).unwrap();
    let result: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(
        serde_json::from_value::<Plan>(result["plan"].clone()).unwrap(),
        Plan::default()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn footprints_left_empty_are_named_a_list_of_footprints() {
    assert_refused(
        "null-footprints",
        r#"{"footprints": null}"#,
        "is empty; it is a list of footprints",
    );
}

#[test]
fn a_deeply_nested_array_is_refused_as_not_a_plan_object() {
    let deep = format!("{}{}", "[".repeat(200_000), "]".repeat(200_000));
    assert_refused("deep", &deep, "a plan is a JSON object");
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
        "footprint 3 (right leg) at t = 1.",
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

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn plan_summary_has_the_verdict() {
    let o = plan_example(Path::new(env!("CARGO_TARGET_TMPDIR")), &[]);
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
fn plan_prints_the_physics_answer() {
    // The replay on the plan's servos leads; the planner's checks follow as its why.
    let o = plan_example(Path::new(env!("CARGO_TARGET_TMPDIR")), &[]);
    let text = stdout(&o);
    let answer: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("answer"))
        .take_while(|l| l.starts_with("answer") || l.starts_with("    "))
        .collect();
    assert!(
        answer[0].starts_with(
            "answer            WALKS on its dynamixel_xm430_w350 servos in the physics replay"
        ),
        "{text}"
    );
    let lines = [
        "what it means: the robot walks the whole table",
        "ZMP: the robot's weight stays",
        "servos: the most loaded is the",
        "in the replay no servo reached its stall torque",
        "the planner's checks: STABLE",
    ];
    for (line, want) in answer[1..].iter().zip(lines) {
        assert!(line.trim_start().starts_with(want), "{want:?}: {line}");
    }
    assert_eq!(answer.len(), 1 + lines.len(), "{text}");
}

#[test]
fn an_overloaded_build_is_told_what_helps_and_how_to_fix_it() {
    // Issue 26's MG996R build: the standing knee over its usable torque. The advice names what
    // can help a standing load (not slower steps), and the way to a plan that walks.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../..",
        "/examples/plans/mg996r_build.json"
    );
    let o = zmpwalk(&["plan", path]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    let advice = text
        .lines()
        .find(|l| l.trim_start().starts_with("advice: "))
        .unwrap();
    assert!(advice.contains("robot.com_height_m"), "{advice}");
    assert!(
        advice.contains("which slower or shorter steps do not change")
            && !advice.contains("timing.single_support_s"),
        "{advice}"
    );
    assert!(
        text.contains("zmpwalk fix PLAN --out FIXED.json finds the nearest plan that walks"),
        "{text}"
    );
}

#[test]
fn fix_writes_the_nearest_plan_that_walks() {
    let dir = scratch("fix");
    let fixed = dir.join("fixed.json");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../..",
        "/examples/plans/mg996r_build.json"
    );
    let o = zmpwalk(&["fix", path, "--out", fixed.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    let found = text.lines().find(|l| l.starts_with("found ")).unwrap();
    let plan = Plan::from_json(&std::fs::read_to_string(&fixed).unwrap()).unwrap();
    let result = zmpwalk_physics::fix::fix(
        &Plan::from_json(&std::fs::read_to_string(path).unwrap()).unwrap(),
        |_, _| {},
    )
    .unwrap();
    assert_eq!(Some(&plan), result.plan.as_ref());
    assert!(
        found.starts_with("found pelvis height (the centre of mass), zc: 0.2 → "),
        "{found}"
    );
    // --json: every candidate tried, the last the one found.
    let o = zmpwalk(&["fix", path, "--json"]);
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let tried = json["tried"].as_array().unwrap();
    assert_eq!(tried.len(), result.tried.len());
    assert_eq!(json["found"], tried.len() - 1);
    assert_eq!(tried.last().unwrap()["outcome"]["result"], "walks");
    assert_eq!(tried[0]["outcome"]["result"], "unstable");
    assert_eq!(
        serde_json::from_value::<Plan>(json["plan"].clone()).unwrap(),
        plan
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fix_that_finds_nothing_fails_and_says_so() {
    // Ten AX-12A on a 3 kg pelvis: no change of the walk's settings carries it.
    let dir = scratch("fix-none");
    let path = dir.join("heavy.json");
    let mut plan = Plan::default();
    plan.robot.servo.preset = zmpwalk::servo::Preset::DynamixelAx12a;
    plan.robot.mass_kg.pelvis = 3.0;
    std::fs::write(&path, plan.to_json()).unwrap();
    let o = zmpwalk(&[
        "fix",
        path.to_str().unwrap(),
        "--out",
        dir.join("f.json").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("error: none of the "),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!dir.join("f.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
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

// ---- the firmware export flags ----------------------------------------------------------

#[test]
fn cli_writes_the_same_bytes_as_the_core_with_its_flags() {
    let dir = scratch("firmware-flags");
    let out = dir.join("out");
    let run = plan_example(
        &out,
        &["--servo-preset", "kondo_ics", "--flash-budget", "20000"],
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let mut plan = Plan::default();
    plan.export.format = ExportFormat::Servo;
    plan.export.servo.preset = ServoPreset::KondoIcs;
    plan.export.flash_budget_bytes = 20_000;
    let fw = Firmware::encode(&plan, &JointTable::new(&zmpwalk::plan(&plan).unwrap())).unwrap();
    assert_eq!(
        std::fs::read_to_string(out.join("gait.h")).unwrap(),
        fw.gait_h()
    );
    assert_eq!(
        std::fs::read_to_string(out.join("joints_fixed.csv")).unwrap(),
        fw.joints_fixed_csv()
    );
    assert!(
        stdout.contains("export            servo (kondo_ics): 751 rows x 10 joints, 15020 bytes of flash (budget 20000 bytes)"),
        "{stdout}"
    );
    assert!(
        stdout.contains(&format!("plan sha256       {}", fw.plan_sha256)),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cli_export_error_writes_nothing() {
    let dir = scratch("firmware-error");
    let out = dir.join("out");
    let run = plan_example(&out, &["--flash-budget", "1000"]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.starts_with("error: gait.h:") && stderr.contains("15020"),
        "{stderr}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cli_servo_preset_conflicts_with_another_format() {
    let run = zmpwalk(&[
        "plan",
        "--example",
        "--format",
        "q15",
        "--servo-preset",
        "dynamixel_ax",
    ]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("--servo-preset needs --format servo"),
        "{stderr}"
    );
}

#[test]
fn cli_example_prints_the_plan_with_the_overrides() {
    let run = zmpwalk(&["plan", "--example", "--format", "q13"]);
    assert!(run.status.success());
    let plan = Plan::from_json(&String::from_utf8_lossy(&run.stdout)).unwrap();
    assert_eq!(plan.export.format, ExportFormat::Radians { frac_bits: 13 });
}

#[test]
fn summary_says_which_boards_the_table_fits() {
    let o = plan_example(&scratch("fit-default"), &[]);
    let text = stdout(&o);
    for line in [
        "flash fit         fits the Arduino Uno (ATmega328P): the table takes 15020 of the 28160 bytes free (32768 less 4608 for the bootloader and the playback program)",
        "                  fits the dsPIC30F6014: the table takes 22530 of the 147456 bytes free (a 16-bit entry takes a 24-bit word; your program not counted)",
        "                  fits the Arduino Mega 2560 (ATmega2560): the table takes 15020 of the 249856 bytes free",
    ] {
        assert!(text.contains(line), "{line:?} missing in\n{text}");
    }
    // A slow gait of 2401 rows (48 KB): too big for the Uno, reported, still written.
    let dir = scratch("fit-slow");
    let mut plan = Plan::default();
    plan.timing.single_support_s = 2.0;
    plan.timing.double_support_s = 0.4;
    let path = dir.join("slow.json");
    std::fs::write(&path, plan.to_json()).unwrap();
    let o = zmpwalk(&[
        "plan",
        path.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(
        text.contains(
            "flash fit         does NOT fit the Arduino Uno (ATmega328P): the table takes 48020 of the 28160 bytes free"
        ) && text.contains("fits the Arduino Mega 2560 (ATmega2560): the table takes 48020 of the 249856 bytes free"),
        "{text}"
    );
    assert!(dir.join("gait.h").exists());
}

#[test]
fn plan_out_writes_loads_csv_and_the_servo_table_worst_joint_first() {
    let dir = scratch("loads");
    let out = dir.join("out");
    let o = plan_example(&out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    assert_eq!(
        std::fs::read_to_string(out.join("loads.csv")).unwrap(),
        zmpwalk::export::loads_csv(&walk)
    );
    let text = stdout(&o);
    assert!(
        text.contains(
            "servos            dynamixel_xm430_w350, usable torque 0.2 of stall; \
             the right knee is the most loaded (table below)\n"
        ),
        "{text}"
    );
    // The rows after the header, worst first: the knees carry the default robot's weight.
    let rows: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("  joint"))
        .skip(1)
        .take(10)
        .collect();
    assert!(
        rows[0].trim_start().starts_with("r_knee") || rows[0].trim_start().starts_with("l_knee"),
        "{rows:?}"
    );
    // Worst first: by the larger of the torque and the speed ratio (columns 4 and 7).
    let ratio = |row: &str| -> f64 {
        let cols: Vec<&str> = row.split_whitespace().collect();
        cols[3]
            .parse::<f64>()
            .unwrap()
            .max(cols[6].parse().unwrap())
    };
    assert!(
        rows.windows(2).all(|w| ratio(w[0]) >= ratio(w[1])),
        "{rows:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_servo_failure_names_the_joint_and_the_limit() {
    let dir = scratch("ax12a");
    let path = dir.join("plan.json");
    std::fs::write(
        &path,
        r#"{"robot": {"mass_kg": {"pelvis": 2.8}, "servo": {"preset": "dynamixel_ax12a"}}}"#,
    )
    .unwrap();
    let o = zmpwalk(&["plan", path.to_str().unwrap()]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(
        text.contains("verdict           UNSTABLE: the right knee needs 0.724 N·m, more than its servo's usable 0.300 N·m (servo torque above the usable torque) at t = 0.000 s, footprint 1 (right)"),
        "{text}"
    );
    assert!(
        text.contains("                  advice: this is the load of standing"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_guide_lists_the_settings_as_the_schema_prints_them() {
    let o = zmpwalk(&["schema"]);
    assert!(o.status.success());
    let table = stdout(&o);
    let guide = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../..",
        "/docs/book/src/generated/settings.md"
    ))
    .unwrap();
    assert!(
        guide.contains(&table),
        "docs/book/src/generated/settings.md differs from `zmpwalk schema`:\n{table}"
    );
    let o = zmpwalk(&["schema", "--json"]);
    let groups: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let fields: usize = groups
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["fields"].as_array().unwrap().len())
        .sum();
    assert_eq!(fields, zmpwalk::plan::schema::FIELDS.len());
}

#[test]
fn plan_out_writes_every_export_file_with_the_cores_bytes() {
    let dir = scratch("every-file");
    let out = dir.join("out");
    let run = plan_example(&out, &[]);
    assert!(run.status.success());
    let stdout = stdout(&run);
    let walk = zmpwalk::plan(&Plan::default()).unwrap();
    let table = JointTable::new(&walk);
    let exports = Exports::new(&walk, &table).unwrap();
    for file in File::ALL {
        let text = exports.file(file);
        assert_eq!(
            std::fs::read_to_string(out.join(file.name())).unwrap(),
            text,
            "{}",
            file.name()
        );
        let line = format!("{} ({} bytes)", out.join(file.name()).display(), text.len());
        assert!(stdout.contains(&line), "{line} in\n{stdout}");
    }
    for (name, model) in ROBOT_MODELS {
        let text = model(&walk.plan);
        assert_eq!(
            std::fs::read_to_string(out.join(name)).unwrap(),
            text,
            "{name}"
        );
        let line = format!("{} ({} bytes)", out.join(name).display(), text.len());
        assert!(stdout.contains(&line), "{line} in\n{stdout}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_writes_the_cores_sim_files_and_prints_the_verdict() {
    let dir = scratch("simulate");
    let out = dir.join("out");
    let run = zmpwalk(&["simulate", "--example", "--out", out.to_str().unwrap()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = stdout(&run);
    assert!(text.contains("verdict           WALKS"), "{text}");
    assert!(
        text.contains("replayed          751 of 751 rows, 8000 steps"),
        "{text}"
    );
    let plan = Plan::default();
    let walk = zmpwalk::plan(&plan).unwrap();
    let sim = zmpwalk_physics::simulate(&walk, &JointTable::new(&walk)).unwrap();
    assert_eq!(
        std::fs::read_to_string(out.join("sim.csv")).unwrap(),
        zmpwalk_physics::sim_csv(&sim)
    );
    assert_eq!(
        std::fs::read_to_string(out.join("sim.json")).unwrap(),
        zmpwalk_physics::sim_json(&plan, &sim)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_prints_a_fall_with_its_time_and_threshold() {
    let dir = scratch("simulate-fall");
    let path = dir.join("lq_servo.json");
    let mut plan = Plan::default();
    plan.controller.kind = zmpwalk::plan::ControllerKind::LqServo;
    std::fs::write(&path, plan.to_json()).unwrap();
    let run = zmpwalk(&["simulate", path.to_str().unwrap()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = stdout(&run);
    let line = text.lines().find(|l| l.starts_with("verdict")).unwrap();
    assert!(
        line.starts_with("verdict           FALLS: the pelvis"),
        "{text}"
    );
    assert!(
        line.contains(", over the setting \"fall: pelvis "),
        "{line}"
    );
    // Nothing written without --out.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_push_is_printed_and_written_and_a_bad_one_is_one_error_line() {
    let dir = scratch("simulate-push");
    let out = dir.join("out");
    let run = zmpwalk(&[
        "simulate",
        "--example",
        "--push",
        "3.0,-y,0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = stdout(&run);
    assert!(
        text.contains("push              0.2 N·s along -y at t = 3 s over 0.1 s (2.0 N)"),
        "{text}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sim.json")).unwrap()).unwrap();
    assert_eq!(
        json["pushes"],
        serde_json::json!([{"t_s": 3.0, "axis": "-y", "impulse_ns": 0.2}])
    );
    std::fs::remove_dir_all(&dir).unwrap();
    // A push after the walk: one line naming the time and the range, exit 1, nothing written.
    let dir = scratch("simulate-push-late");
    let out = dir.join("out");
    let run = zmpwalk(&[
        "simulate",
        "--example",
        "--push",
        "9,+x,0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(
        err,
        "error: push time 9 s is outside the walk: a push of 0.1 s must start in [0, 7.400] s\n"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---- the firmware bundle ----------------------------------------------------------------

/// The entries of a zip, read and CRC-checked by Python's zipfile (an implementation other than
/// the one that wrote it): (name, bytes) in order.
fn unzip(path: &Path) -> Vec<(String, Vec<u8>)> {
    let script = "import sys, zipfile\n\
                  z = zipfile.ZipFile(sys.argv[1])\n\
                  assert z.testzip() is None, 'a CRC differs'\n\
                  for i in z.infolist():\n\
                  \x20   assert i.compress_type == zipfile.ZIP_STORED and i.date_time == (1980, 1, 1, 0, 0, 0)\n\
                  \x20   sys.stdout.buffer.write(b'%s %d\\n' % (i.filename.encode(), i.file_size) + z.read(i) + b'\\n')\n";
    let out = Command::new("python3")
        .args(["-c", script, path.to_str().unwrap()])
        .output()
        .expect("python3 runs (scripts/setup.sh toolchain installs it)");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut rest = &out.stdout[..];
    let mut entries = Vec::new();
    while !rest.is_empty() {
        let eol = rest.iter().position(|&b| b == b'\n').unwrap();
        let head = std::str::from_utf8(&rest[..eol]).unwrap();
        let (name, size) = head.rsplit_once(' ').unwrap();
        let size: usize = size.parse().unwrap();
        entries.push((name.to_string(), rest[eol + 1..eol + 1 + size].to_vec()));
        rest = &rest[eol + 2 + size..];
    }
    entries
}

#[test]
fn bundle_is_a_zip_of_the_headers_and_the_example_of_each_board() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let root = root.as_path();
    for (board, folder, files) in [
        (
            "arduino_uno",
            "zmpwalk_servo",
            &[
                "arduino/zmpwalk_servo/README.md",
                "arduino/zmpwalk_servo/zmpwalk_servo.ino",
                "arduino/zmpwalk_servo/gait_player.h",
                "arduino/zmpwalk_servo/Makefile",
            ][..],
        ),
        (
            "arduino_mega",
            "zmpwalk_servo",
            &[
                "arduino/zmpwalk_servo/README.md",
                "arduino/zmpwalk_servo/zmpwalk_servo.ino",
                "arduino/zmpwalk_servo/gait_player.h",
                "arduino/zmpwalk_servo/Makefile",
            ],
        ),
        (
            "generic_c",
            "zmpwalk_arm",
            &[
                "arm/README.md",
                "arm/zmpwalk_arm.c",
                "arm/Makefile",
                "arm/lm3s6965.ld",
            ],
        ),
        ("dspic30f6014", "zmpwalk_dspic", &["dspic/README.md"]),
    ] {
        let dir = scratch(&format!("bundle-{board}"));
        let zip = dir.join("bundle.zip");
        let out = dir.join("out");
        let run = plan_example(&out, &["--board", board, "--bundle", zip.to_str().unwrap()]);
        assert!(
            run.status.success(),
            "{board}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        assert!(stdout(&run).contains(&format!("wrote {} (", zip.display())));
        let mut want: Vec<_> = ["gait.h", "stabilizer.h"]
            .map(|h| (format!("{folder}/{h}"), std::fs::read(out.join(h)).unwrap()))
            .into();
        for f in files {
            let name = f.rsplit('/').next().unwrap();
            let text = std::fs::read(root.join("examples/firmware").join(f)).unwrap();
            want.push((format!("{folder}/{name}"), text));
        }
        assert_eq!(unzip(&zip), want, "{board}");
        // The plan of the bundle is the plan written with it, its board in it.
        let gait_h = String::from_utf8(want.swap_remove(0).1).unwrap();
        let mut plan = Plan::default();
        plan.export.board = board.parse().unwrap();
        let fw = Firmware::encode(&plan, &JointTable::new(&zmpwalk::plan(&plan).unwrap())).unwrap();
        assert!(gait_h.contains(&fw.plan_sha256), "{board}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// A plan with issue 27's calibration (right knee zero 1550 us, left knee sign −1) for `format`.
fn calibrated(format: &str) -> String {
    format!(
        r#"{{"export": {{"format": "{format}", "servo": {{"preset": "rc_pwm_us",
            "joints": {{"r_knee": {{"zero": 1550}}, "l_knee": {{"sign": -1}}}}}}}}}}"#
    )
}

/// The bundle's `zmpwalk_servo.ino` for the plan `text`.
fn bundled_sketch(name: &str, text: &str) -> String {
    let dir = scratch(name);
    let (plan, zip) = (dir.join("plan.json"), dir.join("bundle.zip"));
    std::fs::write(&plan, text).unwrap();
    let run = zmpwalk(&[
        "plan",
        plan.to_str().unwrap(),
        "--bundle",
        zip.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (_, ino) = unzip(&zip)
        .into_iter()
        .find(|(n, _)| n == "zmpwalk_servo/zmpwalk_servo.ino")
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    String::from_utf8(ino).unwrap()
}

#[test]
fn the_calibration_reaches_the_sketch_in_an_angle_format() {
    // Issue 27: set on the page, the q15 bundle's sketch still read {4, 24, 0, +1}.
    let ino = bundled_sketch("bundle-calibrated-q15", &calibrated("q15"));
    assert!(ino.contains("    {4, 24, 50, +1},  // r_knee\n"), "{ino}");
    assert!(ino.contains("    {9, 29, 0, -1},  // l_knee\n"), "{ino}");
    assert!(
        ino.contains("    {2, 22, 0, +1},  // r_hip_roll\n"),
        "{ino}"
    );
    // In the servo format gait.h holds them: the sketch's stay 0 and +1, as in the repository.
    let ino = bundled_sketch("bundle-calibrated-servo", &calibrated("servo"));
    let repository =
        include_str!("../../../examples/firmware/arduino/zmpwalk_servo/zmpwalk_servo.ino");
    assert_eq!(ino, repository);
}

#[test]
fn a_calibration_the_sketch_cannot_play_is_refused_and_nothing_written() {
    let dir = scratch("bundle-units-per-rad");
    let (plan, zip) = (dir.join("plan.json"), dir.join("bundle.zip"));
    std::fs::write(
        &plan,
        r#"{"export": {"servo": {"joints": {"r_knee": {"units_per_rad": 700}}}}}"#,
    )
    .unwrap();
    let run = zmpwalk(&[
        "plan",
        plan.to_str().unwrap(),
        "--bundle",
        zip.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.starts_with("error: right knee units_per_rad: the Arduino sketch plays angle number formats (q15, qN) as RC pulses")
            && stderr.trim_end().ends_with(" [export.servo.joints.r_knee.units_per_rad]"),
        "{stderr}"
    );
    assert!(!zip.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bundle_of_dynamixel_servos_for_an_arduino_is_refused_and_nothing_written() {
    let dir = scratch("bundle-refused");
    let zip = dir.join("bundle.zip");
    let out = dir.join("out");
    let run = plan_example(
        &out,
        &[
            "--servo-preset",
            "dynamixel_ax",
            "--bundle",
            zip.to_str().unwrap(),
        ],
    );
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.starts_with("error: servo units: dynamixel_ax servos take positions over their serial bus, and the Arduino Uno (ATmega328P) sketch drives RC servos")
            && stderr.trim_end().ends_with(" [export.servo.preset]"),
        "{stderr}"
    );
    assert!(!zip.exists() && !out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
