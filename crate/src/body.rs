//! The robot as rigid bodies: the one description that the physics replay and the robot-model
//! exports (MJCF, URDF) are built from, so that both simulators see the same robot.
//!
//! **Tree.** A free-floating pelvis, then per leg five revolute joints (six with
//! `robot.hip_yaw`), each moving one link:
//!
//! ```text
//! joint          axis  parent         origin in the parent's frame   link it moves
//! r_hip_yaw      +z    pelvis         (0, −l3/2, 0)                  r_hip_bracket   (hip yaw only)
//! r_hip_roll     +x    pelvis         (0, −l3/2, 0)                  r_hip
//!                      r_hip_bracket  (0, 0, 0)                                      (with hip yaw)
//! r_hip_pitch    +y    r_hip          (0, 0, 0)                      r_thigh
//! r_knee         +y    r_thigh        (0, 0, −l2)                    r_shank
//! r_ankle_pitch  +y    r_shank        (0, 0, −l1)                    r_ankle
//! r_ankle_roll   +x    r_ankle        (0, 0, 0)                      r_foot
//! ```
//!
//! and the same for the left leg at `(0, +l3/2, 0)` (REP-103: x forward, y left, z up; the axes
//! and signs of [`crate::kinematics`]: the three hip axes meet at the hip joint). Every link frame sits at its joint and is parallel to the
//! world's when all angles are zero (straight legs, torso upright, feet flat), so a link's pose
//! is the product of its joints' rotations along the chain.
//!
//! **Masses.** The planner's point masses ([`crate::robot::Masses`]), where the planner puts them:
//! the pelvis mass at the pelvis centre (on `pelvis`), each hip mass at its hip joint (on
//! `r_hip`), each knee mass at its knee (on `r_thigh`, at its far end) and each ankle mass at its
//! ankle joint (on `r_shank`, at its far end): the links between and the feet carry none of them.
//! A simulator needs a positive mass and inertia in every moving link, so each link that holds no
//! point mass (by default `r_ankle` and `r_foot`, `r_hip` when `mass_kg.hip` is 0, and
//! `r_hip_bracket` with hip yaw) gets
//! [`EMPTY_LINK_MASS_FRACTION`] of the plan's total mass. Each point mass is a solid sphere of
//! radius [`POINT_MASS_RADIUS_M`] about its point: inertia `2/5·m·r²` about every axis.
//!
//! **Soles.** A box `foot_length_m × foot_width_m × ankle_height_m` on `r_foot`, its top face at
//! the ankle joint and its bottom face the sole, centred under the ankle (the footprint's centre,
//! [`crate::swing`]).
//!
//! **Servos.** Every joint keeps its servo's numbers ([`crate::servo::Params`]) and its limits
//! (`robot.joint_limits_rad`). A simulator drives it as a position servo
//! ([`Joint::position_servo`]): a spring–damper towards the commanded angle, its torque limited
//! to the stall torque, the rotor inertia as armature, the gear train's dry friction, and the
//! command's delay. The `ideal` preset's infinite numbers
//! have no simulated counterpart; its stand-in is a loop ten times as stiff as the default
//! servo's ([`IDEAL_STIFFNESS_NM_PER_RAD`], [`IDEAL_DAMPING_NM_S_PER_RAD`]) with no torque limit
//! and the default servo's rotor inertia as armature ([`IDEAL_ARMATURE_KG_M2`]; the ideal
//! servo's rotor inertia is zero, which the replay cannot step). A servo model's own rotor
//! inertia below the least the replay steps ([`MIN_ARMATURE_KG_M2`]) is refused by
//! `zmpwalk_physics::check_plan`, not raised.

use crate::plan::Plan;
use crate::servo::Params;

/// Each link that holds none of the plan's point masses gets this fraction of the plan's total
/// mass (0.5 %: 7 g on the default 1.4 kg robot, about a servo horn and bracket).
pub const EMPTY_LINK_MASS_FRACTION: f64 = 0.005;

/// Radius of the solid sphere each point mass is taken to be \[m\] (a servo-sized lump).
pub const POINT_MASS_RADIUS_M: f64 = 0.02;

/// The `ideal` servo's stiffness in a simulator \[N·m/rad\]: ten times the default
/// XM430-W350's (4.1 N·m over 12.4°, 18.9 N·m/rad), rounded.
pub const IDEAL_STIFFNESS_NM_PER_RAD: f64 = 200.0;

/// The `ideal` servo's damping in a simulator \[N·m·s/rad\] (the default servo's 0.85, ×2.4,
/// for the same damping ratio at ten times the stiffness, rounded).
pub const IDEAL_DAMPING_NM_S_PER_RAD: f64 = 2.0;

/// The least armature (rotor inertia at the output shaft) a joint of the physics replay may
/// have \[kg·m²\]. rapier's multibody is f32 and solved with one iteration, and the foot and
/// ankle links are light (7 g, 1.1·10⁻⁶ kg·m² about the ankle on the default robot): with an
/// armature far below the robot's other inertias the solver no longer holds the light links.
/// Measured on the default walk (docs/engineering.md, Physics replay), XM430-W350 and the ideal
/// stand-in: armature 0 falls at t = 0 (a sole flips over), 10⁻⁴ and 2·10⁻⁴ slip, 5·10⁻⁴ walks
/// (final pelvis 26 mm and 20 mm from the plan's), as do the presets' own rotor inertias
/// (7.3·10⁻⁴ for KRS-2572HV and more).
pub const MIN_ARMATURE_KG_M2: f64 = 5e-4;

/// The `ideal` servo's armature in a simulator \[kg·m²\]: the default XM430-W350's rotor
/// inertia (0.3 g·cm² × 353.5², rounded), as its stiffness is ten times that servo's. The ideal
/// servo has no rotor inertia, which the replay cannot step ([`MIN_ARMATURE_KG_M2`]).
pub const IDEAL_ARMATURE_KG_M2: f64 = 3.75e-3;

/// Link names of one leg, in chain order: the link each of
/// [`crate::kinematics::LEG_JOINT_NAMES`] moves (the first only with hip yaw).
pub const LINK_NAMES: [&str; 6] = ["hip_bracket", "hip", "thigh", "shank", "ankle", "foot"];

/// The pelvis link's name.
pub const PELVIS: &str = "pelvis";

/// A link's mass and inertia, in the link's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// \[kg\].
    pub mass_kg: f64,
    /// Centre of mass in the link's frame \[m\].
    pub com_m: [f64; 3],
    /// Principal moments about the centre of mass, along the link frame's x, y, z \[kg·m²\].
    pub inertia_kg_m2: [f64; 3],
}

impl Inertial {
    /// A solid sphere of [`POINT_MASS_RADIUS_M`] and mass `mass_kg` at `com_m`.
    fn sphere(mass_kg: f64, com_m: [f64; 3]) -> Inertial {
        let i = 0.4 * mass_kg * POINT_MASS_RADIUS_M * POINT_MASS_RADIUS_M;
        Inertial {
            mass_kg,
            com_m,
            inertia_kg_m2: [i; 3],
        }
    }
}

/// A revolute joint and the link it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The `joints.csv` name without `_rad` (`r_hip_roll`, …,
    /// [`crate::kinematics::Joints::names`]).
    pub name: &'static str,
    /// The name of the link it moves (`r_hip`, …).
    pub link: String,
    /// The parent link's name.
    pub parent: String,
    /// The joint's position in the parent's frame \[m\].
    pub origin_m: [f64; 3],
    /// Unit axis, the same in the parent's and the child's frame (they are parallel at zero).
    pub axis: [f64; 3],
    /// `[lower, upper]` \[rad\].
    pub limit_rad: [f64; 2],
    pub servo: Params,
    /// The moved link's mass and inertia.
    pub inertial: Inertial,
}

/// A joint's servo as a simulator's position actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionServo {
    /// kp \[N·m/rad\].
    pub stiffness_nm_per_rad: f64,
    /// kv \[N·m·s/rad\].
    pub damping_nm_s_per_rad: f64,
    /// The stall torque; `None` for no limit \[N·m\].
    pub max_torque_nm: Option<f64>,
    /// The fastest the commanded angle may move at zero load (the torque–speed line's ω₀);
    /// `None` for no limit \[rad/s\].
    pub no_load_speed_rad_s: Option<f64>,
    /// Rotor inertia at the output shaft \[kg·m²\].
    pub armature_kg_m2: f64,
    /// The largest dry-friction torque (MuJoCo's `frictionloss`) \[N·m\].
    pub coulomb_friction_nm: f64,
    /// The time a command takes to reach the servo \[s\].
    pub command_delay_s: f64,
}

impl Joint {
    /// The joint's servo as a position actuator: its own numbers where they are finite, the
    /// `ideal` stand-in ([`IDEAL_STIFFNESS_NM_PER_RAD`], [`IDEAL_DAMPING_NM_S_PER_RAD`],
    /// [`IDEAL_ARMATURE_KG_M2`]) where the stiffness is infinite; its friction and delay as
    /// they are (finite for every servo).
    pub fn position_servo(&self) -> PositionServo {
        let s = &self.servo;
        let finite = |v: f64| v.is_finite().then_some(v);
        let (stiffness_nm_per_rad, damping_nm_s_per_rad, armature_kg_m2) =
            if s.stiffness_nm_per_rad.is_finite() {
                (
                    s.stiffness_nm_per_rad,
                    s.damping_nm_s_per_rad,
                    s.rotor_inertia_kg_m2,
                )
            } else {
                (
                    IDEAL_STIFFNESS_NM_PER_RAD,
                    IDEAL_DAMPING_NM_S_PER_RAD,
                    IDEAL_ARMATURE_KG_M2,
                )
            };
        PositionServo {
            stiffness_nm_per_rad,
            damping_nm_s_per_rad,
            max_torque_nm: finite(s.stall_torque_nm),
            no_load_speed_rad_s: finite(s.no_load_speed_rad_s),
            armature_kg_m2,
            coulomb_friction_nm: s.coulomb_friction_nm,
            command_delay_s: s.command_delay_s,
        }
    }
}

/// The rigid-body robot of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub pelvis: Inertial,
    /// The joints in [`crate::kinematics::Joints::names`] order: right leg then left, each from
    /// the hip down.
    pub joints: Vec<Joint>,
    /// Half extents of each sole box along x, y, z \[m\].
    pub sole_half_extents_m: [f64; 3],
    /// Centre of the sole box in the foot link's frame \[m\]: `(0, 0, −ankle_height_m / 2)`.
    pub sole_center_m: [f64; 3],
}

impl Robot {
    /// The robot of `plan` (a validated plan: positive lengths, non-negative masses).
    pub fn new(plan: &Plan) -> Robot {
        let r = &plan.robot;
        let m = &r.mass_kg;
        let empty_kg = EMPTY_LINK_MASS_FRACTION * m.total_kg();
        let point = |mass_kg: f64, com_m: [f64; 3]| {
            Inertial::sphere(if mass_kg > 0.0 { mass_kg } else { empty_kg }, com_m)
        };
        let kinds = r.joints();
        let (absent, per_leg) = (kinds.absent(), kinds.per_leg());
        let limits = r.joint_limits_rad.as_array();
        let servos = r.servo.params(kinds);
        let mut joints = Vec::with_capacity(kinds.count());
        for (side, (prefix, y_m)) in [("r", -0.5), ("l", 0.5)].into_iter().enumerate() {
            let link = |j: usize| format!("{prefix}_{}", LINK_NAMES[j]);
            let hip = [0.0, y_m * r.hip_width_m, 0.0];
            // Per joint (LEG_JOINT_NAMES order): origin in the parent, axis, the moved link's
            // mass. The leg's first joint sits at the hip, in the pelvis.
            let chain = [
                (hip, [0.0, 0.0, 1.0], point(0.0, [0.0; 3])),
                (
                    if absent == 0 { [0.0; 3] } else { hip },
                    [1.0, 0.0, 0.0],
                    point(m.hip, [0.0; 3]),
                ),
                (
                    [0.0; 3],
                    [0.0, 1.0, 0.0],
                    point(m.knee, [0.0, 0.0, -r.thigh_m]),
                ),
                (
                    [0.0, 0.0, -r.thigh_m],
                    [0.0, 1.0, 0.0],
                    point(m.ankle, [0.0, 0.0, -r.shank_m]),
                ),
                (
                    [0.0, 0.0, -r.shank_m],
                    [0.0, 1.0, 0.0],
                    point(0.0, [0.0; 3]),
                ),
                ([0.0; 3], [1.0, 0.0, 0.0], point(0.0, [0.0; 3])),
            ];
            for j in absent..chain.len() {
                let (origin_m, axis, inertial) = chain[j];
                let k = per_leg * side + j - absent;
                joints.push(Joint {
                    name: kinds.names()[k],
                    link: link(j),
                    parent: if j == absent {
                        PELVIS.to_string()
                    } else {
                        link(j - 1)
                    },
                    origin_m,
                    axis,
                    limit_rad: limits[j],
                    servo: servos[k],
                    inertial,
                });
            }
        }
        Robot {
            pelvis: point(m.pelvis, [0.0; 3]),
            joints,
            sole_half_extents_m: [
                r.foot_length_m / 2.0,
                r.foot_width_m / 2.0,
                r.ankle_height_m / 2.0,
            ],
            sole_center_m: [0.0, 0.0, -r.ankle_height_m / 2.0],
        }
    }

    /// The total mass of the links \[kg\].
    pub fn mass_kg(&self) -> f64 {
        self.pelvis.mass_kg + self.joints.iter().map(|j| j.inertial.mass_kg).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_robot_keeps_the_plans_masses_where_the_planner_puts_them() {
        let plan = Plan::default();
        let m = &plan.robot.mass_kg;
        let robot = Robot::new(&plan);
        assert_eq!(robot.joints.len(), 10);
        let names: Vec<_> = robot.joints.iter().map(|j| j.name).collect();
        assert_eq!(names, plan.robot.joints().names());
        // The default plan has no hip mass: r_hip, r_ankle, r_foot (and the left ones) are
        // the empty links.
        assert_eq!(m.hip, 0.0);
        let total = m.pelvis + 2.0 * (m.knee + m.ankle);
        let empty = EMPTY_LINK_MASS_FRACTION * total;
        assert!((robot.mass_kg() - (total + 6.0 * empty)).abs() < 1e-12);
        let shank = &robot.joints[2];
        assert_eq!((shank.name, shank.link.as_str()), ("r_knee", "r_shank"));
        assert_eq!(shank.parent, "r_thigh");
        assert_eq!(shank.inertial.mass_kg, m.ankle);
        assert_eq!(shank.inertial.com_m, [0.0, 0.0, -plan.robot.shank_m]);
        assert_eq!(robot.joints[5].origin_m[1], plan.robot.hip_width_m / 2.0);
        assert_eq!(robot.joints[5].parent, PELVIS);
    }

    #[test]
    fn a_position_servo_takes_the_servos_numbers_and_the_ideal_one_the_stand_in() {
        let mut plan = Plan::default();
        let xm430 = Robot::new(&plan).joints[2].position_servo();
        let p = crate::servo::Preset::DynamixelXm430W350.params();
        assert_eq!(xm430.stiffness_nm_per_rad, p.stiffness_nm_per_rad);
        assert_eq!(xm430.damping_nm_s_per_rad, p.damping_nm_s_per_rad);
        assert_eq!(xm430.max_torque_nm, Some(p.stall_torque_nm));
        assert_eq!(xm430.no_load_speed_rad_s, Some(p.no_load_speed_rad_s));
        assert_eq!(xm430.armature_kg_m2, p.rotor_inertia_kg_m2);
        assert_eq!(xm430.coulomb_friction_nm, p.coulomb_friction_nm);
        assert_eq!(xm430.command_delay_s, p.command_delay_s);
        plan.robot.servo.preset = crate::servo::Preset::Ideal;
        let ideal = Robot::new(&plan).joints[2].position_servo();
        assert_eq!(
            ideal,
            PositionServo {
                stiffness_nm_per_rad: IDEAL_STIFFNESS_NM_PER_RAD,
                damping_nm_s_per_rad: IDEAL_DAMPING_NM_S_PER_RAD,
                max_torque_nm: None,
                no_load_speed_rad_s: None,
                armature_kg_m2: IDEAL_ARMATURE_KG_M2,
                coulomb_friction_nm: 0.0,
                command_delay_s: 0.0,
            }
        );
    }

    #[test]
    fn with_hip_yaw_each_leg_starts_with_a_yaw_joint_at_the_hip() {
        let mut plan = Plan::default();
        plan.robot.hip_yaw = true;
        let robot = Robot::new(&plan);
        let names: Vec<_> = robot.joints.iter().map(|j| j.name).collect();
        assert_eq!(names, crate::kinematics::ALL_JOINT_NAMES);
        for (yaw, roll) in [(0, 1), (6, 7)] {
            let (yaw, roll) = (&robot.joints[yaw], &robot.joints[roll]);
            assert_eq!(yaw.axis, [0.0, 0.0, 1.0]);
            assert_eq!(yaw.parent, PELVIS);
            assert_eq!(yaw.limit_rad, crate::robot::HIP_YAW_LIMITS_RAD);
            assert_eq!(roll.parent, yaw.link);
            assert_eq!(roll.origin_m, [0.0; 3]);
            assert_eq!(yaw.origin_m[1].abs(), plan.robot.hip_width_m / 2.0);
        }
        assert_eq!(robot.joints[1].link, "r_hip");
        // Two more empty links than the robot without hip yaw.
        let ten = Robot::new(&Plan::default());
        let m = &plan.robot.mass_kg;
        let empty = EMPTY_LINK_MASS_FRACTION * (m.pelvis + 2.0 * (m.hip + m.knee + m.ankle));
        assert!((robot.mass_kg() - ten.mass_kg() - 2.0 * empty).abs() < 1e-12);
    }

    #[test]
    fn the_legs_reach_the_ground_at_zero_angles_through_the_sole_box() {
        // Straight legs: the sole's bottom lies l2 + l1 + ankle_height below the hip.
        let plan = Plan::default();
        let robot = Robot::new(&plan);
        let depth_m: f64 = robot.joints[..5]
            .iter()
            .map(|j| -j.origin_m[2])
            .sum::<f64>()
            - robot.sole_center_m[2]
            + robot.sole_half_extents_m[2];
        let r = &plan.robot;
        assert!((depth_m - (r.thigh_m + r.shank_m + r.ankle_height_m)).abs() < 1e-15);
    }
}
