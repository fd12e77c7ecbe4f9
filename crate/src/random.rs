//! A seeded random source, the same stream on every target: SplitMix64 (Steele, Lea & Flood
//! 2014; the seeding generator of Java's `SplittableRandom` and of the xoshiro family), its
//! uniforms through Box–Muller with libm's `log`, `sqrt` and `cos`. The physics replay's IMU
//! noise (`zmpwalk_physics::imu`) and the tests' random inputs draw from it. Not `rand`: its
//! `StdRng` may change its stream between versions (its documentation says so), and the noise
//! must stay byte-reproducible and be reproducible in the MuJoCo cross-check's Python in a few
//! lines.

/// SplitMix64: one 64-bit state, each output a bijective mix of it.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1]: 53 bits.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal deviate (Box–Muller, the cosine branch).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2)
    }
}
