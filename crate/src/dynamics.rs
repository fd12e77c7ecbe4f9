//! Inverse dynamics of the point-mass robot: the torque and the speed of every joint at every
//! sample.
//!
//! The masses are those of [`crate::verify`]: the pelvis, and a point at each hip, knee and
//! ankle joint (the links and feet are massless). With g⃗ = (0, 0, −g), each point i of mass mᵢ at
//! rᵢ needs the force `fᵢ = mᵢ(r̈ᵢ − g⃗)` (gravity and inertia together); accelerations are the
//! central second differences of [`crate::verify`], so the ground reaction below has its
//! multi-mass ZMP.
//!
//! **Ground reaction.** The feet are flat and do not move, so the ground's wrench on the robot is
//! the total `F = Σ fᵢ`, with the moment `M_p = Σ (rᵢ − p) × fᵢ` about the multi-mass ZMP p on
//! the ground (horizontal components zero by the ZMP's definition; the vertical one is the free
//! moment the soles' friction gives). If `F_z ≤ 0` there is no ZMP (the verdict fails with
//! `lift_off`); p is then the pelvis's ground point, and `M_p` keeps its horizontal part.
//!
//! - Single support: the stance foot carries the whole wrench.
//! - Double support: the ZMP distribution ratio of Kajita et al., *Introduction to Humanoid
//!   Robotics* (Springer 2014, Sec. 3.6): p is projected onto the segment between the two foot
//!   centres `c_a`, `c_b` (clamped to it), `q = c_a + t·(c_b − c_a)`; foot a carries `(1 − t)` of
//!   the force and of `M_p`, foot b `t`, and each foot's centre of pressure is its centre moved by
//!   `p − q`. The two centres of pressure average to p with those weights, so the two feet
//!   together give exactly the wrench above, and each foot's vertical force has the sign of `F_z`.
//!
//! **Joint torques.** Cut the leg at a joint j at `p_j` with axis `a_j`. The foot side S (the
//! masses beyond the joint, and the foot's ground wrench `(F_foot, M_foot)` about p) moves as it
//! does only if the body side applies the moment
//!
//! ```text
//! M_j = Σ_{i∈S} (rᵢ − p_j) × fᵢ − (M_foot + (p − p_j) × F_foot)
//! τ_j = a_j · M_j + J_j · q̈_j
//! ```
//!
//! about `p_j`; the servo applies its component along the axis (the bearings carry the rest),
//! and also accelerates its own rotor (J_j at the output shaft, [`crate::servo`]). So `τ_j` is
//! the torque the joint's servo applies to the link on the foot side, about the joint's REP-103
//! axis: `τ_j·q̇_j` is the servo's mechanical power. Beyond the hip joints lie the knee and ankle
//! masses, beyond the knee the ankle mass, beyond the ankle joints only the foot (the hip mass
//! rides with the pelvis). The hip joints' axes meet at the hip joint, the ankle's at the ankle
//! joint ([`crate::kinematics`]).
//!
//! Axes without hip yaw (torso upright, feet flat): the rolls turn about world +x, the pitches
//! and the knee about `R_x(hip_roll)·ŷ = (0, cos r, sin r)`. With hip yaw, for the pelvis at
//! heading ψ and the leg's angles (yaw y, roll r, pitch p, knee k, ankle pitch a), with
//! `φ = ψ + y` and `β = p + k + a`:
//!
//! ```text
//! hip yaw                       the pelvis's z = world +z (the pelvis is upright)
//! hip roll                      R_z(φ)·x̂ = (cos φ, sin φ, 0)
//! hip pitch, knee, ankle pitch  R_z(φ)·R_x(r)·ŷ = (−sin φ·cos r, cos φ·cos r, sin r)
//! ankle roll                    R_z(φ)·R_x(r)·R_y(β)·x̂           (the sole's x for a flat foot)
//! ```
//!
//! The pelvis's turning adds no torque of its own: the masses are points, and the hips' two
//! move with it ([`crate::pose`]).
//!
//! **Speeds.** `q̇_k = (q_{k+1} − q_{k−1})/(2·dt)` and `q̈_k` the second difference, with the
//! same ends as the accelerations: at rest before the first sample, and the last sample takes
//! the differences of the one before.

use crate::com::GRAVITY_M_S2;
use crate::kinematics::{Joints, MAX_JOINTS, PerJoint};
use crate::pose::Pose;
use crate::robot::Masses;

/// What the inverse dynamics needs of a walk, per sample.
#[derive(Debug, Clone, Copy)]
pub struct Body<'a> {
    /// Sample period \[s\].
    pub dt_s: f64,
    pub mass_kg: &'a Masses,
    /// Pelvis centre \[m\].
    pub pelvis_m: &'a [[f64; 3]],
    /// Joint angles and the hip, knee and ankle points.
    pub poses: &'a [Pose],
    /// `[right, left]`: the ground point (footprint centre, z = 0) of each foot on the ground,
    /// `None` for a swinging foot \[m\].
    pub contacts: &'a [[Option<[f64; 2]>; 2]],
    /// The robot's joints (with or without hip yaw).
    pub joints: Joints,
    /// J of each joint's servo at the output shaft, [`Joints::names`] order \[kg·m²\].
    pub rotor_inertia_kg_m2: &'a PerJoint<f64>,
}

/// Torque and speed of every joint per sample, in [`Joints::names`] order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Loads {
    /// τ: the torque the servo applies to the link on the foot side, about the joint's REP-103
    /// axis \[N·m\].
    pub torque_nm: Vec<PerJoint<f64>>,
    /// q̇ \[rad/s\].
    pub speed_rad_s: Vec<PerJoint<f64>>,
}

/// The three samples of the difference stencil at sample `k` of `n`: `[k−1, k, k+1]`, the
/// first repeated at the start (at rest before it) and centred on `n − 2` at the end.
fn stencil(k: usize, n: usize) -> [usize; 3] {
    let c = if k + 1 == n && n >= 2 { k - 1 } else { k };
    [c.saturating_sub(1), c, (c + 1).min(n - 1)]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(s: f64, a: [f64; 3]) -> [f64; 3] {
    [s * a[0], s * a[1], s * a[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `fᵢ = mᵢ(r̈ᵢ − g⃗)` of a point of `mass` \[kg\] at the positions `r` of the difference
/// stencil \[m\].
#[inline]
fn point_force(mass: f64, r: [[f64; 3]; 3], inv_dt2: f64) -> [f64; 3] {
    let acc = |d: usize| (r[2][d] - 2.0 * r[1][d] + r[0][d]) * inv_dt2;
    [mass * acc(0), mass * acc(1), mass * (acc(2) + GRAVITY_M_S2)]
}

/// Pipeline stage: every joint's torque and speed at every sample (module doc).
pub fn joint_loads(body: &Body) -> Loads {
    let n = body.poses.len();
    let dt = body.dt_s;
    let inv_dt2 = 1.0 / (dt * dt);
    let inv_2dt = 0.5 / dt;
    let m = body.mass_kg;
    let mut loads = Loads {
        torque_nm: Vec::with_capacity(n),
        speed_rad_s: Vec::with_capacity(n),
    };
    for k in 0..n {
        let [a, b, c] = stencil(k, n);
        let (pa, pb, pn) = (&body.poses[a], &body.poses[b], &body.poses[c]);
        let pc = &body.poses[k];
        let pelvis = body.pelvis_m;
        let pelvis_force = point_force(m.pelvis, [pelvis[a], pelvis[b], pelvis[c]], inv_dt2);
        let legs: [[([f64; 3], [f64; 3]); 3]; 2] = [0, 1].map(|i| {
            [
                (
                    pc.hip[i],
                    point_force(m.hip, [pa.hip[i], pb.hip[i], pn.hip[i]], inv_dt2),
                ),
                (
                    pc.knee[i],
                    point_force(m.knee, [pa.knee[i], pb.knee[i], pn.knee[i]], inv_dt2),
                ),
                (
                    pc.ankle[i],
                    point_force(m.ankle, [pa.ankle[i], pb.ankle[i], pn.ankle[i]], inv_dt2),
                ),
            ]
        });
        // The total wrench about the pelvis (local coordinates: footprints may lie far from
        // the origin), then the ZMP p and the moment about it.
        let centre = pelvis[k];
        let mut total_force = pelvis_force;
        let mut total_moment = [0.0; 3];
        for &(r, f) in legs.as_flattened() {
            total_force = add(total_force, f);
            total_moment = add(total_moment, cross(sub(r, centre), f));
        }
        let [fx, fy, fz] = total_force;
        let zmp = if fz > 0.0 {
            [
                centre[0] - (total_moment[1] + centre[2] * fx) / fz,
                centre[1] - (centre[2] * fy - total_moment[0]) / fz,
                0.0,
            ]
        } else {
            [centre[0], centre[1], 0.0]
        };
        let zmp_moment = add(total_moment, cross(sub(centre, zmp), total_force));
        // Each foot's share of the wrench, as (force, moment about p).
        let contacts = body.contacts[k];
        let ground = |c: [f64; 2]| [c[0], c[1], 0.0];
        let feet: [([f64; 3], [f64; 3]); 2] = match contacts {
            [Some(ca), Some(cb)] => {
                let (ca, cb) = (ground(ca), ground(cb));
                let e = sub(cb, ca);
                let t = (dot(sub(zmp, ca), e) / dot(e, e)).clamp(0.0, 1.0);
                let q = add(ca, scale(t, e));
                let share = |w: f64, c: [f64; 3]| {
                    let f = scale(w, total_force);
                    (f, add(cross(sub(c, q), f), scale(w, zmp_moment)))
                };
                [share(1.0 - t, ca), share(t, cb)]
            }
            [Some(_), None] => [(total_force, zmp_moment), ([0.0; 3], [0.0; 3])],
            [None, Some(_)] => [([0.0; 3], [0.0; 3]), (total_force, zmp_moment)],
            [None, None] => [([0.0; 3], [0.0; 3]); 2],
        };
        // The legs' torques from the moments, `per_leg` a leg, then the rotors' and the speeds
        // over the whole fixed arrays (the values past the joints stand for none).
        let per_leg = body.joints.per_leg();
        let mut link = [0.0; MAX_JOINTS];
        for i in 0..2 {
            let (foot_force, foot_moment) = feet[i];
            let [(hip_p, _), (knee_p, knee_f), (ankle_p, ankle_f)] = legs[i];
            // Moment the body side applies about p_j, given the masses beyond the joint.
            let joint_moment = |p_j: [f64; 3], beyond: &[([f64; 3], [f64; 3])]| {
                let mut mo = scale(-1.0, add(foot_moment, cross(sub(zmp, p_j), foot_force)));
                for &(r, f) in beyond {
                    mo = add(mo, cross(sub(r, p_j), f));
                }
                mo
            };
            let at_hip = joint_moment(hip_p, &[(knee_p, knee_f), (ankle_p, ankle_f)]);
            let at_knee = joint_moment(knee_p, &[(ankle_p, ankle_f)]);
            let at_ankle = joint_moment(ankle_p, &[]);
            let q = &pc.joints.padded()[per_leg * i..];
            let leg = &mut link[per_leg * i..];
            if body.joints.hip_yaw {
                let (sf, cf) = libm::sincos(pc.pelvis_yaw_rad + q[0]);
                let (sr, cr) = libm::sincos(q[1]);
                let (sb, cb) = libm::sincos(q[2] + q[3] + q[4]);
                let roll_axis = [cf, sf, 0.0];
                let pitch_axis = [-sf * cr, cf * cr, sr];
                // R_x(r)·R_y(β)·x̂, then turned by φ.
                let (vx, vy, vz) = (cb, sr * sb, -cr * sb);
                let ankle_roll_axis = [cf * vx - sf * vy, sf * vx + cf * vy, vz];
                leg[..6].copy_from_slice(&[
                    at_hip[2],
                    dot(roll_axis, at_hip),
                    dot(pitch_axis, at_hip),
                    dot(pitch_axis, at_knee),
                    dot(pitch_axis, at_ankle),
                    dot(ankle_roll_axis, at_ankle),
                ]);
            } else {
                let (s, co) = libm::sincos(q[0]);
                let x_axis = [1.0, 0.0, 0.0];
                let y_axis = [0.0, co, s];
                leg[..5].copy_from_slice(&[
                    dot(x_axis, at_hip),
                    dot(y_axis, at_hip),
                    dot(y_axis, at_knee),
                    dot(y_axis, at_ankle),
                    dot(x_axis, at_ankle),
                ]);
            }
        }
        let (q_prev, q_here, q_next) = (pa.joints.padded(), pb.joints.padded(), pn.joints.padded());
        let inertia = body.rotor_inertia_kg_m2.padded();
        let mut torque = [0.0; MAX_JOINTS];
        let mut speed = [0.0; MAX_JOINTS];
        for j in 0..MAX_JOINTS {
            let qdd = (q_next[j] - 2.0 * q_here[j] + q_prev[j]) * inv_dt2;
            torque[j] = link[j] + inertia[j] * qdd;
            speed[j] = (q_next[j] - q_prev[j]) * inv_2dt;
        }
        let (torque, speed) = (
            PerJoint::from_padded(body.joints, torque),
            PerJoint::from_padded(body.joints, speed),
        );
        loads.torque_nm.push(torque);
        loads.speed_rad_s.push(speed);
    }
    loads
}
