//! The robot models (`robot.urdf`, `robot.xml`) read back by other parsers and compared with the
//! plan and [`zmpwalk::body`]: urdf-rs for the URDF, roxmltree for the MJCF. Native only (the
//! parsers are native dev-dependencies). MuJoCo itself loads `robot.xml` in
//! tests/mujoco/crosscheck.py.
#![cfg(not(target_arch = "wasm32"))]

use zmpwalk::Plan;
use zmpwalk::body::{PELVIS, Robot};
use zmpwalk::export::{mjcf, urdf};
use zmpwalk::servo::Preset;

/// Numbers are written with nine decimals: each read back within half a unit of the last.
const WRITTEN_TOL: f64 = 5e-10;

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= WRITTEN_TOL)
}

/// The default plan, one with another servo, a hip mass (no empty hip link), other lengths
/// and limits and one joint's own servo, and the default robot with hip yaws (12 joints).
fn plans() -> [Plan; 3] {
    let mut other = Plan::default();
    let r = &mut other.robot;
    r.servo.preset = Preset::DynamixelAx12a;
    *r.servo.joints.get_mut("l_knee").unwrap() = Some(zmpwalk::servo::Overrides {
        stall_torque_nm: Some(2.5),
        no_load_speed_rad_s: Some(3.0),
        ..Default::default()
    });
    r.mass_kg.hip = 0.03;
    r.thigh_m = 0.11;
    r.foot_length_m = 0.1;
    r.joint_limits_rad.ankle_roll = [-0.4, 0.5];
    other.validate().unwrap();
    let mut yaw = Plan::default();
    yaw.robot.hip_yaw = true;
    yaw.validate().unwrap();
    [Plan::default(), other, yaw]
}

#[test]
fn robot_urdf_reads_back_as_the_plans_robot() {
    for plan in plans() {
        let robot = Robot::new(&plan);
        let read = urdf_rs::read_from_string(&urdf::robot_urdf(&plan)).unwrap();
        // Links: the pelvis, then the one each joint moves.
        let links: Vec<&str> = read.links.iter().map(|l| l.name.as_str()).collect();
        let expected: Vec<&str> = std::iter::once(PELVIS)
            .chain(robot.joints.iter().map(|j| j.link.as_str()))
            .collect();
        assert_eq!(links, expected);
        let inertials =
            std::iter::once(&robot.pelvis).chain(robot.joints.iter().map(|j| &j.inertial));
        let mut total_kg = 0.0;
        for (link, inertial) in read.links.iter().zip(inertials) {
            let i = &link.inertial;
            assert!(close(&[i.mass.value], &[inertial.mass_kg]), "{}", link.name);
            assert!(close(&i.origin.xyz.0, &inertial.com_m), "{}", link.name);
            assert_eq!(i.origin.rpy.0, [0.0; 3]);
            let t = &i.inertia;
            assert!(close(&[t.ixx, t.iyy, t.izz], &inertial.inertia_kg_m2));
            assert_eq!([t.ixy, t.ixz, t.iyz], [0.0; 3]);
            total_kg += i.mass.value;
            // Only the feet collide: one box each, the plan's foot and ankle height.
            let foot = link.name.ends_with("_foot");
            assert_eq!(link.collision.len(), usize::from(foot), "{}", link.name);
            for c in &link.collision {
                let urdf_rs::Geometry::Box { size } = &c.geometry else {
                    panic!("{}: a sole is a box, got {:?}", link.name, c.geometry);
                };
                let r = &plan.robot;
                assert!(close(
                    &size.0,
                    &[r.foot_length_m, r.foot_width_m, r.ankle_height_m]
                ));
                assert!(close(&c.origin.xyz.0, &[0.0, 0.0, -r.ankle_height_m / 2.0]));
            }
        }
        assert!(
            (total_kg - robot.mass_kg()).abs() <= (1 + robot.joints.len()) as f64 * WRITTEN_TOL
        );

        let names: Vec<&str> = read.joints.iter().map(|j| j.name.as_str()).collect();
        let joints = plan.robot.joints();
        assert_eq!(names, joints.names());
        let limits = plan.robot.joint_limits_rad.as_array();
        for (i, (joint, body)) in read.joints.iter().zip(&robot.joints).enumerate() {
            assert!(matches!(joint.joint_type, urdf_rs::JointType::Revolute));
            assert_eq!(joint.parent.link, body.parent);
            assert_eq!(joint.child.link, body.link);
            assert!(close(&joint.origin.xyz.0, &body.origin_m), "{}", joint.name);
            assert_eq!(joint.origin.rpy.0, [0.0; 3]);
            assert!(close(&joint.axis.xyz.0, &body.axis));
            let l = &joint.limit;
            assert!(
                close(
                    &[l.lower, l.upper],
                    &limits[joints.absent() + i % joints.per_leg()]
                ),
                "{}",
                joint.name
            );
            let servo = body.position_servo();
            assert!(close(&[l.effort], &[servo.max_torque_nm.unwrap()]));
            assert!(close(&[l.velocity], &[servo.no_load_speed_rad_s.unwrap()]));
        }
        // The plan's lengths along the right leg: the first hip joint at half the hip width,
        // the knee a thigh below the hip, the ankle a shank below the knee.
        let r = &plan.robot;
        let knee = joints.index("r_knee").unwrap();
        assert!(close(
            &read.joints[0].origin.xyz.0,
            &[0.0, -r.hip_width_m / 2.0, 0.0]
        ));
        assert!(close(
            &read.joints[knee].origin.xyz.0,
            &[0.0, 0.0, -r.thigh_m]
        ));
        assert!(close(
            &read.joints[knee + 1].origin.xyz.0,
            &[0.0, 0.0, -r.shank_m]
        ));
    }
}

#[test]
fn robot_urdf_gives_a_servo_without_limits_the_written_stand_in() {
    let mut plan = Plan::default();
    plan.robot.servo.preset = Preset::Ideal;
    let read = urdf_rs::read_from_string(&urdf::robot_urdf(&plan)).unwrap();
    for joint in &read.joints {
        assert_eq!(
            (joint.limit.effort, joint.limit.velocity),
            (urdf::UNLIMITED, urdf::UNLIMITED)
        );
    }
}

/// `attribute` of `node` as numbers.
fn numbers(node: roxmltree::Node, attribute: &str) -> Vec<f64> {
    node.attribute(attribute)
        .unwrap_or_else(|| panic!("{:?} has no {attribute}", node.tag_name()))
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn robot_xml_is_well_formed_and_names_every_joint_and_actuator() {
    for plan in plans() {
        let robot = Robot::new(&plan);
        let text = mjcf::robot_xml(&plan);
        let doc = roxmltree::Document::parse(&text).unwrap();
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "mujoco");
        let find = |tag: &'static str| doc.descendants().filter(move |n| n.has_tag_name(tag));
        let compiler = find("compiler").next().unwrap();
        assert_eq!(compiler.attribute("angle"), Some("radian"));
        let option = find("option").next().unwrap();
        assert!(close(&numbers(option, "timestep"), &[plan.sim.dt_s]));
        // A free pelvis in the world.
        let free = find("freejoint").next().unwrap();
        let pelvis = free.parent_element().unwrap();
        assert_eq!(pelvis.attribute("name"), Some(PELVIS));
        assert_eq!(
            pelvis.parent_element().unwrap().tag_name().name(),
            "worldbody"
        );

        // Every joint: a hinge in the body of its link, nested in its parent's body, with the
        // plan's limits and the servo's armature.
        let hinges: Vec<_> = find("joint").collect();
        let names: Vec<_> = hinges
            .iter()
            .map(|j| j.attribute("name").unwrap())
            .collect();
        assert_eq!(names, plan.robot.joints().names());
        let mut mass_kg = numbers(
            pelvis
                .children()
                .find(|n| n.has_tag_name("inertial"))
                .unwrap(),
            "mass",
        )[0];
        for (hinge, joint) in hinges.iter().zip(&robot.joints) {
            assert_eq!(hinge.attribute("type"), Some("hinge"));
            assert_eq!(hinge.attribute("limited"), Some("true"));
            assert!(close(&numbers(*hinge, "range"), &joint.limit_rad));
            assert!(close(&numbers(*hinge, "axis"), &joint.axis));
            let servo = joint.position_servo();
            assert!(close(&numbers(*hinge, "armature"), &[servo.armature_kg_m2]));
            let body = hinge.parent_element().unwrap();
            assert_eq!(body.attribute("name"), Some(joint.link.as_str()));
            assert!(close(&numbers(body, "pos"), &joint.origin_m));
            let parent = body.parent_element().unwrap();
            assert_eq!(parent.attribute("name"), Some(joint.parent.as_str()));
            let inertial = body
                .children()
                .find(|n| n.has_tag_name("inertial"))
                .unwrap();
            assert!(close(&numbers(inertial, "mass"), &[joint.inertial.mass_kg]));
            assert!(close(&numbers(inertial, "pos"), &joint.inertial.com_m));
            assert!(close(
                &numbers(inertial, "diaginertia"),
                &joint.inertial.inertia_kg_m2
            ));
            mass_kg += numbers(inertial, "mass")[0];
        }
        assert!((mass_kg - robot.mass_kg()).abs() <= (1 + robot.joints.len()) as f64 * WRITTEN_TOL);

        // One position actuator per joint, named as it, with the servo's numbers.
        let actuators: Vec<_> = find("position").collect();
        assert_eq!(actuators.len(), plan.robot.joints().count());
        for (actuator, joint) in actuators.iter().zip(&robot.joints) {
            assert_eq!(actuator.attribute("name"), Some(joint.name));
            assert_eq!(actuator.attribute("joint"), Some(joint.name));
            let servo = joint.position_servo();
            assert!(close(
                &numbers(*actuator, "kp"),
                &[servo.stiffness_nm_per_rad]
            ));
            assert!(close(
                &numbers(*actuator, "kv"),
                &[servo.damping_nm_s_per_rad]
            ));
            let stall = servo.max_torque_nm.unwrap();
            assert_eq!(actuator.attribute("forcelimited"), Some("true"));
            assert!(close(&numbers(*actuator, "forcerange"), &[-stall, stall]));
        }

        // Two sole boxes and the floor collide, with the plan's friction; nothing else does.
        let colliding: Vec<_> = find("geom")
            .filter(|g| g.attribute("class") == Some("contact"))
            .map(|g| g.attribute("name").unwrap())
            .collect();
        assert_eq!(colliding, ["floor", "r_foot_sole", "l_foot_sole"]);
        let contact_class = find("default")
            .find(|d| d.attribute("class") == Some("contact"))
            .unwrap();
        let geom = contact_class.first_element_child().unwrap();
        assert!(close(&numbers(geom, "friction")[..1], &[plan.sim.friction]));
        for sole in find("geom").filter(|g| g.attribute("type") == Some("box")) {
            assert!(close(&numbers(sole, "size"), &robot.sole_half_extents_m));
            assert!(close(&numbers(sole, "pos"), &robot.sole_center_m));
        }
        // The neighbouring links' contacts excluded.
        let excluded: Vec<_> = find("exclude")
            .map(|e| (e.attribute("body1").unwrap(), e.attribute("body2").unwrap()))
            .collect();
        let neighbours: Vec<_> = robot
            .joints
            .iter()
            .map(|j| (j.parent.as_str(), j.link.as_str()))
            .collect();
        assert_eq!(excluded, neighbours);
    }
}

#[test]
fn robot_xml_leaves_a_servo_without_a_torque_limit_unlimited() {
    let mut plan = Plan::default();
    plan.robot.servo.preset = Preset::Ideal;
    let text = mjcf::robot_xml(&plan);
    let doc = roxmltree::Document::parse(&text).unwrap();
    let actuators: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("position"))
        .collect();
    assert_eq!(actuators.len(), plan.robot.joints().count());
    for a in actuators {
        assert_eq!(a.attribute("forcelimited"), Some("false"));
        assert_eq!(a.attribute("forcerange"), None);
        assert!(close(
            &numbers(a, "kp"),
            &[zmpwalk::body::IDEAL_STIFFNESS_NM_PER_RAD]
        ));
    }
}
