//! The summary of a planned walk in words: one row per fact, which the CLI prints after
//! planning (under its own labels) and the page's summary panel shows (under its terms). Both
//! take the text from here, so that they say the same.

use crate::export::board;
use crate::footsteps;
use crate::plan::schema;
use crate::verify::Verdict;
use crate::walk::Walk;
use serde::Serialize;

/// Which fact a row is; serialised as the page's `data-key` (`zmp-error`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Key {
    /// The COM generator in words and by name ([`schema::option_words`] of `controller.kind`).
    Controller,
    /// The footprints and the steps they walk.
    Footprints,
    Duration,
    /// The samples at `dt_s` and the rows exported.
    Samples,
    /// The model ZMP's largest distance to the reference per axis.
    ZmpError,
    /// The model ZMP's smallest support margin and when.
    Margin,
    /// The multi-mass ZMP's error, and its distance to the model ZMP.
    MbError,
    /// The multi-mass ZMP's smallest support margin, and the margin required.
    MbMargin,
    Verdict,
    /// The multi-body correction's before and after (with `verify.multibody_correction`).
    Correction,
    /// What can help a failed verdict ([`crate::verify::Advice`]).
    Hint,
    /// Where the COM ends.
    ComEnd,
    /// The fastest joint and its peak speed.
    PeakSpeed,
    /// The servos in one line ([`crate::servo::ServoSummary::line`]).
    Servo,
    /// How far forward kinematics puts the table's ankles from the IK targets.
    Fk,
    /// How the table fits each board's flash, a line per board ([`board::fit_lines`]).
    Flash,
}

/// How a row is marked: good (a stable verdict) or bad (what fails).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mark {
    Good,
    Bad,
}

/// One fact of the summary: its key, its text (the flash fit has a line per board) and its mark.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    pub key: Key,
    pub value: String,
    pub mark: Option<Mark>,
}

/// A length in millimetres, as the summary writes it (`2.663 mm`).
fn mm(m: f64) -> String {
    format!("{:.3} mm", m * 1e3)
}

/// The summary of `walk`, in the order the CLI prints and the page shows it. The correction
/// only with `verify.multibody_correction`, the hint only for an unstable walk.
pub fn rows(walk: &Walk) -> Vec<Row> {
    let m = &walk.metrics;
    let plan = &walk.plan;
    let v = &walk.verification;
    let mb = &v.multibody;
    let names = plan.robot.joints().names();
    let row = |key, value: String| Row {
        key,
        value,
        mark: None,
    };
    let bad_if = |bad: bool| bad.then_some(Mark::Bad);

    let steps = footsteps::steps_of(plan.footprints.len());
    let inside = m.min_support_margin_m >= 0.0;
    let where_ = if inside {
        "inside the support area"
    } else {
        "OUTSIDE the support area"
    };
    let mut rows = vec![
        row(
            Key::Controller,
            schema::option_words("controller.kind", plan.controller.kind.name()),
        ),
        row(
            Key::Footprints,
            format!(
                "{} ({steps} {})",
                plan.footprints.len(),
                if steps == 1 { "step" } else { "steps" }
            ),
        ),
        row(Key::Duration, format!("{:.3} s", m.duration_s)),
        row(
            Key::Samples,
            format!(
                "{} at dt {} s, {} exported every {} s",
                m.samples, plan.timing.dt_s, m.export_samples, plan.timing.export_period_s
            ),
        ),
        row(
            Key::ZmpError,
            format!(
                "x {}, y {}",
                mm(m.max_zmp_error_m[0]),
                mm(m.max_zmp_error_m[1])
            ),
        ),
        Row {
            mark: bad_if(!inside),
            ..row(
                Key::Margin,
                format!(
                    "{} at t = {:.3} s ({where_})",
                    mm(m.min_support_margin_m),
                    m.min_support_margin_t_s
                ),
            )
        },
        row(
            Key::MbError,
            format!(
                "max |ZMP - ref| x {}, y {}; off the model ZMP by up to x {}, y {}",
                mm(mb.max_zmp_error_m[0]),
                mm(mb.max_zmp_error_m[1]),
                mm(mb.max_model_error_m[0]),
                mm(mb.max_model_error_m[1])
            ),
        ),
        Row {
            // Marked when it is the ZMP that fails, not a servo.
            mark: bad_if(matches!(v.verdict, Verdict::Unstable(f) if f.servo.is_none())),
            ..row(
                Key::MbMargin,
                format!(
                    "{} at t = {:.3} s (required {})",
                    mm(mb.min_margin_m),
                    mb.min_margin_t_s,
                    mm(v.min_margin_m)
                ),
            )
        },
        Row {
            mark: Some(if v.verdict.is_stable() {
                Mark::Good
            } else {
                Mark::Bad
            }),
            ..row(Key::Verdict, v.verdict.to_string())
        },
    ];
    if let Some(c) = &v.correction {
        rows.push(row(
            Key::Correction,
            format!(
                "{} pass(es): max |ZMP - ref| x {} -> {}, y {} -> {}; margin {} -> {} ({} before)",
                c.passes,
                mm(c.before.max_zmp_error_m[0]),
                mm(c.after.max_zmp_error_m[0]),
                mm(c.before.max_zmp_error_m[1]),
                mm(c.after.max_zmp_error_m[1]),
                mm(c.before.min_margin_m),
                mm(c.after.min_margin_m),
                if c.before_stable {
                    "stable"
                } else {
                    "unstable"
                }
            ),
        ));
    }
    if let Some(advice) = walk.advice() {
        rows.push(row(Key::Hint, advice.to_string()));
    }
    let end = walk
        .export_indices()
        .next_back()
        .expect("a walk has samples");
    // The first of the fastest joints.
    let (fastest, peak) = m.peak_joint_speed_rad_s.iter().enumerate().fold(
        (0, f64::NEG_INFINITY),
        |best, (j, &s)| {
            if s > best.1 { (j, s) } else { best }
        },
    );
    let ankle = m.fk_max_error_m;
    let fit = board::fits(m.export_samples, plan.robot.joints());
    rows.extend([
        row(
            Key::ComEnd,
            format!(
                "x {:.4} m, y {:.4} m",
                walk.com[0].com[end], walk.com[1].com[end]
            ),
        ),
        row(
            Key::PeakSpeed,
            format!(
                "{peak:.3} rad/s = {:.1}°/s ({})",
                peak.to_degrees(),
                names[fastest]
            ),
        ),
        row(
            Key::Servo,
            v.servo.line(plan.robot.servo.preset.name(), names),
        ),
        row(
            Key::Fk,
            match m.fk_max_sole_error_rad {
                Some(sole) => format!("max ankle error {ankle:.1e} m, sole {sole:.1e} rad"),
                None => format!("max ankle error {ankle:.1e} m"),
            },
        ),
        Row {
            mark: bad_if(fit.iter().any(|f| !f.fits)),
            ..row(
                Key::Flash,
                board::fit_lines(m.export_samples, plan.robot.joints()).join("\n"),
            )
        },
    ]);
    rows
}
