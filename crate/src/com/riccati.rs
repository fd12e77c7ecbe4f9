//! Algebraic Riccati equations for the 4-state integral-augmented cart-table systems.
//!
//! - Discrete (preview control): `P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA`, solved by the
//!   structure-preserving doubling algorithm (Chu, Fan, Lin 2005), quadratically convergent.
//! - Continuous (the paper's LQ servo): `AᵀP + PA − PBR⁻¹BᵀP + Q = 0`, solved by the matrix
//!   sign function of the Hamiltonian `[[A, −G], [−Q, −Aᵀ]]`, `G = BR⁻¹Bᵀ` (Roberts 1980), with
//!   determinant scaling.
//!
//! Both return the solution with its relative residual `‖res‖_F / max(‖Q‖_F, ‖P‖_F·‖A‖_F)`, or
//! `None` when the iteration does not converge to a finite, symmetric stabilising solution.

use nalgebra::{Matrix4, SMatrix, Vector4};

type Matrix8 = SMatrix<f64, 8, 8>;

/// Iteration cap of both solvers; convergence takes well under 60 steps for sane weights.
const MAX_ITERATIONS: usize = 200;

/// A Riccati solution and its relative residual.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    pub p: Matrix4<f64>,
    pub residual: f64,
}

/// Residual of the discrete equation at `p`, relative.
pub fn dare_residual(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> f64 {
    let pb = p * b;
    let s = r + b.dot(&pb);
    let apb = a.transpose() * pb;
    let res = q + a.transpose() * p * a - apb * apb.transpose() / s - p;
    res.norm() / q.norm().max(p.norm())
}

/// Residual of the continuous equation at `p`, relative.
pub fn care_residual(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> f64 {
    let pb = p * b;
    let res = a.transpose() * p + p * a - pb * pb.transpose() / r + q;
    res.norm() / q.norm().max(p.norm() * a.norm())
}

/// Solves the discrete algebraic Riccati equation.
pub fn dare(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Matrix4<f64>, r: f64) -> Option<Solution> {
    let id = Matrix4::identity();
    let mut ak = *a;
    let mut gk = b * b.transpose() / r;
    let mut hk = *q;
    for _ in 0..MAX_ITERATIONS {
        let w = (id + gk * hk).try_inverse()?;
        let a_w = ak * w;
        let h_next = hk + ak.transpose() * hk * w * ak;
        let g_next = gk + a_w * gk * ak.transpose();
        ak = a_w * ak;
        let step = (h_next - hk).norm();
        hk = (h_next + h_next.transpose()) / 2.0;
        gk = (g_next + g_next.transpose()) / 2.0;
        if !hk.iter().all(|v| v.is_finite()) {
            return None;
        }
        if step <= 1e-14 * hk.norm() {
            return refine(
                hk,
                |p| dare_newton_step(a, b, q, r, p),
                |p| dare_residual(a, b, q, r, p),
            );
        }
    }
    None
}

/// Solves the continuous algebraic Riccati equation.
pub fn care(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Matrix4<f64>, r: f64) -> Option<Solution> {
    let g = b * b.transpose() / r;
    let mut z = Matrix8::zeros();
    z.fixed_view_mut::<4, 4>(0, 0).copy_from(a);
    z.fixed_view_mut::<4, 4>(0, 4).copy_from(&(-g));
    z.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-q));
    z.fixed_view_mut::<4, 4>(4, 4).copy_from(&(-a.transpose()));
    let mut converged = false;
    for _ in 0..MAX_ITERATIONS {
        let det = z.determinant();
        if !det.is_finite() || det == 0.0 {
            return None;
        }
        let c = libm::pow(det.abs(), -1.0 / 8.0);
        let zi = z.try_inverse()?;
        let next = (z * c + zi / c) / 2.0;
        let step = (next - z).norm();
        z = next;
        if step <= 1e-13 * z.norm() {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    // sign(H) = W; the stable invariant subspace gives [W12; W22 + I] P = −[W11 + I; W21].
    let mut lhs = SMatrix::<f64, 8, 4>::zeros();
    let mut rhs = SMatrix::<f64, 8, 4>::zeros();
    let id = Matrix4::<f64>::identity();
    lhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&z.fixed_view::<4, 4>(0, 4));
    lhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(z.fixed_view::<4, 4>(4, 4) + id));
    rhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&(-(z.fixed_view::<4, 4>(0, 0) + id)));
    rhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(-z.fixed_view::<4, 4>(4, 0)));
    let qr = lhs.qr();
    let p = qr.r().solve_upper_triangular(&(qr.q().transpose() * rhs))?;
    let p = (p + p.transpose()) / 2.0;
    refine(
        p,
        |p| care_newton_step(a, b, q, r, p),
        |p| care_residual(a, b, q, r, p),
    )
}

/// One Newton (Hewer) step of the discrete equation: the gain of `p`, then the discrete
/// Lyapunov equation `X = AcᵀXAc + Q + KᵀRK` of its closed loop.
fn dare_newton_step(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> Option<Matrix4<f64>> {
    let k = (p * a).transpose() * b / (r + b.dot(&(p * b))); // Kᵀ
    let ac = a - b * k.transpose();
    let rhs = q + k * k.transpose() * r;
    let act = ac.transpose();
    lyapunov(
        SMatrix::<f64, 16, 16>::identity() - act.kronecker(&act),
        &rhs,
    )
}

/// One Newton (Kleinman) step of the continuous equation: the gain of `p`, then the
/// Lyapunov equation `AcᵀX + XAc + Q + KᵀRK = 0` of its closed loop.
fn care_newton_step(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> Option<Matrix4<f64>> {
    let k = p * b / r; // Kᵀ
    let ac = a - b * k.transpose();
    let rhs = -(q + k * k.transpose() * r);
    let id = Matrix4::<f64>::identity();
    let act = ac.transpose();
    lyapunov(id.kronecker(&act) + act.kronecker(&id), &rhs)
}

/// Solves `M·vec(X) = vec(rhs)` for a symmetric 4 × 4 `X` (column-major vec).
fn lyapunov(m: SMatrix<f64, 16, 16>, rhs: &Matrix4<f64>) -> Option<Matrix4<f64>> {
    let v = SMatrix::<f64, 16, 1>::from_column_slice(rhs.as_slice());
    let x = m.lu().solve(&v)?;
    let x = Matrix4::from_column_slice(x.as_slice());
    Some((x + x.transpose()) / 2.0)
}

/// Newton refinement of a first solution from a structured iteration, to full precision: steps
/// are taken while they lower the residual (quadratic convergence takes two or three).
fn refine(
    mut p: Matrix4<f64>,
    step: impl Fn(&Matrix4<f64>) -> Option<Matrix4<f64>>,
    residual: impl Fn(&Matrix4<f64>) -> f64,
) -> Option<Solution> {
    let mut res = residual(&p);
    for _ in 0..8 {
        let Some(next) = step(&p) else { break };
        let next_res = residual(&next);
        if next_res.is_nan() || next_res >= res {
            break;
        }
        p = next;
        res = next_res;
    }
    (p.iter().all(|v| v.is_finite()) && res < 1e-6).then_some(Solution { p, residual: res })
}
