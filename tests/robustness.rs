//! Property tests over random plans: random geometry, timing, weights, masses, footprints in
//! and out of reach, NaN / infinite / huge / tiny values and mangled JSON. The planner never
//! panics; it returns a typed error with a one-line message, or a walk whose every number is
//! finite.
//!
//! Each property counts its cases that gave a walk (accepted) and a typed error (refused),
//! prints both, and asserts a lower bound on the accepted share and at least one refusal: a
//! validator that refuses every plan (or none) fails them, where "no panic" alone would pass.
//!
//! 11 600 cases in all (see `CASES_*`), on short walks at coarse `dt` so that the debug-build
//! `cargo test` stays quick. The seed is fixed so that CI is reproducible; set
//! `PROPTEST_RNG_SEED=<u64>` to explore other plans and `PROPTEST_CASES=<n>` to run more.

#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{assert_no_null, check, check_error};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use std::cell::Cell;
use zmpwalk::error::InputError;
use zmpwalk::footsteps::MAX_COORDINATE_M;
use zmpwalk::footsteps::{Footprint, Side};
use zmpwalk::frontier::{self, Bracket};
use zmpwalk::plan::ControllerKind;
use zmpwalk::robot::{MAX_MASS_KG, Masses};
use zmpwalk::setting::MAX_LENGTH_M;
use zmpwalk::{Plan, PlanError, Walk};

const CASES_PLANS: u32 = 4_000;
const CASES_EXTREME: u32 = 3_000;
const CASES_JSON: u32 = 3_500;
const CASES_FRONTIER: u32 = 100;
const CASES_TURNING: u32 = 1_000;

// The least share of each property's cases that must give a walk. Measured with the fixed
// seed (`cargo test --test robustness -- --nocapture` prints them): random plans 2 379 of
// 4 000 (59.5 %), extreme numbers 202 of 3 000 (6.7 %), mangled JSON 74 of 3 500 (2.1 %),
// frontier 95 of 100, random turning plans (hip yaw) 360 of 1 000 (36.0 %). Each bound is
// about half of that, so that other seeds pass too; the
// rest of each property's cases must include a refusal (with `PROPTEST_CASES` far below these
// counts the frontier's few refusals may not come up).
const MIN_ACCEPTED_PLANS: f64 = 0.30;
const MIN_ACCEPTED_EXTREME: f64 = 0.03;
const MIN_ACCEPTED_JSON: f64 = 0.01;
const MIN_ACCEPTED_FRONTIER: f64 = 0.50;
const MIN_ACCEPTED_TURNING: f64 = 0.18;

fn config(cases: u32) -> Config {
    let base = Config::default();
    let env_seed = std::env::var_os("PROPTEST_RNG_SEED").is_some();
    let env_cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok());
    Config {
        cases: env_cases.unwrap_or(cases),
        rng_seed: if env_seed {
            base.rng_seed
        } else {
            RngSeed::Fixed(0x5eed_2013)
        },
        failure_persistence: None,
        ..base
    }
}

/// Runs `property` on `cases` values of `strategy` (see [`config`]); the property panics on a
/// broken check and returns whether the plan was accepted. Prints how many were accepted and
/// refused, and asserts that at least `min_accepted` of the cases run (a share) were accepted
/// and at least one refused.
fn run_property<S: Strategy>(
    name: &str,
    cases: u32,
    min_accepted: f64,
    strategy: S,
    property: impl Fn(S::Value) -> bool,
) {
    let config = config(cases);
    let cases = config.cases;
    let (accepted, refused) = (Cell::new(0u32), Cell::new(0u32));
    let result = TestRunner::new(config).run(&strategy, |value| {
        let count = if property(value) { &accepted } else { &refused };
        count.set(count.get() + 1);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    let (accepted, refused) = (accepted.get(), refused.get());
    println!(
        "{name}: {accepted} of {cases} accepted ({:.1} %), {refused} refused",
        100.0 * f64::from(accepted) / f64::from(cases)
    );
    assert_eq!(accepted + refused, cases, "{name}");
    assert!(
        f64::from(accepted) >= min_accepted * f64::from(cases),
        "{name}: only {accepted} of {cases} accepted, fewer than {:.0} %",
        100.0 * min_accepted
    );
    assert!(refused > 0, "{name}: none of {cases} refused");
}

/// Checks a walk or an error ([`check`]); whether it was a walk.
fn accepted(result: Result<Walk, PlanError>) -> bool {
    let walk = result.is_ok();
    check(result);
    walk
}

/// A log-uniform number in [lo, hi].
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// One step: where the swing foot lands relative to the other foot (forward) and to its own
/// last footprint (sideways), in leg lengths, and optional timing overrides.
#[derive(Debug, Clone)]
struct Step {
    dx: f64,
    dy: f64,
    single_support_s: Option<f64>,
    double_support_s: Option<f64>,
}

fn step() -> impl Strategy<Value = Step> {
    (
        mostly(-0.2..0.4, -1.2..1.2),
        mostly(-0.05..0.05, -0.5..0.5),
        proptest::option::weighted(0.2, 0.03..0.8f64),
        proptest::option::weighted(0.2, 0.005..0.3f64),
    )
        .prop_map(|(dx, dy, single_support_s, double_support_s)| Step {
            dx,
            dy,
            single_support_s,
            double_support_s,
        })
}

/// Mostly in `usual`, sometimes anywhere in `wide`.
fn mostly(usual: std::ops::Range<f64>, wide: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![9 => usual, 1 => wide]
}

prop_compose! {
    /// Short walks with random robot, timing, controller and verification settings, scaled to
    /// the leg length so that most are valid; about one in four steps out of reach, crosses
    /// the feet or leaves the joint limits.
    fn arb_plan()(
        leg_m in 0.06..0.6f64,
        shank_share in 0.35..0.65f64,
        ankle_height_m in 0.005..0.08f64,
        crouch in mostly(0.7..0.97, 0.1..1.3),
        hip_width_m in 0.02..0.2f64,
        stance in (mostly(0.8..1.5, 0.1..3.0), 0.2..0.8f64, 0.1..0.5f64),
        masses in (log_uniform(0.01, 20.0), [0.0..1.0f64, 0.0..1.0, 0.0..1.0]),
        dt_s in prop_oneof![1 => Just(0.01), 2 => Just(0.02), 2 => Just(0.04)],
        stride in 1usize..4,
        times in [0.03..0.6f64, 0.005..0.2, 0.02..0.3, 0.02..0.3],
        lift in 0.01..0.25f64,
        kind in prop_oneof![
            Just(ControllerKind::LqServo),
            Just(ControllerKind::Preview),
            Just(ControllerKind::Exact),
        ],
        qe in log_uniform(1e-4, 1e4),
        r in log_uniform(1e-10, 1e-2),
        preview in 0.0..1.0f64,
        lead_s in prop_oneof![Just(0.0), 0.0..0.3f64],
        steps in proptest::collection::vec(step(), 0..4),
        verify in (0.0..1.0f64, any::<bool>(), 1u32..4),
    ) -> Plan {
        let mut p = Plan::default();
        let rb = &mut p.robot;
        rb.shank_m = leg_m * shank_share;
        rb.thigh_m = leg_m - rb.shank_m;
        rb.ankle_height_m = ankle_height_m;
        rb.com_height_m = ankle_height_m + crouch * leg_m;
        rb.hip_width_m = hip_width_m;
        let width_m = hip_width_m * stance.0;
        rb.foot_width_m = width_m * stance.1;
        rb.foot_length_m = leg_m * stance.2;
        // Leg masses as a share of the pelvis mass.
        rb.mass_kg = Masses {
            pelvis: masses.0,
            hip: masses.0 * masses.1[0],
            knee: masses.0 * masses.1[1],
            ankle: masses.0 * masses.1[2],
        };
        let t = &mut p.timing;
        t.dt_s = dt_s;
        t.export_period_s = dt_s * stride as f64;
        [t.single_support_s, t.double_support_s, t.start_s, t.end_s] = times;
        t.step_height_m = lift * leg_m;
        let c = &mut p.controller;
        c.kind = kind;
        c.qe = qe;
        c.r = r;
        c.preview_s = dt_s + preview;
        c.lead_s = lead_s;
        let half = width_m / 2.0;
        let mut feet = [[0.0, -half], [0.0, half]]; // right, left
        p.footprints = vec![
            Footprint::new(Side::Right, 0.0, -half),
            Footprint::new(Side::Left, 0.0, half),
        ];
        for (i, s) in steps.iter().enumerate() {
            let (side, foot) = if i % 2 == 0 { (Side::Right, 0) } else { (Side::Left, 1) };
            feet[foot] = [feet[1 - foot][0] + s.dx * leg_m, feet[foot][1] + s.dy * leg_m];
            let mut f = Footprint::new(side, feet[foot][0], feet[foot][1]);
            f.single_support_s = s.single_support_s;
            f.double_support_s = s.double_support_s;
            p.footprints.push(f);
        }
        p.verify.min_margin_m = verify.0 * p.robot.foot_width_m.min(p.robot.foot_length_m) / 2.0;
        p.verify.multibody_correction = verify.1;
        p.verify.correction_passes = verify.2;
        p
    }
}

/// Numbers that break naive arithmetic.
fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(1e-300),
        Just(-1e-300),
        Just(1e-12),
        Just(-1.0),
        Just(1e6),
        Just(1e300),
        Just(-1e300),
        Just(f64::MAX),
        Just(f64::MIN),
        log_uniform(1e-320, 1e308),
        log_uniform(1e-320, 1e308).prop_map(|v| -v),
    ]
}

/// Sets the `i`-th number of a plan (every f64 a plan holds, footprints by index modulo).
fn set_number(p: &mut Plan, i: usize, v: f64) {
    let n = p.footprints.len();
    let r = &mut p.robot;
    let l = &mut r.joint_limits_rad;
    let t = &mut p.timing;
    let c = &mut p.controller;
    match i % 32 {
        0 => r.shank_m = v,
        1 => r.thigh_m = v,
        2 => r.hip_width_m = v,
        3 => r.ankle_height_m = v,
        4 => r.foot_length_m = v,
        5 => r.foot_width_m = v,
        6 => r.com_height_m = v,
        7 => r.mass_kg.pelvis = v,
        8 => r.mass_kg.hip = v,
        9 => r.mass_kg.knee = v,
        10 => r.mass_kg.ankle = v,
        11 => l.hip_roll[i / 32 % 2] = v,
        12 => l.hip_pitch[i / 32 % 2] = v,
        13 => l.knee[i / 32 % 2] = v,
        14 => l.ankle_pitch[i / 32 % 2] = v,
        15 => l.ankle_roll[i / 32 % 2] = v,
        16 => t.dt_s = v,
        17 => t.single_support_s = v,
        18 => t.double_support_s = v,
        19 => t.start_s = v,
        20 => t.end_s = v,
        21 => t.step_height_m = v,
        22 => t.export_period_s = v,
        23 => c.qe = v,
        24 => c.r = v,
        25 => c.preview_s = v,
        26 => c.lead_s = v,
        27 => p.verify.min_margin_m = v,
        28 => p.footprints[i / 32 % n].x_m = v,
        29 => p.footprints[i / 32 % n].y_m = v,
        30 => p.footprints[i / 32 % n].single_support_s = Some(v),
        _ => p.footprints[i / 32 % n].double_support_s = Some(v),
    }
}

#[test]
fn random_plans_give_a_finite_walk_or_a_typed_error() {
    run_property(
        "random plans",
        CASES_PLANS,
        MIN_ACCEPTED_PLANS,
        arb_plan(),
        |p| accepted(zmpwalk::plan(&p)),
    );
}

/// The random plans on a robot with hip yaw, each footprint turned: mostly within ±0.5 rad,
/// sometimes anywhere (beyond ±π, which is refused), and the hip yaw's limits random too.
#[test]
fn random_turning_plans_give_a_finite_walk_or_a_typed_error() {
    let yaws = proptest::collection::vec(mostly(-0.5..0.5, -3.3..3.3), 6);
    run_property(
        "random turning plans",
        CASES_TURNING,
        MIN_ACCEPTED_TURNING,
        (arb_plan(), yaws, 0.05..1.5f64),
        |(mut p, yaws, limit)| {
            p.robot.hip_yaw = true;
            p.robot.joint_limits_rad.hip_yaw = [-limit, limit];
            for (f, yaw) in p.footprints.iter_mut().zip(yaws) {
                f.yaw_rad = yaw;
            }
            accepted(zmpwalk::plan(&p))
        },
    );
}

#[test]
fn extreme_numbers_give_a_finite_walk_or_a_typed_error() {
    let edits = proptest::collection::vec((any::<usize>(), special()), 1..4);
    run_property(
        "extreme numbers",
        CASES_EXTREME,
        MIN_ACCEPTED_EXTREME,
        (arb_plan(), edits),
        |(mut p, edits)| {
            for (i, v) in edits {
                set_number(&mut p, i, v);
            }
            accepted(zmpwalk::plan(&p))
        },
    );
}

/// JSON tokens to splice into a plan's text.
const TOKENS: [&str; 18] = [
    r#""a\nb""#,
    r#"{"k\u0000": 1}"#,
    "1e999",
    "-1e999",
    "1e308",
    "-1e308",
    "0",
    "-0",
    "null",
    "\"x\"",
    "[]",
    "{}",
    "true",
    "5e-324",
    "123456789012345678901234567890",
    "-1",
    "[0.1, 0.2]",
    "{\"side\": \"left\"}",
];

/// Cuts, splices and number swaps applied to a plan's JSON text.
fn mangle(mut text: String, edits: Vec<(usize, usize, usize, usize)>) -> String {
    for (kind, at, len, token) in edits {
        let at = at % (text.len() + 1);
        let end = (at + len % 12).min(text.len());
        // Cut only on character boundaries (the JSON is ASCII, but stay general).
        if !text.is_char_boundary(at) || !text.is_char_boundary(end) {
            continue;
        }
        match kind {
            0 => text.truncate(at),
            1 => text.replace_range(at..end, ""),
            2 => text.replace_range(at..end, TOKENS[token]),
            _ => {
                // (most edits) Replace the number at or after `at` by a token.
                if let Some(off) = text[at..].find(|c: char| c.is_ascii_digit()) {
                    let start = at + off;
                    let stop = text[start..]
                        .find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
                        .map_or(text.len(), |o| start + o);
                    text.replace_range(start..stop, TOKENS[token]);
                }
            }
        }
    }
    text
}

#[test]
fn mangled_json_gives_a_finite_walk_or_a_typed_error() {
    let edits = proptest::collection::vec(
        (
            0usize..8,
            any::<usize>(),
            any::<usize>(),
            0usize..TOKENS.len(),
        ),
        1..4,
    );
    run_property(
        "mangled JSON",
        CASES_JSON,
        MIN_ACCEPTED_JSON,
        (arb_plan(), edits),
        |(p, edits)| match Plan::from_json(&mangle(p.to_json(), edits)) {
            Ok(plan) => accepted(zmpwalk::plan(&plan)),
            Err(e) => {
                check_error(&e);
                false
            }
        },
    );
}

#[test]
fn frontier_of_random_plans_is_finite_or_a_typed_error() {
    run_property(
        "frontier",
        CASES_FRONTIER,
        MIN_ACCEPTED_FRONTIER,
        (arb_plan(), (0.02..0.3f64, 0.05..0.8f64)),
        |(p, (slowest_s, span_s))| {
            let bracket = Bracket::new(slowest_s, slowest_s + span_s).unwrap();
            match frontier::frontier(&p, bracket, |_, _| {}) {
                Ok(rows) => {
                    assert_eq!(rows.len(), 3);
                    let json = serde_json::to_value(&rows).unwrap();
                    assert_no_null(&json, "frontier", &["faster_unstable"]);
                    true
                }
                Err(e) => {
                    check_error(&e);
                    false
                }
            }
        },
    );
}

// --- Regressions: what the property tests found, each now a typed error -----------------------

#[test]
fn regression_huge_mass_is_refused_not_a_nan_zmp() {
    // Found by the mangled-JSON property: a mass of 1e308 made m·g infinite and the
    // multi-mass ZMP NaN.
    let e = Plan::from_json(r#"{"robot": {"mass_kg": {"pelvis": 1e308}}}"#).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::OutOfRange {
            field: "robot.mass_kg.pelvis".into(),
            value: 1e308,
            min: 0.0,
            max: MAX_MASS_KG
        })
    );
    let e = Plan::from_json(r#"{"robot": {"mass_kg": {"knee": 1e7}}}"#).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::OutOfRange { ref field, .. }) if field == "robot.mass_kg.knee"),
        "{e}"
    );
}

#[test]
fn regression_huge_sole_is_refused_not_an_infinite_margin() {
    // Found by the extreme-numbers property: a 1.4e222 m sole squared to infinity in the
    // support polygon's signed distance.
    let mut p = Plan::default();
    p.robot.foot_length_m = 1.4198114756669542e222;
    let e = zmpwalk::plan(&p).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::OutOfRange {
            field: "robot.foot_length_m".into(),
            value: 1.4198114756669542e222,
            min: 0.0,
            max: MAX_LENGTH_M
        })
    );
}

#[test]
fn step_height_beyond_the_length_limit() {
    let e = Plan::from_json(r#"{"timing": {"step_height_m": 1000}}"#).unwrap_err();
    assert!(
        matches!(e, PlanError::Input(InputError::OutOfRange { ref field, max, .. }) if field == "timing.step_height_m" && max == MAX_LENGTH_M),
        "{e}"
    );
}

#[test]
fn footprint_beyond_the_coordinate_limit() {
    let mut p = Plan::default();
    p.footprints[4].x_m = -2e6;
    let e = zmpwalk::plan(&p).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::OutOfRange {
            field: "footprints[4].x_m".into(),
            value: -2e6,
            min: -MAX_COORDINATE_M,
            max: MAX_COORDINATE_M
        })
    );
}

#[test]
fn regression_control_characters_in_a_key_stay_escaped_on_one_line() {
    // Found by the fuzz target: an unknown key "fo\n" (JSON escape) put a newline into the
    // message that the CLI prints as one line.
    let e = Plan::from_json(r#"{"fo\n": 1}"#).unwrap_err();
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "{msg}");
    assert!(
        msg.contains(r"`fo\n`") && msg.contains("unknown field"),
        "{msg}"
    );
    // The same for a wrong format string.
    let e = Plan::from_json(r#"{"format": "zmpwalk-plan/1\n"}"#).unwrap_err();
    assert_eq!(
        e,
        PlanError::Input(InputError::Format {
            expected: "zmpwalk-plan/1",
            found: "zmpwalk-plan/1\n".into()
        })
    );
    assert!(!e.to_string().contains('\n'), "{e}");
}
