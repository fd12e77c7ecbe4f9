//! The IMU as the replay reads it for the stabilizer: an MPU-6050-class part on the pelvis
//! (plan section `sim.imu`, [`zmpwalk::plan::Imu`]; defaults from InvenSense's datasheet
//! PS-MPU-6000A-00 rev. 3.4, tables 6.1 and 6.2).
//!
//! **A reading** is taken every row period T (`timing.export_period_s`), at the end of it:
//!
//! ```text
//! gyro   = mean over the period's steps of the pelvis's angular velocity, in the sensor's axes
//! accel  = ((v_p(end) − v_p(start)) / T − g), in the sensor's axes (the specific force at
//!          the sensor's point p, v_p its velocity: the lever arm's terms included)
//! counts = round(scale · (value + bias + noise)), saturated to [−32768, 32767]
//! ```
//!
//! in the sensor's axes `Mᵀ·Rᵀ·w` of a world vector w, with `R` the pelvis's orientation at the
//! reading and `M` the mounting (sensor to pelvis, `sim.imu.rpy_rad`); scales 131 LSB per °/s (±250 °/s) and 16 384 LSB per g (±2 g). The
//! mean over the period is the part's digital low-pass filter at about the bandwidth of
//! `DLPF_CFG = 3` (44 Hz): a moving average of T = 10 ms has its −3 dB point at 0.443/T. Its
//! equivalent noise bandwidth is 1/(2T), so each reading's white noise has the standard
//! deviation `density · √(1/(2T))` (0.035 °/s and 2.8 mg at 10 ms), drawn per axis and reading.
//! The bias is constant. The stabilizer at row k gets the reading taken `round(latency / T)`
//! rows before (row 0's reading before the first; readings are taken through the settle too).
//!
//! **Noise source.** [`zmpwalk::random::SplitMix64`], seeded by `sim.imu.seed`, so that the noise
//! stays byte-reproducible on every target.

use zmpwalk::plan::Imu;
use zmpwalk::random::SplitMix64;
use zmpwalk::stabilizer::{ACCEL_LSB_PER_G, GYRO_LSB_PER_DEG_S, ImuCounts, rotation};

/// Standard gravity \[m/s²\] (the replay's, [`crate::model`]).
const G_M_S2: f64 = 9.81;

/// `mᵀ · v`.
fn times_transposed(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|j| m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2])
}

/// A value in counts of `per_unit`, rounded and saturated to the part's 16 bits.
pub fn counts(value: f64, per_unit: f64) -> i16 {
    (value * per_unit)
        .round()
        .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
}

/// Gyro counts per rad/s and accelerometer counts per m/s².
pub fn gyro_per_rad_s() -> f64 {
    GYRO_LSB_PER_DEG_S * 180.0 / std::f64::consts::PI
}
pub fn accel_per_m_s2() -> f64 {
    f64::from(ACCEL_LSB_PER_G) / G_M_S2
}

/// The IMU during a replay: the period's sums, the noise, the readings so far.
#[derive(Debug, Clone)]
pub struct ImuModel {
    params: Imu,
    /// Sensor to pelvis.
    mount: [[f64; 3]; 3],
    rng: SplitMix64,
    /// Each reading's noise \[rad/s\], \[m/s²\].
    gyro_sigma: f64,
    accel_sigma: f64,
    /// Over the period so far: the sum of the pelvis's angular velocity (world), the steps, and
    /// the sensor point's velocity at its start (world).
    omega_sum: [f64; 3],
    steps: usize,
    v_start: [f64; 3],
    latency_rows: usize,
    readings: Vec<ImuCounts>,
}

impl ImuModel {
    /// The IMU of `params`, read every `period_s`, its sensor point moving at `v_start` now.
    pub fn new(params: &Imu, period_s: f64, v_start: [f64; 3]) -> ImuModel {
        let bandwidth_hz = 1.0 / (2.0 * period_s);
        ImuModel {
            mount: rotation(params.rpy_rad),
            rng: SplitMix64::new(u64::from(params.seed)),
            gyro_sigma: params.gyro_noise_rad_s_rthz * libm::sqrt(bandwidth_hz),
            accel_sigma: params.accel_noise_m_s2_rthz * libm::sqrt(bandwidth_hz),
            omega_sum: [0.0; 3],
            steps: 0,
            v_start,
            latency_rows: (params.latency_s / period_s).round() as usize,
            readings: Vec::new(),
            params: params.clone(),
        }
    }

    /// Where the sensor sits in the pelvis's frame \[m\].
    pub fn position_m(&self) -> [f64; 3] {
        self.params.position_m
    }

    /// Adds a physics step's pelvis angular velocity (world) to the period's mean.
    pub fn accumulate(&mut self, omega_world: [f64; 3]) {
        for (s, w) in self.omega_sum.iter_mut().zip(omega_world) {
            *s += w;
        }
        self.steps += 1;
    }

    /// Ends the period: the reading from its sums, the pelvis's orientation `pelvis` (pelvis
    /// to world, by rows) and the sensor point's velocity `v_end` (world) over `period_s`.
    /// Starts the next period.
    pub fn read(&mut self, pelvis: &[[f64; 3]; 3], v_end: [f64; 3], period_s: f64) {
        let steps = self.steps.max(1) as f64;
        let omega = self.omega_sum.map(|w| w / steps);
        let mut specific = [0.0; 3];
        for (i, s) in specific.iter_mut().enumerate() {
            *s = (v_end[i] - self.v_start[i]) / period_s;
        }
        specific[2] += G_M_S2;
        // World to sensor: Mᵀ·Rᵀ.
        let sensor = |w: [f64; 3]| times_transposed(&self.mount, times_transposed(pelvis, w));
        let (gyro, accel) = (sensor(omega), sensor(specific));
        let p = &self.params;
        let reading = ImuCounts {
            gyro: [0, 1, 2].map(|i| {
                let noise = self.gyro_sigma * self.rng.normal();
                counts(gyro[i] + p.gyro_bias_rad_s[i] + noise, gyro_per_rad_s())
            }),
            accel: [0, 1, 2].map(|i| {
                let noise = self.accel_sigma * self.rng.normal();
                counts(accel[i] + p.accel_bias_m_s2[i] + noise, accel_per_m_s2())
            }),
        };
        self.readings.push(reading);
        self.omega_sum = [0.0; 3];
        self.steps = 0;
        self.v_start = v_end;
    }

    /// The reading the stabilizer gets now: the one taken the latency's rows before the last
    /// (the first one while there are fewer).
    pub fn delivered(&self) -> ImuCounts {
        let last = self.readings.len().saturating_sub(1);
        self.readings
            .get(last.saturating_sub(self.latency_rows))
            .copied()
            .unwrap_or_default()
    }

    /// The latency in rows.
    pub fn latency_rows(&self) -> usize {
        self.latency_rows
    }
}

/// The pelvis's orientation matrix from the model's rotation (a unit quaternion).
pub fn matrix(q: rapier3d::prelude::Rotation) -> [[f64; 3]; 3] {
    let [x, y, z, w] = [q.x, q.y, q.z, q.w].map(f64::from);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}
