//! Will it stay up? The ZMP of the robot *with* its legs' masses, its distance to the support
//! area, and a verdict.
//!
//! The planner (like the paper) models the robot as one mass at the pelvis centre. The real
//! robot also carries point masses at each hip, knee and ankle (the paper's Sec. 2.1). Their COM
//! is the mass-weighted mean of the seven points — the paper's Eqs. 10–12, which are misprinted
//! (Eq. 11's denominator, Eq. 12's numerator and denominator); in correct form, with `M = Σ mᵢ`
//! over the pelvis C, the hips B, K, the knees B₁, K₁ and the ankles B₂, E:
//!
//! ```text
//! x_com = Σ mᵢ xᵢ / M,   y_com = Σ mᵢ yᵢ / M,   z_com = Σ mᵢ zᵢ / M          (Eqs. 10–12)
//! ```
//!
//! and the ZMP of the point masses (moments about the ground point where the horizontal
//! moments of gravity and inertia vanish; Kajita et al. 2003, the multibody ZMP used for their
//! two-stage preview control) is
//!
//! ```text
//! p_x = Σ mᵢ((z̈ᵢ + g)·xᵢ − ẍᵢ·zᵢ) / Σ mᵢ(z̈ᵢ + g)
//! p_y = Σ mᵢ((z̈ᵢ + g)·yᵢ − ÿᵢ·zᵢ) / Σ mᵢ(z̈ᵢ + g)
//! ```
//!
//! With the pelvis alone (zero leg masses, z̈ = 0 at the constant height zc) this is the
//! cart-table's `p = x − (zc/g)·ẍ` (the paper's Eqs. 30–31). The denominator is the vertical
//! ground reaction force `N = Σ mᵢ(z̈ᵢ + g)`; when it is not positive the feet would leave the
//! ground and the ZMP does not exist.
//!
//! Positions are the pelvis on the COM path at height zc and the hip, knee and ankle joints of
//! both legs as the IK places them ([`Pose`]). Accelerations are central second differences
//! at `dt`, `r̈_k = (r_{k+1} − 2r_k + r_{k−1})/dt²`. Before the first sample the robot stands
//! still (`r_{−1} = r_0`: every generator starts at rest); at the last sample the difference of
//! the sample before is used, so the check covers the table as planned and not the stop when a
//! firmware holds its last row (the walk ends standing for `end_s`, so that stop is slight).
//! Judging that stop instead would make the multi-body correction feed it back into the last
//! reference samples pass after pass, and diverge.
//!
//! The support area of a sample is that of its phase ([`SupportPolygon`]): the stance sole, or
//! the convex hull of both soles in double support. The verdict is *stable* when at every sample
//! the multi-mass ZMP exists and lies inside with at least `verify.min_margin_m`, and every
//! joint's servo carries its torque at its speed ([`crate::servo::check`]); otherwise it names
//! the first sample that fails, its footprint and its margin (and for a servo, the joint).

use crate::com::{ComAxis, GRAVITY_M_S2};
use crate::footsteps::{Phase, Side, Support};
use crate::plan::Plan;
use crate::pose::Pose;
use crate::servo::{Limit, Overload, ServoSummary};
use crate::support::SupportPolygon;
use serde::Serialize;
use std::fmt;

/// The multi-mass ZMP of a walk, per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct MultiBody {
    /// Multi-mass ZMP `[x, y]` \[m\]. Where the ground force is not positive (see
    /// `normal_force_n`) the ZMP does not exist and these hold the model ZMP instead.
    pub zmp_m: [Vec<f64>; 2],
    /// Vertical ground reaction force `Σ mᵢ(z̈ᵢ + g)` \[N\].
    pub normal_force_n: Vec<f64>,
    /// Signed distance of the multi-mass ZMP to the support-area boundary (negative = outside)
    /// \[m\]; the model ZMP's where the ground force is not positive.
    pub margin_m: Vec<f64>,
}

/// Summary of a multi-mass ZMP.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ZmpSummary {
    /// Largest |multi-mass ZMP − ZMP reference| per axis `[x, y]` \[m\].
    pub max_zmp_error_m: [f64; 2],
    /// Largest |multi-mass ZMP − model ZMP| per axis: what the one-mass model misses \[m\].
    pub max_model_error_m: [f64; 2],
    /// Smallest signed distance to the support-area boundary \[m\], and when \[s\].
    pub min_margin_m: f64,
    pub min_margin_t_s: f64,
    /// Smallest vertical ground force over the walk \[N\] (≤ 0: the feet leave the ground).
    pub min_normal_force_n: f64,
}

/// Why a sample fails the verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// The multi-mass ZMP is outside the support area.
    Outside,
    /// Inside, but closer to the edge than `verify.min_margin_m`.
    NearEdge,
    /// The vertical ground force is not positive: the feet would leave the ground.
    LiftOff,
    /// A joint needs more than its servo's usable torque ([`crate::servo`]).
    TorqueLimit,
    /// A joint turns faster than its servo's torque–speed line allows at that torque.
    SpeedLimit,
}

impl Cause {
    /// Name as in `result.json`.
    pub fn name(self) -> &'static str {
        match self {
            Cause::Outside => "outside",
            Cause::NearEdge => "near_edge",
            Cause::LiftOff => "lift_off",
            Cause::TorqueLimit => "torque_limit",
            Cause::SpeedLimit => "speed_limit",
        }
    }

    /// The cause in words, as the CLI summary and the page print it.
    pub fn description(self) -> &'static str {
        match self {
            Cause::Outside => "the ZMP of all the masses outside the feet's support area",
            Cause::NearEdge => "the ZMP of all the masses too close to the support area's edge",
            Cause::LiftOff => "vertical ground force not positive (the feet lift off)",
            Cause::TorqueLimit => "servo torque above the usable torque",
            Cause::SpeedLimit => "joint faster than its servo's torque-speed line",
        }
    }
}

/// The first sample that fails the verdict.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Failure {
    pub cause: Cause,
    /// Time \[s\] and sample index.
    pub t_s: f64,
    pub sample: usize,
    /// The stance footprint, or in double support the one nearer to the ZMP, and its side.
    pub footprint: usize,
    pub side: Side,
    /// Signed distance of the multi-mass ZMP to the support-area boundary \[m\].
    pub margin_m: f64,
    /// Multi-mass ZMP `[x, y]` \[m\] and the vertical ground force \[N\] at that sample.
    pub zmp_m: [f64; 2],
    pub normal_force_n: f64,
    /// For `torque_limit` and `speed_limit`: the joint, its torque and speed and their limits.
    #[serde(flatten)]
    pub servo: Option<Overload>,
}

/// What can help a failed verdict: only the changes that act on its cause. A servo overloaded
/// while both feet are down before the first step or after the last (standing, or shifting the
/// weight onto the first stance leg) carries the weight of a pose the step timing does not
/// change; an overload during the steps also carries
/// their accelerations; a servo too slow for the table and a ZMP near the sole's edge depend on
/// how fast and how far the feet move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Advice {
    /// [`Cause::TorqueLimit`] while both feet stand still.
    StandingOverload,
    /// [`Cause::TorqueLimit`] during the steps.
    WalkingOverload,
    /// [`Cause::SpeedLimit`].
    TooFast,
    /// [`Cause::Outside`], [`Cause::NearEdge`] or [`Cause::LiftOff`].
    Balance,
}

impl Advice {
    /// The advice for `failure` of a walk whose phases are `phases`, the failing sample in
    /// phase `phase` (the walk's `phase[failure.sample]`).
    pub fn new(failure: &Failure, phases: &[Phase], phase: usize) -> Advice {
        let stepping = |p: &Phase| matches!(p.support, Support::Single { .. });
        let standing =
            !phases[..=phase].iter().any(stepping) || !phases[phase..].iter().any(stepping);
        match failure.cause {
            Cause::TorqueLimit if standing => Advice::StandingOverload,
            Cause::TorqueLimit => Advice::WalkingOverload,
            Cause::SpeedLimit => Advice::TooFast,
            Cause::Outside | Cause::NearEdge | Cause::LiftOff => Advice::Balance,
        }
    }
}

/// The advice in words, as the CLI and the page print it; each change names its plan field.
impl fmt::Display for Advice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const STRONGER: &str = "less knee bend (a higher COM, robot.com_height_m), a stronger \
            servo (robot.servo.preset), or more of the servo's stall torque for the walk \
            (verify.torque_fraction; a servo held nearer its stall runs hotter)";
        match self {
            Advice::StandingOverload => write!(
                f,
                "this is the load of standing (on both feet, or shifting the weight onto one \
                 before the first step), which slower or shorter steps do not change; try \
                 {STRONGER}"
            ),
            Advice::WalkingOverload => write!(
                f,
                "try {STRONGER}; slower steps (timing.single_support_s) help only with the \
                 part of the load that the steps' accelerations add"
            ),
            Advice::TooFast => write!(
                f,
                "the joint turns faster than its servo can under that load: try slower steps \
                 (timing.single_support_s), a lower step height (timing.step_height_m), or a \
                 faster servo (robot.servo.preset)"
            ),
            Advice::Balance => write!(
                f,
                "the robot's weight comes too near the edge of its feet: try slower steps \
                 (timing.single_support_s), a longer double support \
                 (timing.double_support_s), shorter steps (the footprints), or the multi-body \
                 correction for heavy legs (verify.multibody_correction)"
            ),
        }
    }
}

/// Will the robot with its leg masses stay up?
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "verdict", content = "first_failure", rename_all = "snake_case")]
pub enum Verdict {
    /// The multi-mass ZMP stays inside with at least the required margin at every sample.
    Stable,
    /// It does not; the first failing sample.
    Unstable(Failure),
}

/// The verdict in one line, as the CLI's summary and the page say it: `STABLE`, or `UNSTABLE:`
/// and the first failure (what the joint asked of its servo, or the ZMP's cause) with its time
/// and its footprint, numbered from 1 as messages number them.
impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Verdict::Unstable(x) = self else {
            return f.write_str("STABLE");
        };
        let at = format!(
            "at t = {:.3} s, footprint {} ({})",
            x.t_s,
            x.footprint + 1,
            x.side.name()
        );
        let cause = x.cause.description();
        let limit =
            |l: Option<f64>, unit: &str| l.map_or(String::new(), |l| format!(" {l:.3} {unit}"));
        match &x.servo {
            Some(o) if x.cause == Cause::SpeedLimit => write!(
                f,
                "UNSTABLE: the {} turns at {:.3} rad/s, faster than its servo's{} at {:.3} N·m ({cause}) {at}",
                crate::kinematics::joint_words(o.joint),
                o.speed_rad_s.abs(),
                limit(o.speed_limit_rad_s, "rad/s"),
                o.torque_nm.abs()
            ),
            Some(o) => write!(
                f,
                "UNSTABLE: the {} needs {:.3} N·m, more than its servo's usable{} ({cause}) {at}",
                crate::kinematics::joint_words(o.joint),
                o.torque_nm.abs(),
                limit(o.usable_torque_nm, "N·m")
            ),
            None => write!(
                f,
                "UNSTABLE: {cause} {at}, margin {:.3} mm",
                x.margin_m * 1e3
            ),
        }
    }
}

impl Verdict {
    /// True for [`Verdict::Stable`].
    pub fn is_stable(&self) -> bool {
        matches!(self, Verdict::Stable)
    }

    /// The verdict in a few words, for a label: `STABLE`, or `UNSTABLE at t = 1.234 s` (the
    /// first failure's time); [`Display`](fmt::Display) says why and where.
    pub fn headline(&self) -> String {
        match self {
            Verdict::Stable => "STABLE".to_string(),
            Verdict::Unstable(x) => format!("UNSTABLE at t = {:.3} s", x.t_s),
        }
    }
}

/// The walk's multi-mass ZMP before and after the multi-body correction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Correction {
    /// Passes run.
    pub passes: u32,
    /// The first (uncorrected) pass and its verdict.
    pub before: ZmpSummary,
    pub before_stable: bool,
    /// After the last pass (the same as [`Verification::multibody`]).
    pub after: ZmpSummary,
}

/// The verification written to `result.json` and shown in the CLI summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Verification {
    /// The required margin `verify.min_margin_m` \[m\].
    pub min_margin_m: f64,
    pub multibody: ZmpSummary,
    #[serde(flatten)]
    pub verdict: Verdict,
    /// Present when `verify.multibody_correction` is on.
    pub correction: Option<Correction>,
    /// Peak and RMS torque and peak speed of every joint against its servo.
    pub servo: ServoSummary,
}

impl MultiBody {
    /// The multi-mass ZMP of a tracked walk: its COM path (`com`, the pelvis at height zc), its
    /// poses, and per sample the phase whose support polygon applies.
    pub fn new(
        plan: &Plan,
        com: &[ComAxis; 2],
        poses: &[Pose],
        polygons: &[SupportPolygon],
        phase: &[usize],
    ) -> MultiBody {
        let n = poses.len();
        let dt = plan.timing.dt_s;
        let zc = plan.robot.com_height_m;
        let m = &plan.robot.mass_kg;
        // The hips are fixed to the pelvis (torso upright) at ±hip_width/2 along its y, turned by
        // its heading with hip yaw, so they lie symmetric about its centre at its height and their
        // two equal masses act as one there: with r_hip = r_pelvis ± h(t), h horizontal, the
        // terms in h and ḧ cancel, Σ_hips m(z̈+g)·y = 2m(z̈+g)·y_pelvis, and likewise for every
        // other term of the sums below.
        let pelvis = m.pelvis + 2.0 * m.hip;
        // The sums of every sample, one moving point at a time: the pelvis with both hips, the
        // knees, the ankles (every sample adds them in this order; one point's window of three
        // samples fits in registers, where all five's do not).
        let inv_dt2 = 1.0 / (dt * dt);
        let mut sums = vec![[0.0; 3]; n];
        add_point(&mut sums, pelvis, inv_dt2, |k| {
            [com[0].com[k], com[1].com[k], zc]
        });
        add_point(&mut sums, m.knee, inv_dt2, |k| poses[k].knee[0]);
        add_point(&mut sums, m.knee, inv_dt2, |k| poses[k].knee[1]);
        add_point(&mut sums, m.ankle, inv_dt2, |k| poses[k].ankle[0]);
        add_point(&mut sums, m.ankle, inv_dt2, |k| poses[k].ankle[1]);
        let mut out = MultiBody {
            zmp_m: [Vec::with_capacity(n), Vec::with_capacity(n)],
            normal_force_n: Vec::with_capacity(n),
            margin_m: Vec::with_capacity(n),
        };
        for (k, [num_x, num_y, force]) in sums.into_iter().enumerate() {
            let zmp = if force > 0.0 {
                [num_x / force, num_y / force]
            } else {
                [com[0].zmp[k], com[1].zmp[k]]
            };
            out.zmp_m[0].push(zmp[0]);
            out.zmp_m[1].push(zmp[1]);
            out.normal_force_n.push(force);
            out.margin_m.push(polygons[phase[k]].signed_distance(zmp));
        }
        out
    }

    /// Summary against the ZMP reference and the model ZMP.
    pub fn summary(&self, t_s: &[f64], zmp_ref: &[Vec<f64>; 2], com: &[ComAxis; 2]) -> ZmpSummary {
        // One pass over the samples (finite values: plain comparisons; the first minimum wins).
        let mut max_zmp_error_m = [0.0f64; 2];
        let mut max_model_error_m = [0.0f64; 2];
        let (mut min_k, mut min_margin_m) = (0, f64::INFINITY);
        let mut min_normal_force_n = f64::INFINITY;
        // Both axes written out and every series walked by an iterator (at opt-level "s" a loop
        // over the axes is not unrolled, and indexing checks bounds).
        let zmp = self.zmp_m[0].iter().zip(&self.zmp_m[1]);
        let reference = zmp_ref[0].iter().zip(&zmp_ref[1]);
        let model = com[0].zmp.iter().zip(&com[1].zmp);
        let support = self.margin_m.iter().zip(&self.normal_force_n);
        let samples = zmp.zip(reference).zip(model).zip(support);
        let larger = |max: &mut f64, d: f64| {
            if d > *max {
                *max = d;
            }
        };
        for (k, (((zmp, reference), model), (&margin, &force))) in samples.enumerate() {
            larger(&mut max_zmp_error_m[0], (zmp.0 - reference.0).abs());
            larger(&mut max_zmp_error_m[1], (zmp.1 - reference.1).abs());
            larger(&mut max_model_error_m[0], (zmp.0 - model.0).abs());
            larger(&mut max_model_error_m[1], (zmp.1 - model.1).abs());
            if margin < min_margin_m {
                (min_k, min_margin_m) = (k, margin);
            }
            if force < min_normal_force_n {
                min_normal_force_n = force;
            }
        }
        ZmpSummary {
            max_zmp_error_m,
            max_model_error_m,
            min_margin_m,
            min_margin_t_s: t_s[min_k],
            min_normal_force_n,
        }
    }

    /// The verdict: the first sample whose ground force is not positive or whose margin is
    /// below `plan.verify.min_margin_m`, or the servos' first `overload` if it comes earlier
    /// ([`crate::servo::check`]; at the same sample the ZMP's failure is reported). `phases`
    /// and `phase` give each sample's support.
    pub fn verdict(
        &self,
        plan: &Plan,
        t_s: &[f64],
        phases: &[Phase],
        phase: &[usize],
        overload: Option<Overload>,
    ) -> Verdict {
        let min_margin = plan.verify.min_margin_m;
        // The ZMP's checks up to and including the servos' first overload.
        let until = overload.map_or(self.margin_m.len(), |o| o.sample + 1);
        let failing =
            (0..until).find(|&k| !(self.normal_force_n[k] > 0.0 && self.margin_m[k] >= min_margin));
        let (k, servo) = match (failing, overload) {
            (Some(k), _) => (k, None),
            (None, Some(o)) => (o.sample, Some(o)),
            (None, None) => return Verdict::Stable,
        };
        let zmp = [self.zmp_m[0][k], self.zmp_m[1][k]];
        let footprint = match phases[phase[k]].support {
            Support::Single { stance, .. } => stance,
            Support::Double { a, b } => {
                let d2 = |i: usize| {
                    let [dx, dy] = [0, 1].map(|a| plan.footprints[i].xy()[a] - zmp[a]);
                    dx * dx + dy * dy
                };
                if d2(b) < d2(a) { b } else { a }
            }
        };
        let (margin_m, normal_force_n) = (self.margin_m[k], self.normal_force_n[k]);
        let cause = match servo {
            Some(Overload {
                limit: Limit::Torque,
                ..
            }) => Cause::TorqueLimit,
            Some(Overload {
                limit: Limit::Speed,
                ..
            }) => Cause::SpeedLimit,
            None if normal_force_n <= 0.0 => Cause::LiftOff,
            None if margin_m < 0.0 => Cause::Outside,
            None => Cause::NearEdge,
        };
        Verdict::Unstable(Failure {
            cause,
            t_s: t_s[k],
            sample: k,
            footprint,
            side: plan.footprints[footprint].side,
            margin_m,
            zmp_m: zmp,
            normal_force_n,
            servo,
        })
    }
}

/// Adds one point mass's terms to the sums `[Σ mᵢ((z̈ᵢ + g)·xᵢ − ẍᵢ·zᵢ), Σ mᵢ((z̈ᵢ + g)·yᵢ − ÿᵢ·zᵢ),
/// Σ mᵢ(z̈ᵢ + g)]` of every sample, for a point of `mass` \[kg\] at `position(k)` \[m\].
/// Accelerations are central second differences, `inv_dt2` = 1/dt², over a sliding window of
/// three samples, with the point at rest before the first sample (`before` = `here` at k = 0);
/// at the last sample the difference centred one sample earlier (n ≥ 2).
fn add_point(sums: &mut [[f64; 3]], mass: f64, inv_dt2: f64, position: impl Fn(usize) -> [f64; 3]) {
    let n = sums.len();
    let mut before = position(0);
    let mut here = before;
    let mut after = if n > 1 { position(1) } else { here };
    let mut a = [0.0; 3];
    for (k, [num_x, num_y, force]) in sums.iter_mut().enumerate() {
        if k + 1 < n || n < 2 {
            a = [
                (after[0] - 2.0 * here[0] + before[0]) * inv_dt2,
                (after[1] - 2.0 * here[1] + before[1]) * inv_dt2,
                (after[2] - 2.0 * here[2] + before[2]) * inv_dt2,
            ];
        }
        let fz = mass * (a[2] + GRAVITY_M_S2);
        *num_x += fz * here[0] - mass * a[0] * here[2];
        *num_y += fz * here[1] - mass * a[1] * here[2];
        *force += fz;
        before = here;
        here = after;
        after = if k + 2 < n { position(k + 2) } else { here };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_verdict_says_the_joint_its_need_and_the_footprint_from_1() {
        let overload = Overload {
            sample: 0,
            limit: Limit::Speed,
            joint: "l_knee",
            torque_nm: -0.5,
            usable_torque_nm: Some(0.8),
            speed_rad_s: -6.0,
            speed_limit_rad_s: Some(4.5),
        };
        let failure = Failure {
            cause: Cause::SpeedLimit,
            t_s: 2.25,
            sample: 450,
            footprint: 4,
            side: Side::Left,
            margin_m: 0.01,
            zmp_m: [0.0; 2],
            normal_force_n: 14.0,
            servo: Some(overload),
        };
        assert_eq!(
            Verdict::Unstable(failure).to_string(),
            "UNSTABLE: the left knee turns at 6.000 rad/s, faster than its servo's 4.500 rad/s at \
             0.500 N·m (joint faster than its servo's torque-speed line) at t = 2.250 s, \
             footprint 5 (left)"
        );
        let ideal = Failure {
            servo: Some(Overload {
                limit: Limit::Torque,
                usable_torque_nm: None,
                ..overload
            }),
            cause: Cause::TorqueLimit,
            ..failure
        };
        assert!(Verdict::Unstable(ideal).to_string().starts_with(
            "UNSTABLE: the left knee needs 0.500 N·m, more than its servo's usable ("
        ),);
        assert_eq!(Verdict::Stable.to_string(), "STABLE");
    }
}
