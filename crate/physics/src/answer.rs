//! One answer to "will it walk?": the physics replay's verdict on the robot's own servos, with
//! the planner's checks as the explanation of why — the multi-mass ZMP margin
//! ([`zmpwalk::verify`]), the servos' loads ([`zmpwalk::servo`]) and the replay's first failure —
//! in the words the CLI prints and the page shows.
//!
//! The replay is the verdict because it is the only check that plays what the robot will be
//! sent (the joint table) through servos that give way and saturate; the ZMP and servo checks
//! judge the plan's own model (point masses, rigid joints), which can pass where the robot
//! falls and fail where it walks (issue 26). They stay in the answer as the why: a ZMP near a
//! sole's edge or a servo beyond its usable torque is what usually makes a replay fail.

use crate::outcome::{Failure, Simulation, Verdict};
use serde::Serialize;
use std::fmt;
use zmpwalk::kinematics::joint_words;
use zmpwalk::verify::{self, Cause};
use zmpwalk::walk::Walk;

impl Verdict {
    /// What the verdict means for the robot, in plain words.
    pub fn meaning(self) -> &'static str {
        match self {
            Verdict::Walks => {
                "the robot walks the whole table on its servos and ends where the plan ends"
            }
            Verdict::Rocks => {
                "the robot stays up, but a foot that should stand flat tips onto its edge: it \
                 rocks from foot to foot"
            }
            Verdict::Slips => {
                "the robot stays up, but a standing foot slides on the floor, or the walk ends \
                 away from where the plan ends"
            }
            Verdict::Falls => "the robot falls over",
        }
    }

    /// What usually causes it; `None` for [`Verdict::Walks`].
    pub fn usual_causes(self) -> Option<&'static str> {
        match self {
            Verdict::Walks => None,
            Verdict::Rocks => Some(
                "the weight coming too near the edge of a sole (steps too fast or too long for \
                 the feet), or servos that give way under the load",
            ),
            Verdict::Slips => Some(
                "a floor with too little grip (floor friction), steps too fast, or a swing leg \
                 that turns the robot about its standing foot",
            ),
            Verdict::Falls => Some(
                "servos at their stall torque that give way (a heavy robot, a deep knee bend, a \
                 weak servo), or the weight leaving the feet (steps too fast or too long)",
            ),
        }
    }
}

/// A value of a failure's unit: `12.3 mm`, or `0.612 rad (35.1°)`.
fn quantity(value: f64, unit: &str) -> String {
    match unit {
        "m" => format!("{:.1} mm", value * 1e3),
        _ => format!("{value:.3} rad ({:.1}°)", value.to_degrees()),
    }
}

/// `the pelvis tilted at t = 3.210 s: 0.612 rad (35.1°) > 0.500 rad (28.6°), over the setting
/// "fall: pelvis tilt"`, as the CLI and the page print a replay's failure (the setting by its
/// label; its path is `Cause::threshold_field`).
impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sole = self.sole.map_or(String::new(), |s| format!(" ({s} sole)"));
        let unit = self.cause.unit();
        write!(
            f,
            "{}{sole} at t = {:.3} s: {} > {}, over the setting \"{}\"",
            self.cause.description(),
            self.t_s,
            quantity(self.value, unit),
            quantity(self.limit, unit),
            zmpwalk::plan::schema::field(self.cause.threshold_field())
                .map_or(self.cause.threshold_field(), |s| s.label)
        )
    }
}

impl Simulation {
    /// The replay's verdict in one line, as the CLI's summary and the page's physics panel say
    /// it: `WALKS`, or the verdict and its first failure (`FALLS: the pelvis tilted at …`).
    pub fn verdict_text(&self) -> String {
        match &self.first_failure {
            None => "WALKS".to_string(),
            Some(f) => format!("{}: {f}", self.verdict.name().to_uppercase()),
        }
    }
}

/// The answer for one plan: its walk and the replay of its table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Answer {
    /// The replay's verdict (`walks`, `rocks`, `slips`, `falls`).
    pub verdict: Verdict,
    /// The verdict in one line: `WALKS on its mg996r servos …` or `FALLS at t = …: …`.
    pub headline: String,
    /// [`Verdict::meaning`].
    pub meaning: &'static str,
    /// [`Verdict::usual_causes`], when it does not walk.
    pub usual_causes: Option<&'static str>,
    /// The why, one line each: the multi-mass ZMP's margin, the servos' loads in the planner's
    /// check and in the replay, and the planner's verdict.
    pub why: Vec<String>,
    /// What can help the planner's failed check ([`verify::Advice`]).
    pub advice: Option<String>,
}

impl Answer {
    /// The answer for `walk` and `sim`, its replay.
    pub fn new(walk: &Walk, sim: &Simulation) -> Answer {
        let plan = &walk.plan;
        let servo = plan.robot.servo.preset.name();
        let headline = match &sim.first_failure {
            None => {
                let off_m = (sim.final_pelvis_m[0] - sim.planned_pelvis_m[0])
                    .hypot(sim.final_pelvis_m[1] - sim.planned_pelvis_m[1]);
                format!(
                    "WALKS on its {servo} servos in the physics replay, ending {:.1} mm from \
                     the plan's end",
                    off_m * 1e3
                )
            }
            Some(f) => format!(
                "{} on its {servo} servos: {f}",
                sim.verdict.name().to_uppercase()
            ),
        };
        let v = &walk.verification;
        let mm = |m: f64| format!("{:.1} mm", m * 1e3);
        let mb = &v.multibody;
        let zmp = if mb.min_margin_m < 0.0 {
            format!(
                "ZMP: the robot's weight leaves its feet by {} at t = {:.3} s",
                mm(-mb.min_margin_m),
                mb.min_margin_t_s
            )
        } else {
            format!(
                "ZMP: the robot's weight stays {} inside its feet at the closest (t = {:.3} s; \
                 {} required, verify.min_margin_m)",
                mm(mb.min_margin_m),
                mb.min_margin_t_s,
                mm(v.min_margin_m)
            )
        };
        let s = &v.servo;
        let names = plan.robot.joints().names();
        let worst = s.worst_first()[0];
        let planned = match (s.usable_torque_nm[worst], s.torque_ratio(worst)) {
            (Some(usable), Some(ratio)) => format!(
                "servos: the most loaded is the {}, {:.3} N·m at its peak against a usable \
                 {usable:.3} N·m ({} of stall, verify.torque_fraction): {:.0} % of it",
                joint_words(names[worst]),
                s.peak_torque_nm[worst],
                s.torque_fraction,
                ratio * 100.0
            ),
            _ => "servos: ideal, no torque or speed limit".to_string(),
        };
        let at_limit: Vec<String> = sim
            .joints
            .iter()
            .filter(|j| j.time_at_limit_s > 0.0)
            .map(|j| format!("the {} {:.3} s", joint_words(j.name), j.time_at_limit_s))
            .collect();
        let replayed = if at_limit.is_empty() {
            "in the replay no servo reached its stall torque".to_string()
        } else {
            format!(
                "in the replay servos held at their stall torque: {}",
                at_limit.join(", ")
            )
        };
        let checks = match &v.verdict {
            verify::Verdict::Stable => "the planner's checks: STABLE".to_string(),
            verify::Verdict::Unstable(f) => {
                let what = match (f.cause, &f.servo) {
                    (Cause::TorqueLimit, Some(o)) => format!(
                        "the {} needs {:.3} N·m, more than its usable {}",
                        joint_words(o.joint),
                        o.torque_nm.abs(),
                        o.usable_torque_nm
                            .map_or("none".to_string(), |u| format!("{u:.3} N·m"))
                    ),
                    (Cause::SpeedLimit, Some(o)) => format!(
                        "the {} turns at {:.3} rad/s, faster than its servo's {} under {:.3} N·m",
                        joint_words(o.joint),
                        o.speed_rad_s.abs(),
                        o.speed_limit_rad_s
                            .map_or("none".to_string(), |l| format!("{l:.3} rad/s")),
                        o.torque_nm.abs()
                    ),
                    _ => format!("{}, margin {}", f.cause.description(), mm(f.margin_m)),
                };
                format!(
                    "the planner's checks: UNSTABLE at t = {:.3} s: {what}",
                    f.t_s
                )
            }
        };
        Answer {
            verdict: sim.verdict,
            headline,
            meaning: sim.verdict.meaning(),
            usual_causes: sim.verdict.usual_causes(),
            why: vec![zmp, planned, replayed, checks],
            advice: walk.advice().map(|a| a.to_string()),
        }
    }
}

impl Answer {
    /// The answer in lines, as the CLI prints them: the headline, what it means, what usually
    /// causes it, the why, and the advice.
    pub fn lines(&self) -> Vec<String> {
        let mut lines = vec![
            self.headline.clone(),
            format!("what it means: {}", self.meaning),
        ];
        if let Some(causes) = self.usual_causes {
            lines.push(format!("usually caused by: {causes}"));
        }
        lines.extend(self.why.iter().cloned());
        if let Some(advice) = &self.advice {
            lines.push(format!("advice: {advice}"));
        }
        lines
    }
}
