//! The robot model `robot.urdf` read back by urdf-rs and compared with the plan and
//! [`zmpwalk::body`]. Native only (the parser is a native dev-dependency).
#![cfg(not(target_arch = "wasm32"))]

use zmpwalk::Plan;
use zmpwalk::body::{PELVIS, Robot};
use zmpwalk::export::urdf;
use zmpwalk::kinematics::ALL_JOINT_NAMES;
use zmpwalk::servo::Preset;

/// Numbers are written with nine decimals: each read back within half a unit of the last.
const WRITTEN_TOL: f64 = 5e-10;

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= WRITTEN_TOL)
}

/// The default plan, and one with another servo, a hip mass (no empty hip link), other lengths
/// and limits and one joint's own servo.
fn plans() -> [Plan; 2] {
    let mut other = Plan::default();
    let r = &mut other.robot;
    r.servo.preset = Preset::DynamixelAx12a;
    r.servo.joints.l_knee = Some(zmpwalk::servo::Overrides {
        stall_torque_nm: Some(2.5),
        no_load_speed_rad_s: Some(3.0),
        ..Default::default()
    });
    r.mass_kg.hip = 0.03;
    r.thigh_m = 0.11;
    r.foot_length_m = 0.1;
    r.joint_limits_rad.ankle_roll = [-0.4, 0.5];
    other.validate().unwrap();
    [Plan::default(), other]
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
        assert!((total_kg - robot.mass_kg()).abs() <= 11.0 * WRITTEN_TOL);

        let names: Vec<&str> = read.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ALL_JOINT_NAMES);
        let limits = plan.robot.joint_limits_rad.as_array();
        for (i, (joint, body)) in read.joints.iter().zip(&robot.joints).enumerate() {
            assert!(matches!(joint.joint_type, urdf_rs::JointType::Revolute));
            assert_eq!(joint.parent.link, body.parent);
            assert_eq!(joint.child.link, body.link);
            assert!(close(&joint.origin.xyz.0, &body.origin_m), "{}", joint.name);
            assert_eq!(joint.origin.rpy.0, [0.0; 3]);
            assert!(close(&joint.axis.xyz.0, &body.axis));
            let l = &joint.limit;
            assert!(close(&[l.lower, l.upper], &limits[i % 5]), "{}", joint.name);
            let servo = body.position_servo();
            assert!(close(&[l.effort], &[servo.max_torque_nm.unwrap()]));
            assert!(close(&[l.velocity], &[servo.no_load_speed_rad_s.unwrap()]));
        }
        // The plan's lengths along the right leg: hip at half the hip width, knee a thigh
        // below, ankle a shank below.
        let r = &plan.robot;
        assert!(close(
            &read.joints[0].origin.xyz.0,
            &[0.0, -r.hip_width_m / 2.0, 0.0]
        ));
        assert!(close(&read.joints[2].origin.xyz.0, &[0.0, 0.0, -r.thigh_m]));
        assert!(close(&read.joints[3].origin.xyz.0, &[0.0, 0.0, -r.shank_m]));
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
