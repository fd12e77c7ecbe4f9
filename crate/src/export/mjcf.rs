//! `robot.xml`: the robot of [`crate::body`] as a MuJoCo model (MJCF), with its servos and a
//! floor, ready for `mujoco.MjModel.from_xml_path` (MuJoCo XML reference).
//!
//! - `<compiler angle="radian"/>`; `<option>` with `timestep` = `sim.dt_s`, the `implicitfast`
//!   integrator (the servos' damping `kv` integrated implicitly, as MuJoCo's documentation
//!   recommends for position actuators with `kv`) and the `elliptic` friction cone (Coulomb's
//!   circle, not its pyramid).
//! - A `freejoint` on the `pelvis` body, placed so that the soles touch the floor at zero angles
//!   (straight legs); then per joint a body named after the link it moves, with an `<inertial>`
//!   (mass, centre of mass `pos`, `diaginertia`) and a `hinge` joint named as the `joints.csv`
//!   column without `_rad`: `axis`, `range` from `robot.joint_limits_rad` (`limited`),
//!   `armature` the servo's rotor inertia, and `frictionloss` its dry friction where it has one
//!   (MuJoCo's default is none). No joint damping: the servo's damping is the actuator's `kv`.
//! - The feet carry the sole boxes (`size` the half extents) and the world a `plane` floor, both
//!   of class `contact`: `condim` 3 (sliding friction only) with the sliding friction
//!   `sim.friction` (MuJoCo takes the larger of two geoms' frictions: both have it). Their
//!   `solref` and `solimp` are MuJoCo's defaults. Spheres of
//!   [`crate::body::POINT_MASS_RADIUS_M`] at every centre of mass and thin capsules from each
//!   body to its children's joints are drawn and never collide (the default class).
//! - `<contact>` excludes each joint's parent and child link, as MuJoCo Menagerie's humanoids
//!   list their neighbouring links (MuJoCo already skips parent–child pairs; the list says so
//!   for a reader and for tools that turn that filter off).
//! - One `position` actuator per joint, named as its joint: `kp` and `kv` from
//!   [`Joint::position_servo`], `forcerange` ± the stall torque with `forcelimited="true"` (a
//!   servo without a limit, the `ideal` preset's stand-in, has `forcelimited="false"`):
//!   `τ = kp·(ctrl − q) − kv·q̇`, clamped. The torque–speed line that slows the command and the
//!   command delay are not MJCF: the replay applies them to `ctrl` (the simulation contract,
//!   `zmpwalk_physics`).
//!
//! Numbers are written as in `joints.csv` (nine decimals), so the bytes are the same for the
//! same plan on every platform.

use super::{moves_a_foot, push_attribute};
use crate::body::{Joint, PELVIS, POINT_MASS_RADIUS_M, Robot};
use crate::plan::Plan;
use std::fmt::Write;

/// Radius of the drawn capsules between joints \[m\] (drawing only, never in contact).
const BONE_RADIUS_M: f64 = 0.005;

/// MuJoCo's default torsional and rolling friction, written beside the sliding friction
/// (unused with `condim` 3).
const TORSIONAL_ROLLING_FRICTION: [f64; 2] = [0.005, 0.0001];

/// `robot.xml` of `plan` (a validated plan).
pub fn robot_xml(plan: &Plan) -> String {
    let robot = Robot::new(plan);
    let mut out = String::with_capacity(16_000);
    out.push_str(
        "<!-- zmpwalk robot model (crate/src/body.rs). Joints and actuators are named as the \
         joints.csv columns without _rad. -->\n",
    );
    out.push_str(
        "<mujoco model=\"zmpwalk\">\n  <compiler angle=\"radian\" autolimits=\"true\"/>\n",
    );
    out.push_str("  <option");
    push_attribute(&mut out, "timestep", &[plan.sim.dt_s]);
    out.push_str(" integrator=\"implicitfast\" cone=\"elliptic\"/>\n");
    out.push_str(
        "  <default>\n    <geom contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\"0.6 0.6 0.65 1\"/>\n    <default class=\"contact\">\n      <geom contype=\"1\" conaffinity=\"1\" group=\"0\" condim=\"3\"",
    );
    let [torsional, rolling] = TORSIONAL_ROLLING_FRICTION;
    push_attribute(
        &mut out,
        "friction",
        &[plan.sim.friction, torsional, rolling],
    );
    out.push_str(" rgba=\"0.3 0.4 0.6 1\"/>\n    </default>\n  </default>\n");
    out.push_str("  <worldbody>\n    <light name=\"sun\" pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n");
    out.push_str(
        "    <geom name=\"floor\" class=\"contact\" type=\"plane\" size=\"0 0 0.05\" rgba=\"0.8 0.8 0.8 1\"/>\n",
    );
    // Straight legs: the soles' bottom faces lie this far below the pelvis (the right leg's
    // joints, the first half).
    let leg_m = robot.joints[..robot.joints.len() / 2]
        .iter()
        .map(|j| -j.origin_m[2])
        .sum::<f64>()
        - robot.sole_center_m[2]
        + robot.sole_half_extents_m[2];
    out.push_str("    <body name=\"pelvis\"");
    push_attribute(&mut out, "pos", &[0.0, 0.0, leg_m]);
    out.push_str(">\n      <freejoint name=\"pelvis\"/>\n");
    push_body_content(&mut out, &robot, None, 6);
    out.push_str("    </body>\n  </worldbody>\n  <contact>\n");
    for joint in &robot.joints {
        writeln!(
            out,
            "    <exclude body1=\"{}\" body2=\"{}\"/>",
            joint.parent, joint.link
        )
        .expect("writing to a String cannot fail");
    }
    out.push_str("  </contact>\n  <actuator>\n");
    for joint in &robot.joints {
        push_actuator(&mut out, joint);
    }
    out.push_str("  </actuator>\n</mujoco>\n");
    out
}

/// What a body holds, at `indent` spaces: the joint that moves it (`joint`, an index into
/// [`Robot::joints`]; `None` for the pelvis, whose free joint the caller writes), its inertial,
/// its drawn geoms and a foot's sole, then its child bodies, nested.
fn push_body_content(out: &mut String, robot: &Robot, joint: Option<usize>, indent: usize) {
    let pad = " ".repeat(indent);
    let (link, inertial) = match joint {
        None => (PELVIS, &robot.pelvis),
        Some(i) => {
            let j = &robot.joints[i];
            write!(out, "{pad}<joint name=\"{}\" type=\"hinge\"", j.name)
                .expect("writing to a String cannot fail");
            push_attribute(out, "axis", &j.axis);
            out.push_str(" limited=\"true\"");
            push_attribute(out, "range", &j.limit_rad);
            let servo = j.position_servo();
            push_attribute(out, "armature", &[servo.armature_kg_m2]);
            if servo.coulomb_friction_nm > 0.0 {
                push_attribute(out, "frictionloss", &[servo.coulomb_friction_nm]);
            }
            out.push_str("/>\n");
            (j.link.as_str(), &j.inertial)
        }
    };
    write!(out, "{pad}<inertial").expect("writing to a String cannot fail");
    push_attribute(out, "pos", &inertial.com_m);
    push_attribute(out, "mass", &[inertial.mass_kg]);
    push_attribute(out, "diaginertia", &inertial.inertia_kg_m2);
    write!(out, "/>\n{pad}<geom type=\"sphere\"").expect("writing to a String cannot fail");
    push_attribute(out, "size", &[POINT_MASS_RADIUS_M]);
    push_attribute(out, "pos", &inertial.com_m);
    out.push_str("/>\n");
    if joint.is_some_and(|i| moves_a_foot(robot, i)) {
        write!(
            out,
            "{pad}<geom name=\"{link}_sole\" class=\"contact\" type=\"box\""
        )
        .expect("writing to a String cannot fail");
        push_attribute(out, "size", &robot.sole_half_extents_m);
        push_attribute(out, "pos", &robot.sole_center_m);
        out.push_str("/>\n");
    }
    let children: Vec<usize> = (0..robot.joints.len())
        .filter(|&i| robot.joints[i].parent == link)
        .collect();
    for &i in &children {
        let origin_m = robot.joints[i].origin_m;
        if origin_m != [0.0; 3] {
            write!(out, "{pad}<geom type=\"capsule\"").expect("writing to a String cannot fail");
            push_attribute(out, "size", &[BONE_RADIUS_M]);
            let [x, y, z] = origin_m;
            push_attribute(out, "fromto", &[0.0, 0.0, 0.0, x, y, z]);
            out.push_str("/>\n");
        }
    }
    for i in children {
        write!(out, "{pad}<body name=\"{}\"", robot.joints[i].link)
            .expect("writing to a String cannot fail");
        push_attribute(out, "pos", &robot.joints[i].origin_m);
        out.push_str(">\n");
        push_body_content(out, robot, Some(i), indent + 2);
        writeln!(out, "{pad}</body>").expect("writing to a String cannot fail");
    }
}

/// The joint's servo as a `position` actuator.
fn push_actuator(out: &mut String, joint: &Joint) {
    let servo = joint.position_servo();
    write!(out, "    <position name=\"{0}\" joint=\"{0}\"", joint.name)
        .expect("writing to a String cannot fail");
    push_attribute(out, "kp", &[servo.stiffness_nm_per_rad]);
    push_attribute(out, "kv", &[servo.damping_nm_s_per_rad]);
    match servo.max_torque_nm {
        Some(limit_nm) => {
            out.push_str(" forcelimited=\"true\"");
            push_attribute(out, "forcerange", &[-limit_nm, limit_nm]);
        }
        None => out.push_str(" forcelimited=\"false\""),
    }
    out.push_str("/>\n");
}
