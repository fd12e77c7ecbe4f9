//! The firmware examples on simulated microcontrollers.
//!
//! - `examples/firmware/avr` built with avr-gcc (through its Makefile) for the ATmega328P (Uno,
//!   the default walk, and a turn in place on the twelve servos of a robot with hip yaw) and the
//!   ATmega2560 (Mega, a 75 KB table: parts above 64 KB, far reads);
//!   the Arduino sketch `examples/firmware/arduino/zmpwalk_servo` built with arduino-mk against
//!   Debian's arduino-core-avr for both boards, its trim and sign table edited. Both run in
//!   simavr through `tests/mcu/trace.c`, a small program on libsimavr that prints every pin edge
//!   and UART line with its CPU cycle (the simavr command line shows UART lines but no pin
//!   edges).
//! - `examples/firmware/arm` built with gcc-arm-none-eabi (`-Wall -Wextra -Werror`) for a
//!   Cortex-M3 and run under qemu-system-arm with semihosting.
//!
//! Checked: every row the firmware reads with `ZMPWALK_READ` equals `joints_fixed.csv`, value for
//! value; the row period from the simulated timer within 1 %; the last row held; each servo
//! pulse within 1 µs of its value. A missing tool fails the test and names the setup part.
//!
//! The stabilizer builds (`make STABILIZER=1`, issue 29): the Uno's with an MPU-6050 on simavr's
//! TWI (`tests/mcu/trace.c` answers its register reads from an IMU trace, some reads refused),
//! the Cortex-M3's reading the same trace over semihosting. Every row they play equals
//! [`zmpwalk::stabilizer::Stabilizer::step`]'s on the same readings (the table's row where the
//! read failed); on the Uno the servo pulses follow them and the IMU read and the step take at
//! most a fifth of a row.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use zmpwalk::Plan;
use zmpwalk::export::board::{BOARDS, PLAYBACK_PROGRAM_BYTES};
use zmpwalk::export::bundle;
use zmpwalk::export::firmware::Firmware;
use zmpwalk::kinematics::Joints;
use zmpwalk::plan::{ExportFormat, ServoOverride, ServoPreset};
use zmpwalk::random::SplitMix64;
use zmpwalk::stabilizer::{ACCEL_LSB_PER_G, ImuCounts, Stabilizer};
use zmpwalk::table::{FIRST_JOINT, JointTable};

/// The boards' clock \[Hz\].
const F_CPU: u64 = 16_000_000;
/// Largest difference between a servo pulse and its value \[µs\].
const PULSE_TOL_US: f64 = 1.0;
/// Largest relative difference between a row interval and `ZMPWALK_PERIOD_US`.
const PERIOD_TOL: f64 = 0.01;
/// Simulated time after the last row, to see it held \[s\].
const HOLD_S: f64 = 0.3;
const SETUP: &str = "run `bash scripts/setup.sh firmware` (Debian gcc-avr, avr-libc, simavr, \
                     libsimavr-dev, arduino-core-avr, arduino-mk, gcc-arm-none-eabi, \
                     libnewlib-arm-none-eabi, qemu-system-arm)";

/// A pin as port letter and bit.
type Pin = (char, u8);

/// Per joint of the ten: trim \[µs\] and sign, as in the sketch's `JOINTS` table.
type Trims = [(i32, i32); 10];

/// An AVR, the examples' pin map (examples/firmware/avr/zmpwalk_play.c, the sketch's `JOINTS`)
/// and the sketch's arduino-mk board.
struct Mcu {
    name: &'static str,
    /// The ten joints' pins, and the hip yaws' (right, left) of a robot with hip yaw.
    servos: [Pin; 10],
    hip_yaws: [Pin; 2],
    strobe: Pin,
    /// High while the stabilizer build reads the IMU and corrects a row.
    probe: Pin,
    /// arduino-mk's board variables.
    arduino_board: &'static [&'static str],
}

const UNO: Mcu = Mcu {
    name: "atmega328p",
    servos: [
        ('D', 2),
        ('D', 3),
        ('D', 4),
        ('D', 5),
        ('D', 6),
        ('D', 7),
        ('B', 0),
        ('B', 1),
        ('B', 3),
        ('B', 4),
    ],
    hip_yaws: [('C', 0), ('C', 1)],
    strobe: ('B', 2),
    probe: ('C', 2),
    arduino_board: &["BOARD_TAG=uno"],
};

const MEGA: Mcu = Mcu {
    name: "atmega2560",
    servos: [
        ('A', 0),
        ('A', 1),
        ('A', 2),
        ('A', 3),
        ('A', 4),
        ('A', 5),
        ('A', 6),
        ('A', 7),
        ('C', 7),
        ('C', 6),
    ],
    hip_yaws: [('C', 5), ('C', 4)],
    strobe: ('B', 6),
    probe: ('C', 3),
    arduino_board: &["BOARD_TAG=mega", "BOARD_SUB=atmega2560"],
};

impl Mcu {
    /// The servo pins of a robot's joints, in `ZMPWALK_J_*` order: each leg's hip yaw first
    /// when it has one.
    fn pins(&self, joints: Joints) -> Vec<Pin> {
        let mut pins = Vec::with_capacity(joints.count());
        for (leg, yaw) in self.servos.chunks(5).zip(self.hip_yaws) {
            if joints.hip_yaw {
                pins.push(yaw);
            }
            pins.extend_from_slice(leg);
        }
        pins
    }
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// An empty folder under cargo's test scratch dir (kept after the run for a look).
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("mcu")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs a command; a missing program fails with the setup part to run.
fn run(cmd: &mut Command) -> Output {
    let program = cmd.get_program().to_string_lossy().into_owned();
    cmd.output()
        .unwrap_or_else(|e| panic!("cannot run `{program}` ({e}): {SETUP}"))
}

fn ok(out: &Output, what: &str) -> String {
    assert!(
        out.status.success(),
        "{what} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Plans `plan` and writes its `gait.h` and `joints_fixed.csv` into `dir`.
fn export(plan: &Plan, dir: &Path) -> Firmware {
    let walk = zmpwalk::plan(plan).expect("the plan runs");
    let fw = Firmware::encode(plan, &JointTable::new(&walk)).expect("the table encodes");
    std::fs::write(dir.join("gait.h"), fw.gait_h()).unwrap();
    std::fs::write(dir.join("joints_fixed.csv"), fw.joints_fixed_csv()).unwrap();
    fw
}

/// The default walk planned at 2 ms: 3 751 rows, 75 020 bytes.
fn plan_75_kb() -> Plan {
    let mut plan = Plan::default();
    plan.timing.dt_s = 0.002;
    plan.timing.export_period_s = 0.002;
    plan
}

fn rc_servo(mut plan: Plan) -> Plan {
    plan.export.format = ExportFormat::Servo;
    plan.export.servo.preset = ServoPreset::RcPwmUs;
    plan
}

/// The build folder under `dir`: with the row dump (for the simulation) or without (what a user
/// flashes, measured with avr-size).
fn build_dir(dir: &Path, dump: bool) -> PathBuf {
    dir.join(if dump { "build-dump" } else { "build" })
}

/// Runs `make`; stderr when it fails.
fn make(cmd: &mut Command) -> Result<(), String> {
    let out = run(cmd);
    if out.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}

/// Builds the plain example for `mcu` from `dir/gait.h`, the row dump on or off, with the
/// stabilizer (`dir/stabilizer.h`, the MPU-6050 read) or without; the ELF's path.
fn build_play(mcu: &Mcu, dir: &Path, dump: bool, stabilizer: bool) -> Result<PathBuf, String> {
    let build = build_dir(dir, dump);
    make(
        Command::new("make")
            .arg("-C")
            .arg(root().join("examples/firmware/avr"))
            .arg(format!("MCU={}", mcu.name))
            .arg(format!("GAIT={}", dir.display()))
            .arg(format!("BUILD={}", build.display()))
            .arg(format!("DUMP={}", u8::from(dump)))
            .arg(format!("STABILIZER={}", u8::from(stabilizer))),
    )?;
    Ok(build.join("zmpwalk_play.elf"))
}

/// The sketch's `JOINTS` line of `joint` with field `field` (0 Uno pin, 1 Mega pin, 2 trim, 3
/// sign) set to `value`.
fn edit_joint(ino: &str, joint: &str, field: usize, value: &str) -> String {
    let tag = format!("// {joint}");
    let lines: Vec<&str> = ino
        .lines()
        .filter(|l| l.trim_start().starts_with('{') && l.ends_with(&tag))
        .collect();
    assert_eq!(lines.len(), 1, "JOINTS line of {joint}");
    let (fields, rest) = lines[0].trim_start().split_once('}').unwrap();
    let mut fields: Vec<&str> = fields[1..].split(", ").collect();
    fields[field] = value;
    let indent = &lines[0][..lines[0].len() - lines[0].trim_start().len()];
    ino.replace(
        lines[0],
        &format!("{indent}{{{}}}{rest}", fields.join(", ")),
    )
}

/// Copies the Arduino sketch into `dir` (beside its `gait.h`) and applies `edits` (joint, field,
/// value) to its `JOINTS` table.
fn copy_sketch(dir: &Path, edits: &[(&str, usize, String)]) {
    let sketch = root().join("examples/firmware/arduino/zmpwalk_servo");
    for entry in std::fs::read_dir(&sketch).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
    }
    let ino_path = dir.join("zmpwalk_servo.ino");
    let mut ino = std::fs::read_to_string(&ino_path).unwrap();
    for (joint, field, value) in edits {
        ino = edit_joint(&ino, joint, *field, value);
    }
    std::fs::write(&ino_path, ino).unwrap();
}

/// Builds the sketch copied into `dir` with arduino-mk for `mcu`, the row dump on or off; the
/// ELF's path.
fn build_sketch(mcu: &Mcu, dir: &Path, dump: bool) -> Result<PathBuf, String> {
    let build = build_dir(dir, dump);
    make(
        Command::new("make")
            .arg("-C")
            .arg(dir)
            .args(mcu.arduino_board)
            .arg(format!("OBJDIR={}", build.display()))
            .arg(format!("DUMP={}", u8::from(dump))),
    )?;
    Ok(build.join("zmpwalk_servo.elf"))
}

/// `avr-size` of an ELF: (flash, RAM) \[bytes\], and its report.
fn avr_size(mcu: &Mcu, elf: &Path) -> (u64, u64, String) {
    let text = ok(
        &run(Command::new("avr-size")
            .arg("--format=avr")
            .arg(format!("--mcu={}", mcu.name))
            .arg(elf)),
        "avr-size",
    );
    let bytes = |label: &str| -> u64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("no {label} in\n{text}"));
        line.split_whitespace().nth(1).unwrap().parse().unwrap()
    };
    (bytes("Program:"), bytes("Data:"), text)
}

/// The trace program, built once.
fn tracer() -> &'static Path {
    static TRACE: OnceLock<PathBuf> = OnceLock::new();
    TRACE.get_or_init(|| {
        let dir = scratch("trace");
        let exe = dir.join("trace");
        let out = run(Command::new("cc")
            .args(["-O2", "-Wall", "-Wextra", "-Werror", "-o"])
            .arg(&exe)
            .arg(root().join("tests/mcu/trace.c"))
            .arg("-lsimavr"));
        ok(
            &out,
            &format!("building tests/mcu/trace.c against libsimavr ({SETUP})"),
        );
        exe
    })
}

/// What the simulated board did.
struct Trace {
    /// Every output pin change: cycle, pin, level.
    edges: Vec<(u64, Pin, bool)>,
    /// Every UART line: cycle of its newline, text.
    uart: Vec<(u64, String)>,
    /// What the MPU-6050 on the bus saw: "write REG VALUE", "sample N", "nack N".
    mpu: Vec<String>,
}

impl Trace {
    /// Runs `elf` on `mcu` for `seconds` of simulated time, with an MPU-6050 on the I²C bus
    /// answering from the IMU trace file `imu` when there is one (tests/mcu/trace.c).
    fn simulate(mcu: &Mcu, elf: &Path, seconds: f64, imu: Option<&Path>) -> Trace {
        let out = run(Command::new(tracer())
            .arg(mcu.name)
            .arg(F_CPU.to_string())
            .arg(elf)
            .arg(seconds.to_string())
            .args(imu));
        let text = ok(&out, "simavr");
        let mut trace = Trace {
            edges: Vec::new(),
            uart: Vec::new(),
            mpu: Vec::new(),
        };
        for line in text.lines() {
            let mut words = line.splitn(3, ' ');
            let (kind, cycle, rest) = (words.next(), words.next(), words.next().unwrap_or(""));
            let cycle: u64 = cycle.unwrap().parse().unwrap();
            match kind {
                Some("pin") => {
                    let f: Vec<&str> = rest.split(' ').collect();
                    let pin = (f[0].chars().next().unwrap(), f[1].parse().unwrap());
                    trace.edges.push((cycle, pin, f[2] == "1"));
                }
                Some("uart") => trace.uart.push((cycle, rest.to_string())),
                Some("mpu") => trace.mpu.push(rest.to_string()),
                Some("end") => assert!(
                    cycle as f64 >= seconds * F_CPU as f64 - 1.0,
                    "the simulation stopped early: {line}"
                ),
                _ => panic!("trace: {line}"),
            }
        }
        trace
    }

    /// The cycles at which a pin changed.
    fn changes(&self, pin: Pin) -> Vec<(u64, bool)> {
        self.edges
            .iter()
            .filter(|e| e.1 == pin)
            .map(|e| (e.0, e.2))
            .collect()
    }

    /// The high pulses of a pin: (start cycle, width in cycles).
    fn pulses(&self, pin: Pin) -> Vec<(u64, u64)> {
        let mut out = Vec::new();
        let mut rose = None;
        for (cycle, level) in self.changes(pin) {
            match (level, rose) {
                (true, _) => rose = Some(cycle),
                (false, Some(start)) => {
                    out.push((start, cycle - start));
                    rose = None;
                }
                (false, None) => {}
            }
        }
        out
    }
}

/// The joint codes of row `k`.
fn codes(fw: &Firmware, k: usize) -> &[i64] {
    &fw.data[k * fw.width() + FIRST_JOINT..][..fw.joints.count()]
}

/// The values of a dumped row, "row k v0 v1 ...".
fn dumped_row(line: &str, k: usize) -> Vec<i64> {
    line.strip_prefix(&format!("row {k} "))
        .unwrap_or_else(|| panic!("row {k}: {line}"))
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect()
}

/// The dump: a header, then "row k v0 ... v9" (or to v11) for every row equal to
/// `joints_fixed.csv`, then "end".
fn check_rows(lines: &[&str], fw: &Firmware) {
    assert_eq!(
        lines.first().copied(),
        Some(format!("zmpwalk {} rows every {} us", fw.len(), fw.period_us).as_str())
    );
    assert_eq!(lines.len(), fw.len() + 2, "UART lines: {:?}", lines.last());
    let csv = fw.joints_fixed_csv();
    for (k, (line, csv_line)) in lines[1..=fw.len()]
        .iter()
        .zip(csv.lines().skip(1))
        .enumerate()
    {
        let want: Vec<i64> = csv_line.split(',').map(|v| v.parse().unwrap()).collect();
        let got = dumped_row(line, k);
        assert_eq!(
            got,
            want[FIRST_JOINT..FIRST_JOINT + fw.joints.count()],
            "row {k}"
        );
    }
    assert_eq!(lines[fw.len() + 1], "end");
}

/// Row strobe: one toggle per row at the table's period (each interval within 1 %), none after
/// the last. The cycle of row 0 and the measured mean period \[s\].
fn check_row_clock(trace: &Trace, mcu: &Mcu, fw: &Firmware) -> (u64, f64) {
    let toggles: Vec<u64> = trace
        .changes(mcu.strobe)
        .windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| w[1].0)
        .collect();
    assert_eq!(toggles.len(), fw.len(), "one strobe toggle per row");
    let period_cycles = fw.period_us as f64 * 1e-6 * F_CPU as f64;
    for (k, w) in toggles.windows(2).enumerate() {
        let d = (w[1] - w[0]) as f64;
        assert!(
            (d / period_cycles - 1.0).abs() <= PERIOD_TOL,
            "rows {k} to {}: {d} cycles, want {period_cycles}",
            k + 1
        );
    }
    let mean = (toggles[fw.len() - 1] - toggles[0]) as f64 / (fw.len() - 1) as f64;
    (toggles[0], mean / F_CPU as f64)
}

/// The value of joint `j` at walk time `t_s`, linear between rows, the last row held.
fn value_at(fw: &Firmware, value_us: &dyn Fn(usize, i64) -> f64, j: usize, t_s: f64) -> f64 {
    let period_s = fw.period_us as f64 * 1e-6;
    let x = (t_s / period_s).max(0.0);
    let k = (x.floor() as usize).min(fw.len() - 1);
    let k1 = (k + 1).min(fw.len() - 1);
    let (a, b) = (value_us(j, codes(fw, k)[j]), value_us(j, codes(fw, k1)[j]));
    a + (b - a) * (x - k as f64).min(1.0)
}

/// Every servo pulse of every frame against `want_us(j, t)`, joint `j`'s pulse at the frame's
/// start (`t` the walk time from frame 0), within 1 µs; frames every 20 ms; at least `HOLD_S`
/// of frames after the last row. The largest error \[µs\].
fn check_frames(
    trace: &Trace,
    mcu: &Mcu,
    fw: &Firmware,
    want_us: &dyn Fn(usize, f64) -> f64,
) -> f64 {
    let pins = mcu.pins(fw.joints);
    let frames: Vec<u64> = trace.pulses(pins[0]).iter().map(|p| p.0).collect();
    for w in frames.windows(2) {
        let d_ms = (w[1] - w[0]) as f64 / F_CPU as f64 * 1e3;
        assert!((d_ms - 20.0).abs() < 0.01, "frame of {d_ms} ms");
    }
    let last_row_s = (fw.len() - 1) as f64 * fw.period_us as f64 * 1e-6;
    let t = |cycle: u64| (cycle - frames[0]) as f64 / F_CPU as f64;
    let held = frames.iter().filter(|&&c| t(c) > last_row_s).count();
    assert!(
        held as f64 >= HOLD_S / 0.02 - 2.0,
        "{held} frames after the last row"
    );
    let mut worst: f64 = 0.0;
    for (j, &pin) in pins.iter().enumerate() {
        let pulses = trace.pulses(pin);
        assert!(
            pulses.len() + 1 >= frames.len(),
            "servo {j}: {} pulses",
            pulses.len()
        );
        for (n, (&(start, width), &frame)) in pulses.iter().zip(&frames).enumerate() {
            assert!(start >= frame, "servo {j} frame {n}");
            let want = want_us(j, t(frame));
            let got = width as f64 / F_CPU as f64 * 1e6;
            assert!(
                (got - want).abs() <= PULSE_TOL_US,
                "servo {j} frame {n} (t = {:.3} s): {got} us, want {want} us",
                t(frame)
            );
            worst = worst.max((got - want).abs());
        }
    }
    worst
}

/// The pulse of a table value \[µs\]: from the value itself for `servo` (rc_pwm_us), for q15
/// and qN from the examples' map, 1500 µs + 2000 µs/π rad · angle; then the joint's trim and sign
/// around 1500 µs, kept in 500 … 2500 µs.
fn pulse_us<'a>(fw: &'a Firmware, trims: &'a [(i32, i32)]) -> impl Fn(usize, i64) -> f64 + 'a {
    move |j, code| {
        let table_us = match fw.plan.export.format {
            ExportFormat::Servo => code as f64,
            _ => 1500.0 + 2000.0 / std::f64::consts::PI * fw.quantizers[j].decode(code),
        };
        let (trim_us, sign) = trims[j];
        (1500.0 + trim_us as f64 + sign as f64 * (table_us - 1500.0)).clamp(500.0, 2500.0)
    }
}

/// Which firmware plays the table.
enum Program {
    /// examples/firmware/avr/zmpwalk_play.c, with its table's trims and signs (none).
    Plain,
    /// The Arduino sketch, its `JOINTS` table set to these trims and signs.
    Sketch(Trims),
    /// The Arduino sketch as the firmware bundle writes it: its `JOINTS` table from the plan's
    /// calibration (`export::bundle::sketch`).
    Bundled,
}

/// Plays `plan` with `program` on `mcu` (the build with the row dump); prints what it measured
/// and returns the flash and RAM use of the build without the dump \[bytes\].
fn play(name: &str, mcu: &Mcu, plan: &Plan, program: Program) -> (u64, u64) {
    let dir = scratch(name);
    let fw = export(plan, &dir);
    let trims: Vec<(i32, i32)> = match program {
        // The examples' defaults: no trim, every sign +1.
        Program::Plain => vec![(0, 1); fw.joints.count()],
        Program::Sketch(trims) => {
            let edits: Vec<(&str, usize, String)> = fw
                .joints
                .names()
                .iter()
                .zip(&trims)
                .filter(|(_, t)| **t != (0, 1))
                .flat_map(|(&joint, &(trim_us, sign))| {
                    [
                        (joint, 2, trim_us.to_string()),
                        (joint, 3, format!("{sign:+}")),
                    ]
                })
                .collect();
            copy_sketch(&dir, &edits);
            trims.to_vec()
        }
        Program::Bundled => {
            copy_sketch(&dir, &[]);
            let ino_path = dir.join("zmpwalk_servo.ino");
            let ino = std::fs::read_to_string(&ino_path).unwrap();
            let ino = bundle::sketch(&ino, &plan.export, plan.robot.joints()).unwrap();
            std::fs::write(&ino_path, ino).unwrap();
            // The calibration in RC pulse widths: the trim is the zero's offset from 1500 us.
            plan.export
                .servo
                .maps(plan.robot.joints())
                .iter()
                .map(|m| ((m.zero - 1500.0).round() as i32, i32::from(m.sign)))
                .collect()
        }
    };
    let build = |dump| {
        match program {
            Program::Plain => build_play(mcu, &dir, dump, false),
            Program::Sketch(_) | Program::Bundled => build_sketch(mcu, &dir, dump),
        }
        .unwrap_or_else(|e| panic!("{name}: make failed:\n{e}"))
    };
    let (flash, ram, _) = avr_size(mcu, &build(false));
    let elf = build(true);
    let seconds = 0.001 + (fw.len() - 1) as f64 * fw.period_us as f64 * 1e-6 + HOLD_S;
    let trace = Trace::simulate(mcu, &elf, seconds, None);
    check_rows(
        &trace
            .uart
            .iter()
            .map(|(_, l)| l.as_str())
            .collect::<Vec<_>>(),
        &fw,
    );
    let (_, period_s) = check_row_clock(&trace, mcu, &fw);
    let value_us = pulse_us(&fw, &trims);
    let worst_us = check_frames(&trace, mcu, &fw, &|j, t_s| value_at(&fw, &value_us, j, t_s));
    println!(
        "{name}: {} {}: {} rows, table {} bytes; avr-size (no dump) flash {flash} bytes, RAM {ram} \
         bytes; row period {:.3} us (table {} us); pulses within {worst_us:.3} us",
        mcu.name,
        fw.plan.export.format,
        fw.len(),
        fw.flash_bytes(),
        period_s * 1e6,
        fw.period_us,
    );
    assert!(
        flash - fw.flash_bytes() <= PLAYBACK_PROGRAM_BYTES,
        "the program takes {} bytes, more than the {PLAYBACK_PROGRAM_BYTES} export::board keeps for it",
        flash - fw.flash_bytes()
    );
    (flash, ram)
}

/// Trims and signs for the sketch: a reversed knee, trims both ways, one joint reversed and
/// trimmed.
const SKETCH_TRIMS: Trims = [
    (0, 1),
    (35, 1),
    (0, -1),
    (0, 1),
    (-20, 1),
    (0, 1),
    (0, 1),
    (12, -1),
    (-45, 1),
    (0, 1),
];

#[test]
fn uno_plays_the_default_walk_q15() {
    play("uno-q15", &UNO, &Plan::default(), Program::Plain);
}

#[test]
fn uno_plays_the_default_walk_as_rc_pulses() {
    play(
        "uno-servo",
        &UNO,
        &rc_servo(Plan::default()),
        Program::Plain,
    );
}

#[test]
fn uno_plays_a_quarter_turn_on_twelve_servos() {
    // examples/plans/quarter_turn.json: the generator's 90° turn in place (tests/turning.rs).
    let plan = Plan::from_json(include_str!("../examples/plans/quarter_turn.json")).unwrap();
    play("uno-turn-12", &UNO, &rc_servo(plan), Program::Plain);
}

#[test]
fn mega_plays_a_75_kb_table_with_far_reads() {
    let (flash, _) = play("mega-75kb", &MEGA, &plan_75_kb(), Program::Plain);
    assert!(
        flash > 65_536,
        "the table reaches above 64 KB: {flash} bytes"
    );
    let mega = BOARDS
        .iter()
        .find(|b| b.name.contains("ATmega2560"))
        .unwrap();
    assert!(flash <= mega.flash_bytes - 8_192);
}

#[test]
fn arduino_sketch_plays_the_default_walk_q15_on_the_uno_with_trims() {
    play(
        "sketch-uno-q15",
        &UNO,
        &Plan::default(),
        Program::Sketch(SKETCH_TRIMS),
    );
}

#[test]
fn the_bundled_sketch_plays_the_plans_calibration_in_q15_on_the_uno() {
    // Issue 27: the calibration typed on the page reaches the servos in the q15 bundle. The
    // trims and signs of SKETCH_TRIMS, given as the plan's zeros and signs.
    let mut plan = Plan::default();
    let names = plan.robot.joints().names();
    for (name, (trim_us, sign)) in names.iter().zip(SKETCH_TRIMS) {
        if (trim_us, sign) != (0, 1) {
            *plan.export.servo.joints.get_mut(name).unwrap() = Some(ServoOverride {
                zero: Some(1500.0 + f64::from(trim_us)),
                sign: Some(sign as i8),
                ..ServoOverride::default()
            });
        }
    }
    play("sketch-uno-q15-bundled", &UNO, &plan, Program::Bundled);
}

#[test]
fn arduino_sketch_plays_a_75_kb_table_as_rc_pulses_on_the_mega_with_trims() {
    play(
        "sketch-mega-75kb-servo",
        &MEGA,
        &rc_servo(plan_75_kb()),
        Program::Sketch(SKETCH_TRIMS),
    );
}

#[test]
fn arduino_sketch_refuses_a_bad_joints_table_at_compile_time() {
    let pin = "JOINTS: a pin is 0, 1 (Serial), the row strobe or not on this board";
    for (name, field, value, error) in [
        ("strobe", 0, "10", pin),
        ("serial", 0, "1", pin),
        ("absent", 0, "20", pin),
        ("twice", 0, "2", "JOINTS: two joints on one pin"),
        ("sign", 3, "0", "JOINTS: a sign is not +1 or -1"),
    ] {
        let dir = scratch(&format!("sketch-bad-{name}"));
        export(&Plan::default(), &dir);
        copy_sketch(&dir, &[("r_knee", field, value.to_string())]);
        let err = build_sketch(&UNO, &dir, false).expect_err("a bad JOINTS table builds");
        assert!(
            err.contains(&format!("static assertion failed: {error}")),
            "{name}: {err}"
        );
    }
}

#[test]
fn uno_refuses_a_table_over_32_kb_at_compile_time() {
    let dir = scratch("uno-75kb");
    let fw = export(&plan_75_kb(), &dir);
    assert_eq!(fw.avr_parts(), 3);
    let err = build_play(&UNO, &dir, false, false).expect_err("a 75 KB table builds for the Uno");
    assert!(
        err.contains("#error \"gait.h: the table takes 75020 bytes of flash")
            && err.contains("ATmega328P (Arduino Uno) has 32 KB"),
        "{err}"
    );
}

#[test]
fn cortex_m3_reads_every_row_under_qemu() {
    for (name, plan) in [("arm-default", Plan::default()), ("arm-75kb", plan_75_kb())] {
        let dir = scratch(name);
        let fw = export(&plan, &dir);
        let out = run(Command::new("make")
            .arg("-C")
            .arg(root().join("examples/firmware/arm"))
            .arg(format!("GAIT={}", dir.display()))
            .arg(format!("BUILD={}", dir.join("build").display()))
            .args(["--no-print-directory", "run"]));
        let text = ok(
            &out,
            &format!("{name}: make run (arm-none-eabi-gcc, qemu-system-arm)"),
        );
        let lines: Vec<&str> = text
            .lines()
            .skip_while(|l| !l.starts_with("zmpwalk "))
            .collect();
        check_rows(&lines, &fw);
        println!("{name}: {} rows read back under qemu", fw.len());
    }
}

/// Joint `j`'s pulse at walk time `t_s` \[µs\] as the stabilizer build plays the rows `played`
/// (gait_player.h with GAIT_PLAYER_ROW): a frame takes the last row the row clock had corrected
/// before it (a row's correction waits for its IMU read, so a frame at a row's instant takes the
/// row before), held, with the table's step to the next row interpolated; before row 0, the
/// table's row 0. No trims (zmpwalk_play.c's table).
fn stabilized_at(fw: &Firmware, played: &[Vec<i64>], j: usize, t_s: f64) -> f64 {
    let pulse = pulse_us(fw, &[(0, 1); 12]);
    let x = t_s / (fw.period_us as f64 * 1e-6);
    // Rows at the frame's instant, within rounding, are not done yet.
    let Some(k) = ((x - 1e-6).ceil() as usize).checked_sub(1) else {
        return pulse(j, codes(fw, 0)[j]);
    };
    let k = k.min(fw.len() - 1);
    let k1 = (k + 1).min(fw.len() - 1);
    let lo = played[k][j];
    let hi = lo + codes(fw, k1)[j] - codes(fw, k)[j];
    let f = (x - k as f64).min(1.0);
    pulse(j, lo) + (pulse(j, hi) - pulse(j, lo)) * f
}

/// The largest share of a row the IMU read and the stabilizer's step may take.
const STABILIZER_ROW_SHARE: f64 = 0.2;
/// The I²C clock of the stabilizer build \[Hz\].
const TWI_HZ: u64 = 400_000;
/// SCL periods of one sample's read: three bytes written (the address, the register, the
/// address again), fourteen read, nine periods each; START, repeated START and STOP.
const TWI_SAMPLE_BITS: u64 = 17 * 9 + 3;
/// Rows of the IMU trace the simulated MPU-6050 does not acknowledge (failed reads).
const NACK_ROWS: [usize; 3] = [250, 251, 600];
/// Rows of a large, fast tilt: corrections at their bound.
const TILT_ROWS: std::ops::Range<usize> = 400..430;

/// A count in `[lo, hi]`.
fn count(random: &mut SplitMix64, lo: i32, hi: i32) -> i32 {
    lo + (random.next_u64() % (hi - lo + 1) as u64) as i32
}

/// An IMU trace for `rows` rows (seeded): the robot standing still over the calibration (a
/// gyro bias, the accelerometer near 1 g), then swaying (tilts of a few degrees, rates of tens
/// of °/s), a block of large fast tilt; within the sensor's ranges. `None` at the rows whose
/// read fails.
fn imu_trace(rows: usize, calibration_rows: usize) -> Vec<Option<ImuCounts>> {
    let mut random = SplitMix64::new(2029);
    let bias = [150, -90, 60];
    let g = f64::from(ACCEL_LSB_PER_G);
    let clip = |v: i32| v.clamp(i16::MIN.into(), i16::MAX.into()) as i16;
    (0..rows)
        .map(|k| {
            if NACK_ROWS.contains(&k) {
                return None;
            }
            let (tilt_rad, rate) = if k < calibration_rows {
                (0.0, 40)
            } else if TILT_ROWS.contains(&k) {
                (0.9, 25_000)
            } else {
                (0.08, 4_000)
            };
            let pitch = tilt_rad * (2.0 * random.uniform() - 1.0);
            let roll = tilt_rad * (2.0 * random.uniform() - 1.0);
            let mut noise = |n: i32| count(&mut random, -n, n);
            let gyro = bias.map(|b| clip(b + noise(rate)));
            let accel = [
                clip((-g * libm::sin(pitch)) as i32 + noise(150)),
                clip((g * libm::sin(roll) * libm::cos(pitch)) as i32 + noise(150)),
                clip((g * libm::cos(roll) * libm::cos(pitch)) as i32 + noise(150)),
            ];
            Some(ImuCounts { gyro, accel })
        })
        .collect()
}

/// The default walk with the stabilizer on, its `gait.h`, `stabilizer.h` and an IMU trace
/// (`imu.txt`, "nack" at a failed read) in a folder, and the rows the law commands for it.
struct Stabilized {
    dir: PathBuf,
    fw: Firmware,
    imu: Vec<Option<ImuCounts>>,
    /// Per row, [`Stabilizer::step`]'s codes; the table's where the read failed (the state
    /// left as it was).
    want: Vec<Vec<i64>>,
    /// Rows whose codes differ from the table's.
    moved: usize,
}

impl Stabilized {
    fn new(name: &str) -> Stabilized {
        let mut plan = Plan::default();
        plan.stabilizer.enabled = true;
        let dir = scratch(name);
        let walk = zmpwalk::plan(&plan).expect("the plan runs");
        let fw = Firmware::encode(&plan, &JointTable::new(&walk)).expect("the table encodes");
        std::fs::write(dir.join("gait.h"), fw.gait_h()).unwrap();
        std::fs::write(
            dir.join("stabilizer.h"),
            zmpwalk::export::stabilizer_h::stabilizer_h(&walk, &fw),
        )
        .unwrap();
        let calibration_rows = (plan.timing.start_s / plan.timing.export_period_s).round() as usize;
        let imu = imu_trace(fw.len(), calibration_rows);
        let lines: Vec<String> = imu
            .iter()
            .map(|r| match r {
                None => "nack".to_string(),
                Some(imu) => format!(
                    "{} {} {} {} {} {}",
                    imu.gyro[0], imu.gyro[1], imu.gyro[2], imu.accel[0], imu.accel[1], imu.accel[2]
                ),
            })
            .collect();
        std::fs::write(dir.join("imu.txt"), lines.join("\n") + "\n").unwrap();

        let mut law = Stabilizer::new(&walk, &fw);
        let n = fw.joints.count();
        let mut moved = 0;
        let mut largest_delta = 0;
        // A failed read repeats the last good sample (before any, the table's row plays).
        let mut last = None;
        let want: Vec<Vec<i64>> = imu
            .iter()
            .enumerate()
            .map(|(k, imu)| {
                last = imu.or(last);
                let Some(imu) = &last else {
                    return codes(&fw, k).to_vec();
                };
                // The row the step plays: the step timing may play the table ahead of k.
                let table = codes(&fw, law.table_row(k));
                let mut out = vec![0; n];
                law.step(k, imu, &mut out);
                let out: Vec<i64> = out.into_iter().map(i64::from).collect();
                moved += usize::from(out != table);
                for (o, t) in out.iter().zip(table) {
                    largest_delta = largest_delta.max((o - t).abs());
                }
                out
            })
            .collect();
        // The large tilt drives a correction to its bound: in q15, max_correction_rad in codes
        // (within one code of rounding).
        let bound = plan.stabilizer.max_correction_rad * fw.quantizers[0].units_per_rad.abs();
        assert!(
            (largest_delta as f64 - bound).abs() <= 1.0,
            "largest correction {largest_delta} codes, bound {bound}"
        );
        assert!(
            moved > (fw.len() - calibration_rows) / 2,
            "{moved} rows moved"
        );
        Stabilized {
            dir,
            fw,
            imu,
            want,
            moved,
        }
    }

    /// The firmware's dump: the header, "row k v0 ... v9" equal to the law's codes for every
    /// row, "end", then the failed reads counted.
    fn check_rows(&self, lines: &[&str]) {
        let fw = &self.fw;
        assert_eq!(
            lines.first().copied(),
            Some(format!("zmpwalk {} rows every {} us", fw.len(), fw.period_us).as_str())
        );
        assert_eq!(lines.len(), fw.len() + 3, "lines: {:?}", lines.last());
        for (k, (line, want)) in lines[1..=fw.len()].iter().zip(&self.want).enumerate() {
            let got = dumped_row(line, k);
            assert_eq!(&got, want, "row {k} ({:?})", self.imu[k]);
        }
        assert_eq!(lines[fw.len() + 1], "end");
        assert_eq!(
            lines[fw.len() + 2],
            format!("imu errors {}", NACK_ROWS.len())
        );
    }
}

#[test]
fn uno_stabilizes_the_default_walk_from_an_mpu_6050_on_i2c() {
    // Issue 29: the player reads the IMU over TWI at each row, corrects the row with
    // stabilizer.h and sends that to the servos; the simulated MPU-6050 answers from a trace.
    let stabilized = Stabilized::new("uno-stabilizer");
    let (dir, fw, want, moved) = (
        &stabilized.dir,
        &stabilized.fw,
        &stabilized.want,
        stabilized.moved,
    );
    let build = |dump| {
        build_play(&UNO, dir, dump, true)
            .unwrap_or_else(|e| panic!("uno-stabilizer: make failed:\n{e}"))
    };
    let (flash, ram, _) = avr_size(&UNO, &build(false));
    let uno = BOARDS
        .iter()
        .find(|b| b.name.contains("ATmega328P"))
        .unwrap();
    // The Uno's bootloader (optiboot) takes 512 bytes (export::board).
    assert!(
        flash <= uno.flash_bytes - 512,
        "{flash} bytes of flash with the stabilizer"
    );
    let seconds = 0.001 + (fw.len() - 1) as f64 * fw.period_us as f64 * 1e-6 + HOLD_S;
    let trace = Trace::simulate(&UNO, &build(true), seconds, Some(&dir.join("imu.txt")));

    // The MPU-6050 woken, at ±250 °/s and ±2 g, then one sample read per row.
    assert_eq!(
        trace.mpu[..3],
        ["write 6b 00", "write 1b 00", "write 1c 00"]
    );
    let reads: Vec<String> = stabilized
        .imu
        .iter()
        .enumerate()
        .map(|(k, r)| format!("{} {k}", if r.is_some() { "sample" } else { "nack" }))
        .collect();
    assert_eq!(trace.mpu[3..], reads[..]);
    stabilized.check_rows(
        &trace
            .uart
            .iter()
            .map(|(_, l)| l.as_str())
            .collect::<Vec<_>>(),
    );
    let (_, period_s) = check_row_clock(&trace, &UNO, fw);
    let worst_us = check_frames(&trace, &UNO, fw, &|j, t_s| stabilized_at(fw, want, j, t_s));

    // The read and the step per row, from the probe pin. simavr's TWI does not take a byte's
    // nine SCL periods at 400 kHz (it times a byte read its own way, a byte written not at
    // all), so the bus's whole time for a sample is added on top: an upper bound.
    let probe = trace.pulses(UNO.probe);
    assert_eq!(probe.len(), fw.len(), "one probe pulse per row");
    let busiest = probe.iter().map(|p| p.1).max().unwrap();
    let bus_cycles = TWI_SAMPLE_BITS * F_CPU / TWI_HZ;
    let row_cycles = fw.period_us * F_CPU / 1_000_000;
    println!(
        "uno-stabilizer: {} rows ({moved} corrected, {} failed reads); avr-size (no dump) flash \
         {flash} bytes, RAM {ram} bytes; row period {:.3} us; pulses within {worst_us:.3} us; \
         IMU read + step at most {busiest} cycles simulated, {} with the bus at {TWI_HZ} Hz, of \
         {row_cycles} a row ({:.1} %)",
        fw.len(),
        NACK_ROWS.len(),
        period_s * 1e6,
        busiest + bus_cycles,
        (busiest + bus_cycles) as f64 / row_cycles as f64 * 100.0,
    );
    assert!(
        (busiest + bus_cycles) as f64 <= STABILIZER_ROW_SHARE * row_cycles as f64,
        "{busiest} + {bus_cycles} cycles of {row_cycles}"
    );
}

#[test]
fn cortex_m3_stabilizes_the_default_walk_under_qemu() {
    // The IMU trace comes in over semihosting (qemu's LM3S6965 has no MPU-6050).
    let stabilized = Stabilized::new("arm-stabilizer");
    let dir = &stabilized.dir;
    let out = run(Command::new("make")
        .arg("-C")
        .arg(root().join("examples/firmware/arm"))
        .arg(format!("GAIT={}", dir.display()))
        .arg(format!("BUILD={}", dir.join("build").display()))
        .arg("STABILIZER=1")
        .arg(format!("IMU={}", dir.join("imu.txt").display()))
        .args(["--no-print-directory", "run"]));
    let text = ok(
        &out,
        "arm-stabilizer: make run (arm-none-eabi-gcc, qemu-system-arm)",
    );
    let lines: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("zmpwalk "))
        .collect();
    stabilized.check_rows(&lines);
    println!(
        "arm-stabilizer: {} rows ({} corrected, {} failed reads) equal to the Rust law's under qemu",
        stabilized.fw.len(),
        stabilized.moved,
        NACK_ROWS.len()
    );
}
