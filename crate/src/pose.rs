//! Pipeline stage after the swing feet: the robot's pose at every sample by closed-form IK of
//! both legs ([`crate::kinematics`], Huy et al. 2013 Sec. 4: the pelvis at the COM path at
//! height zc, the torso upright, the feet flat), the exported rows checked by forward
//! kinematics.
//!
//! With hip yaw the pelvis turns with the feet: its heading is the mean of the two soles'
//! headings, `ψ_pelvis = (ψ_right + ψ_left)/2` (the stance foot's constant, the swing foot's
//! blended with zero yaw rate at lift-off and touch-down, [`crate::swing`]), so it turns smoothly
//! and each hip yaw stays half the soles' difference. The hips are `R_z(ψ_pelvis)·(0, ±l3/2, 0)`
//! from the pelvis centre, and each leg is solved in the pelvis frame for its ankle and its
//! sole's heading (Kajita's 6-DOF solution, [`crate::kinematics::Leg::ik_6dof`]).

use crate::com::ComAxis;
use crate::error::{PlanError, WalkError};
use crate::footsteps::Side;
use crate::kinematics::{Joints, Leg, OutOfReach, PerJoint, rot_z};
use crate::plan::Plan;
use crate::robot::Robot;
use crate::swing::Ankle;
use libm::sincos;

/// The robot's configuration at one sample, world frame \[m\] / \[rad\]. Per-leg arrays are
/// `[right, left]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The joint angles in [`crate::kinematics::Joints::names`] order \[rad\].
    pub joints: PerJoint<f64>,
    /// The pelvis's heading about +z \[rad\]: 0 without hip yaw, else the mean of the soles'.
    pub pelvis_yaw_rad: f64,
    pub hip: [[f64; 3]; 2],
    /// Knees as the IK places them ([`crate::kinematics::LegSolution`]).
    pub knee: [[f64; 3]; 2],
    /// Ankles at their targets ([`crate::swing::ankle_targets`]).
    pub ankle: [[f64; 3]; 2],
    /// Each sole's heading about +z \[rad\] (continuous over the walk; 0 without hip yaw).
    pub foot_yaw_rad: [f64; 2],
}

impl Pose {
    /// Every angle and point 0, for `joints`.
    pub fn new(joints: Joints) -> Pose {
        Pose {
            joints: PerJoint::splat(joints, 0.0),
            pelvis_yaw_rad: 0.0,
            hip: [[0.0; 3]; 2],
            knee: [[0.0; 3]; 2],
            ankle: [[0.0; 3]; 2],
            foot_yaw_rad: [0.0; 2],
        }
    }
}

/// What [`solve_poses`] returns: the poses and the largest FK errors over the exported rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    pub poses: Vec<Pose>,
    /// Largest distance between a target ankle and the ankle FK puts at the angles \[m\].
    pub fk_max_error_m: f64,
    /// With hip yaw: the largest angle between a target sole orientation and FK's \[rad\].
    pub fk_max_sole_error_rad: Option<f64>,
}

/// Pipeline stage: both legs' joint angles at every sample by closed-form IK. The pelvis is at
/// the COM path at height zc, the hips `hip_width_m / 2` to either side, the ankles at `ankles`
/// (from [`crate::swing::ankle_targets`]). The rows of the joint table (every `export_stride`-th
/// sample) are checked by forward kinematics from their angles. A target out of reach or an
/// angle outside its limit is a [`PlanError`]; reach is checked over the whole walk first, then
/// the limits.
pub fn solve_poses(
    plan: &Plan,
    t_s: &[f64],
    com: &[ComAxis; 2],
    ankles: &[[Ankle; 2]],
) -> Result<Solved, PlanError> {
    if plan.robot.hip_yaw {
        solve_poses_6dof(plan, t_s, com, ankles)
    } else {
        solve_poses_5dof(plan, t_s, com, ankles)
    }
}

/// The leg of `robot`.
fn leg(robot: &Robot) -> Leg {
    Leg {
        shank_m: robot.shank_m,
        thigh_m: robot.thigh_m,
    }
}

/// The error of a leg that cannot reach its ankle at sample `k`: at t = 0 with the hips
/// `height_m` above the ankles and that height out of reach, the robot cannot stand wherever
/// its feet are (its sizes are at fault, not a footprint).
fn reach_error(
    robot: &Robot,
    e: OutOfReach,
    k: usize,
    t_s: f64,
    height_m: f64,
    side: Side,
    ankle: &Ankle,
) -> PlanError {
    if k == 0 && !(e.min_m..=e.max_m).contains(&height_m) {
        return PlanError::Walk(WalkError::CannotStand {
            com_height_m: robot.com_height_m,
            ankle_height_m: ankle.position[2],
            thigh_m: robot.thigh_m,
            shank_m: robot.shank_m,
            height_m,
            min_m: e.min_m,
            max_m: e.max_m,
        });
    }
    PlanError::Walk(WalkError::Unreachable {
        footprint: ankle.footprint,
        side: side.name(),
        t_s,
        distance_m: e.distance_m,
        min_m: e.min_m,
        max_m: e.max_m,
    })
}

/// The error of a joint angle outside its limit `[lo, hi]`.
fn joint_limit(joint: &'static str, t_s: f64, value_rad: f64, [lo, hi]: [f64; 2]) -> PlanError {
    PlanError::Walk(WalkError::JointLimit {
        joint,
        t_s,
        value_rad,
        min_rad: lo,
        max_rad: hi,
    })
}

/// The 10-DOF legs, in two passes: the leg triangles (and so the hips, knees and ankles) of
/// every sample, then their angles, so that the inverse trigonometry of consecutive samples
/// overlaps.
fn solve_poses_5dof(
    plan: &Plan,
    t_s: &[f64],
    com: &[ComAxis; 2],
    ankles: &[[Ankle; 2]],
) -> Result<Solved, PlanError> {
    let robot = &plan.robot;
    let joints = robot.joints();
    let leg = leg(robot);
    let half = robot.hip_width_m / 2.0;
    let mut poses = Vec::with_capacity(t_s.len());
    // Two per sample, right leg first.
    let mut solutions = Vec::with_capacity(2 * t_s.len());
    for (k, targets) in ankles.iter().enumerate() {
        let mut pose = Pose::new(joints);
        for (i, (side, ankle)) in [Side::Right, Side::Left]
            .into_iter()
            .zip(targets)
            .enumerate()
        {
            let hip = [
                com[0].com[k],
                com[1].com[k] + if side == Side::Left { half } else { -half },
                robot.com_height_m,
            ];
            let [x, y, z] = ankle.position;
            let solution = leg
                .ik([x - hip[0], y - hip[1], z - hip[2]])
                .map_err(|e| reach_error(robot, e, k, t_s[k], hip[2] - z, side, ankle))?;
            let knee = solution.knee;
            pose.hip[i] = hip;
            pose.knee[i] = [hip[0] + knee[0], hip[1] + knee[1], hip[2] + knee[2]];
            pose.ankle[i] = ankle.position;
            solutions.push(solution);
        }
        poses.push(pose);
    }
    let limits = robot.joint_limits_rad.as_array();
    let limits = &limits[joints.absent()..];
    let names = joints.names();
    let stride = plan.export_stride();
    let mut fk_max_error_m: f64 = 0.0;
    for (k, (pose, solved)) in poses.iter_mut().zip(solutions.chunks_exact(2)).enumerate() {
        for (i, solution) in solved.iter().enumerate() {
            let q = solution.angles();
            for (j, (&value, &[lo, hi])) in q.as_array().iter().zip(limits).enumerate() {
                if !(lo..=hi).contains(&value) {
                    return Err(joint_limit(names[5 * i + j], t_s[k], value, [lo, hi]));
                }
                pose.joints[5 * i + j] = value;
            }
            if k % stride == 0 {
                let (hip, fk, target) = (pose.hip[i], leg.fk(&q).ankle, pose.ankle[i]);
                let e = |j: usize| hip[j] + fk[j] - target[j];
                let (ex, ey, ez) = (e(0), e(1), e(2));
                fk_max_error_m = fk_max_error_m.max((ex * ex + ey * ey + ez * ez).sqrt());
            }
        }
    }
    Ok(Solved {
        poses,
        fk_max_error_m,
        fk_max_sole_error_rad: None,
    })
}

/// The 12-DOF legs (module doc): the pelvis turned to the soles' mean heading, each leg solved
/// in its frame for the ankle and the flat sole at its heading.
fn solve_poses_6dof(
    plan: &Plan,
    t_s: &[f64],
    com: &[ComAxis; 2],
    ankles: &[[Ankle; 2]],
) -> Result<Solved, PlanError> {
    let robot = &plan.robot;
    let joints = robot.joints();
    let leg = leg(robot);
    let half = robot.hip_width_m / 2.0;
    let limits = robot.joint_limits_rad.as_array();
    let names = joints.names();
    let stride = plan.export_stride();
    let mut fk_max_error_m: f64 = 0.0;
    let mut fk_max_sole_error_rad: f64 = 0.0;
    let mut poses = Vec::with_capacity(t_s.len());
    for (k, targets) in ankles.iter().enumerate() {
        let foot_yaw_rad = [targets[0].yaw_rad, targets[1].yaw_rad];
        let pelvis_yaw_rad = 0.5 * (foot_yaw_rad[0] + foot_yaw_rad[1]);
        let (sp, cp) = sincos(pelvis_yaw_rad);
        let pelvis = [com[0].com[k], com[1].com[k], robot.com_height_m];
        let mut pose = Pose {
            pelvis_yaw_rad,
            foot_yaw_rad,
            ..Pose::new(joints)
        };
        for (i, (side, ankle)) in [Side::Right, Side::Left]
            .into_iter()
            .zip(targets)
            .enumerate()
        {
            let offset = if side == Side::Left { half } else { -half };
            let hip = [pelvis[0] - sp * offset, pelvis[1] + cp * offset, pelvis[2]];
            let [dx, dy, dz] = [0, 1, 2].map(|a| ankle.position[a] - hip[a]);
            // The hip–ankle vector and the sole in the pelvis frame: R_z(−ψ_pelvis)·d and
            // R_z(ψ_foot − ψ_pelvis).
            let d = [cp * dx + sp * dy, cp * dy - sp * dx, dz];
            let foot = rot_z(ankle.yaw_rad - pelvis_yaw_rad);
            let solution = leg
                .ik_6dof(d, &foot)
                .map_err(|e| reach_error(robot, e, k, t_s[k], -dz, side, ankle))?;
            for (j, (&value, &[lo, hi])) in solution.angles.iter().zip(&limits).enumerate() {
                if !(lo..=hi).contains(&value) {
                    return Err(joint_limit(names[6 * i + j], t_s[k], value, [lo, hi]));
                }
                pose.joints[6 * i + j] = value;
            }
            let [kx, ky, kz] = solution.knee;
            pose.hip[i] = hip;
            pose.knee[i] = [
                hip[0] + cp * kx - sp * ky,
                hip[1] + sp * kx + cp * ky,
                hip[2] + kz,
            ];
            pose.ankle[i] = ankle.position;
            if k % stride == 0 {
                let chain = leg.fk_6dof(&solution.angles);
                let e = [0, 1, 2].map(|a| chain.ankle[a] - d[a]);
                fk_max_error_m =
                    fk_max_error_m.max((e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt());
                fk_max_sole_error_rad =
                    fk_max_sole_error_rad.max(rotation_angle(&chain.foot, &foot));
            }
        }
        poses.push(pose);
    }
    Ok(Solved {
        poses,
        fk_max_error_m,
        fk_max_sole_error_rad: Some(fk_max_sole_error_rad),
    })
}

/// The angle between two rotations \[rad\], as `‖a − b‖_F / √2` = `2·sin(θ/2)` for the
/// rotation angle θ of `aᵀb`: θ to within θ³/24 (1e-48 relative for the 1e-16 rad of these
/// checks; an asin for the exact angle cost 336 bytes of the page's module).
fn rotation_angle(a: &crate::kinematics::Rotation, b: &crate::kinematics::Rotation) -> f64 {
    let d2: f64 = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y) * (x - y))
        .sum();
    (0.5 * d2).sqrt()
}
