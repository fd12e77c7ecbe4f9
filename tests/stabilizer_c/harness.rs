//! The stabilizer's C port (`stabilizer.h`) against its Rust law ([`Stabilizer::step`]), step
//! for step: shared by the core's `tests/stabilizer_c.rs` (random inputs) and the physics
//! crate's `tests/stabilizer_c.rs` (the replay's IMU traces), each including this file.
//!
//! A plan's `gait.h` and `stabilizer.h` are compiled with `harness.c` by the host's `cc`, with
//! the flags (`-std=c99 -pedantic -Wall -Wextra -Werror`) and UBSan trapping (a signed
//! overflow, a shift out of range: the C is wrong even where the numbers agree); the steps go
//! in on stdin, the codes come out on stdout, and Rust steps the same inputs.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use zmpwalk::Walk;
use zmpwalk::export::firmware::Firmware;
use zmpwalk::export::stabilizer_h::stabilizer_h;
use zmpwalk::stabilizer::{ImuCounts, Stabilizer};

/// The flags the issue asks `stabilizer.h` to compile with after `gait.h`.
pub const C99_STRICT: [&str; 5] = ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"];

/// One walk from `zmpwalk_stabilizer_init`: each step's row and IMU reading, in order.
pub type Pass = Vec<(u16, ImuCounts)>;

/// What the Rust law did over the steps compared.
#[derive(Debug, Default, Clone, Copy)]
pub struct Seen {
    pub steps: usize,
    /// Steps whose codes differ from the table's row.
    pub moved: usize,
    /// Steps with a code kept within its joint's limits.
    pub clamped: usize,
    /// Steps that left a tilt estimate at its bound, ±1 rad.
    pub saturated: usize,
}

/// A folder for `name` under cargo's test scratch dir, emptied.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("stabilizer_c")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `gait.h` and `stabilizer.h` of `walk`'s table `firmware` into `dir`.
pub fn write_headers(dir: &Path, walk: &Walk, firmware: &Firmware) {
    std::fs::write(dir.join("gait.h"), firmware.gait_h()).unwrap();
    std::fs::write(dir.join("stabilizer.h"), stabilizer_h(walk, firmware)).unwrap();
}

/// Runs `cmd`; its stdout, or a panic with its output.
pub fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {what} ({e})"));
    assert!(
        out.status.success(),
        "{what} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Compiles the harness for `walk`'s `firmware` (in `scratch(name)`), feeds it `passes` and
/// requires every step's codes to equal [`Stabilizer::step`]'s on the same inputs; a difference
/// fails at the first, with its pass, step, row, input and both outputs.
pub fn compare(name: &str, walk: &Walk, firmware: &Firmware, passes: &[Pass]) -> Seen {
    let dir = scratch(name);
    write_headers(&dir, walk, firmware);
    std::fs::write(dir.join("harness.c"), include_str!("harness.c")).unwrap();
    let exe = dir.join("harness");
    run(
        Command::new("cc")
            .args(C99_STRICT)
            .args(["-O2", "-fsanitize=undefined", "-fno-sanitize-recover=all"])
            .arg("-I")
            .arg(&dir)
            .arg(dir.join("harness.c"))
            .arg("-o")
            .arg(&exe),
        &format!("cc on {name}'s stabilizer.h (host gcc: apt-get install gcc)"),
    );
    let mut input = String::new();
    for pass in passes {
        input.push_str("-1 0 0 0 0 0 0\n");
        for (row, imu) in pass {
            let [gx, gy, gz] = imu.gyro;
            let [ax, ay, az] = imu.accel;
            input.push_str(&format!("{row} {gx} {gy} {gz} {ax} {ay} {az}\n"));
        }
    }
    let input_path = dir.join("input.txt");
    std::fs::write(&input_path, input).unwrap();
    let stdout = run(
        Command::new(&exe).stdin(Stdio::from(std::fs::File::open(&input_path).unwrap())),
        &format!("{name}'s harness"),
    );
    let mut c_rows = stdout.lines().map(|line| {
        line.split(' ')
            .map(|v| v.parse::<i32>().unwrap())
            .collect::<Vec<_>>()
    });
    let fresh = Stabilizer::new(walk, firmware);
    let table: Vec<Vec<i32>> = firmware
        .rows()
        .map(|r| {
            r[1..=firmware.joints.count()]
                .iter()
                .map(|&c| c as i32)
                .collect()
        })
        .collect();
    let mut out = vec![0; firmware.joints.count()];
    let mut seen = Seen::default();
    for (p, pass) in passes.iter().enumerate() {
        let mut s = fresh.clone();
        for (i, (row, imu)) in pass.iter().enumerate() {
            let c = s.step(usize::from(*row), imu, &mut out);
            let c_out = c_rows.next().unwrap_or_else(|| {
                panic!("{name}: the C harness stopped before pass {p}, step {i}")
            });
            assert!(
                c_out == out,
                "{name}: pass {p}, step {i}, row {row}, imu {imu:?}:\n  Rust {out:?}\n  C    {c_out:?}"
            );
            seen.steps += 1;
            seen.moved += usize::from(out != table[usize::from(*row).min(table.len() - 1)]);
            seen.clamped += usize::from(c.clamped > 0);
            seen.saturated += usize::from(s.tilt_rad().iter().any(|a| a.abs() == 1.0));
        }
    }
    assert!(
        c_rows.next().is_none(),
        "{name}: the C harness wrote more rows"
    );
    seen
}
