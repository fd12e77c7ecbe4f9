//! The exact COM for a given ZMP: the discretised ZMP equation solved over the whole walk as a
//! boundary-value problem (Nishiwaki & Kagami 2002, "Online generation of humanoid walking
//! motion based on a fast generation method of motion pattern that follows desired ZMP").
//!
//! With central differences `ẍ_k = (x_{k+1} − 2x_k + x_{k−1})/dt²` the ZMP equation
//! `p_k = x_k − (zc/g)·ẍ_k` is the tridiagonal system
//!
//! ```text
//! a·x_{k−1} + (1 − 2a)·x_k + a·x_{k+1} = p_k,   a = −zc/(g·dt²),   k = 0…N−1
//! ```
//!
//! closed by the robot standing still before the first sample and holding its last pose after
//! the last one, `x_{−1} = x_0`, `x_N = x_{N−1}` (what a firmware playing the table back does,
//! and the boundary rule of [`crate::verify`]): the first and last diagonal entries become
//! `1 − a`. The matrix is strictly diagonally dominant, so the Thomas algorithm solves it in
//! O(N) without pivoting, and the model ZMP equals the reference up to rounding.

use super::{CartTable, ComAxis, GRAVITY_M_S2};

/// Solves one axis. The velocity is the central difference of the solution.
pub fn solve(model: CartTable, reference: &[f64]) -> ComAxis {
    let n = reference.len();
    let dt = model.dt_s;
    let a = -model.zc_m / (GRAVITY_M_S2 * dt * dt);
    let diag = 1.0 - 2.0 * a;
    let mut out = ComAxis::with_len(n);
    // `x_{−1} = x_0` and `x_N = x_{N−1}` fold into the first and last diagonal entries.
    let diagonal =
        |k: usize| diag + if k == 0 { a } else { 0.0 } + if k + 1 == n { a } else { 0.0 };
    let mut c_prev = 0.0;
    let mut d_prev = 0.0;
    for (k, &p) in reference.iter().enumerate() {
        let denom = diagonal(k) - a * c_prev;
        let c = a / denom;
        let d = (p - a * d_prev) / denom;
        out.comd[k] = c;
        out.com[k] = d;
        c_prev = c;
        d_prev = d;
    }
    for k in (0..n.saturating_sub(1)).rev() {
        out.com[k] -= out.comd[k] * out.com[k + 1];
    }
    for k in 0..n {
        let prev = if k == 0 { out.com[0] } else { out.com[k - 1] };
        let next = if k + 1 == n {
            out.com[n - 1]
        } else {
            out.com[k + 1]
        };
        out.comdd[k] = (next - 2.0 * out.com[k] + prev) / (dt * dt);
        out.comd[k] = (next - prev) / (2.0 * dt);
        out.zmp[k] = model.zmp(out.com[k], out.comdd[k]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zmp_equals_reference_and_com_rests_at_the_ends() {
        let model = CartTable {
            dt_s: 0.005,
            zc_m: 0.2,
        };
        let reference: Vec<f64> = (0..1500)
            .map(|k| match k {
                0..=299 => 0.0,
                300..=1199 => 0.04 * if (k / 120) % 2 == 0 { 1.0 } else { -1.0 },
                _ => 0.0,
            })
            .collect();
        let axis = solve(model, &reference);
        for (z, r) in axis.zmp.iter().zip(&reference) {
            assert!((z - r).abs() < 1e-9);
        }
        // At rest before the first and after the last sample: x_{−1} = x_0, x_N = x_{N−1}.
        assert_eq!(
            axis.comd[0],
            (axis.com[1] - axis.com[0]) / (2.0 * model.dt_s)
        );
        assert!(axis.comd[0].abs() < 1e-5 && axis.comd[1499].abs() < 1e-5);
        // 300 samples (1.5 s) from the nearest reference jump of 4 cm, the COM has settled on
        // the ZMP up to the stable mode λ^300, λ ≈ exp(−dt·√(g/zc)): about 1.1e-6 m.
        let settle = 0.04 * libm::exp(-300.0 * model.dt_s * (GRAVITY_M_S2 / model.zc_m).sqrt());
        assert!(axis.com[0].abs() < 2.0 * settle, "{}", axis.com[0]);
        assert!(axis.com[1499].abs() < 2.0 * settle, "{}", axis.com[1499]);
    }
}
