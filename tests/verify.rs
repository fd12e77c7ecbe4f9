//! Stability verification: the multi-mass ZMP identity, the verdict, the multi-body correction,
//! the frontier search, and one test per new error path.

use zmpwalk::com::GRAVITY_M_S2;
use zmpwalk::error::{FrontierError, InputError};
use zmpwalk::footsteps::{Direction, Support, generate};
use zmpwalk::frontier::{self, Bracket, Outcome, RESOLUTION_S, Trial};
use zmpwalk::plan::{ControllerKind, MAX_CORRECTION_PASSES};
use zmpwalk::robot::Masses;
use zmpwalk::servo::Preset;
use zmpwalk::verify::{Advice, Cause, Verdict};
use zmpwalk::{Plan, PlanError, Walk};

/// The default robot and timing on a shorter walk (3 steps), so debug-build tests stay quick.
fn short_plan(kind: ControllerKind) -> Plan {
    let mut p = Plan {
        footprints: generate(4, 0.05, 0.08, Direction::Forward),
        ..Plan::default()
    };
    p.controller.kind = kind;
    p
}

/// Legs heavy enough that the one-mass model's walk fails the verdict, on ideal servos (2.4 kg
/// overload the default servo's knees first; these tests are about the ZMP).
fn heavy_legs(p: &mut Plan) {
    p.robot.servo.preset = Preset::Ideal;
    p.robot.mass_kg = Masses {
        pelvis: 0.6,
        hip: 0.1,
        knee: 0.4,
        ankle: 0.4,
    };
}

fn walk(p: &Plan) -> Walk {
    zmpwalk::plan(p).expect("plan is valid")
}

#[test]
fn massless_legs_give_the_model_zmp_for_exact() {
    // The exact solver's acceleration is the same central difference of the COM that the
    // verification takes, with the same start (at rest before the first sample), so up to the
    // last sample the two ZMPs agree to rounding: p = x − (zc/g)ẍ evaluated as
    // (m·g·x − m·ẍ·zc)/(m·g), a few ulps of |x| ≤ 0.2 m: 1e-12 m. At the last sample the
    // verification takes the difference of the one before, ẍ_{N−2}.
    let mut p = short_plan(ControllerKind::Exact);
    p.robot.mass_kg = Masses {
        pelvis: 1.0,
        hip: 0.0,
        knee: 0.0,
        ankle: 0.0,
    };
    let w = walk(&p);
    let n = w.t_s.len();
    let zc_g = p.robot.com_height_m / GRAVITY_M_S2;
    for axis in 0..2 {
        for k in 0..n - 1 {
            let d = w.multibody.zmp_m[axis][k] - w.com[axis].zmp[k];
            assert!(d.abs() < 1e-12, "axis {axis} k {k}: {d}");
        }
        let dd = &w.com[axis].comdd;
        let d = w.multibody.zmp_m[axis][n - 1] - w.com[axis].zmp[n - 1];
        let predicted = -zc_g * (dd[n - 2] - dd[n - 1]);
        assert!(
            (d - predicted).abs() < 1e-12,
            "axis {axis} last: {d} vs {predicted}"
        );
    }
    for k in 0..n {
        assert_eq!(w.multibody.normal_force_n[k], GRAVITY_M_S2);
    }
}

#[test]
fn massless_legs_give_the_model_zmp_for_preview_up_to_the_difference_error() {
    // Preview control holds the jerk u_k over each sample, so x(t) is a cubic on every
    // interval and the central second difference is exactly
    //   (x_{k+1} − 2x_k + x_{k−1})/dt² = ẍ_k + dt·(u_k − u_{k−1})/6 = ẍ_k + Δ²ẍ_k/6,
    // with Δ²ẍ_k = ẍ_{k+1} − 2ẍ_k + ẍ_{k−1}. Hence, for massless legs,
    //   p_multi − p_model = −(zc/g)·Δ²ẍ_k/6
    // exactly, up to rounding of the second difference: 4 ulps of |x| ≤ 0.2 m over dt² =
    // 2.5e-5 s², times zc/g ≈ 0.02 s², ≈ 2e-13 m; 1e-11 m leaves a factor 50. At k = 0 the
    // robot was at rest before (x_{−1} = x_0, ẍ_{−1} = 0), which the same formula covers.
    let mut p = short_plan(ControllerKind::Preview);
    p.robot.mass_kg.hip = 0.0;
    p.robot.mass_kg.knee = 0.0;
    p.robot.mass_kg.ankle = 0.0;
    let w = walk(&p);
    let zc_g = p.robot.com_height_m / GRAVITY_M_S2;
    let n = w.t_s.len();
    let mut largest: f64 = 0.0;
    for axis in 0..2 {
        let dd = &w.com[axis].comdd;
        for k in 0..n - 1 {
            let before = if k == 0 { 0.0 } else { dd[k - 1] };
            let predicted = -zc_g * (dd[k + 1] - 2.0 * dd[k] + before) / 6.0;
            let d = w.multibody.zmp_m[axis][k] - w.com[axis].zmp[k];
            assert!(
                (d - predicted).abs() < 1e-11,
                "axis {axis} k {k}: {d} vs {predicted}"
            );
            largest = largest.max(d.abs());
        }
        // The last sample takes the difference of the one before, so there
        //   p_multi − p_model = −(zc/g)·(ẍ_{N−2} + Δ²ẍ_{N−2}/6 − ẍ_{N−1}).
        let predicted =
            -zc_g * (dd[n - 2] + (dd[n - 1] - 2.0 * dd[n - 2] + dd[n - 3]) / 6.0 - dd[n - 1]);
        let d = w.multibody.zmp_m[axis][n - 1] - w.com[axis].zmp[n - 1];
        assert!(
            (d - predicted).abs() < 1e-11,
            "axis {axis} last: {d} vs {predicted}"
        );
    }
    // And the finite-difference error as such is far below a millimetre.
    assert!(largest < 1e-4, "{largest}");
}

#[test]
fn standing_still_the_zmp_is_the_ground_projection_of_the_seven_mass_com() {
    // Standing on the initial stance the reference is constant, the COM never moves and every
    // acceleration is exactly 0: the multi-mass ZMP is then the COM of Eqs. 10–11 in correct
    // form, Σ mᵢ xᵢ / Σ mᵢ (to rounding of the 7-term sums, 1e-15 m).
    let mut p = short_plan(ControllerKind::Preview);
    p.footprints.truncate(2);
    heavy_legs(&mut p);
    let w = walk(&p);
    let m = &p.robot.mass_kg;
    let total = m.pelvis + 2.0 * (m.hip + m.knee + m.ankle);
    for (k, pose) in w.poses.iter().enumerate() {
        let points = [
            (m.pelvis, [w.com[0].com[k], w.com[1].com[k]]),
            (m.hip, [pose.hip[0][0], pose.hip[0][1]]),
            (m.hip, [pose.hip[1][0], pose.hip[1][1]]),
            (m.knee, [pose.knee[0][0], pose.knee[0][1]]),
            (m.knee, [pose.knee[1][0], pose.knee[1][1]]),
            (m.ankle, [pose.ankle[0][0], pose.ankle[0][1]]),
            (m.ankle, [pose.ankle[1][0], pose.ankle[1][1]]),
        ];
        for axis in 0..2 {
            let com = points.iter().map(|(m, r)| m * r[axis]).sum::<f64>() / total;
            let zmp = w.multibody.zmp_m[axis][k];
            assert!(
                (zmp - com).abs() < 1e-15,
                "k {k} axis {axis}: {zmp} vs {com}"
            );
        }
        assert!((w.multibody.normal_force_n[k] - total * GRAVITY_M_S2).abs() < 1e-12);
    }
}

#[test]
fn leg_masses_move_the_zmp_off_the_model() {
    let mut p = short_plan(ControllerKind::Preview);
    heavy_legs(&mut p);
    let w = walk(&p);
    // Heavy swinging legs shift the ZMP by centimetres that the one-mass model does not see.
    assert!(
        w.verification.multibody.max_model_error_m[0] > 0.01,
        "{:?}",
        w.verification
    );
}

#[test]
fn default_walk_is_stable() {
    let w = walk(&Plan::default());
    assert_eq!(w.verification.verdict, Verdict::Stable);
    let min = w.plan.verify.min_margin_m;
    assert!(w.multibody.margin_m.iter().all(|&m| m >= min));
    assert!(w.multibody.normal_force_n.iter().all(|&f| f > 0.0));
    assert_eq!(
        w.verification.multibody.min_margin_m,
        w.multibody
            .margin_m
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    );
    assert!(w.verification.correction.is_none());
}

#[test]
fn margins_are_the_signed_distances_to_each_samples_support() {
    let w = walk(&short_plan(ControllerKind::Preview));
    for k in 0..w.t_s.len() {
        let poly = &w.support[w.phase[k]];
        let mb = [w.multibody.zmp_m[0][k], w.multibody.zmp_m[1][k]];
        let model = [w.com[0].zmp[k], w.com[1].zmp[k]];
        assert_eq!(w.multibody.margin_m[k], poly.signed_distance(mb));
        assert_eq!(w.support_margin_m[k], poly.signed_distance(model));
    }
}

#[test]
fn heavy_legs_fail_at_the_first_sample_below_the_margin() {
    let mut p = short_plan(ControllerKind::Preview);
    heavy_legs(&mut p);
    let w = walk(&p);
    let Verdict::Unstable(f) = w.verification.verdict else {
        panic!(
            "heavy legs without correction must fail: {:?}",
            w.verification
        );
    };
    let min = p.verify.min_margin_m;
    let mb = &w.multibody;
    assert!(mb.margin_m[f.sample] < min);
    assert!(mb.margin_m[..f.sample].iter().all(|&m| m >= min));
    assert_eq!(f.t_s, w.t_s[f.sample]);
    assert_eq!(f.margin_m, mb.margin_m[f.sample]);
    assert_eq!(f.zmp_m, [mb.zmp_m[0][f.sample], mb.zmp_m[1][f.sample]]);
    assert_eq!(
        f.cause,
        if f.margin_m < 0.0 {
            Cause::Outside
        } else {
            Cause::NearEdge
        }
    );
    // The footprint is one the robot stands on at that time, and its side is the footprint's.
    let contacts = w.timeline.phases[w.phase[f.sample]].support.contacts();
    assert!(f.footprint == contacts.0 || Some(f.footprint) == contacts.1);
    assert_eq!(f.side, p.footprints[f.footprint].side);
    // The model ZMP alone would have passed: the legs are what fails.
    assert!(w.metrics.min_support_margin_m > min);
}

#[test]
fn a_stricter_margin_fails_earlier_or_at_the_same_sample() {
    let mut p = short_plan(ControllerKind::Preview);
    heavy_legs(&mut p);
    let first = |margin: f64| {
        let mut q = p.clone();
        q.verify.min_margin_m = margin;
        match walk(&q).verification.verdict {
            Verdict::Unstable(f) => f.sample,
            Verdict::Stable => usize::MAX,
        }
    };
    let samples: Vec<usize> = [0.0, 0.003, 0.005, 0.01, 0.02].map(first).to_vec();
    assert!(samples.windows(2).all(|w| w[1] <= w[0]), "{samples:?}");
}

#[test]
fn feet_that_leave_the_ground_are_a_lift_off() {
    // Heavy ankles on a light body and a fast, high step: the swing ankle accelerates down at
    // 24·h/T² = 120 m/s² at mid-swing, more than g·M/m_ankle, so Σ m(z̈ + g) < 0.
    let mut p = short_plan(ControllerKind::Exact);
    p.robot.mass_kg = Masses {
        pelvis: 0.1,
        hip: 0.0,
        knee: 0.0,
        ankle: 1.0,
    };
    p.timing.single_support_s = 0.1;
    p.timing.step_height_m = 0.05;
    // Its knees' 25 N·m would bend a servo past the knee's limit, which compensated is a
    // `CommandLimit`; the lift-off is the planner's model, not the servos'.
    p.export.compensate_compliance = false;
    let w = walk(&p);
    let mb = &w.multibody;
    let k = mb
        .normal_force_n
        .iter()
        .position(|&f| f <= 0.0)
        .expect("the feet lift off");
    // Where the ZMP does not exist, the model ZMP stands in and the values stay finite.
    assert_eq!(mb.zmp_m[0][k], w.com[0].zmp[k]);
    assert!(
        mb.zmp_m
            .iter()
            .flatten()
            .chain(&mb.margin_m)
            .all(|v| v.is_finite())
    );
    match w.verification.verdict {
        Verdict::Unstable(f) if f.cause == Cause::LiftOff => {
            assert!(f.normal_force_n <= 0.0);
            assert!(matches!(
                w.timeline.phases[w.phase[f.sample]].support,
                Support::Single { .. }
            ));
        }
        // The ZMP may leave the sole before the feet leave the ground; then the lift-off is
        // later than the first failure.
        Verdict::Unstable(f) => assert!(f.sample < k, "{f:?}"),
        Verdict::Stable => panic!("a lift-off is not stable"),
    }
    assert!(w.verification.multibody.min_normal_force_n <= 0.0);
}

#[test]
fn correction_brings_heavy_legs_back_inside() {
    let mut p = short_plan(ControllerKind::Preview);
    heavy_legs(&mut p);
    let uncorrected = walk(&p);
    p.verify.multibody_correction = true;
    let corrected = walk(&p);
    let c = corrected
        .verification
        .correction
        .expect("correction report");
    assert_eq!(c.passes, 1);
    // "before" is exactly the uncorrected walk, "after" the walk returned.
    assert_eq!(c.before, uncorrected.verification.multibody);
    assert!(!c.before_stable);
    assert_eq!(c.after, corrected.verification.multibody);
    for axis in 0..2 {
        assert!(
            c.after.max_zmp_error_m[axis] < 0.7 * c.before.max_zmp_error_m[axis],
            "axis {axis}: {c:?}"
        );
    }
    assert!(
        c.after.min_margin_m > c.before.min_margin_m + 0.005,
        "{c:?}"
    );
    assert_eq!(corrected.verification.verdict, Verdict::Stable);
}

#[test]
fn more_correction_passes_converge_for_the_exact_controller() {
    // Each pass feeds the exact solver the reference minus the current multi-mass error, so the
    // error contracts by roughly the share of the legs' ZMP effect that moves with the pelvis
    // (hips fully, knees partly): measured ≈ 0.55 per pass for these masses; 0.75 is asserted.
    let mut p = short_plan(ControllerKind::Exact);
    heavy_legs(&mut p);
    p.verify.multibody_correction = true;
    let mut errors = Vec::new();
    for passes in 1..=4 {
        p.verify.correction_passes = passes;
        let c = walk(&p).verification.correction.unwrap();
        errors.push(c.after.max_zmp_error_m[0].max(c.after.max_zmp_error_m[1]));
    }
    for w in errors.windows(2) {
        assert!(w[1] < 0.75 * w[0], "{errors:?}");
    }
}

#[test]
fn regression_preview_correction_does_not_feed_back_the_end_of_the_walk() {
    // With the last sample judged as the robot stopping dead (r_N = r_{N−1}), each pass fed the
    // stop's ZMP blip back into preview control's last reference samples, the COM ended faster,
    // the blip grew, and from the third pass the walk diverged (default walk: 23, 127 mm, then
    // out of reach; this shorter walk fails its verdict at four passes). With
    // the last sample's difference taken one sample earlier the passes converge on preview
    // control's own tracking error.
    let mut p = short_plan(ControllerKind::Preview);
    heavy_legs(&mut p);
    p.verify.multibody_correction = true;
    let mut errors = Vec::new();
    for passes in 1..=6 {
        p.verify.correction_passes = passes;
        let w = walk(&p);
        let c = w.verification.correction.unwrap();
        errors.push(c.after.max_zmp_error_m[0].max(c.after.max_zmp_error_m[1]));
        assert_eq!(w.verification.verdict, Verdict::Stable, "{passes} passes");
    }
    for w in errors.windows(2) {
        assert!(w[1] <= w[0], "{errors:?}");
    }
}

#[test]
fn correction_off_leaves_the_walk_as_the_model_plans_it() {
    // The verification only reads the walk: with the correction off, the COM path is the one
    // the controller makes from the plain reference.
    let p = short_plan(ControllerKind::Preview);
    let w = walk(&p);
    let mut q = p.clone();
    q.verify.min_margin_m = 0.02;
    let v = walk(&q);
    assert_eq!(w.com, v.com);
    assert_eq!(w.poses, v.poses);
    assert_eq!(w.metrics, v.metrics);
}

#[test]
fn result_json_carries_the_verification() {
    let w = walk(&short_plan(ControllerKind::Preview));
    let table = zmpwalk::table::JointTable::new(&w);
    let v: serde_json::Value =
        serde_json::from_str(&zmpwalk::export::result_json(&w, &table)).unwrap();
    let ver = &v["verification"];
    assert_eq!(ver["verdict"], "stable");
    assert_eq!(ver["min_margin_m"], 0.005);
    assert_eq!(
        ver["multibody"]["min_margin_m"].as_f64().unwrap(),
        w.verification.multibody.min_margin_m
    );
    assert!(ver["correction"].is_null());
    assert_eq!(v["plan"]["verify"]["multibody_correction"], false);
}

// --- frontier -------------------------------------------------------------------------------

#[test]
fn frontier_brackets_a_stable_and_an_unstable_time() {
    let p = short_plan(ControllerKind::Exact);
    let bracket = Bracket::new(0.1, 0.6).unwrap();
    let f = frontier::search(&p, ControllerKind::Exact, bracket, |_| {}).unwrap();
    let Outcome::Stable {
        fastest,
        faster_unstable,
    } = f.outcome
    else {
        panic!("{f:?}");
    };
    assert!(matches!(fastest.trial, Trial::Stable { .. }));
    let faster = faster_unstable.expect("0.1 s single support is not stable");
    assert!(!matches!(faster.trial, Trial::Stable { .. }));
    // Both on the time step, so their gap is whole steps up to the doubles' rounding (1e-9 s).
    let gap = fastest.single_support_s - faster.single_support_s;
    assert!(gap > 0.0 && gap <= RESOLUTION_S + 1e-9, "{gap}");
    let dt = p.timing.dt_s;
    for t in [fastest.single_support_s, faster.single_support_s] {
        assert_eq!(frontier::on_time_step(t, dt), t);
    }
    // Double support scales in the same ratio, to the time step.
    let ratio = p.timing.double_support_s / p.timing.single_support_s;
    assert_eq!(
        fastest.double_support_s,
        frontier::on_time_step(ratio * fastest.single_support_s, dt)
    );
    // Monotonic sanity: slower than the frontier stays stable.
    for s in [0.2, 0.3, 0.45, 0.6] {
        if s > fastest.single_support_s {
            assert!(
                matches!(frontier::trial(&p, s), Trial::Stable { .. }),
                "{s} s single support"
            );
        }
    }
    // The exact solver tracks better than preview control: its frontier is no slower.
    let pv = frontier::search(&p, ControllerKind::Preview, bracket, |_| {}).unwrap();
    let Outcome::Stable { fastest: pf, .. } = pv.outcome else {
        panic!("{pv:?}");
    };
    assert!(fastest.single_support_s <= pf.single_support_s + RESOLUTION_S);
}

#[test]
fn frontier_of_a_stricter_margin_is_no_faster() {
    let mut p = short_plan(ControllerKind::Exact);
    let bracket = Bracket::new(0.1, 0.6).unwrap();
    let fastest = |p: &Plan| match frontier::search(p, ControllerKind::Exact, bracket, |_| {})
        .unwrap()
        .outcome
    {
        Outcome::Stable { fastest, .. } => fastest.single_support_s,
        other => panic!("{other:?}"),
    };
    let loose = fastest(&p);
    p.verify.min_margin_m = 0.015;
    let strict = fastest(&p);
    assert!(strict >= loose - RESOLUTION_S, "{strict} vs {loose}");
}

#[test]
fn frontier_reports_when_nothing_in_the_bracket_is_stable() {
    // The LQ servo lags the zigzag by centimetres at these speeds (user guide, Will it stay up?).
    let p = short_plan(ControllerKind::LqServo);
    let bracket = Bracket::new(0.2, 1.0).unwrap();
    let f = frontier::search(&p, ControllerKind::LqServo, bracket, |_| {}).unwrap();
    assert_eq!(f.trials, 1);
    match f.outcome {
        Outcome::NoneStable { slowest } => {
            assert_eq!(slowest.single_support_s, 1.0);
            assert!(
                matches!(slowest.trial, Trial::Unstable { min_margin_m, .. } if min_margin_m < 0.0)
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn frontier_counts_a_refused_trial_as_not_stable() {
    // So slow that the walk needs more than 10⁶ samples.
    let p = short_plan(ControllerKind::Exact);
    let bracket = Bracket::new(0.2, 5000.0).unwrap();
    let f = frontier::search(&p, ControllerKind::Exact, bracket, |_| {}).unwrap();
    match f.outcome {
        Outcome::NoneStable { slowest } => match slowest.trial {
            Trial::Refused { error } => assert!(error.contains("samples"), "{error}"),
            other => panic!("{other:?}"),
        },
        other => panic!("{other:?}"),
    }
}

#[test]
fn frontier_scales_footprint_overrides() {
    let mut p = short_plan(ControllerKind::Exact);
    p.footprints[3].single_support_s = Some(0.8);
    p.footprints[3].double_support_s = Some(0.2);
    let q = frontier::rescaled(&p, 0.25);
    assert_eq!(q.timing.single_support_s, 0.25);
    assert!((q.timing.double_support_s - 0.05).abs() < 1e-15);
    assert!((q.footprints[3].single_support_s.unwrap() - 0.4).abs() < 1e-15);
    assert!((q.footprints[3].double_support_s.unwrap() - 0.1).abs() < 1e-15);
    assert_eq!(q.footprints[2].single_support_s, None);
    assert_eq!(
        (q.timing.start_s, q.timing.end_s),
        (p.timing.start_s, p.timing.end_s)
    );
}

#[test]
fn frontier_candidate_is_the_plan_its_probes_judged() {
    // Searched with exact from a plan that names another controller: the candidate carries the
    // controller, and planning it gives each probe's verdict and margin to the bit.
    let p = short_plan(ControllerKind::Preview);
    let bracket = Bracket::new(0.1, 0.6).unwrap();
    let f = frontier::search(&p, ControllerKind::Exact, bracket, |_| {}).unwrap();
    let fastest = f
        .outcome
        .fastest()
        .expect("exact is stable in the bracket")
        .clone();
    let faster = f
        .outcome
        .nearest_not_stable()
        .expect("0.1 s is not stable")
        .clone();
    for probe in [&fastest, &faster] {
        let c = frontier::candidate(&p, ControllerKind::Exact, probe.single_support_s);
        assert_eq!(c.controller.kind, ControllerKind::Exact);
        assert_eq!(c.timing.single_support_s, probe.single_support_s);
        assert_eq!(c.timing.double_support_s, probe.double_support_s);
        assert_eq!(c.footprints, p.footprints);
        let w = walk(&c);
        let margin = w.verification.multibody.min_margin_m;
        match (&probe.trial, &w.verification.verdict) {
            (Trial::Stable { min_margin_m }, Verdict::Stable) => assert_eq!(*min_margin_m, margin),
            (
                Trial::Unstable {
                    min_margin_m,
                    first_failure_t_s,
                    ..
                },
                Verdict::Unstable(failure),
            ) => {
                assert_eq!(*min_margin_m, margin);
                assert_eq!(*first_failure_t_s, failure.t_s);
            }
            (trial, verdict) => panic!("{trial:?} but the candidate plans {verdict:?}"),
        }
    }
    // The CLI's last column names the faster time and what it gave.
    assert_eq!(
        f.outcome.note(),
        format!("{:.3} s: {}", faster.single_support_s, faster.trial)
    );
    assert!(faster.trial.to_string().starts_with("unstable from t = "));
}

#[test]
fn frontier_outcome_without_a_stable_time_has_no_fastest() {
    let p = short_plan(ControllerKind::LqServo);
    let bracket = Bracket::new(0.2, 1.0).unwrap();
    let f = frontier::search(&p, ControllerKind::LqServo, bracket, |_| {}).unwrap();
    assert!(f.outcome.fastest().is_none());
    let slowest = f.outcome.nearest_not_stable().unwrap();
    assert_eq!(slowest.single_support_s, 1.0);
    assert_eq!(
        f.outcome.note(),
        format!("none stable in the bracket; at 1.000 s: {}", slowest.trial)
    );
    // A bracket whose fast end is stable bounds nothing.
    let f = frontier::search(
        &p,
        ControllerKind::Exact,
        Bracket::new(0.5, 0.6).unwrap(),
        |_| {},
    )
    .unwrap();
    assert_eq!(f.outcome.fastest().unwrap().single_support_s, 0.5);
    assert!(f.outcome.nearest_not_stable().is_none());
    assert_eq!(
        f.outcome.note(),
        "none tried: the bracket's fastest end is stable"
    );
}

#[test]
fn frontier_reports_every_trial_in_the_order_it_is_judged() {
    let p = short_plan(ControllerKind::Exact);
    let bracket = Bracket::new(0.1, 0.6).unwrap();
    let mut seen = Vec::new();
    let f = frontier::search(&p, ControllerKind::Exact, bracket, |probe| {
        seen.push(probe.clone())
    })
    .unwrap();
    assert_eq!(seen.len(), f.trials);
    assert!(f.trials <= bracket.max_trials(), "{} trials", f.trials);
    // The bracket's ends first, slow then fast; the answer and its bound among the probes.
    assert_eq!(seen[0].single_support_s, 0.6);
    assert_eq!(seen[1].single_support_s, 0.1);
    let Outcome::Stable {
        fastest,
        faster_unstable: Some(faster),
    } = &f.outcome
    else {
        panic!("{f:?}");
    };
    assert!(seen.contains(fastest) && seen.contains(faster));
    // Every controller's probes, in ControllerKind::ALL order, as many as each one's trials.
    let mut all = Vec::new();
    let rows =
        frontier::frontier(&p, bracket, |kind, probe| all.push((kind, probe.clone()))).unwrap();
    let mut at = 0;
    for row in &rows {
        assert!(row.trials <= bracket.max_trials());
        let mine = &all[at..at + row.trials];
        assert!(mine.iter().all(|(kind, _)| *kind == row.controller));
        at += row.trials;
    }
    assert_eq!(at, all.len());
    let order: Vec<ControllerKind> = rows.iter().map(|r| r.controller).collect();
    assert_eq!(order, ControllerKind::ALL);
}

#[test]
fn frontier_trials_are_bounded_by_the_bracket() {
    // Both ends, then halvings of the width down to RESOLUTION_S.
    assert_eq!(Bracket::new(0.1, 0.11).unwrap().max_trials(), 2);
    assert_eq!(Bracket::new(0.1, 0.12).unwrap().max_trials(), 3);
    assert_eq!(Bracket::new(0.1, 0.6).unwrap().max_trials(), 2 + 6); // 0.5 / 2⁶ < 0.01
    assert_eq!(Bracket::default().max_trials(), 2 + 11); // 19.9 / 2¹¹ < 0.01 < 19.9 / 2¹⁰
}

#[test]
fn frontier_of_an_invalid_plan_is_its_error() {
    let mut p = short_plan(ControllerKind::Exact);
    p.timing.dt_s = -1.0;
    let e = frontier::frontier(&p, Bracket::default(), |_, _| {}).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::NotPositive { ref field, .. }) if field == "timing.dt_s"),
        "{e}"
    );
}

// --- new error paths ------------------------------------------------------------------------

#[test]
fn bracket_with_a_non_finite_end() {
    let e = Bracket::new(f64::NAN, 1.0).unwrap_err();
    assert!(
        matches!(e, FrontierError::NotFinite { end: "min_s", .. }),
        "{e}"
    );
    let e = Bracket::new(0.1, f64::INFINITY).unwrap_err();
    assert!(
        matches!(e, FrontierError::NotFinite { end: "max_s", .. }),
        "{e}"
    );
}

#[test]
fn bracket_starting_at_zero() {
    let e = Bracket::new(0.0, 1.0).unwrap_err();
    assert_eq!(e, FrontierError::NotPositive { min_s: 0.0 });
}

#[test]
fn bracket_narrower_than_the_resolution() {
    let e = Bracket::new(0.5, 0.505).unwrap_err();
    assert!(
        matches!(
            e,
            FrontierError::Empty {
                min_s: 0.5,
                max_s: 0.505,
            }
        ),
        "{e}"
    );
}

#[test]
fn negative_min_margin() {
    let e = Plan::from_json(r#"{"verify": {"min_margin_m": -0.001}}"#).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::Negative {
            field: "verify.min_margin_m".into(),
            value: -0.001
        })
    );
}

#[test]
fn min_margin_wider_than_half_the_sole() {
    let e = Plan::from_json(r#"{"verify": {"min_margin_m": 0.03}}"#).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::OutOfRange {
            field: "verify.min_margin_m".into(),
            value: 0.03,
            min: 0.0,
            max: 0.025
        })
    );
}

#[test]
fn correction_passes_out_of_range() {
    for passes in [0, MAX_CORRECTION_PASSES + 1] {
        let text = format!(
            r#"{{"verify": {{"multibody_correction": true, "correction_passes": {passes}}}}}"#
        );
        let e = Plan::from_json(&text).unwrap_err();
        assert!(
            matches!(e, PlanError::Input(InputError::OutOfRange { ref field, value, .. }) if field == "verify.correction_passes" && value == f64::from(passes)),
            "{e}"
        );
    }
}

#[test]
fn unknown_field_in_verify() {
    let e = Plan::from_json(r#"{"verify": {"margin_m": 0.01}}"#).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::Json { ref path, .. }) if path == "verify.margin_m"),
        "{e}"
    );
}

#[test]
fn negative_correction_passes_is_a_json_error() {
    let e = Plan::from_json(r#"{"verify": {"correction_passes": -1}}"#).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::Json { ref path, .. }) if path == "verify.correction_passes"),
        "{e}"
    );
}

/// The build of issue 26: 3D-printed legs of 0.10 m, 1.1 kg, ten MG996R.
fn mg996r_build() -> Plan {
    Plan::from_json(include_str!("../examples/plans/mg996r_build.json")).expect("example plan")
}

#[test]
fn a_standing_overload_is_advised_what_a_standing_robot_can_change() {
    // The MG996R build's right knee at t = 0, before the first step: no step timing helps.
    let w = walk(&mg996r_build());
    let Verdict::Unstable(f) = w.verification.verdict else {
        panic!("the MG996R build at a fifth of stall is unstable")
    };
    assert_eq!((f.cause, f.t_s), (Cause::TorqueLimit, 0.0));
    assert_eq!(w.advice(), Some(Advice::StandingOverload));
    let text = w.advice().unwrap().to_string();
    for field in [
        "robot.com_height_m",
        "robot.servo.preset",
        "verify.torque_fraction",
    ] {
        assert!(text.contains(field), "{text}");
    }
    assert!(!text.contains("timing."), "{text}");
}

#[test]
fn an_overload_during_the_steps_is_advised_slower_steps_too() {
    // At half of stall the MG996R's knees carry the robot standing and shifting its weight,
    // not in the first step.
    let mut p = mg996r_build();
    p.verify.torque_fraction = 0.5;
    let w = walk(&p);
    let Verdict::Unstable(f) = w.verification.verdict else {
        panic!("unstable on one leg")
    };
    assert_eq!(f.cause, Cause::TorqueLimit);
    assert!(matches!(
        w.timeline.phases[w.phase[f.sample]].support,
        Support::Single { .. }
    ));
    assert_eq!(w.advice(), Some(Advice::WalkingOverload));
    let text = w.advice().unwrap().to_string();
    assert!(
        text.contains("timing.single_support_s") && text.contains("robot.com_height_m"),
        "{text}"
    );
}

#[test]
fn a_zmp_failure_is_advised_the_steps_and_a_stable_walk_none() {
    let mut p = short_plan(ControllerKind::Preview);
    heavy_legs(&mut p);
    let w = walk(&p);
    assert!(!w.verification.verdict.is_stable());
    assert_eq!(w.advice(), Some(Advice::Balance));
    assert!(
        w.advice()
            .unwrap()
            .to_string()
            .contains("verify.multibody_correction")
    );
    assert_eq!(walk(&short_plan(ControllerKind::Preview)).advice(), None);
}

/// The summary's rows ([`zmpwalk::summary::rows`], the CLI's and the page's): the verdict's row is
/// the verdict's `Display`, marked as it is; the hint only for an unstable walk, the advice's
/// words; the correction only when it ran, and the margin row marked when the ZMP fails.
#[test]
fn summary_rows_say_the_verdict_and_only_the_rows_that_apply() {
    use zmpwalk::summary::{Key, Mark, rows};
    let keys = |w: &Walk| rows(w).iter().map(|r| r.key).collect::<Vec<_>>();
    let row = |w: &Walk, key| rows(w).into_iter().find(|r| r.key == key);

    let stable = walk(&short_plan(ControllerKind::Preview));
    let verdict = row(&stable, Key::Verdict).expect("a verdict row");
    assert_eq!(verdict.value, "STABLE");
    assert_eq!(verdict.mark, Some(Mark::Good));
    assert_eq!(
        keys(&stable),
        [
            Key::Controller,
            Key::Footprints,
            Key::Duration,
            Key::Samples,
            Key::ZmpError,
            Key::Margin,
            Key::MbError,
            Key::MbMargin,
            Key::Verdict,
            Key::ComEnd,
            Key::PeakSpeed,
            Key::Servo,
            Key::Fk,
            Key::Flash,
        ]
    );
    assert!(rows(&stable).iter().all(|r| !r.value.is_empty()));

    let mut p = short_plan(ControllerKind::Preview);
    heavy_legs(&mut p);
    let unstable = walk(&p);
    let verdict = row(&unstable, Key::Verdict).expect("a verdict row");
    assert_eq!(verdict.value, unstable.verification.verdict.to_string());
    assert_eq!(verdict.mark, Some(Mark::Bad));
    assert_eq!(row(&unstable, Key::MbMargin).unwrap().mark, Some(Mark::Bad));
    let hint = row(&unstable, Key::Hint).expect("a hint for an unstable walk");
    assert_eq!(hint.value, unstable.advice().unwrap().to_string());
    assert!(row(&unstable, Key::Correction).is_none());

    p.verify.multibody_correction = true;
    let corrected = walk(&p);
    let correction = row(&corrected, Key::Correction).expect("a correction row");
    assert!(
        correction.value.starts_with("1 pass(es)"),
        "{}",
        correction.value
    );
    assert!(
        correction.value.ends_with("(unstable before)"),
        "{}",
        correction.value
    );
}
