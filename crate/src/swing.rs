//! Swing foot: where each ankle joint is at every sample, and where its sole points.
//!
//! A foot on the ground keeps its ankle at `(x, y, ankle_height)` above its footprint and its
//! sole at the footprint's heading (feet flat, no slip). During single support the swing foot
//! travels from its previous footprint to the next with smooth lift-off and touch-down — zero
//! velocity and acceleration at both ends, and (with hip yaw) zero yaw rate and yaw
//! acceleration too:
//!
//! ```text
//! s(τ)   = 10τ³ − 15τ⁴ + 6τ⁵                      (horizontal blend, τ = phase progress)
//! xy(τ)  = from + (to − from)·s(τ)
//! ψ(τ)   = ψ_from + (ψ_to − ψ_from)·s(τ)               (headings unwrapped, footsteps::headings)
//! z(τ)   = ankle_height + step_height · 64 τ³(1 − τ)³   (peak step_height at τ = ½)
//! ```

use crate::footsteps::{Footprint, Phase, Side, Support, Timeline, headings};
use crate::plan::Plan;

/// One ankle joint: its position \[m\], its sole's heading \[rad\] (continuous over the walk,
/// [`crate::footsteps::headings`]; 0 without hip yaw) and the footprint it stands on or swings
/// to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ankle {
    pub position: [f64; 3],
    pub yaw_rad: f64,
    pub footprint: usize,
}

/// The horizontal blend `s(τ)` at progress `tau` ∈ [0, 1]: 0 to 1 with zero first and second
/// derivatives at both ends.
#[inline]
pub fn blend(tau: f64) -> f64 {
    tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
}

/// Ankle position along the swing path at progress `tau` ∈ [0, 1].
pub fn swing_path(
    from: [f64; 2],
    to: [f64; 2],
    tau: f64,
    step_height_m: f64,
    ankle_height_m: f64,
) -> [f64; 3] {
    path_at(from, to, tau, blend(tau), step_height_m, ankle_height_m)
}

/// [`swing_path`] with the blend `s` = [`blend`]`(tau)` given.
#[inline]
fn path_at(
    from: [f64; 2],
    to: [f64; 2],
    tau: f64,
    s: f64,
    step_height_m: f64,
    ankle_height_m: f64,
) -> [f64; 3] {
    let b = tau * (1.0 - tau);
    [
        from[0] + (to[0] - from[0]) * s,
        from[1] + (to[1] - from[1]) * s,
        ankle_height_m + step_height_m * 64.0 * b * b * b,
    ]
}

/// Pipeline stage: both ankles at every sample, `[right, left]` (they do not depend on the COM
/// path, so one pass serves every controller pass of the planner).
pub fn ankle_targets(
    plan: &Plan,
    timeline: &Timeline,
    t_s: &[f64],
    phase: &[usize],
) -> Vec<[Ankle; 2]> {
    let headings = headings(&plan.footprints);
    t_s.iter()
        .zip(phase)
        .map(|(&t, &p)| {
            ankles(
                &timeline.phases[p],
                t,
                &plan.footprints,
                &headings,
                plan.timing.step_height_m,
                plan.robot.ankle_height_m,
            )
        })
        .collect()
}

/// Both ankles at time `t_s` within `phase`, as `[right, left]`; `headings` are the
/// footprints' ([`crate::footsteps::headings`]).
#[inline]
pub fn ankles(
    phase: &Phase,
    t_s: f64,
    footprints: &[Footprint],
    headings: &[f64],
    step_height_m: f64,
    ankle_height_m: f64,
) -> [Ankle; 2] {
    let standing = |i: usize| Ankle {
        position: [footprints[i].x_m, footprints[i].y_m, ankle_height_m],
        yaw_rad: headings[i],
        footprint: i,
    };
    let (a, b) = match phase.support {
        Support::Double { a, b } => (standing(a), standing(b)),
        Support::Single { stance, from, to } => {
            let tau = phase.progress(t_s);
            let s = blend(tau);
            let (yaw_from, yaw_to) = (headings[from], headings[to]);
            let swing = Ankle {
                position: path_at(
                    footprints[from].xy(),
                    footprints[to].xy(),
                    tau,
                    s,
                    step_height_m,
                    ankle_height_m,
                ),
                yaw_rad: yaw_from + (yaw_to - yaw_from) * s,
                footprint: to,
            };
            (standing(stance), swing)
        }
    };
    if footprints[a.footprint].side == Side::Right {
        [a, b]
    } else {
        [b, a]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lift_off_and_touch_down_are_smooth() {
        let (from, to) = ([0.0, -0.04], [0.1, -0.04]);
        let at = |t: f64| swing_path(from, to, t, 0.02, 0.03);
        let h = 1e-6;
        for t in [0.0f64, 1.0] {
            let (lo, hi) = (at((t - h).max(0.0)), at((t + h).min(1.0)));
            for i in 0..3 {
                assert!((hi[i] - lo[i]).abs() / h < 1e-5, "velocity at τ={t}");
            }
        }
        assert_eq!(at(0.0), [0.0, -0.04, 0.03]);
        assert_eq!(at(1.0), [0.1, -0.04, 0.03]);
        assert!((at(0.5)[2] - 0.05).abs() < 1e-15);
        assert!((at(0.5)[0] - 0.05).abs() < 1e-15);
    }
}
