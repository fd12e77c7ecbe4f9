//! A way from "no" to "yes": the nearest plan that walks on the robot's servos.
//!
//! [`fix`] tries changes of the settings a builder can change without rebuilding the robot —
//! the COM height (how far the knees bend), the single and the double support, the stride, the
//! step height, the COM generator, and last the servos' usable torque fraction — from the
//! smallest to the largest, and stops at the first plan that
//!
//! 1. the planner calls stable: its multi-mass ZMP stays inside the feet by
//!    `verify.min_margin_m` and every servo stays within its usable torque and speed
//!    ([`zmpwalk::verify`], [`zmpwalk::servo`]);
//! 2. the physics replay ([`crate`]) judges `walks` on the plan's servos;
//! 3. still walks with margin: replayed again with the pelvis's centre of mass
//!    [`ROBUST_COM_OFFSET_M`] ahead of and behind where the plan has it (a build's mass is
//!    rarely where its CAD puts it), it stays up both times, its standing soles flat and
//!    holding (no fall, no rocking, no sole sliding; it may end farther from the plan's end
//!    than `sim.max_final_error_m`: the table is played open loop, and a robot whose mass is
//!    elsewhere walks elsewhere).
//!
//! **The size of a change** is its relative change `|new − old| / old` (a factor of 1.1 is
//! 0.1), summed over the settings changed; a change of COM generator counts
//! [`CONTROLLER_CHANGE`]. A change scales a setting by one of a few factors per setting
//! ([`Setting::factors`]); candidates are every single change and every pair of changes of two
//! settings, tried in order of size (the order of [`Setting::ALL`] and of the factors breaking
//! ties), the plan as it is first. The stride scales each step: every footprint after the two
//! standing ones moves to the footprint two before it (the same foot's last) plus the factor
//! times its step from there, so the feet keep their width apart and their headings.
//!
//! Each candidate's outcome is kept (the CLI's `--json`, the page's list), so a search that
//! finds nothing still says what each change gave. The standing loads while both feet are
//! down depend on the COM height alone among these settings (and on the servos and the robot's
//! weight, which are not searched): the advice after a standing overload ([`zmpwalk::verify`])
//! names the COM height first. Some loads no setting of the walk changes: in single support the
//! stance hip roll carries the pelvis's weight at half the hip width (an MG996R build's 0.8 kg
//! pelvis on 8 cm hips, 0.31 N·m, against 0.22 N·m at the default fifth of stall); there the
//! search can only raise `verify.torque_fraction`, and says so in the change it returns.

use crate::{Cause, Verdict};
use serde::Serialize;
use std::fmt;
use zmpwalk::error::PlanError;
use zmpwalk::frontier::on_time_step;
use zmpwalk::plan::{ControllerKind, Plan, schema};
use zmpwalk::table::JointTable;
use zmpwalk::verify;

/// How far ahead and behind of the plan's the pelvis's centre of mass is put for the robustness
/// replays \[m\].
pub const ROBUST_COM_OFFSET_M: f64 = 0.01;

/// The size a change of COM generator counts (as a 20 % change of a setting).
pub const CONTROLLER_CHANGE: f64 = 0.2;

/// A setting [`fix`] scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Setting {
    /// `robot.com_height_m`: higher bends the knees less, which is what lowers a standing
    /// knee's load.
    ComHeight,
    /// `timing.single_support_s` and the footprints' own.
    SingleSupport,
    /// `timing.double_support_s` and the footprints' own.
    DoubleSupport,
    /// The footprints' steps.
    Stride,
    /// `timing.step_height_m`.
    StepHeight,
    /// `verify.torque_fraction`: how much of its stall torque a servo may carry in the walk.
    /// More is a hotter servo, not a stronger one: the search takes it only where the
    /// settings above cannot bring the loads within the usable torque.
    TorqueFraction,
}

impl Setting {
    pub const ALL: [Setting; 6] = [
        Setting::ComHeight,
        Setting::SingleSupport,
        Setting::DoubleSupport,
        Setting::Stride,
        Setting::StepHeight,
        Setting::TorqueFraction,
    ];

    /// The plan field the setting is.
    pub fn field(self) -> &'static str {
        match self {
            Setting::ComHeight => "robot.com_height_m",
            Setting::SingleSupport => "timing.single_support_s",
            Setting::DoubleSupport => "timing.double_support_s",
            Setting::Stride => "footprints",
            Setting::StepHeight => "timing.step_height_m",
            Setting::TorqueFraction => "verify.torque_fraction",
        }
    }

    /// The factors tried, nearest first: the COM height mostly up (less knee bend) in steps of
    /// 2.5 %, the timing both ways (a faster step can walk where a slower one rocks), the
    /// stride and the step height shorter.
    pub fn factors(self) -> &'static [f64] {
        match self {
            Setting::ComHeight => &[1.025, 1.05, 0.95, 1.075, 1.1, 1.125, 1.15, 1.2],
            Setting::SingleSupport => &[1.25, 0.8, 1.5, 0.6, 2.0],
            Setting::DoubleSupport => &[1.5, 0.5, 2.0, 3.0],
            Setting::Stride => &[0.75, 0.5],
            Setting::StepHeight => &[0.75, 1.5, 0.5],
            Setting::TorqueFraction => &[1.25, 1.5, 1.75, 2.0, 2.5],
        }
    }

    /// `plan` with the setting scaled by `factor`, the times on the planner's time step
    /// ([`on_time_step`]) and the rest to four decimals (0.1 mm), as a user would type them.
    fn apply(self, plan: &mut Plan, factor: f64) {
        let dt_s = plan.timing.dt_s;
        let time = |s: f64| on_time_step(s * factor, dt_s);
        let t = &mut plan.timing;
        match self {
            Setting::ComHeight => plan.robot.com_height_m = round(plan.robot.com_height_m * factor),
            Setting::SingleSupport => {
                t.single_support_s = time(t.single_support_s);
                for f in &mut plan.footprints {
                    f.single_support_s = f.single_support_s.map(time);
                }
            }
            Setting::DoubleSupport => {
                t.double_support_s = time(t.double_support_s);
                for f in &mut plan.footprints {
                    f.double_support_s = f.double_support_s.map(time);
                }
            }
            Setting::Stride => {
                let old = plan.footprints.clone();
                for i in 2..old.len() {
                    let (bx, by) = (plan.footprints[i - 2].x_m, plan.footprints[i - 2].y_m);
                    let f = &mut plan.footprints[i];
                    f.x_m = round(bx + factor * (old[i].x_m - old[i - 2].x_m));
                    f.y_m = round(by + factor * (old[i].y_m - old[i - 2].y_m));
                }
            }
            Setting::StepHeight => t.step_height_m = round(t.step_height_m * factor),
            Setting::TorqueFraction => {
                plan.verify.torque_fraction = round(plan.verify.torque_fraction * factor)
            }
        }
    }
}

/// One change of a candidate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "change", rename_all = "snake_case")]
pub enum Change {
    /// A setting scaled by `factor`.
    Scale { setting: Setting, factor: f64 },
    /// The COM generator.
    Controller {
        from: ControllerKind,
        to: ControllerKind,
    },
}

impl Change {
    /// The change's size (the module doc).
    pub fn size(&self) -> f64 {
        match self {
            Change::Scale { factor, .. } => (factor - 1.0).abs(),
            Change::Controller { .. } => CONTROLLER_CHANGE,
        }
    }

    fn apply(&self, plan: &mut Plan) {
        match *self {
            Change::Scale { setting, factor } => setting.apply(plan, factor),
            Change::Controller { to, .. } => plan.controller.kind = to,
        }
    }

    /// The change in words, the setting by its label, with its values in `plan` (the plan
    /// before any change): `pelvis height (the centre of mass), zc: 0.2 → 0.22 (+10.0 %)`,
    /// `body path generator (COM): look-ahead, preview → exact solution, exact`.
    pub fn describe(&self, plan: &Plan) -> String {
        match *self {
            Change::Scale { setting, factor } => {
                let percent = (factor - 1.0) * 100.0;
                let value = match setting {
                    Setting::ComHeight => Some(plan.robot.com_height_m),
                    Setting::SingleSupport => Some(plan.timing.single_support_s),
                    Setting::DoubleSupport => Some(plan.timing.double_support_s),
                    Setting::StepHeight => Some(plan.timing.step_height_m),
                    Setting::TorqueFraction => Some(plan.verify.torque_fraction),
                    Setting::Stride => None,
                };
                match value {
                    Some(v) => format!(
                        "{}: {} → {} ({percent:+.1} %)",
                        label(setting.field()),
                        round(v),
                        round(v * factor)
                    ),
                    None => format!("every step of the footprints {percent:+.1} %"),
                }
            }
            Change::Controller { from, to } => {
                let path = "controller.kind";
                let words = |kind: ControllerKind| schema::option_words(path, kind.name());
                format!("{}: {} → {}", label(path), words(from), words(to))
            }
        }
    }
}

/// A setting's label in the schema (the page's words for it).
fn label(path: &str) -> &'static str {
    schema::field(path).map_or_else(|| unreachable!("{path} is in the schema"), |f| f.label)
}

/// A value to four decimals: a tenth of a millimetre, as the changes write and show it.
fn round(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// What a candidate gave, the first check it failed or that it walks.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "result", rename_all = "snake_case")]
pub enum Outcome {
    /// The planner refused the changed plan; its message.
    Refused { error: String },
    /// The planner's checks failed: the first failure's cause, time and, for a servo, joint.
    Unstable {
        cause: verify::Cause,
        t_s: f64,
        #[serde(skip_serializing_if = "Option::is_none")]
        joint: Option<&'static str>,
    },
    /// The replay on the plan's robot did not walk.
    Replay {
        verdict: Verdict,
        #[serde(skip_serializing_if = "Option::is_none")]
        failure: Option<crate::Failure>,
    },
    /// It walks on the plan's robot but not with the pelvis's mass `com_offset_m` (along x)
    /// from the plan's: the replay's verdict then and its first failure.
    NotRobust {
        com_offset_m: f64,
        verdict: Verdict,
        #[serde(skip_serializing_if = "Option::is_none")]
        failure: Option<crate::Failure>,
    },
    /// It walks, with the robustness replays: the smallest multi-mass ZMP margin \[m\] and how
    /// far from the plan's the final pelvis lies on the plan's robot \[m\].
    Walks {
        min_margin_m: f64,
        final_error_m: f64,
    },
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Outcome::Refused { error } => write!(f, "refused: {error}"),
            Outcome::Unstable { cause, t_s, joint } => {
                write!(f, "the planner's checks fail at t = {t_s:.3} s: ")?;
                match joint {
                    Some(joint) => write!(
                        f,
                        "{} (the {})",
                        cause.description(),
                        zmpwalk::kinematics::joint_words(joint)
                    ),
                    None => f.write_str(cause.description()),
                }
            }
            Outcome::Replay {
                verdict,
                failure: Some(failure),
            } => write!(f, "the replay {}: {failure}", verdict.name()),
            Outcome::Replay {
                verdict,
                failure: None,
            } => write!(f, "the replay {}", verdict.name()),
            Outcome::NotRobust {
                com_offset_m,
                verdict,
                failure,
            } => {
                write!(
                    f,
                    "walks, but {} with the pelvis's mass {:+.0} mm forward",
                    verdict.name(),
                    com_offset_m * 1e3
                )?;
                match failure {
                    Some(failure) => write!(f, ": {failure}"),
                    None => Ok(()),
                }
            }
            Outcome::Walks {
                min_margin_m,
                final_error_m,
            } => write!(
                f,
                "walks (also with the pelvis's mass ±{:.0} mm): ZMP margin {:.1} mm, ends \
                 {:.1} mm from the plan",
                ROBUST_COM_OFFSET_M * 1e3,
                min_margin_m * 1e3,
                final_error_m * 1e3
            ),
        }
    }
}

/// A candidate tried: its changes, their size and what it gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    pub changes: Vec<Change>,
    pub size: f64,
    pub outcome: Outcome,
}

impl Candidate {
    /// The candidate's changes in words, with their values in `plan` (the plan searched):
    /// `as planned`, or each [`Change::describe`] joined by semicolons.
    pub fn describe(&self, plan: &Plan) -> String {
        if self.changes.is_empty() {
            return "as planned".to_string();
        }
        let words: Vec<String> = self.changes.iter().map(|c| c.describe(plan)).collect();
        words.join("; ")
    }

    /// The candidate in one line, as the CLI lists it and the page shows it: its changes, their
    /// size and its outcome.
    pub fn line(&self, plan: &Plan) -> String {
        format!(
            "{} (size {:.3}): {}",
            self.describe(plan),
            self.size,
            self.outcome
        )
    }
}

/// What [`fix`] found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fix {
    /// Every candidate tried, in the order tried; the last is the one found, if any.
    pub tried: Vec<Candidate>,
    /// How many candidates the search had.
    pub candidates: usize,
    /// The plan found: the smallest change that walks with margin; `None` when none did.
    #[serde(skip)]
    pub plan: Option<Plan>,
}

impl Fix {
    /// The candidate found.
    pub fn found(&self) -> Option<&Candidate> {
        self.plan.as_ref().and(self.tried.last())
    }

    /// What the search gave in one line, as the CLI ends its list and the page shows it: the
    /// change found with its size, or that none of the candidates walks (`plan` the plan
    /// searched).
    pub fn conclusion(&self, plan: &Plan) -> String {
        match self.found() {
            Some(found) => format!("found {} (size {:.3})", found.describe(plan), found.size),
            None => format!(
                "none of the {} candidates walks with margin (each is listed with what it gave)",
                self.candidates
            ),
        }
    }
}

/// What the search tries, in one line, as the CLI starts its list and the page starts a
/// search.
pub const SEARCHING: &str = "searching the nearest plan that walks: changes of COM height, \
                             timing, stride, step height, COM generator and usable torque \
                             fraction, smallest first";

/// Every candidate's changes for `plan`, smallest first (the module doc).
pub fn candidates(plan: &Plan) -> Vec<Vec<Change>> {
    let mut single: Vec<Change> = Vec::new();
    for setting in Setting::ALL {
        for &factor in setting.factors() {
            single.push(Change::Scale { setting, factor });
        }
    }
    let from = plan.controller.kind;
    for to in ControllerKind::ALL.into_iter().filter(|&k| k != from) {
        single.push(Change::Controller { from, to });
    }
    let kind = |c: &Change| match c {
        Change::Scale { setting, .. } => Some(*setting),
        Change::Controller { .. } => None,
    };
    let mut all: Vec<Vec<Change>> = vec![Vec::new()];
    all.extend(single.iter().map(|c| vec![*c]));
    for (i, a) in single.iter().enumerate() {
        for b in &single[i + 1..] {
            if kind(a) != kind(b) {
                all.push(vec![*a, *b]);
            }
        }
    }
    let size = |changes: &[Change]| total_size(changes);
    // A stable sort: equal sizes keep the order above.
    all.sort_by(|a, b| size(a).total_cmp(&size(b)));
    all
}

/// The size of a candidate's changes: their sizes summed, from +0 (a float sum of nothing is
/// −0, which the candidate's line would print as `-0.000` for the plan as it is).
fn total_size(changes: &[Change]) -> f64 {
    changes.iter().map(Change::size).fold(0.0, |a, b| a + b)
}

/// `plan` with `changes` made.
pub fn apply(changes: &[Change], plan: &mut Plan) {
    for c in changes {
        c.apply(plan);
    }
}

/// Plans, checks and replays `plan` (the module doc's three tests, in that order).
fn judge(plan: &Plan) -> Outcome {
    let walk = match zmpwalk::walk::plan(plan) {
        Ok(walk) => walk,
        Err(e) => {
            return Outcome::Refused {
                error: e.to_string(),
            };
        }
    };
    if let verify::Verdict::Unstable(f) = walk.verification.verdict {
        return Outcome::Unstable {
            cause: f.cause,
            t_s: f.t_s,
            joint: f.servo.map(|o| o.joint),
        };
    }
    let table = JointTable::new(&walk);
    let replay =
        |offset_m: f64| crate::simulate_offset(&walk, &table, [offset_m, 0.0, 0.0], &mut |_| {});
    let sim = match replay(0.0) {
        Ok(sim) => sim,
        Err(e) => {
            return Outcome::Refused {
                error: e.to_string(),
            };
        }
    };
    if sim.verdict != Verdict::Walks {
        return Outcome::Replay {
            verdict: sim.verdict,
            failure: sim.first_failure,
        };
    }
    for com_offset_m in [ROBUST_COM_OFFSET_M, -ROBUST_COM_OFFSET_M] {
        // The plan's sim settings were checked by the first replay: this one runs too. A build
        // whose mass is elsewhere may end elsewhere; it must stay up on flat feet that hold.
        if let Ok(s) = replay(com_offset_m)
            && let Some(failure) = s
                .failures
                .iter()
                .find(|f| !matches!(f.cause, Cause::FinalError | Cause::FinalHeading))
        {
            return Outcome::NotRobust {
                com_offset_m,
                verdict: failure.cause.verdict(),
                failure: Some(*failure),
            };
        }
    }
    Outcome::Walks {
        min_margin_m: walk.verification.multibody.min_margin_m,
        final_error_m: (sim.final_pelvis_m[0] - sim.planned_pelvis_m[0])
            .hypot(sim.final_pelvis_m[1] - sim.planned_pelvis_m[1]),
    }
}

/// The nearest plan to `plan` that walks with margin (the module doc), calling `on_candidate`
/// with each candidate as it is judged and the number of candidates. `plan` itself must be a
/// valid plan the replay can step (a [`PlanError`] otherwise); a search that finds nothing is
/// a result.
pub fn fix(plan: &Plan, mut on_candidate: impl FnMut(&Candidate, usize)) -> Result<Fix, PlanError> {
    plan.validate()?;
    crate::check_plan(plan).map_err(PlanError::Input)?;
    let all = candidates(plan);
    let mut tried = Vec::new();
    for changes in &all {
        let mut changed = plan.clone();
        apply(changes, &mut changed);
        let candidate = Candidate {
            size: total_size(changes),
            changes: changes.clone(),
            outcome: judge(&changed),
        };
        on_candidate(&candidate, all.len());
        let walks = matches!(candidate.outcome, Outcome::Walks { .. });
        tried.push(candidate);
        if walks {
            return Ok(Fix {
                tried,
                candidates: all.len(),
                plan: Some(changed),
            });
        }
    }
    Ok(Fix {
        tried,
        candidates: all.len(),
        plan: None,
    })
}
