//! The fastest stable gait: per controller, the shortest single-support time at which the
//! verdict of [`crate::verify`] is still *stable*.
//!
//! A trial time `s` rescales the plan's step timing by `s / timing.single_support_s`: the
//! single and the double support, and every footprint's own overrides of them. Standing at the
//! start and the end, the robot, the weights and the verification settings stay as planned.
//! Each trial is a full [`crate::walk::plan`] (with the multi-body correction when the plan asks
//! for it) and its verdict includes the servos' torque and speed checks ([`crate::servo`]), so
//! the fastest gait is one the servos can follow; a trial the planner refuses (a joint past its
//! limit, too many samples, …) counts as not stable.
//!
//! The search brackets `[min_s, max_s]`: if the slowest time is not stable, no time in the
//! bracket is reported stable (a result, not an error); if the fastest is stable, it is the
//! answer; otherwise bisection keeps a stable upper and an unstable lower end until they are
//! [`RESOLUTION_S`] apart (or one time step, if that is longer) and reports the stable one.
//! Every time tried is on the planner's time step (`timing.dt_s`, [`on_time_step`]), so that
//! the answer applied to a plan is a time the user could have typed. Bisection assumes that
//! walking slower never makes the verdict worse; the answer is always a time verified stable
//! with a time at most [`RESOLUTION_S`] (or one time step) faster verified not stable.
//!
//! Each trial is reported as it is judged (`on_trial`), so that a caller can show the search's
//! progress; [`Bracket::max_trials`] bounds how many there are.

use crate::error::{FrontierError, PlanError};
use crate::plan::{ControllerKind, Plan};
use crate::verify::{Cause, Verdict};
use serde::Serialize;
use std::fmt;

/// Width of the final bisection interval \[s\].
pub const RESOLUTION_S: f64 = 0.01;
/// Default search bracket of the single-support time \[s\].
pub const DEFAULT_BRACKET_S: [f64; 2] = [0.1, 20.0];

/// The single-support times to search \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bracket {
    pub min_s: f64,
    pub max_s: f64,
}

impl Default for Bracket {
    fn default() -> Self {
        Bracket {
            min_s: DEFAULT_BRACKET_S[0],
            max_s: DEFAULT_BRACKET_S[1],
        }
    }
}

impl Bracket {
    /// A bracket with `0 < min_s` and `min_s + RESOLUTION_S ≤ max_s`.
    pub fn new(min_s: f64, max_s: f64) -> Result<Bracket, FrontierError> {
        for (end, value) in [("min_s", min_s), ("max_s", max_s)] {
            if !value.is_finite() {
                return Err(FrontierError::NotFinite { end, value });
            }
        }
        if min_s <= 0.0 {
            return Err(FrontierError::NotPositive { min_s });
        }
        if max_s < min_s + RESOLUTION_S {
            return Err(FrontierError::Empty { min_s, max_s });
        }
        Ok(Bracket { min_s, max_s })
    }

    /// The walks [`search`] plans for one controller at most: the bracket's two ends, then one
    /// per halving of its width until it is no wider than [`RESOLUTION_S`] (the midpoints'
    /// rounding aside, which the search's own end test sees).
    pub fn max_trials(&self) -> usize {
        let mut width = self.max_s - self.min_s;
        let mut trials = 2;
        while width > RESOLUTION_S {
            width /= 2.0;
            trials += 1;
        }
        trials
    }
}

/// What one trial time gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "result", rename_all = "snake_case")]
pub enum Trial {
    /// Stable, with the smallest multi-mass support margin \[m\].
    Stable { min_margin_m: f64 },
    /// Planned, but the verdict is unstable: the first failure's time, cause and, for a
    /// servo's limit, its joint (the walk's verification has the details).
    Unstable {
        min_margin_m: f64,
        first_failure_t_s: f64,
        cause: Cause,
        #[serde(skip_serializing_if = "Option::is_none")]
        joint: Option<&'static str>,
    },
    /// The planner refused the rescaled plan; its message.
    Refused { error: String },
}

impl Trial {
    fn is_stable(&self) -> bool {
        matches!(self, Trial::Stable { .. })
    }
}

/// The trial in words, as the CLI's table and the page print it.
impl fmt::Display for Trial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Trial::Stable { min_margin_m } => {
                write!(f, "stable, margin {:.3} mm", min_margin_m * 1e3)
            }
            Trial::Unstable {
                min_margin_m,
                first_failure_t_s,
                cause,
                joint,
            } => {
                write!(f, "unstable from t = {first_failure_t_s:.3} s")?;
                match joint {
                    Some(joint) => write!(
                        f,
                        " (the {}: {})",
                        crate::kinematics::joint_words(joint),
                        cause.description()
                    )?,
                    None => write!(f, " ({})", cause.description())?,
                }
                write!(f, ", min margin {:.3} mm", min_margin_m * 1e3)
            }
            Trial::Refused { error } => write!(f, "refused: {error}"),
        }
    }
}

/// One trial time, its double support and what it gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Probe {
    pub single_support_s: f64,
    pub double_support_s: f64,
    #[serde(flatten)]
    pub trial: Trial,
}

/// The answer for one controller.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum Outcome {
    /// The shortest stable single-support time found and, when the bracket's fastest end is not
    /// stable, the fastest time tried that is not (at most [`RESOLUTION_S`] faster).
    Stable {
        fastest: Probe,
        faster_unstable: Option<Probe>,
    },
    /// Not even the slowest time of the bracket is stable; what it gave.
    NoneStable { slowest: Probe },
}

impl Outcome {
    /// The shortest stable single support found, if any.
    pub fn fastest(&self) -> Option<&Probe> {
        match self {
            Outcome::Stable { fastest, .. } => Some(fastest),
            Outcome::NoneStable { .. } => None,
        }
    }

    /// The probe that bounds the answer: the fastest time tried that is not stable, or, when
    /// nothing is stable, the bracket's slowest end. `None` when the bracket's fastest end is
    /// stable.
    pub fn nearest_not_stable(&self) -> Option<&Probe> {
        match self {
            Outcome::Stable {
                faster_unstable, ..
            } => faster_unstable.as_ref(),
            Outcome::NoneStable { slowest } => Some(slowest),
        }
    }

    /// [`Outcome::nearest_not_stable`] in words, as the last column of the CLI's table.
    pub fn note(&self) -> String {
        match self {
            Outcome::Stable {
                faster_unstable: Some(p),
                ..
            } => format!("{:.3} s: {}", p.single_support_s, p.trial),
            Outcome::Stable {
                faster_unstable: None,
                ..
            } => "none tried: the bracket's fastest end is stable".to_string(),
            Outcome::NoneStable { slowest } => format!(
                "none stable in the bracket; at {:.3} s: {}",
                slowest.single_support_s, slowest.trial
            ),
        }
    }
}

/// The frontier of one controller.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Frontier {
    pub controller: ControllerKind,
    pub bracket: Bracket,
    pub outcome: Outcome,
    /// Walks planned for this controller.
    pub trials: usize,
}

/// `t_s` to the nearest multiple of the planner's time step `dt_s`, one step at least for a
/// positive time: what a trial plans is a time the user could type, and a result applied to a
/// plan is one ("0.265", not the bisection's 0.265185546875). Divided by the whole number of
/// steps in a second when there is one (5 ms: 200), so that 53 steps are the double nearest
/// 0.265, as typing it gives.
pub fn on_time_step(t_s: f64, dt_s: f64) -> f64 {
    let per_s = (1.0 / dt_s).round();
    let steps = (t_s / dt_s).round();
    let steps = if steps == 0.0 && t_s > 0.0 {
        1.0
    } else {
        steps
    };
    if (per_s * dt_s - 1.0).abs() < 1e-12 {
        steps / per_s
    } else {
        steps * dt_s
    }
}

/// `plan` with its step timing scaled so that the default single support is `single_support_s`,
/// each time then on the planner's time step ([`on_time_step`]).
pub fn rescaled(plan: &Plan, single_support_s: f64) -> Plan {
    let dt_s = plan.timing.dt_s;
    let single_support_s = on_time_step(single_support_s, dt_s);
    let ratio = single_support_s / plan.timing.single_support_s;
    let scaled = |s: f64| on_time_step(s * ratio, dt_s);
    let mut p = plan.clone();
    p.timing.single_support_s = single_support_s;
    p.timing.double_support_s = scaled(p.timing.double_support_s);
    for f in &mut p.footprints {
        f.single_support_s = f.single_support_s.map(scaled);
        f.double_support_s = f.double_support_s.map(scaled);
    }
    p
}

/// The plan a trial of `controller` at `single_support_s` plans: `plan` with that controller
/// and its step timing [`rescaled`]. Applying a frontier result to a plan is this plan with the
/// result's `single_support_s` (what the page's "Apply" does).
pub fn candidate(plan: &Plan, controller: ControllerKind, single_support_s: f64) -> Plan {
    let mut p = rescaled(plan, single_support_s);
    p.controller.kind = controller;
    p
}

/// Plans `plan` rescaled to `single_support_s` and judges it.
pub fn trial(plan: &Plan, single_support_s: f64) -> Trial {
    judge(&rescaled(plan, single_support_s))
}

/// Plans `plan` as it is and judges it.
fn judge(plan: &Plan) -> Trial {
    match crate::walk::plan(plan) {
        Ok(walk) => {
            let min_margin_m = walk.verification.multibody.min_margin_m;
            match walk.verification.verdict {
                Verdict::Stable => Trial::Stable { min_margin_m },
                Verdict::Unstable(f) => Trial::Unstable {
                    min_margin_m,
                    first_failure_t_s: f.t_s,
                    cause: f.cause,
                    joint: f.servo.map(|o| o.joint),
                },
            }
        }
        Err(e) => Trial::Refused {
            error: e.to_string(),
        },
    }
}

/// The frontier of `plan` with `controller`; `on_trial` sees each probe as it is judged, in the
/// order the search plans them. The plan itself must be valid.
pub fn search(
    plan: &Plan,
    controller: ControllerKind,
    bracket: Bracket,
    mut on_trial: impl FnMut(&Probe),
) -> Result<Frontier, PlanError> {
    plan.validate()?;
    let mut trials = 0;
    let mut run = |s: f64| {
        trials += 1;
        let p = candidate(plan, controller, s);
        let probe = Probe {
            // On the time step, as the trial planned it.
            single_support_s: p.timing.single_support_s,
            double_support_s: p.timing.double_support_s,
            trial: judge(&p),
        };
        on_trial(&probe);
        probe
    };
    let slow = run(bracket.max_s);
    let outcome = if !slow.trial.is_stable() {
        Outcome::NoneStable { slowest: slow }
    } else {
        let fast = run(bracket.min_s);
        if fast.trial.is_stable() {
            Outcome::Stable {
                fastest: fast,
                faster_unstable: None,
            }
        } else {
            let (mut unstable, mut stable) = (fast, slow);
            // The halvings max_trials counts: a time step that is no whole fraction of
            // RESOLUTION_S may leave the ends more than it apart after them (one step at most).
            let mut halvings = bracket.max_trials() - 2;
            // Ends on the time step are a whole number of steps apart, up to the doubles'
            // rounding: two 5 ms steps are 0.010000000000000009 s from 0.295 to 0.305.
            while halvings > 0
                && stable.single_support_s - unstable.single_support_s > RESOLUTION_S + 1e-9
            {
                halvings -= 1;
                let (lo, hi) = (unstable.single_support_s, stable.single_support_s);
                // Ends one time step apart have no time between them to try.
                let mid = on_time_step((lo + hi) / 2.0, plan.timing.dt_s);
                if mid <= lo || mid >= hi {
                    break;
                }
                let probe = run(mid);
                if probe.trial.is_stable() {
                    stable = probe;
                } else {
                    unstable = probe;
                }
            }
            Outcome::Stable {
                fastest: stable,
                faster_unstable: Some(unstable),
            }
        }
    };
    Ok(Frontier {
        controller,
        bracket,
        outcome,
        trials,
    })
}

/// The frontier of every controller of [`ControllerKind::ALL`], in that order; `on_trial` sees
/// each probe with its controller as [`search`] judges it.
pub fn frontier(
    plan: &Plan,
    bracket: Bracket,
    mut on_trial: impl FnMut(ControllerKind, &Probe),
) -> Result<Vec<Frontier>, PlanError> {
    ControllerKind::ALL
        .iter()
        .map(|&kind| search(plan, kind, bracket, |probe| on_trial(kind, probe)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_go_to_the_nearest_time_step_and_read_as_typed() {
        assert_eq!(on_time_step(0.265_185_546_875, 0.005), 0.265);
        assert_eq!(on_time_step(0.2675, 0.005), 0.27); // 53.5 steps: away from zero
        assert_eq!(on_time_step(0.001, 0.005), 0.005); // a positive time is one step at least
        assert_eq!(on_time_step(0.0, 0.005), 0.0);
        // A step that is no whole fraction of a second: whole steps of it.
        assert_eq!(on_time_step(0.5, 0.003), 167.0 * 0.003);
    }

    #[test]
    fn a_rescaled_plan_has_every_time_on_the_time_step() {
        let mut plan = Plan::default();
        plan.footprints[4].single_support_s = Some(0.7);
        plan.footprints[5].double_support_s = Some(0.15);
        let p = rescaled(&plan, 0.265_185_546_875);
        let dt = plan.timing.dt_s;
        let on_step = |t: f64| on_time_step(t, dt) == t;
        assert_eq!(p.timing.single_support_s, 0.265);
        assert!(
            on_step(p.timing.double_support_s),
            "{}",
            p.timing.double_support_s
        );
        for f in &p.footprints {
            for t in [f.single_support_s, f.double_support_s]
                .into_iter()
                .flatten()
            {
                assert!(on_step(t), "{t}");
            }
        }
        // In the ratio of the plan's times, to the step: 0.7 s of 0.5 s is 0.371 s of 0.265 s.
        assert_eq!(p.footprints[4].single_support_s, Some(0.37));
        assert_eq!(
            candidate(&plan, ControllerKind::Exact, 0.265_185_546_875).timing,
            p.timing
        );
    }
}
