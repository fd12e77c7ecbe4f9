//! `stabilizer.h`: the stabilizer ([`crate::stabilizer`]) in C99 for the firmware, header-only,
//! included after `gait.h`. Its law is a port of [`Stabilizer::step`], line for line; its
//! constants are the ones [`Stabilizer::new`] computes for the plan, written as numbers (one
//! computation for both). `tests/stabilizer_c.rs` and the physics crate's `tests/stabilizer_c.rs`
//! require the two to give the same integers.
//!
//! The C has no allocation and no floating point, and nothing C99 leaves to the implementation:
//! every value is an `int32_t` (an AVR's `int` is 16 bits), a right shift of a signed value is
//! `zmpwalk_stab_shr` (floor division by a power of two, as Rust's `>>`), a left shift of one a
//! multiplication, and `/` truncates as Rust's does. The table's codes are read from `gait.h`
//! (`ZMPWALK_READ`); the legs on the ground per row are two bits a row, in program memory
//! (`PROGMEM` on AVR, `gait.h`'s `ZMPWALK_ROM` elsewhere). The functions are `static inline`,
//! so that a program that includes the header and calls none of them still compiles warning-free.
//!
//! It is written whether or not `stabilizer.enabled` is on: that setting is the replay's (whether
//! the physics replay plays the table through the stabilizer); in the firmware, calling
//! `zmpwalk_stabilizer_step` is the user's choice, with the plan's gains, and the header's
//! comment says whether the replay checked them.

use super::firmware::Firmware;
use crate::error::Num;
use crate::stabilizer::{
    ACCEL_LSB_PER_G, ANGLE_ONE, GYRO_LSB_PER_DEG_S, MAX_ADVANCE_Q8, ROLE_PLANES, ROLE_STEP_OUT,
    ROLES, Stabilizer,
};
use crate::walk::Walk;
use std::fmt::Write;

/// Rows a `uint16_t` row number reaches.
const MAX_ROWS: usize = 1 << 16;

/// `stabilizer.h` for `walk`'s table `firmware` (its plan's `stabilizer` section and IMU
/// mounting).
pub fn stabilizer_h(walk: &Walk, firmware: &Firmware) -> String {
    let s = Stabilizer::new(walk, firmware);
    let mut h = String::new();
    write_comment(&mut h, firmware, &s);
    write_checks(&mut h, firmware);
    write_constants(&mut h, &s);
    write_law(&mut h, firmware, &s);
    h
}

fn write_comment(h: &mut String, firmware: &Firmware, s: &Stabilizer) {
    let p = &firmware.plan;
    let g = &p.stabilizer;
    let [r, pitch, y] = p.sim.imu.rpy_rad.map(Num);
    let gain = |name: &str, kp: f64, kd: f64| {
        format!(
            "           {name:<12} {:<8} {}",
            Num(kp).to_string(),
            Num(kd)
        )
    };
    let mut lines = vec![
        "stabilizer.h: IMU feedback on the rows of gait.h, from zmpwalk's stabilizer".to_string(),
        "(crate/src/stabilizer.rs), ported to C99 integers: the same outputs value for value."
            .to_string(),
        String::new(),
        format!(
            "Plan     SHA-256 {} (gait.h's ZMPWALK_PLAN_SHA256)",
            firmware.plan_sha256
        ),
        "Gains    stabilizer section of the plan; a correction in rad per rad of pelvis tilt (kp)"
            .to_string(),
        "         and per rad/s of its rate (kd_s); positive opposes the tilt:".to_string(),
        "           joint        kp       kd_s".to_string(),
        gain("ankle pitch", g.ankle_pitch_kp, g.ankle_pitch_kd_s),
        gain("hip pitch", g.hip_pitch_kp, g.hip_pitch_kd_s),
        gain("ankle roll", g.ankle_roll_kp, g.ankle_roll_kd_s),
        gain("hip roll", g.hip_roll_kp, g.hip_roll_kd_s),
        format!(
            "         tilt filter time constant {} s; largest correction {} rad, and the joint limits",
            Num(g.filter_time_constant_s),
            Num(g.max_correction_rad)
        ),
        format!(
            "         step timing: {} extra rows a row per rad/s rolling towards the swing foot, {}",
            Num(g.timing_roll_kd_s),
            Num(g.timing_pitch_kd_s)
        ),
        format!(
            "         pitching forwards, beyond {} rad/s, at most {} extra rows a row; step-out: the",
            Num(g.timing_deadband_rad_s),
            Num(g.timing_max_speedup)
        ),
        format!(
            "         swing hip roll {} rad per rad/s rolling towards it beyond that, over {} s",
            Num(g.step_roll_kd_s),
            Num(g.step_time_constant_s)
        ),
    ];
    lines.push(if g.enabled {
        "         (stabilizer.enabled true: the physics replay played the table through this law)"
            .to_string()
    } else {
        "         (stabilizer.enabled false: the physics replay played the table without it)"
            .to_string()
    });
    lines.extend([
        format!(
            "IMU      an MPU-6050's raw counts: gyro {GYRO_LSB_PER_DEG_S} LSB per deg/s (FS_SEL 0, +-250 deg/s),"
        ),
        format!("         accelerometer {ACCEL_LSB_PER_G} LSB per g (AFS_SEL 0, +-2 g), in the sensor's axes, mounted"),
        format!(
            "         at roll {r}, pitch {pitch}, yaw {y} rad from the pelvis's (sim.imu.rpy_rad; pelvis x forward,"
        ),
        "         y left, z up)".to_string(),
        String::new(),
        "Use: include after gait.h, in the same .c file. Call zmpwalk_stabilizer_init once, then every"
            .to_string(),
        "ZMPWALK_PERIOD_US microseconds read the IMU (gyro and accelerometer registers, 0x43 and 0x3B,"
            .to_string(),
        "big-endian) and call zmpwalk_stabilizer_step(&s, k, &imu, out) for k = 0, 1, ...; send out[]"
            .to_string(),
        "to the joints in place of row k. A row past the last is the last.".to_string(),
        format!(
            "The first {} rows (the robot standing still) calibrate the gyro's bias and the",
            s.calibration_rows
        ),
        "accelerometer's level; they are played unchanged.".to_string(),
    ]);
    super::firmware::c_comment(h, &lines);
}

/// The include guard, and the build refused where the header cannot serve the table.
fn write_checks(h: &mut String, firmware: &Firmware) {
    h.push_str(
        "#ifndef ZMPWALK_STABILIZER_H\n#define ZMPWALK_STABILIZER_H\n\n\
         #ifndef ZMPWALK_GAIT_H\n\
         #error \"stabilizer.h: include gait.h first\"\n\
         #endif\n",
    );
    writeln!(
        h,
        "#if ZMPWALK_SAMPLES != {} || ZMPWALK_JOINT_COUNT != {}\n\
         #error \"stabilizer.h: this gait.h is of another plan (compare ZMPWALK_PLAN_SHA256 with the comment above)\"\n\
         #endif",
        firmware.len(),
        firmware.joints.count()
    )
    .expect("writing to a String cannot fail");
    if firmware.len() > MAX_ROWS - 1 {
        writeln!(
            h,
            "#error \"stabilizer.h: the table has {} rows, more than the uint16_t row number of zmpwalk_stabilizer_step reaches (65535): export a shorter walk or a longer export period\"",
            firmware.len()
        )
        .expect("writing to a String cannot fail");
    }
    if let Some(q) = firmware
        .quantizers
        .iter()
        .find(|q| q.max > i64::from(i16::MAX))
    {
        writeln!(
            h,
            "#error \"stabilizer.h: servo codes up to {} do not fit the int16_t out[] of zmpwalk_stabilizer_step (at most 32767)\"",
            q.max
        )
        .expect("writing to a String cannot fail");
    }
    h.push('\n');
}

/// `#define NAME VALUE /* NOTE */`, aligned (negative values in parentheses).
fn define(h: &mut String, name: &str, value: i32, note: &str) {
    let value = if value < 0 {
        format!("({value})")
    } else {
        value.to_string()
    };
    writeln!(h, "#define {name:<31} {value:<9} /* {note} */")
        .expect("writing to a String cannot fail");
}

/// The role's name in a macro: `ANKLE_PITCH`.
fn macro_name(role: &str) -> String {
    role.to_ascii_uppercase()
}

fn write_constants(h: &mut String, s: &Stabilizer) {
    h.push_str(
        "/* The plan's constants in fixed point: angles in Q20 rad, corrections in Q16 rad. */\n",
    );
    for (i, row) in s.mount.iter().enumerate() {
        for (j, &m) in row.iter().enumerate() {
            define(
                h,
                &format!("ZMPWALK_STAB_M{i}{j}"),
                m,
                "sensor to pelvis, Q14",
            );
        }
    }
    let rows = i32::try_from(s.calibration_rows).expect("at most MAX_CALIBRATION_ROWS");
    for (name, value, note) in [
        ("ZMPWALK_STAB_CALIBRATION_ROWS", rows, "rows that calibrate"),
        ("ZMPWALK_STAB_ANGLE_ONE", ANGLE_ONE, "1 rad, Q20"),
        (
            "ZMPWALK_STAB_HALF_G",
            ACCEL_LSB_PER_G / 2,
            "accelerometer counts",
        ),
        (
            "ZMPWALK_STAB_GYRO_MUL",
            s.gyro_mul,
            "gyro count to Q20 rad a row,",
        ),
        (
            "ZMPWALK_STAB_GYRO_SHIFT",
            s.gyro_shift as i32,
            "  (count * MUL) >> SHIFT",
        ),
        ("ZMPWALK_STAB_FILTER_Q12", s.filter_q12, "T / tau, Q12"),
        ("ZMPWALK_STAB_MAX_CORRECTION", s.max_correction, "Q16 rad"),
        (
            "ZMPWALK_STAB_TIMING_KD_ROLL",
            s.timing_kd_q16[0],
            "extra rows (Q8) a row per gyro",
        ),
        (
            "ZMPWALK_STAB_TIMING_KD_PITCH",
            s.timing_kd_q16[1],
            "  count, Q16",
        ),
        (
            "ZMPWALK_STAB_TIMING_DEADBAND",
            s.timing_deadband,
            "gyro counts",
        ),
        (
            "ZMPWALK_STAB_TIMING_MAX_Q8",
            s.timing_max_q8,
            "extra rows a row, Q8",
        ),
        (
            "ZMPWALK_STAB_MAX_ADVANCE_Q8",
            MAX_ADVANCE_Q8,
            "rows skipped at most, Q8",
        ),
        (
            "ZMPWALK_STAB_STEP_KD",
            s.step_kd_q8,
            "Q16 rad per gyro count, Q8",
        ),
        (
            "ZMPWALK_STAB_STEP_FILTER_Q12",
            s.step_filter_q12,
            "T / tau_s, Q12",
        ),
    ] {
        define(h, name, value, note);
    }
    for (r, role) in ROLES.iter().enumerate() {
        let name = macro_name(role);
        define(h, &format!("ZMPWALK_STAB_KP_{name}"), s.kp_q12[r], "Q12");
        define(
            h,
            &format!("ZMPWALK_STAB_KD_{name}"),
            s.kd_q8[r],
            "Q16 rad per gyro count, Q8",
        );
    }
    h.push_str(
        "\n/* Per row k, bits 2 (k % 4) and 2 (k % 4) + 1 of byte k / 4: the right sole on the\n\
         \x20  ground, the left. In program memory (AVR: PROGMEM, in the lowest 64 KB). */\n\
         #if defined(__AVR__)\n\
         #define ZMPWALK_STAB_ROM PROGMEM\n\
         #define ZMPWALK_STAB_SUPPORT(k) pgm_read_byte(&zmpwalk_stab_support[(k) >> 2])\n\
         #else\n\
         #define ZMPWALK_STAB_ROM ZMPWALK_ROM\n\
         #define ZMPWALK_STAB_SUPPORT(k) (zmpwalk_stab_support[(k) >> 2])\n\
         #endif\n",
    );
    let packed: Vec<u8> = s
        .support
        .chunks(4)
        .map(|c| {
            c.iter()
                .enumerate()
                .fold(0, |byte, (i, &bits)| byte | (bits << (2 * i)))
        })
        .collect();
    writeln!(
        h,
        "static const ZMPWALK_STAB_ROM uint8_t zmpwalk_stab_support[{}] = {{",
        packed.len()
    )
    .expect("writing to a String cannot fail");
    for (i, line) in packed.chunks(16).enumerate() {
        h.push_str("   ");
        for (j, b) in line.iter().enumerate() {
            let last = i * 16 + j + 1 == packed.len();
            write!(h, " 0x{b:02x}{}", if last { "" } else { "," })
                .expect("writing to a String cannot fail");
        }
        h.push('\n');
    }
    h.push_str("};\n");
}

/// The law: the state, the helpers, `init` and `step` (its corrections and joints written out
/// per role and per joint, with their constants).
fn write_law(h: &mut String, firmware: &Firmware, s: &Stabilizer) {
    h.push_str(LAW_HEAD);
    for (r, role) in ROLES.iter().enumerate() {
        let name = macro_name(role);
        writeln!(
            h,
            "    c[{r}] = zmpwalk_stab_correction(ZMPWALK_STAB_KP_{name}, ZMPWALK_STAB_KD_{name}, s->angle[{p}], rate[{p}]);",
            p = ROLE_PLANES[r]
        )
        .expect("writing to a String cannot fail");
    }
    h.push_str("    support = (uint8_t)((ZMPWALK_STAB_SUPPORT(row) >> (2u * (row & 3u))) & 3u);\n");
    h.push_str(LAW_TIMING);
    let names = firmware.joints.names();
    for (name, m) in names.iter().zip(&s.joints) {
        let index = format!("ZMPWALK_J_{}", name.to_ascii_uppercase());
        match m.role {
            None => writeln!(h, "    out[{index}] = (int16_t)ZMPWALK_READ(row, {index});"),
            Some(r) => writeln!(
                h,
                "    out[{index}] = zmpwalk_stab_joint(ZMPWALK_READ(row, {index}), zmpwalk_stab_total(support & {bit}u, c[{r}], {step}), {mul}, {shift}, {lo}, {hi});",
                bit = 1 << m.leg,
                step = match ROLE_STEP_OUT[r] {
                    0 => "0".to_string(),
                    1 => format!("s->step_out[{}]", m.leg),
                    _ => format!("-s->step_out[{}]", m.leg),
                },
                mul = m.mul,
                shift = m.shift,
                lo = m.lo,
                hi = m.hi,
            ),
        }
        .expect("writing to a String cannot fail");
    }
    h.push_str("}\n\n#endif /* ZMPWALK_STABILIZER_H */\n");
}

/// The step timing and the step-out, after the corrections and the support of [`write_law`].
const LAW_TIMING: &str = r#"    if (support == 1u || support == 2u) {
        /* Rolling left (omega x < 0) is towards the swing foot when the left leg swings (bit 0:
           the right one stands). */
        const uint8_t swing = support == 1u;
        const int32_t towards = swing ? -rate[0] : rate[0];
        const int32_t beyond = zmpwalk_stab_beyond(towards);
        int32_t extra = zmpwalk_stab_shr(beyond * ZMPWALK_STAB_TIMING_KD_ROLL, 16)
            + zmpwalk_stab_shr(zmpwalk_stab_beyond(rate[1]) * ZMPWALK_STAB_TIMING_KD_PITCH, 16);
        int32_t target;
        if (extra > ZMPWALK_STAB_TIMING_MAX_Q8) {
            extra = ZMPWALK_STAB_TIMING_MAX_Q8;
        }
        s->advance_q8 += extra;
        if (s->advance_q8 > ZMPWALK_STAB_MAX_ADVANCE_Q8) {
            s->advance_q8 = ZMPWALK_STAB_MAX_ADVANCE_Q8;
        }
        /* The swing leg's step-out follows its target: the left leg's hip roll up, the right's
           down. */
        target = zmpwalk_stab_shr(ZMPWALK_STAB_STEP_KD * beyond, 8);
        if (target > ZMPWALK_STAB_MAX_CORRECTION) {
            target = ZMPWALK_STAB_MAX_CORRECTION;
        }
        if (!swing) {
            target = -target;
        }
        s->step_out[swing] += zmpwalk_stab_shr((target - s->step_out[swing]) * ZMPWALK_STAB_STEP_FILTER_Q12, 12);
    }
"#;

/// The law up to the corrections of [`write_law`].
const LAW_HEAD: &str = r#"
/* One read of the IMU: raw counts in the sensor's axes (x, y, z). */
struct zmpwalk_imu {
    int16_t gyro[3];
    int16_t accel[3];
};

/* The stabilizer's state. */
struct zmpwalk_stabilizer {
    int32_t sums[5];        /* over the calibration: omega x, y, z and accel x, y */
    int32_t gyro_bias[3];   /* pelvis axes, counts */
    int32_t accel_level[2];
    int32_t angle[2];       /* roll and pitch, Q20 rad */
    int32_t advance_q8;     /* the rows the step timing has skipped, Q8 */
    int32_t step_out[2];    /* per leg (right, left): its hip roll's step-out, Q16 rad */
};

/* floor(x / 2^s), as an arithmetic shift (C99 leaves >> of a negative value to the
   implementation): floor(x / d) = -floor((-x - 1) / d) - 1 for x < 0. */
static inline int32_t zmpwalk_stab_shr(int32_t x, uint8_t s)
{
    return x >= 0 ? x >> s : -((-(x + 1)) >> s) - 1;
}

static inline int32_t zmpwalk_stab_clamp(int32_t x, int32_t lo, int32_t hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* M v >> 14: into the pelvis's axes. */
static inline void zmpwalk_stab_rotate(const int16_t v[3], int32_t out[3])
{
    const int32_t x = v[0], y = v[1], z = v[2];
    out[0] = zmpwalk_stab_shr(ZMPWALK_STAB_M00 * x + ZMPWALK_STAB_M01 * y + ZMPWALK_STAB_M02 * z, 14);
    out[1] = zmpwalk_stab_shr(ZMPWALK_STAB_M10 * x + ZMPWALK_STAB_M11 * y + ZMPWALK_STAB_M12 * z, 14);
    out[2] = zmpwalk_stab_shr(ZMPWALK_STAB_M20 * x + ZMPWALK_STAB_M21 * y + ZMPWALK_STAB_M22 * z, 14);
}

/* A role's correction from its plane's angle and rate, Q16 rad. */
static inline int32_t zmpwalk_stab_correction(int32_t kp_q12, int32_t kd_q8, int32_t angle, int32_t rate)
{
    const int32_t c = zmpwalk_stab_shr(kp_q12 * zmpwalk_stab_shr(angle, 4), 12)
        + zmpwalk_stab_shr(kd_q8 * rate, 8);
    return zmpwalk_stab_clamp(c, -ZMPWALK_STAB_MAX_CORRECTION, ZMPWALK_STAB_MAX_CORRECTION);
}

/* A rate beyond the step timing's deadband, or 0. */
static inline int32_t zmpwalk_stab_beyond(int32_t rate)
{
    return rate > ZMPWALK_STAB_TIMING_DEADBAND ? rate - ZMPWALK_STAB_TIMING_DEADBAND : 0;
}

/* A joint's correction: its role's when its leg is on the ground, and its step-out. */
static inline int32_t zmpwalk_stab_total(unsigned on, int32_t correction, int32_t step)
{
    return zmpwalk_stab_clamp((on ? correction : 0) + step, -ZMPWALK_STAB_MAX_CORRECTION,
                              ZMPWALK_STAB_MAX_CORRECTION);
}

/* A joint's code with the correction added, kept within the joint's limits [lo, hi] (never
   further out than the table's own code). */
static inline int16_t zmpwalk_stab_joint(int32_t code, int32_t correction, int32_t mul,
                                         uint8_t shift, int32_t lo, int32_t hi)
{
    const int32_t wanted =
        code + zmpwalk_stab_shr(correction * mul + ((int32_t)1 << (shift - 1u)), shift);
    return (int16_t)zmpwalk_stab_clamp(wanted, lo < code ? lo : code, hi > code ? hi : code);
}

static inline void zmpwalk_stabilizer_init(struct zmpwalk_stabilizer *s)
{
    uint8_t i;
    for (i = 0; i < 5; i++) {
        s->sums[i] = 0;
    }
    for (i = 0; i < 3; i++) {
        s->gyro_bias[i] = 0;
    }
    for (i = 0; i < 2; i++) {
        s->accel_level[i] = 0;
        s->angle[i] = 0;
        s->step_out[i] = 0;
    }
    s->advance_q8 = 0;
}

/* Once per row (every ZMPWALK_PERIOD_US), with the IMU read just before: writes row `row` of
   the table, in gait.h's format and joint order, with the corrections added and kept within
   the joint limits, into out. Rows are stepped in order from 0; the step timing plays the table
   ahead of `row` by the rows it skipped. */
static inline void zmpwalk_stabilizer_step(struct zmpwalk_stabilizer *s, uint16_t row,
                                           const struct zmpwalk_imu *imu,
                                           int16_t out[ZMPWALK_JOINT_COUNT])
{
    int32_t omega[3], accel[3], rate[2], tilt[2] = {0, 0}, c[4];
    int32_t ax, ay, az, angle;
    /* The row the table plays: `row` and the rows the step timing has skipped. */
    int32_t played = (int32_t)row + zmpwalk_stab_shr(s->advance_q8, 8);
    uint8_t i, support, level;
    if (played > ZMPWALK_SAMPLES - 1) {
        played = ZMPWALK_SAMPLES - 1;
    }
    row = (uint16_t)played;
    zmpwalk_stab_rotate(imu->gyro, omega);
    zmpwalk_stab_rotate(imu->accel, accel);
#if ZMPWALK_STAB_CALIBRATION_ROWS > 0
    if (row < ZMPWALK_STAB_CALIBRATION_ROWS) {
        for (i = 0; i < 3; i++) {
            s->sums[i] += omega[i];
        }
        s->sums[3] += accel[0];
        s->sums[4] += accel[1];
        if (row + 1u == ZMPWALK_STAB_CALIBRATION_ROWS) {
            for (i = 0; i < 3; i++) {
                s->gyro_bias[i] = s->sums[i] / ZMPWALK_STAB_CALIBRATION_ROWS;
            }
            s->accel_level[0] = s->sums[3] / ZMPWALK_STAB_CALIBRATION_ROWS;
            s->accel_level[1] = s->sums[4] / ZMPWALK_STAB_CALIBRATION_ROWS;
            s->angle[0] = 0;
            s->angle[1] = 0;
        }
        for (i = 0; i < ZMPWALK_JOINT_COUNT; i++) {
            out[i] = (int16_t)ZMPWALK_READ(row, i);
        }
        return;
    }
#endif
    /* Roll about x, pitch about y. */
    for (i = 0; i < 2; i++) {
        rate[i] = zmpwalk_stab_clamp(omega[i] - s->gyro_bias[i], -32767, 32767);
    }
    ax = zmpwalk_stab_clamp(accel[0] - s->accel_level[0], -32767, 32767);
    ay = zmpwalk_stab_clamp(accel[1] - s->accel_level[1], -32767, 32767);
    az = accel[2];
    /* The accelerometer's tilt in Q14 rad within +-1 rad, then Q20. */
    level = az > ZMPWALK_STAB_HALF_G;
    if (level) {
        tilt[0] = zmpwalk_stab_clamp(ay * 16384 / az, -16384, 16384) * 64;
        tilt[1] = zmpwalk_stab_clamp(-ax * 16384 / az, -16384, 16384) * 64;
    }
    for (i = 0; i < 2; i++) {
        angle = s->angle[i] + zmpwalk_stab_shr(rate[i] * ZMPWALK_STAB_GYRO_MUL, ZMPWALK_STAB_GYRO_SHIFT);
        if (level) {
            angle = zmpwalk_stab_clamp(angle, -ZMPWALK_STAB_ANGLE_ONE, ZMPWALK_STAB_ANGLE_ONE);
            angle += zmpwalk_stab_shr(zmpwalk_stab_shr(tilt[i] - angle, 4) * ZMPWALK_STAB_FILTER_Q12, 8);
        }
        s->angle[i] = zmpwalk_stab_clamp(angle, -ZMPWALK_STAB_ANGLE_ONE, ZMPWALK_STAB_ANGLE_ONE);
    }
    /* Per role: the plane's angle times kp and its rate times kd, within the largest correction. */
"#;
