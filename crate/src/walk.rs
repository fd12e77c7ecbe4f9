//! The pipeline: plan → timeline → ZMP reference → COM path → swing feet → IK (table rows
//! checked by FK) → per-sample poses and metrics → multi-mass ZMP verification (and, as an
//! option, the multi-body correction) → joint torques and speeds against the servos → the
//! servos' commands, compensated for their give under load ([`crate::compliance`]). [`plan`]
//! is the one entry point the CLI and the page call.

use crate::com::{self, CartTable, ComAxis, Gains};
use crate::compliance;
use crate::dynamics::{self, Body, Loads};
use crate::error::PlanError;
use crate::footsteps::{self, Side, Support, Timeline};
use crate::kinematics::{MAX_JOINTS, PerJoint};
use crate::plan::{ControllerKind, Plan};
use crate::pose::{Pose, solve_poses};
use crate::servo::{self, Overload, ServoSummary};
use crate::support::SupportPolygon;
use crate::swing::{self, Ankle};
use crate::verify::{Advice, Correction, MultiBody, Verdict, Verification};
use crate::zmp_reference::ZmpReference;
use serde::Serialize;

/// Summary numbers of a planned walk.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub duration_s: f64,
    /// Samples at `dt_s`.
    pub samples: usize,
    /// Rows of the exported table.
    pub export_samples: usize,
    /// Largest |model ZMP − ZMP reference| per axis `[x, y]` \[m\].
    pub max_zmp_error_m: [f64; 2],
    /// Smallest signed distance of the model ZMP to the support-area boundary (negative =
    /// outside) \[m\], and when it occurs \[s\].
    pub min_support_margin_m: f64,
    pub min_support_margin_t_s: f64,
    /// Largest |joint speed| per joint, in [`crate::kinematics::Joints::names`] order \[rad/s\].
    pub peak_joint_speed_rad_s: PerJoint<f64>,
    /// Largest distance between the IK target ankle and the ankle that forward kinematics puts
    /// at the exported joint angles, over the rows of the joint table \[m\].
    pub fk_max_error_m: f64,
    /// With hip yaw: the largest angle between the target sole orientation and the one forward
    /// kinematics gives over those rows \[rad\] (absent without hip yaw, whose IK keeps the foot
    /// flat by construction).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fk_max_sole_error_rad: Option<f64>,
}

/// A planned walk: everything the exports and the page draw from.
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    pub plan: Plan,
    pub timeline: Timeline,
    pub gains: Gains,
    /// Sample times \[s\].
    pub t_s: Vec<f64>,
    /// Phase index of each sample in `timeline.phases`.
    pub phase: Vec<usize>,
    /// ZMP reference `[x, y]` \[m\].
    pub zmp_ref: [Vec<f64>; 2],
    /// COM path and model ZMP, `[x, y]`.
    pub com: [ComAxis; 2],
    pub poses: Vec<Pose>,
    /// Signed distance of the model ZMP to the support-area boundary per sample \[m\].
    pub support_margin_m: Vec<f64>,
    /// Support area of each phase of `timeline` (a sample's is `support[phase[k]]`).
    pub support: Vec<SupportPolygon>,
    /// The multi-mass ZMP per sample, with its support margin and the ground force.
    pub multibody: MultiBody,
    /// Every joint's torque and speed per sample ([`crate::dynamics`]).
    pub loads: Loads,
    /// Every joint's servo command at each exported row ([`Walk::export_indices`]): the planned
    /// angle plus what the servo gives way under the load ([`crate::compliance`]) \[rad\].
    pub command_rad: Vec<PerJoint<f64>>,
    /// Multi-mass ZMP summary, verdict and correction ([`crate::verify`]).
    pub verification: Verification,
    pub metrics: Metrics,
}

/// How far, how long and how many steps a walk goes: what the page shows beside the footprint
/// generator and the CLI's summary prints (`7 steps, 0.300 m in 5.000 s`, and the turn when it
/// turns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walked {
    pub steps: usize,
    /// [`footsteps::walked_m`] \[m\].
    pub distance_m: f64,
    /// The heading of the last stance less the first's, counter-clockwise \[rad\].
    pub turn_rad: f64,
    pub duration_s: f64,
}

impl std::fmt::Display for Walked {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let steps = if self.steps == 1 { "step" } else { "steps" };
        write!(
            f,
            "{} {steps}, {:.3} m in {:.3} s",
            self.steps, self.distance_m, self.duration_s
        )?;
        // A turn shown as 0.0° is no turn.
        let degrees = self.turn_rad.to_degrees();
        if degrees.abs() >= 0.05 {
            let toward = if degrees > 0.0 { "left" } else { "right" };
            write!(f, ", turning {:.1}° {toward}", degrees.abs())?;
        }
        Ok(())
    }
}

impl Walk {
    /// How far and how long this walk goes.
    pub fn walked(&self) -> Walked {
        let f = &self.plan.footprints;
        let headings = footsteps::headings(f);
        let stance = |h: &[f64]| (h[0] + h[1]) / 2.0;
        Walked {
            steps: footsteps::steps_of(f.len()),
            distance_m: footsteps::walked_m(f),
            // A plan has at least two footprints (the initial stance).
            turn_rad: stance(&headings[headings.len() - 2..]) - stance(&headings),
            duration_s: self.metrics.duration_s,
        }
    }

    /// Which soles the plan has on the ground at sample `i`, `[right, left]`: the feet of its
    /// phase's support.
    pub fn standing(&self, i: usize) -> [bool; 2] {
        let (a, b) = self.timeline.phases[self.phase[i]].support.contacts();
        let mut on = [false; 2];
        for f in std::iter::once(a).chain(b) {
            on[usize::from(self.plan.footprints[f].side == Side::Left)] = true;
        }
        on
    }

    /// Indices of the samples that go into the exported table (every `export_period_s`).
    pub fn export_indices(&self) -> std::iter::StepBy<std::ops::Range<usize>> {
        (0..self.t_s.len()).step_by(self.plan.export_stride())
    }

    /// What can help the verdict's first failure ([`Advice`]); `None` when it is stable.
    pub fn advice(&self) -> Option<Advice> {
        match &self.verification.verdict {
            Verdict::Stable => None,
            Verdict::Unstable(f) => {
                Some(Advice::new(f, &self.timeline.phases, self.phase[f.sample]))
            }
        }
    }
}

/// Plans a walk. Bad input is a [`PlanError`]; a ZMP outside the support area is reported in
/// [`Metrics::min_support_margin_m`] and [`Walk::verification`], not refused.
///
/// Stages: the controller tracks the ZMP reference and the IK solves every sample (one
/// tracking pass); the multi-mass ZMP of the result is verified ([`crate::verify`]); with
/// `verify.multibody_correction` the controller runs again on the reference minus the
/// multi-mass ZMP error, `verify.correction_passes` times (Kajita et al. 2003's two-stage
/// scheme), and the last pass is the walk.
pub fn plan(plan: &Plan) -> Result<Walk, PlanError> {
    plan.validate()?;
    let robot = &plan.robot;
    let timing = &plan.timing;
    let dt = timing.dt_s;
    let zc = robot.com_height_m;
    let timeline = Timeline::new(&plan.footprints, plan.step_timing());
    let n = plan.sample_count();
    let reference = ZmpReference::sample(&timeline, dt, n, 0.0);
    let lead = match plan.controller.kind {
        ControllerKind::LqServo if plan.controller.lead_s > 0.0 => Some(ZmpReference::sample(
            &timeline,
            dt,
            n,
            plan.controller.lead_s,
        )),
        _ => None,
    };
    let fed = lead.as_ref().unwrap_or(&reference);
    let support: Vec<SupportPolygon> = timeline
        .phases
        .iter()
        .map(|p| {
            SupportPolygon::new(
                p.support,
                &plan.footprints,
                robot.foot_length_m,
                robot.foot_width_m,
            )
        })
        .collect();
    let ankles = swing::ankle_targets(plan, &timeline, &reference.t_s, &reference.phase);
    let contacts = contacts(plan, &timeline, &reference.phase);
    let stage = Stage {
        plan,
        timeline: &timeline,
        reference: &reference,
        support: &support,
        ankles: &ankles,
        contacts: &contacts,
        servos: plan.robot.servo.params(plan.robot.joints()),
        model: CartTable { dt_s: dt, zc_m: zc },
    };
    let mut tracked = stage.track([&fed.zmp[0], &fed.zmp[1]])?;
    let mut multibody = stage.multibody(&tracked);
    let before = if plan.verify.multibody_correction {
        let before = multibody.summary(&reference.t_s, &reference.zmp, &tracked.com);
        // Stable needs both the ZMP and the servos (`MultiBody::verdict`): the loads only
        // when the ZMP holds.
        let before_stable = stage.verdict(&multibody, None).is_stable() && {
            let (_, _, overload) = stage.loads(&tracked);
            overload.is_none()
        };
        for _ in 0..plan.verify.correction_passes {
            // Feed the reference minus what the one-mass model misses.
            let corrected: [Vec<f64>; 2] = [0, 1].map(|a| {
                (0..n)
                    .map(|k| fed.zmp[a][k] - (multibody.zmp_m[a][k] - tracked.com[a].zmp[k]))
                    .collect()
            });
            tracked = stage.track([&corrected[0], &corrected[1]])?;
            multibody = stage.multibody(&tracked);
        }
        Some((before, before_stable))
    } else {
        None
    };
    let summary = multibody.summary(&reference.t_s, &reference.zmp, &tracked.com);
    let (loads, servo_summary, overload) = stage.loads(&tracked);
    let stride = plan.export_stride();
    let command_rad = compliance::commands(
        plan,
        &reference.t_s,
        &tracked.poses,
        &loads,
        &stage.servos,
        (0..n).step_by(stride),
    )?;
    let verification = Verification {
        min_margin_m: plan.verify.min_margin_m,
        multibody: summary,
        verdict: stage.verdict(&multibody, overload),
        correction: before.map(|(before, before_stable)| Correction {
            passes: plan.verify.correction_passes,
            before,
            before_stable,
            after: summary,
        }),
        servo: servo_summary,
    };
    let Tracked {
        com,
        gains,
        poses,
        support_margin_m,
        fk_max_error_m,
        fk_max_sole_error_rad,
    } = tracked;

    let max_zmp_error_m = [0, 1].map(|a| max_abs_diff(&com[a].zmp, &reference.zmp[a]));
    let (min_k, min_support_margin_m) = min_with_index(&support_margin_m);
    // The largest step of each joint, divided by dt once (division is monotonic, so this is
    // the largest of the per-sample speeds to the bit); finite values, so a plain comparison.
    let mut peak = [0.0f64; MAX_JOINTS];
    for w in poses.windows(2) {
        let (a, b) = (w[0].joints.padded(), w[1].joints.padded());
        for j in 0..MAX_JOINTS {
            let step = (b[j] - a[j]).abs();
            if step > peak[j] {
                peak[j] = step;
            }
        }
    }
    let peak_joint_speed_rad_s = PerJoint::from_padded(robot.joints(), peak.map(|p| p / dt));
    let metrics = Metrics {
        duration_s: timeline.duration_s(),
        samples: n,
        export_samples: (n - 1) / stride + 1,
        max_zmp_error_m,
        min_support_margin_m,
        min_support_margin_t_s: reference.t_s[min_k],
        peak_joint_speed_rad_s,
        fk_max_error_m,
        fk_max_sole_error_rad,
    };
    Ok(Walk {
        plan: plan.clone(),
        timeline,
        gains,
        t_s: reference.t_s,
        phase: reference.phase,
        zmp_ref: reference.zmp,
        com,
        poses,
        support_margin_m,
        support,
        multibody,
        loads,
        command_rad,
        verification,
        metrics,
    })
}

/// Pipeline stage: per sample, `[right, left]`, the ground point (footprint centre) of each
/// foot on the ground.
pub fn contacts(plan: &Plan, timeline: &Timeline, phase: &[usize]) -> Vec<[Option<[f64; 2]>; 2]> {
    let by_side = |on: &[usize]| {
        let mut feet = [None; 2];
        for &i in on {
            let f = &plan.footprints[i];
            feet[usize::from(f.side == Side::Left)] = Some(f.xy());
        }
        feet
    };
    let per_phase: Vec<[Option<[f64; 2]>; 2]> = timeline
        .phases
        .iter()
        .map(|p| match p.support {
            Support::Double { a, b } => by_side(&[a, b]),
            Support::Single { stance, .. } => by_side(&[stance]),
        })
        .collect();
    phase.iter().map(|&p| per_phase[p]).collect()
}

/// One controller pass and its IK.
struct Tracked {
    com: [ComAxis; 2],
    gains: Gains,
    poses: Vec<Pose>,
    support_margin_m: Vec<f64>,
    fk_max_error_m: f64,
    fk_max_sole_error_rad: Option<f64>,
}

/// What every pass of [`plan`] shares.
struct Stage<'a> {
    plan: &'a Plan,
    timeline: &'a Timeline,
    reference: &'a ZmpReference,
    support: &'a [SupportPolygon],
    ankles: &'a [[Ankle; 2]],
    contacts: &'a [[Option<[f64; 2]>; 2]],
    /// Each joint's servo.
    servos: PerJoint<servo::Params>,
    model: CartTable,
}

impl Stage<'_> {
    /// Runs the controller on `fed` (`[x, y]` per sample), then the IK (table rows checked by FK)
    /// and the model ZMP's support margin at every sample.
    fn track(&self, fed: [&[f64]; 2]) -> Result<Tracked, PlanError> {
        let (com, gains) = com::generate(&self.plan.controller, self.model, fed)?;
        let solved = solve_poses(self.plan, &self.reference.t_s, &com, self.ankles)?;
        let support_margin_m = support_margins(self.support, &self.reference.phase, &com);
        Ok(Tracked {
            com,
            gains,
            poses: solved.poses,
            support_margin_m,
            fk_max_error_m: solved.fk_max_error_m,
            fk_max_sole_error_rad: solved.fk_max_sole_error_rad,
        })
    }

    fn multibody(&self, tracked: &Tracked) -> MultiBody {
        MultiBody::new(
            self.plan,
            &tracked.com,
            &tracked.poses,
            self.support,
            &self.reference.phase,
        )
    }

    /// Every joint's torque and speed, and their check against the servos.
    fn loads(&self, tracked: &Tracked) -> (Loads, ServoSummary, Option<Overload>) {
        let zc = self.plan.robot.com_height_m;
        let [x, y] = &tracked.com;
        let pelvis_m: Vec<[f64; 3]> = x
            .com
            .iter()
            .zip(&y.com)
            .map(|(&x, &y)| [x, y, zc])
            .collect();
        let loads = dynamics::joint_loads(&Body {
            dt_s: self.plan.timing.dt_s,
            mass_kg: &self.plan.robot.mass_kg,
            pelvis_m: &pelvis_m,
            poses: &tracked.poses,
            contacts: self.contacts,
            joints: self.plan.robot.joints(),
            rotor_inertia_kg_m2: &self.servos.map(|p| p.rotor_inertia_kg_m2),
        });
        let (summary, overload) = servo::check(
            self.plan.robot.joints(),
            &self.servos,
            self.plan.verify.torque_fraction,
            &loads.torque_nm,
            &loads.speed_rad_s,
        );
        (loads, summary, overload)
    }

    fn verdict(&self, multibody: &MultiBody, overload: Option<Overload>) -> Verdict {
        multibody.verdict(
            self.plan,
            &self.reference.t_s,
            &self.timeline.phases,
            &self.reference.phase,
            overload,
        )
    }
}

/// Largest |a − b| over two series (of finite values: a plain comparison, not `f64::max`'s NaN
/// handling).
pub(crate) fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (u, v)| {
        let d = (u - v).abs();
        if d > m { d } else { m }
    })
}

/// The smallest value of a series and its index (the first, on ties).
pub(crate) fn min_with_index(values: &[f64]) -> (usize, f64) {
    values
        .iter()
        .copied()
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |best, (k, m)| if m < best.1 { (k, m) } else { best },
        )
}

/// Pipeline stage: signed distance of the model ZMP to the support area of each sample's phase
/// (negative = outside) \[m\].
pub fn support_margins(
    support: &[SupportPolygon],
    phase: &[usize],
    com: &[ComAxis; 2],
) -> Vec<f64> {
    phase
        .iter()
        .enumerate()
        .map(|(k, &p)| support[p].signed_distance([com[0].zmp[k], com[1].zmp[k]]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walked_says_the_steps_distance_time_and_a_turn() {
        let walk = plan(&Plan::default()).unwrap();
        assert_eq!(walk.walked().to_string(), "9 steps, 0.400 m in 7.500 s");
        let mut turned = Plan::default();
        turned.robot.hip_yaw = true;
        turned.footprints = footsteps::turn_in_place(
            std::f64::consts::FRAC_PI_2,
            footsteps::Turn::Right,
            0.08,
            &turned.robot,
        )
        .unwrap();
        let walked = plan(&turned).unwrap().walked();
        assert!((walked.turn_rad + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(
            walked.to_string().ends_with(", turning 90.0° right"),
            "{walked}"
        );
        let one = Walked { steps: 1, ..walked };
        assert!(one.to_string().starts_with("1 step, "), "{one}");
    }

    #[test]
    fn support_polygons_follow_the_timeline() {
        let walk = plan(&Plan::default()).unwrap();
        assert_eq!(walk.support.len(), walk.timeline.phases.len());
        // Every sample's model ZMP distance matches its phase's polygon.
        for (k, &phase) in walk.phase.iter().enumerate().step_by(37) {
            let d = walk.support[phase].signed_distance([walk.com[0].zmp[k], walk.com[1].zmp[k]]);
            assert_eq!(d, walk.support_margin_m[k]);
        }
    }

    #[test]
    fn export_indices_match_the_export_sample_count() {
        let walk = plan(&Plan::default()).unwrap();
        let idx: Vec<usize> = walk.export_indices().collect();
        assert_eq!(idx.len(), walk.metrics.export_samples);
        assert_eq!(idx[1] - idx[0], walk.plan.export_stride());
    }
}
