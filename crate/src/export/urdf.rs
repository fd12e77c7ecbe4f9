//! `robot.urdf`: the robot of [`crate::body`] in the Unified Robot Description Format (the ROS
//! `urdf` XML specification), for tools that read URDF (ROS, Pinocchio, PyBullet, Drake).
//!
//! - One `<link>` per body of [`Robot`]: its `<inertial>` (mass, centre of mass as the origin,
//!   the principal moments as `ixx`, `iyy`, `izz` with zero products: [`crate::body::Inertial`]
//!   is diagonal in the link's frame); the feet also carry the sole box as `<collision>` and
//!   `<visual>` (`size` the full extents, the origin its centre).
//! - One `revolute` `<joint>` per joint, named as the `joints.csv` column without `_rad`: parent,
//!   child, origin (no rotation: every link frame is parallel to its parent's at zero angles),
//!   axis, and `<limit>` with the plan's `lower` and `upper`, `effort` the servo's stall torque
//!   \[N·m\] and `velocity` its no-load speed \[rad/s\] ([`Joint::position_servo`]).
//! - The floating base is implicit: URDF has no joint to the world, so the root link `pelvis`
//!   floats in a simulator that loads the file as a free body (a fixed base is the loader's
//!   choice, e.g. `useFixedBase` in PyBullet).
//!
//! URDF has no position actuator, armature or servo loop: `robot.xml` ([`super::mjcf`]) carries
//! those. It also requires a finite `effort` and `velocity`, so a servo without a limit (the
//! `ideal` preset) gets [`UNLIMITED`] for both. Numbers are written as in `joints.csv` (nine
//! decimals), so the bytes are the same for the same plan on every platform.

use super::{moves_a_foot, push_attribute};
use crate::body::{Inertial, Joint, PELVIS, Robot};
use crate::plan::Plan;
use std::fmt::Write;

/// The `effort` \[N·m\] and `velocity` \[rad/s\] written for a servo without that limit (URDF
/// requires both): a million, far beyond any servo of a robot this size.
pub const UNLIMITED: f64 = 1e6;

/// Name of the robot in the file.
const ROBOT_NAME: &str = "zmpwalk";

/// `robot.urdf` of `plan` (a validated plan).
pub fn robot_urdf(plan: &Plan) -> String {
    let robot = Robot::new(plan);
    let mut out = String::with_capacity(12_000);
    out.push_str("<?xml version=\"1.0\"?>\n");
    out.push_str(
        "<!-- zmpwalk robot model (crate/src/body.rs). The root link pelvis floats: URDF has no \
         joint to the world. Joints are named as the joints.csv columns without _rad. -->\n",
    );
    writeln!(out, "<robot name=\"{ROBOT_NAME}\">").expect("writing to a String cannot fail");
    push_link(&mut out, &robot, PELVIS, &robot.pelvis, false);
    for (i, joint) in robot.joints.iter().enumerate() {
        push_link(
            &mut out,
            &robot,
            &joint.link,
            &joint.inertial,
            moves_a_foot(&robot, i),
        );
        push_joint(&mut out, joint);
    }
    out.push_str("</robot>\n");
    out
}

/// A `<link>` with its inertial, and with `sole` the robot's sole box.
fn push_link(out: &mut String, robot: &Robot, name: &str, inertial: &Inertial, sole: bool) {
    writeln!(out, "  <link name=\"{name}\">").expect("writing to a String cannot fail");
    out.push_str("    <inertial>\n      <origin");
    push_attribute(out, "xyz", &inertial.com_m);
    push_attribute(out, "rpy", &[0.0; 3]);
    out.push_str("/>\n      <mass");
    push_attribute(out, "value", &[inertial.mass_kg]);
    out.push_str("/>\n      <inertia");
    let [ixx, iyy, izz] = inertial.inertia_kg_m2;
    for (name, v) in [
        ("ixx", ixx),
        ("ixy", 0.0),
        ("ixz", 0.0),
        ("iyy", iyy),
        ("iyz", 0.0),
        ("izz", izz),
    ] {
        push_attribute(out, name, &[v]);
    }
    out.push_str("/>\n    </inertial>\n");
    if sole {
        let size = robot.sole_half_extents_m.map(|h| 2.0 * h);
        for element in ["visual", "collision"] {
            write!(out, "    <{element}>\n      <origin").expect("writing to a String cannot fail");
            push_attribute(out, "xyz", &robot.sole_center_m);
            push_attribute(out, "rpy", &[0.0; 3]);
            out.push_str("/>\n      <geometry>\n        <box");
            push_attribute(out, "size", &size);
            writeln!(out, "/>\n      </geometry>\n    </{element}>")
                .expect("writing to a String cannot fail");
        }
    }
    out.push_str("  </link>\n");
}

/// A revolute `<joint>` with its limits and its servo's effort and velocity.
fn push_joint(out: &mut String, joint: &Joint) {
    let servo = joint.position_servo();
    writeln!(
        out,
        "  <joint name=\"{}\" type=\"revolute\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>",
        joint.name, joint.parent, joint.link
    )
    .expect("writing to a String cannot fail");
    out.push_str("    <origin");
    push_attribute(out, "xyz", &joint.origin_m);
    push_attribute(out, "rpy", &[0.0; 3]);
    out.push_str("/>\n    <axis");
    push_attribute(out, "xyz", &joint.axis);
    out.push_str("/>\n    <limit");
    push_attribute(out, "lower", &[joint.limit_rad[0]]);
    push_attribute(out, "upper", &[joint.limit_rad[1]]);
    push_attribute(out, "effort", &[servo.max_torque_nm.unwrap_or(UNLIMITED)]);
    push_attribute(
        out,
        "velocity",
        &[servo.no_load_speed_rad_s.unwrap_or(UNLIMITED)],
    );
    out.push_str("/>\n  </joint>\n");
}
