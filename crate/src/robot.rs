//! The robot of a plan (its `robot` section): the legs' lengths, the point masses, the joints'
//! limits and the servos, as the paper models the biped (Huy et al. 2013, section 2: shank l1,
//! thigh l2, hip width l3, the COM at the pelvis centre at height zc).

use crate::error::POSITIVE;
use crate::kinematics::Joints;
use crate::servo::Servos;
use crate::setting::{LENGTH, NON_NEGATIVE, Schema, at_most};
use serde::{Deserialize, Serialize};

/// Largest point mass \[kg\].
pub const MAX_MASS_KG: f64 = 1e6;

/// Geometry, masses and joint limits of the biped: the paper's 10-DOF legs, or 12-DOF legs with
/// a hip yaw (`hip_yaw`). The lengths in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Geometry)]
pub struct Robot {
    /// l1, ankle–knee length.
    #[schema(label = "shank length (ankle to knee), l1", unit = "m", range = LENGTH, step = 0.005)]
    pub shank_m: f64,
    /// l2, knee–hip length.
    #[schema(label = "thigh length (knee to hip), l2", unit = "m", range = LENGTH, step = 0.005)]
    pub thigh_m: f64,
    /// l3, distance between the hip joints.
    #[schema(label = "hip width (hip joint to hip joint), l3", unit = "m", range = LENGTH)]
    #[schema(step = 0.005)]
    pub hip_width_m: f64,
    /// ankle joint above the sole.
    #[schema(label = "ankle height", unit = "m", range = LENGTH, step = 0.005)]
    pub ankle_height_m: f64,
    /// sole length along x, centred on the footprint.
    #[schema(label = "foot length", unit = "m", range = LENGTH, step = 0.005)]
    pub foot_length_m: f64,
    /// sole width along y, centred on the footprint.
    #[schema(label = "foot width", unit = "m", range = LENGTH, step = 0.005)]
    pub foot_width_m: f64,
    /// zc, height of the pelvis centre (the COM, by the paper's assumption); above the ankle
    /// joint.
    #[schema(label = "pelvis height (the centre of mass), zc", unit = "m", range = LENGTH)]
    #[schema(step = 0.005)]
    pub com_height_m: f64,
    /// a hip yaw joint first in each leg (12-DOF legs): the feet can turn, footprints take
    /// yaw_rad.
    ///
    /// The joint turns about +z, `r_hip_yaw` and `l_hip_yaw`: the legs of most hobby kits
    /// ([`crate::kinematics`]). Written only when true (see [`crate::Plan::to_json`]).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    #[schema(label = "hip yaw joints")]
    pub hip_yaw: bool,
    pub mass_kg: Masses,
    pub joint_limits_rad: JointLimits,
    /// The servo of every joint ([`crate::servo`]).
    pub servo: Servos,
}

/// Point masses at the pelvis centre and at each hip, knee and ankle joint (per joint, per leg) \[kg\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Masses)]
pub struct Masses {
    /// point mass at the pelvis centre.
    #[schema(label = "pelvis", unit = "kg", range = at_most(POSITIVE, MAX_MASS_KG), step = 0.05)]
    pub pelvis: f64,
    /// point mass at each hip joint.
    #[schema(label = "each hip", unit = "kg", range = at_most(NON_NEGATIVE, MAX_MASS_KG))]
    #[schema(step = 0.01)]
    pub hip: f64,
    /// point mass at each knee.
    #[schema(label = "each knee", unit = "kg", range = at_most(NON_NEGATIVE, MAX_MASS_KG))]
    #[schema(step = 0.01)]
    pub knee: f64,
    /// point mass at each ankle joint.
    #[schema(label = "each ankle", unit = "kg", range = at_most(NON_NEGATIVE, MAX_MASS_KG))]
    #[schema(step = 0.01)]
    pub ankle: f64,
}

impl Masses {
    /// The robot's whole mass \[kg\]: the pelvis and both legs' hips, knees and ankles, what a
    /// scale under the built robot reads.
    pub fn total_kg(&self) -> f64 {
        self.pelvis + 2.0 * (self.hip + self.knee + self.ankle)
    }
}

impl Robot {
    /// The robot's joints: five per leg, or six with the hip yaw.
    pub fn joints(&self) -> Joints {
        Joints {
            hip_yaw: self.hip_yaw,
        }
    }
}

/// `[lower, upper]` limits of each joint, the same for both legs \[rad\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = JointLimits)]
pub struct JointLimits {
    /// limit of the hip yaw (both legs).
    ///
    /// Used with `robot.hip_yaw`. Written only when it is not the default (see
    /// [`crate::Plan::to_json`]).
    #[serde(skip_serializing_if = "JointLimits::is_default_hip_yaw")]
    #[schema(label = "hip yaw", unit = "rad", step = 0.05)]
    #[schema(applies(path = "robot.hip_yaw", values = [true]))]
    pub hip_yaw: [f64; 2],
    /// limit of the hip roll (both legs).
    #[schema(label = "hip roll", unit = "rad", step = 0.05)]
    pub hip_roll: [f64; 2],
    /// limit of the hip pitch (both legs).
    #[schema(label = "hip pitch", unit = "rad", step = 0.05)]
    pub hip_pitch: [f64; 2],
    /// limit of the knee (both legs).
    #[schema(label = "knee", unit = "rad", step = 0.05)]
    pub knee: [f64; 2],
    /// limit of the ankle pitch (both legs).
    #[schema(label = "ankle pitch", unit = "rad", step = 0.05)]
    pub ankle_pitch: [f64; 2],
    /// limit of the ankle roll (both legs).
    #[schema(label = "ankle roll", unit = "rad", step = 0.05)]
    pub ankle_roll: [f64; 2],
}

/// The default limits of the hip yaw \[rad\] (±57°).
pub const HIP_YAW_LIMITS_RAD: [f64; 2] = [-1.0, 1.0];

impl JointLimits {
    /// Limits in [`crate::kinematics::LEG_JOINT_NAMES`] order (the hip yaw first); a robot's
    /// own are the last [`Joints::per_leg`].
    pub fn as_array(&self) -> [[f64; 2]; 6] {
        [
            self.hip_yaw,
            self.hip_roll,
            self.hip_pitch,
            self.knee,
            self.ankle_pitch,
            self.ankle_roll,
        ]
    }

    fn is_default_hip_yaw(limits: &[f64; 2]) -> bool {
        *limits == HIP_YAW_LIMITS_RAD
    }
}

impl Default for Robot {
    fn default() -> Self {
        Robot {
            shank_m: 0.10,
            thigh_m: 0.10,
            hip_width_m: 0.08,
            ankle_height_m: 0.03,
            foot_length_m: 0.09,
            foot_width_m: 0.05,
            com_height_m: 0.20,
            hip_yaw: false,
            mass_kg: Masses::default(),
            joint_limits_rad: JointLimits::default(),
            servo: Servos::default(),
        }
    }
}

impl Default for Masses {
    fn default() -> Self {
        Masses {
            pelvis: 1.2,
            hip: 0.0,
            knee: 0.05,
            ankle: 0.05,
        }
    }
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits {
            hip_yaw: HIP_YAW_LIMITS_RAD,
            hip_roll: [-0.6, 0.6],
            hip_pitch: [-1.6, 1.6],
            knee: [0.0, 2.4],
            ankle_pitch: [-1.2, 1.2],
            ankle_roll: [-0.6, 0.6],
        }
    }
}
