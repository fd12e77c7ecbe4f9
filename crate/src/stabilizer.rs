//! The stabilizer: IMU feedback on top of the joint table (issue 29), in integer arithmetic so
//! that the firmware's C port gives the same outputs, value for value.
//!
//! Once per row of `gait.h` (every `timing.export_period_s`, T), with the IMU read just before,
//! [`Stabilizer::step`] writes the row in `gait.h`'s integers and joint order
//! ([`crate::export::firmware`]) with corrections added to the support legs' ankles and hips,
//! and plays the table faster and steps the swing foot out while the body falls forwards or
//! towards the swing foot.
//! Its input is what the firmware has: an MPU-6050-class part's raw counts (gyro 131 LSB per °/s
//! at ±250 °/s, accelerometer 16 384 LSB per g at ±2 g, [`crate::plan::Imu`]), in the sensor's
//! axes; its output the table's codes. No floating point in the step: `i16` counts in, `i32`
//! arithmetic (every product bounded below 2³¹, the bounds beside each), codes out. Floats are
//! used once, in [`Stabilizer::new`], to turn the plan's gains into integers.
//!
//! **Per step** (the names of Allgeuer & Behnke 2016, "Omnidirectional bipedal walking with
//! direct fused angle feedback mechanisms", Humanoids 2016):
//!
//! ```text
//! ω, a     = M·gyro, M·accel                  into the pelvis's axes (M: the mounting, Q14)
//! calibrate  the first rows that stand (t < timing.start_s, at most 1024): the means of ω
//!            and of a's x, y are the gyro's bias and the accelerometer's level; the rows are
//!            played unchanged
//! θ̂ ← θ̂ + ω_y·T,  φ̂ ← φ̂ + ω_x·T               the gyro integrated (pitch θ, roll φ, Q20 rad)
//! θ_a = −a_x/a_z,  φ_a = a_y/a_z               the accelerometer's tilt (small-angle form of
//!                                               the fused pitch and roll), when a_z > g/2
//! θ̂ ← θ̂ + (T/τ)·(θ_a − θ̂)                     the complementary filter, time constant τ
//! Δankle_pitch = kp_a·θ̂ + kd_a·ω_y,  Δhip_pitch = kp_h·θ̂ + kd_h·ω_y    (and roll alike)
//! s = min(g_φ·max(ω_s − d, 0) + g_θ·max(ω_y − d, 0), s_max)   in single support, ω_s the roll
//!                                               rate towards the swing foot's side
//! σ ← σ + (T/τ_s)·(k_s·max(ω_s − d, 0) − σ)     the swing leg's step-out: its hip roll
//!                                               outwards by σ, its ankle roll back by σ
//! ```
//!
//! each correction clamped to `±max_correction_rad`, added to the legs the plan has on the
//! ground at that row (both in double support, the stance leg in single support), converted to
//! the joint's codes and kept within its limits (and the format's range): a clamp is counted
//! ([`Correction::clamped`]), never silent. A positive gain opposes the tilt: pitched forward
//! (θ > 0, REP-103), a standing leg's ankle pitch turns its shank back over the foot and its hip
//! pitch turns the pelvis back over the leg; rolled right (φ > 0), the ankle and hip rolls lean
//! the leg and the pelvis left. Zero tilt and rate give the table's row unchanged.
//!
//! **Step timing** (their timing feedback): a leg's step cannot catch a push that throws the body
//! over the standing sole's edge if its foot comes down when the table says (user guide, Pushes
//! and the stabilizer), so while the body falls forwards or towards the swing foot faster than
//! the deadband d, the table is played 1 + s rows per row from the next row on: the swing is cut
//! short and the foot put down where the body falls. The rows skipped are skipped for good; the
//! walk ends early and stands on the table's last row. **Step-out** (their step size feedback,
//! sideways): the swing foot goes out towards the side the body falls to, its sole kept
//! parallel to the pelvis, and stays out while that foot stands, until it swings again; never
//! in, since a swing foot cannot cross under the body.
//!
//! **For the C port.** Every `>>` is an arithmetic shift of a signed value (floor division by a
//! power of two): C99 leaves it to the implementation for negative values, so the port writes
//! it as a floor. Every `/` truncates towards zero, as C99's does.
//!
//! Its gains are the plan's `stabilizer` section; it is off by default (the user guide says
//! why: whether it helps is decided by both simulators).

use crate::export::firmware::Firmware;
use crate::kinematics::ALL_JOINT_NAMES;
use crate::plan::Plan;
use crate::walk::Walk;

/// Gyro counts per °/s and accelerometer counts per g (MPU-6050 at `FS_SEL = 0`,
/// `AFS_SEL = 0`).
pub const GYRO_LSB_PER_DEG_S: f64 = 131.0;
pub const ACCEL_LSB_PER_G: i32 = 16_384;

/// Largest gain per tilt \[rad/rad\] and per tilt rate \[s\] (the fixed point's bounds).
pub const MAX_KP: f64 = 4.0;
pub const MAX_KD_S: f64 = 1.0;

/// Most rows the calibration averages (the sums stay below 2³¹).
pub const MAX_CALIBRATION_ROWS: usize = 1024;

/// Largest step timing gain \[(rows/row)/(rad/s)\] (the fixed point's bound).
pub const MAX_TIMING_KD_S: f64 = 10.0;

/// The step timing's advance is held at most this (Q8 rows), an `i32` with room for a row's
/// extra: on a table of more than 2²² rows it stops skipping there.
pub(crate) const MAX_ADVANCE_Q8: i32 = 1 << 30;

/// Angles in Q20 radians (`1 << 20` is 1 rad), held within ±1 rad.
pub(crate) const ANGLE_ONE: i32 = 1 << 20;
/// Corrections in Q16 radians.
const CORRECTION_SHIFT: u32 = 16;

/// One read of the IMU: raw counts in the sensor's axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ImuCounts {
    pub gyro: [i16; 3],
    pub accel: [i16; 3],
}

/// What a step did besides its codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Correction {
    /// Joints whose corrected code was kept within the joint's limits or the format's range.
    pub clamped: usize,
}

/// The joints that get a correction, by their name without the side: the roles, in the order of
/// the gains ([`Stabilizer`]'s `kp_q12`, `kd_q8`), and the plane each corrects (1 pitch, 0 roll).
pub(crate) const ROLES: [&str; 4] = ["ankle_pitch", "hip_pitch", "ankle_roll", "hip_roll"];
pub(crate) const ROLE_PLANES: [usize; 4] = [1, 1, 0, 0];
/// How each role takes its leg's step-out: the hip roll turns the leg out, the ankle roll
/// turns the sole back by as much.
pub(crate) const ROLE_STEP_OUT: [i32; 4] = [0, 0, -1, 1];

/// A joint's fixed-point constants.
#[derive(Debug, Clone, Copy)]
pub(crate) struct JointMap {
    /// The joint's index in [`ROLES`]; `None` for a joint the stabilizer leaves as it is.
    pub(crate) role: Option<usize>,
    /// 0 right, 1 left.
    pub(crate) leg: usize,
    /// A Q16 correction in codes: `(correction · mul + half) >> shift`, `mul / 2^shift` the
    /// format's codes per Q16 rad (signed, `|mul| < 2¹⁵`, `shift ≥ 1`).
    pub(crate) mul: i32,
    pub(crate) shift: u32,
    /// The codes of the joint's limits within the format's range.
    pub(crate) lo: i32,
    pub(crate) hi: i32,
}

/// The stabilizer of one planned walk: its constants (the table's codes, the legs on the
/// ground per row, the gains in fixed point) and its state.
#[derive(Debug, Clone)]
pub struct Stabilizer {
    /// Sensor to pelvis, Q14.
    pub(crate) mount: [[i32; 3]; 3],
    /// Gyro counts to Q20 rad per row: `(ω · gyro_mul) >> gyro_shift`.
    pub(crate) gyro_mul: i32,
    pub(crate) gyro_shift: u32,
    /// T/τ in Q12.
    pub(crate) filter_q12: i32,
    /// Per role (ankle pitch, hip pitch, ankle roll, hip roll): kp in Q12, kd in Q16 rad of
    /// correction per gyro count, Q8.
    pub(crate) kp_q12: [i32; 4],
    pub(crate) kd_q8: [i32; 4],
    /// Per plane (roll, pitch): the step timing's extra rows per row per gyro count beyond the
    /// deadband (Q8 rows), Q16; the deadband in gyro counts; the most extra rows per row, Q8.
    pub(crate) timing_kd_q16: [i32; 2],
    pub(crate) timing_deadband: i32,
    pub(crate) timing_max_q8: i32,
    /// The step-out's hip roll per gyro count (Q16 rad), Q8; T/τ_s of its follow, Q12.
    pub(crate) step_kd_q8: i32,
    pub(crate) step_filter_q12: i32,
    /// The largest correction, Q16 rad.
    pub(crate) max_correction: i32,
    pub(crate) joints: Vec<JointMap>,
    /// Per row, bit 0 the right sole on the ground, bit 1 the left.
    pub(crate) support: Vec<u8>,
    /// The table's codes, row-major.
    codes: Vec<i32>,
    pub(crate) calibration_rows: usize,
    // The state.
    /// Sums over the calibration: ω (x, y, z), a (x, y).
    sums: [i32; 5],
    /// The gyro's bias and the accelerometer's level, pelvis axes.
    gyro_bias: [i32; 3],
    accel_level: [i32; 2],
    /// Roll and pitch, Q20 rad.
    angle: [i32; 2],
    /// The rows the step timing has skipped, Q8.
    advance_q8: i32,
    /// Per leg (right, left): its hip roll's step-out, Q16 rad (the left's outwards positive,
    /// the right's negative).
    step_out: [i32; 2],
}

/// `(m, s)` with `m = round(x · 2^s)` for the largest `s` in `[1, max_shift]` that keeps `|m|`
/// below 2¹⁵ (at `s = 1`, `m` saturates there: a scale no plan's table could use).
fn fixed(x: f64, max_shift: u32) -> (i32, u32) {
    let scaled = |s: u32| (x * f64::from(1u32 << s)).round();
    let shift = (1..=max_shift)
        .rev()
        .find(|&s| scaled(s).abs() < 32_768.0)
        .unwrap_or(1);
    (scaled(shift).clamp(-32_767.0, 32_767.0) as i32, shift)
}

/// `R = Rz(yaw)·Ry(pitch)·Rx(roll)` by rows: the IMU's mounting, sensor to pelvis
/// (`sim.imu.rpy_rad`).
pub fn rotation([r, p, y]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = (libm::sin(r), libm::cos(r));
    let (sp, cp) = (libm::sin(p), libm::cos(p));
    let (sy, cy) = (libm::sin(y), libm::cos(y));
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

impl Stabilizer {
    /// The stabilizer of `walk`'s table in `firmware`'s integers, with the gains of the plan's
    /// `stabilizer` section and the IMU mounting of `sim.imu`.
    pub fn new(walk: &Walk, firmware: &Firmware) -> Stabilizer {
        let plan: &Plan = &walk.plan;
        let g = &plan.stabilizer;
        let period_s = plan.timing.export_period_s;
        let rotation = rotation(plan.sim.imu.rpy_rad);
        let mount = rotation.map(|row| row.map(|m| (m * 16_384.0).round() as i32));
        let rad_s_per_count = std::f64::consts::PI / 180.0 / GYRO_LSB_PER_DEG_S;
        let (gyro_mul, gyro_shift) = fixed(rad_s_per_count * period_s * f64::from(ANGLE_ONE), 24);
        let filter_q12 = (period_s / g.filter_time_constant_s * 4096.0).round() as i32;
        let kp = [
            g.ankle_pitch_kp,
            g.hip_pitch_kp,
            g.ankle_roll_kp,
            g.hip_roll_kp,
        ];
        let kd = [
            g.ankle_pitch_kd_s,
            g.hip_pitch_kd_s,
            g.ankle_roll_kd_s,
            g.hip_roll_kd_s,
        ];
        let kp_q12 = kp.map(|k| (k * 4096.0).round() as i32);
        let kd_q8 = kd.map(|k| (k * rad_s_per_count * 65_536.0 * 256.0).round() as i32);
        let max_correction = (g.max_correction_rad * 65_536.0).round() as i32;
        let timing_kd_q16 = [g.timing_roll_kd_s, g.timing_pitch_kd_s]
            .map(|k| (k * rad_s_per_count * 256.0 * 65_536.0).round() as i32);
        let timing_deadband = (g.timing_deadband_rad_s / rad_s_per_count).round() as i32;
        let timing_max_q8 = (g.timing_max_speedup * 256.0).round() as i32;
        let step_kd_q8 = (g.step_roll_kd_s * rad_s_per_count * 65_536.0 * 256.0).round() as i32;
        // A time constant of a row or less reaches the target within the row: the share of
        // one row is at most all of it (the plan allows any positive one, see the field).
        let step_filter_q12 =
            ((period_s / g.step_time_constant_s).min(1.0) * 4096.0).round() as i32;

        let names = firmware.joints.names();
        let limits = plan.robot.joint_limits_rad.as_array();
        let joints = names
            .iter()
            .zip(&firmware.quantizers)
            .map(|(&name, q)| {
                let role = ROLES.iter().position(|&r| r == &name[2..]);
                // The limits are per joint kind, both legs alike (ALL_JOINT_NAMES: right, then left).
                let kind = ALL_JOINT_NAMES
                    .iter()
                    .position(|&n| n == name)
                    .map_or(0, |i| i % (ALL_JOINT_NAMES.len() / 2));
                let [a, b] = limits[kind].map(|l| q.scaled(l));
                let (lo, hi) = (a.min(b).ceil(), a.max(b).floor());
                let (mul, shift) = fixed(q.units_per_rad / f64::from(1u32 << CORRECTION_SHIFT), 30);
                JointMap {
                    role,
                    leg: usize::from(name.starts_with("l_")),
                    mul,
                    shift,
                    lo: (lo.max(q.min as f64)) as i32,
                    hi: (hi.min(q.max as f64)) as i32,
                }
            })
            .collect();
        let stride = plan.export_stride();
        let support = (0..firmware.len())
            .map(|k| {
                let [right, left] = walk.standing(k * stride);
                u8::from(right) | (u8::from(left) << 1)
            })
            .collect();
        let codes = firmware
            .rows()
            .flat_map(|row| row[1..=names.len()].iter().map(|&c| c as i32))
            .collect();
        let calibration_rows =
            ((plan.timing.start_s / period_s + 1e-9).floor() as usize).min(MAX_CALIBRATION_ROWS);
        Stabilizer {
            mount,
            gyro_mul,
            gyro_shift,
            filter_q12,
            kp_q12,
            kd_q8,
            timing_kd_q16,
            timing_deadband,
            timing_max_q8,
            step_kd_q8,
            step_filter_q12,
            max_correction,
            joints,
            support,
            codes,
            calibration_rows,
            sums: [0; 5],
            gyro_bias: [0; 3],
            accel_level: [0; 2],
            angle: [0; 2],
            advance_q8: 0,
            step_out: [0; 2],
        }
    }

    /// The table's rows.
    pub fn rows(&self) -> usize {
        self.support.len()
    }

    /// The table's row that [`Stabilizer::step`] plays for `row` now: `row` and the rows the
    /// step timing has skipped, at most the table's last.
    pub fn table_row(&self, row: usize) -> usize {
        (row + (self.advance_q8 >> 8) as usize).min(self.rows() - 1)
    }

    /// The estimated roll and pitch of the pelvis \[rad\] (for reports: the step has none of
    /// its floats).
    pub fn tilt_rad(&self) -> [f64; 2] {
        self.angle.map(|a| f64::from(a) / f64::from(ANGLE_ONE))
    }

    /// Row `row` of the table with the corrections from `imu` (read just before) added, in
    /// `gait.h`'s integers and joint order, into `out` (one code per joint). Rows are stepped
    /// in order from 0; the step timing plays the table ahead of `row` by the rows it skipped,
    /// and a row past the table's last is its last (the robot stands).
    pub fn step(&mut self, row: usize, imu: &ImuCounts, out: &mut [i32]) -> Correction {
        let n = self.joints.len();
        let row = self.table_row(row);
        let base = &self.codes[row * n..(row + 1) * n];
        // Into the pelvis's axes: |m| ≤ 2¹⁴, |count| ≤ 2¹⁵, three terms < 2^30.6.
        let rotate = |v: [i16; 3]| -> [i32; 3] {
            self.mount.map(|m| {
                (m[0] * i32::from(v[0]) + m[1] * i32::from(v[1]) + m[2] * i32::from(v[2])) >> 14
            })
        };
        let omega = rotate(imu.gyro);
        let accel = rotate(imu.accel);
        if row < self.calibration_rows {
            // |sum| ≤ 1024 · 2^15.8 < 2^26.
            for (s, v) in self.sums.iter_mut().zip(omega.iter().chain(&accel[..2])) {
                *s += v;
            }
            if row + 1 == self.calibration_rows {
                let rows = self.calibration_rows as i32;
                self.gyro_bias = [0, 1, 2].map(|i| self.sums[i] / rows);
                self.accel_level = [3, 4].map(|i| self.sums[i] / rows);
                self.angle = [0; 2];
            }
            out[..n].copy_from_slice(base);
            return Correction::default();
        }
        let rate = |i: usize| (omega[i] - self.gyro_bias[i]).clamp(-32_767, 32_767);
        // Roll about x, pitch about y.
        let rates = [rate(0), rate(1)];
        let ax = (accel[0] - self.accel_level[0]).clamp(-32_767, 32_767);
        let ay = (accel[1] - self.accel_level[1]).clamp(-32_767, 32_767);
        let az = accel[2];
        // The accelerometer's tilt in Q14 rad (|a << 14| < 2^29), within ±1 rad, then Q20.
        let tilt_a = (az > ACCEL_LSB_PER_G / 2)
            .then(|| [ay, -ax].map(|a| ((a << 14) / az).clamp(-(1 << 14), 1 << 14) << 6));
        for i in 0..2 {
            // |rate · gyro_mul| < 2^30.
            let mut angle = self.angle[i] + ((rates[i] * self.gyro_mul) >> self.gyro_shift);
            if let Some(tilt_a) = tilt_a {
                angle = angle.clamp(-ANGLE_ONE, ANGLE_ONE);
                // |(θ_a − θ̂) >> 4| ≤ 2^17, filter ≤ 2^12: < 2^29.
                angle += (((tilt_a[i] - angle) >> 4) * self.filter_q12) >> 8;
            }
            self.angle[i] = angle.clamp(-ANGLE_ONE, ANGLE_ONE);
        }
        // Per role: the plane's angle (Q16, ≤ 2^16) times kp (≤ 2^14), its rate (≤ 2^15)
        // times kd (≤ 2^11.2).
        let corrections: [i32; 4] = std::array::from_fn(|r| {
            let plane = ROLE_PLANES[r];
            (((self.kp_q12[r] * (self.angle[plane] >> 4)) >> 12)
                + ((self.kd_q8[r] * rates[plane]) >> 8))
                .clamp(-self.max_correction, self.max_correction)
        });
        let support = self.support[row];
        if support == 1 || support == 2 {
            // Rolling left (ω_x < 0) is towards the swing foot when the left leg swings (bit 0:
            // the right one stands). beyond < 2^15, kd < 2^15: < 2^30.
            let towards = if support == 1 { -rates[0] } else { rates[0] };
            let beyond = |rate: i32| (rate - self.timing_deadband).max(0);
            let extra = ((beyond(towards) * self.timing_kd_q16[0]) >> 16)
                + ((beyond(rates[1]) * self.timing_kd_q16[1]) >> 16);
            self.advance_q8 = (self.advance_q8 + extra.min(self.timing_max_q8)).min(MAX_ADVANCE_Q8);
            // The swing leg's step-out follows its target; the standing leg's is held.
            // Outwards is the left leg's hip roll up and the right's down.
            let swing = usize::from(support == 1);
            let outwards = if swing == 1 { 1 } else { -1 };
            // beyond < 2^15, step_kd ≤ 2^11.2: < 2^27.
            let target =
                outwards * ((self.step_kd_q8 * beyond(towards)) >> 8).min(self.max_correction);
            let step = &mut self.step_out[swing];
            // |target − step| ≤ 2^16, filter ≤ 2^12: < 2^29.
            *step += ((target - *step) * self.step_filter_q12) >> 12;
        }
        let mut clamped = 0;
        for ((j, &code), o) in self.joints.iter().zip(base).zip(out.iter_mut()) {
            let Some(role) = j.role else {
                *o = code;
                continue;
            };
            // A leg on the ground takes the corrections; either, its step-out.
            let standing = support & (1 << j.leg) != 0;
            let correction = (if standing { corrections[role] } else { 0 }
                + ROLE_STEP_OUT[role] * self.step_out[j.leg])
                .clamp(-self.max_correction, self.max_correction);
            // |correction| ≤ 2^15 (max_correction ≤ 0.5 rad), |mul| < 2^15: < 2^30.
            let delta = (correction * j.mul + (1 << (j.shift - 1))) >> j.shift;
            let wanted = code + delta;
            // Never further out than the table's own code.
            let kept = wanted.clamp(j.lo.min(code), j.hi.max(code));
            clamped += usize::from(kept != wanted);
            *o = kept;
        }
        Correction { clamped }
    }
}
