//! Inverse dynamics ([`zmpwalk::dynamics`]): a static pose against a hand calculation, the
//! power balance over a whole walk, and the swing leg's torques without masses.

use zmpwalk::com::GRAVITY_M_S2;
use zmpwalk::dynamics::{Body, joint_loads};
use zmpwalk::footsteps::Support;
use zmpwalk::kinematics::{Joints, Leg, PerJoint};
use zmpwalk::pose::Pose;
use zmpwalk::robot::Masses;
use zmpwalk::servo::Preset;
use zmpwalk::{Plan, Walk};

/// The robot without hip yaw.
const TEN: Joints = Joints { hip_yaw: false };

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// A pose with the pelvis at `pelvis` and the ankles at `ankles`, legs solved by the IK.
fn pose(leg: &Leg, pelvis: [f64; 3], half_width_m: f64, ankles: [[f64; 3]; 2]) -> Pose {
    let mut p = Pose::new(TEN);
    for (i, ankle) in ankles.into_iter().enumerate() {
        let hip = [
            pelvis[0],
            pelvis[1] + if i == 1 { half_width_m } else { -half_width_m },
            pelvis[2],
        ];
        let s = leg.ik(sub(ankle, hip)).unwrap();
        let q = s.angles().as_array();
        p.joints[5 * i..5 * i + 5].copy_from_slice(&q);
        p.hip[i] = hip;
        p.knee[i] = [hip[0] + s.knee[0], hip[1] + s.knee[1], hip[2] + s.knee[2]];
        p.ankle[i] = ankle;
    }
    p
}

/// Axis of each joint of leg `i` (rolls +x, pitches R_x(hip_roll)·ŷ) and its point.
fn axes(p: &Pose, i: usize) -> [([f64; 3], [f64; 3]); 5] {
    let (s, c) = libm::sincos(p.joints[5 * i]);
    let (x, y) = ([1.0, 0.0, 0.0], [0.0, c, s]);
    [
        (x, p.hip[i]),
        (y, p.hip[i]),
        (y, p.knee[i]),
        (y, p.ankle[i]),
        (x, p.ankle[i]),
    ]
}

#[test]
fn static_single_support_matches_the_hand_calculation() {
    // Standing still on the right foot (three equal samples: no velocity, no acceleration),
    // the left foot lifted. Pelvis 1 kg, legs massless: by hand, with the right leg's hip roll
    // r = atan2(0.04, 0.17) (hip (0.02, −0.08, 0.2) above the ankle (0, −0.04, 0.03)):
    //   ankle pitch  τ = cos r · m·g·(x_pelvis − x_ankle) = 0.973417 · 9.81 · 0.02 N·m
    //   ankle roll   τ = −m·g·(y_pelvis − y_ankle) = 0
    //   hip roll     τ = −m·g·(y_pelvis − y_hip)  = −9.81 · 0.04 N·m
    //   hip pitch    τ = cos r · m·g·(x_pelvis − x_hip) = 0
    //   knee         τ = cos r · m·g·(x_pelvis − x_knee)
    // (the torque on the foot-side link: the body leaning forward of the ankle needs +y on
    // the foot). The swing leg carries nothing.
    let leg = Leg {
        shank_m: 0.1,
        thigh_m: 0.1,
    };
    let pelvis = [0.02, -0.04, 0.2];
    let p = pose(&leg, pelvis, 0.04, [[0.0, -0.04, 0.03], [0.03, 0.05, 0.05]]);
    let masses = Masses {
        pelvis: 1.0,
        hip: 0.0,
        knee: 0.0,
        ankle: 0.0,
    };
    let loads = joint_loads(&Body {
        dt_s: 0.01,
        mass_kg: &masses,
        pelvis_m: &[pelvis; 3],
        poses: &[p; 3],
        contacts: &[[Some([0.0, -0.04]), None]; 3],
        joints: TEN,
        rotor_inertia_kg_m2: &PerJoint::splat(TEN, 0.05),
    });
    let g = GRAVITY_M_S2;
    let cos_r = libm::cos(libm::atan2(0.04, 0.17));
    assert!((cos_r - 0.973417).abs() < 1e-6);
    let knee_x = p.knee[0][0];
    assert!(
        knee_x > 0.02,
        "the knee points forward of the pelvis: {knee_x}"
    );
    let hand = [
        -g * 0.04,
        0.0,
        cos_r * g * (0.02 - knee_x),
        cos_r * g * 0.02,
        0.0,
    ];
    for k in 0..3 {
        let tau = &loads.torque_nm[k];
        for j in 0..5 {
            // Rounding of sums of a few terms of 0.1 N·m.
            assert!(
                (tau[j] - hand[j]).abs() < 1e-12,
                "sample {k} joint {j}: {} vs {}",
                tau[j],
                hand[j]
            );
            assert_eq!(tau[5 + j], 0.0, "swing leg joint {j}");
        }
        assert_eq!(*loads.speed_rad_s[k], [0.0; 10]);
    }
    assert!((hand[3] - 0.190984).abs() < 1e-6 && (hand[0] + 0.3924).abs() < 1e-12);
}

#[test]
fn static_poses_with_leg_masses_match_the_weights_above_each_joint() {
    // Any static pose, in single or double support: the servo of joint j holds the weights of
    // the body side (everything on the pelvis side of the cut) about its axis,
    //   τ_j = a_j · Σ_{body side} (rᵢ − p_j) × mᵢ·g⃗,
    // which the dynamics computes from the other side (the foot-side masses and the foot's
    // share of the ground reaction at the ZMP). The swing leg holds its own masses:
    //   τ_j = −a_j · Σ_{foot side} (rᵢ − p_j) × mᵢ·g⃗.
    let leg = Leg {
        shank_m: 0.1,
        thigh_m: 0.1,
    };
    let masses = Masses {
        pelvis: 1.2,
        hip: 0.1,
        knee: 0.07,
        ankle: 0.05,
    };
    let pelvis = [0.01, -0.015, 0.19];
    let ankles = [[0.0, -0.04, 0.03], [0.05, 0.04, 0.03]];
    let p = pose(&leg, pelvis, 0.04, ankles);
    let points = |p: &Pose| -> Vec<([f64; 3], f64, usize, usize)> {
        // (position, mass, leg, index along the leg: 0 hip, 1 knee, 2 ankle); the pelvis is
        // leg 2.
        let mut v = vec![(pelvis, masses.pelvis, 2, 0)];
        for i in 0..2 {
            v.push((p.hip[i], masses.hip, i, 0));
            v.push((p.knee[i], masses.knee, i, 1));
            v.push((p.ankle[i], masses.ankle, i, 2));
        }
        v
    };
    let weight = |m: f64| [0.0, 0.0, -m * GRAVITY_M_S2];
    // Joint j of a leg cuts off the points beyond it: hips (0, 1) → knee and ankle; knee → ankle.
    let beyond = |j: usize| match j {
        0 | 1 => 1,
        2 => 2,
        _ => 3,
    };
    for contacts in [
        [Some([0.0, -0.04]), Some([0.05, 0.04])],
        [Some([0.0, -0.04]), None],
    ] {
        let mut p = p;
        if contacts[1].is_none() {
            // Lift the left foot.
            p = pose(&leg, pelvis, 0.04, [ankles[0], [0.04, 0.045, 0.05]]);
        }
        let loads = joint_loads(&Body {
            dt_s: 0.005,
            mass_kg: &masses,
            pelvis_m: &[pelvis; 3],
            poses: &[p; 3],
            contacts: &[contacts; 3],
            joints: TEN,
            rotor_inertia_kg_m2: &PerJoint::splat(TEN, 0.0),
        });
        for i in 0..2 {
            for (j, (axis, at)) in axes(&p, i).into_iter().enumerate() {
                let on_foot_side = |&(_, _, l, along): &([f64; 3], f64, usize, usize)| {
                    l == i && along >= beyond(j)
                };
                let moment = |foot_side: bool| {
                    points(&p)
                        .into_iter()
                        .filter(|pt| on_foot_side(pt) == foot_side)
                        .map(|(r, m, ..)| cross(sub(r, at), weight(m)))
                        .fold([0.0; 3], |s, m| [s[0] + m[0], s[1] + m[1], s[2] + m[2]])
                };
                let dot = |m: [f64; 3]| axis[0] * m[0] + axis[1] * m[1] + axis[2] * m[2];
                let expected = if contacts[i].is_some() {
                    dot(moment(false))
                } else {
                    -dot(moment(true))
                };
                let tau = loads.torque_nm[1][5 * i + j];
                // In double support the split between the feet is a choice (the closed loop
                // through the ground), so only single support has one answer per joint.
                if contacts.iter().all(Option::is_some) {
                    continue;
                }
                assert!(
                    (tau - expected).abs() < 1e-12,
                    "leg {i} joint {j}: {tau} vs {expected}"
                );
            }
        }
    }
}

/// The default walk's pieces the balance needs.
fn energy_terms(walk: &Walk) -> (Vec<f64>, Vec<f64>) {
    let plan = &walk.plan;
    let dt = plan.timing.dt_s;
    let m = &plan.robot.mass_kg;
    let zc = plan.robot.com_height_m;
    let inertia = plan
        .robot
        .servo
        .params(plan.robot.joints())
        .map(|p| p.rotor_inertia_kg_m2);
    let n = walk.poses.len();
    let at = |k: usize| -> Vec<([f64; 3], f64)> {
        let p = &walk.poses[k];
        let mut v = vec![([walk.com[0].com[k], walk.com[1].com[k], zc], m.pelvis)];
        for i in 0..2 {
            v.extend([
                (p.hip[i], m.hip),
                (p.knee[i], m.knee),
                (p.ankle[i], m.ankle),
            ]);
        }
        v
    };
    // Velocities by the dynamics' central differences (at rest before the first sample, the
    // last sample takes the one before's).
    let stencil = |k: usize| {
        let c = if k + 1 == n { k - 1 } else { k };
        (c.saturating_sub(1), c + 1)
    };
    let mut energy = Vec::with_capacity(n);
    let mut power = Vec::with_capacity(n);
    for k in 0..n {
        let (a, b) = stencil(k);
        let (pa, pb) = (at(a), at(b));
        let mut e = 0.0;
        for (i, (r, mass)) in at(k).into_iter().enumerate() {
            let v = [0, 1, 2].map(|d| (pb[i].0[d] - pa[i].0[d]) / (2.0 * dt));
            e +=
                0.5 * mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + mass * GRAVITY_M_S2 * r[2];
        }
        let q = &walk.loads.speed_rad_s[k];
        for j in 0..q.len() {
            e += 0.5 * inertia[j] * q[j] * q[j];
        }
        energy.push(e);
        power.push(
            (0..q.len())
                .map(|j| walk.loads.torque_nm[k][j] * q[j])
                .sum(),
        );
    }
    (energy, power)
}

#[test]
fn power_balance_over_the_whole_default_walk() {
    // Σ τ·q̇ (the servos' power, rotor inertia included) plus the ground's power equals the
    // rate of change of the masses' kinetic and potential energy and the rotors' kinetic
    // energy. The feet on the ground do not move (asserted below: within each phase; a foot
    // lands with zero velocity, swing.rs), so the ground does no work.
    let mut plan = Plan::default();
    plan.robot.servo.preset = Preset::DynamixelXm430W350;
    let walk = zmpwalk::plan(&plan).unwrap();
    for (k, &phase) in walk.phase.iter().enumerate().skip(1) {
        if walk.phase[k - 1] != phase {
            continue;
        }
        let (a, b) = walk.timeline.phases[phase].support.contacts();
        for f in std::iter::once(a).chain(b) {
            let i = usize::from(walk.plan.footprints[f].side == zmpwalk::footsteps::Side::Left);
            assert_eq!(
                walk.poses[k].ankle[i],
                walk.poses[k - 1].ankle[i],
                "foot {f} moves at {k}"
            );
        }
    }
    let (energy, power) = energy_terms(&walk);
    let dt = walk.plan.timing.dt_s;
    let n = energy.len();
    let peak = power.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let mut worst = 0.0f64;
    for k in 1..n - 2 {
        let rate = (energy[k + 1] - energy[k - 1]) / (2.0 * dt);
        worst = worst.max((power[k] - rate).abs());
    }
    println!("peak |Σ τ·q̇| {peak:.4} W, largest |Σ τ·q̇ − dE/dt| {worst:.6} W");
    // Velocities, accelerations and the rate are central differences: each is exact to
    // O(dt²) for the smooth walk, so the balance holds to a few % of the peak power at
    // dt = 5 ms: measured 0.0042 W of a peak 0.65 W (0.65 %, the printed line); 2 % leaves
    // room for other walks' settings.
    assert!(worst < 0.02 * peak, "{worst} W of {peak} W");
    // Over the whole walk (rest to rest) the work of the servos is the change of potential
    // energy, zero on flat ground: ∫ Σ τ·q̇ dt is small against ∫ |Σ τ·q̇| dt (measured
    // 5e-6 J of 1.2 J).
    let work: f64 = power.iter().map(|p| p * dt).sum();
    let gross: f64 = power.iter().map(|p| p.abs() * dt).sum();
    println!("net work {work:.6} J of {gross:.4} J gross");
    assert!(work.abs() < 1e-3 * gross, "{work} J of {gross} J");
}

#[test]
fn swing_leg_torques_vanish_without_leg_masses_and_rotor_inertia() {
    let mut plan = Plan::default();
    plan.robot.mass_kg = Masses {
        pelvis: 1.4,
        hip: 0.0,
        knee: 0.0,
        ankle: 0.0,
    };
    plan.robot.servo.preset = Preset::Ideal;
    let walk = zmpwalk::plan(&plan).unwrap();
    let mut swings = 0;
    for (k, &phase) in walk.phase.iter().enumerate() {
        if let Support::Single { stance, .. } = walk.timeline.phases[phase].support {
            let swing =
                usize::from(walk.plan.footprints[stance].side == zmpwalk::footsteps::Side::Right);
            for j in 0..5 {
                assert_eq!(
                    walk.loads.torque_nm[k][5 * swing + j],
                    0.0,
                    "sample {k} joint {j}"
                );
            }
            swings += 1;
        }
    }
    assert!(swings > 500, "{swings} single-support samples");
    // And the stance leg does carry the pelvis.
    assert!(
        walk.verification
            .servo
            .peak_torque_nm
            .iter()
            .any(|&t| t > 0.1)
    );
}
