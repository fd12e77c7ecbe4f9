//! The simulated robot as the page's stick figure: the points of [`zmpwalk::scene::FIGURE_POINTS`]
//! (all but the model ZMP) of a replay's sample, in the world frame \[m\].
//!
//! Forward kinematics along [`zmpwalk::body`]'s tree from the sample's pelvis pose and measured
//! joint angles: with `R₀ = Rz(yaw)·Ry(pitch)·Rx(roll)` the pelvis's orientation, each joint `j`
//! of a leg sits at `p_j = p_{j−1} + R_{j−1}·o_j` (its origin `o_j` in its parent's frame) and
//! turns the chain to `R_j = R_{j−1}·Rot(a_j, q_j)` (axis `a_j`, measured angle `q_j`). The hip
//! point is the hip roll joint (where the hip yaw's axis meets it), the knee the knee joint, the
//! ankle the ankle pitch joint; the
//! sole's edge midpoints are `ankle + R_foot·(±l/2, 0, −h)` and `(0, ±w/2, −h)` (foot length l,
//! width w, ankle height h), as the planner's figure has them on a flat foot. The multibody is
//! in reduced coordinates, so these are the simulated links' own positions (to rapier's f32).

use crate::outcome::Sample;
use nalgebra::{Rotation3, Unit, Vector3};
use zmpwalk::body::Robot;

/// The figure's points of a simulated sample: [`zmpwalk::scene::FIGURE_POINTS`] without the last
/// (`zmp`), each `[x, y, z]` \[m\].
pub const SIM_FIGURE_POINTS: usize = 15;

/// The stick figure of sample `s` of a replay of `robot`, in [`zmpwalk::scene::FIGURE_POINTS`]
/// order (the model ZMP left out).
pub fn figure(robot: &Robot, s: &Sample) -> [[f64; 3]; SIM_FIGURE_POINTS] {
    let [roll, pitch, yaw] = s.pelvis_rpy_rad;
    let pelvis = Rotation3::from_euler_angles(roll, pitch, yaw);
    let [hl, hw, half_h] = robot.sole_half_extents_m;
    let h = 2.0 * half_h;
    let mut points = [[0.0; 3]; SIM_FIGURE_POINTS];
    points[0] = s.pelvis_m;
    // Joints per leg, and where the hip roll is among them (after the hip yaw, if any).
    let n = robot.joints.len() / 2;
    let roll = n - 5;
    for leg in 0..2 {
        let mut p = Vector3::from(s.pelvis_m);
        let mut r = pelvis;
        let mut at = [[0.0; 3]; 6];
        for (j, joint) in robot.joints[n * leg..n * (leg + 1)].iter().enumerate() {
            p += r * Vector3::from(joint.origin_m);
            at[j] = p.into();
            let axis = Unit::new_normalize(Vector3::from(joint.axis));
            r *= Rotation3::from_axis_angle(&axis, s.angle_rad[n * leg + j]);
        }
        let ankle = Vector3::from(at[roll + 3]);
        let edge = |x: f64, y: f64| -> [f64; 3] { (ankle + r * Vector3::new(x, y, -h)).into() };
        points[1 + 7 * leg..8 + 7 * leg].copy_from_slice(&[
            at[roll],
            at[roll + 2],
            at[roll + 3],
            edge(-hl, 0.0),
            edge(hl, 0.0),
            edge(0.0, -hw),
            edge(0.0, hw),
        ]);
    }
    points
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::simulate;
    use zmpwalk::Plan;
    use zmpwalk::scene::FIGURE_POINTS;
    use zmpwalk::table::JointTable;

    #[test]
    fn the_figures_soles_are_the_simulated_soles() {
        // The chain from the pelvis pose and measured angles ends where rapier has each sole's
        // bottom face: the heel–toe midpoint is the sole's centre within 10 µm (f32 link poses
        // over a 0.3 m chain) at every sample of the default walk, and the pelvis is the sample's.
        let plan = Plan::default();
        let walk = zmpwalk::plan(&plan).unwrap();
        let table = JointTable::new(&walk);
        let sim = simulate(&walk, &table).unwrap();
        let robot = Robot::new(&plan);
        assert_eq!(FIGURE_POINTS[SIM_FIGURE_POINTS], "zmp");
        let at = |name: &str| FIGURE_POINTS.iter().position(|p| *p == name).unwrap();
        for s in &sim.samples {
            let f = figure(&robot, s);
            assert_eq!(f[at("pelvis")], s.pelvis_m);
            for (leg, side) in ["r", "l"].into_iter().enumerate() {
                let (heel, toe) = (
                    f[at(&format!("{side}_heel"))],
                    f[at(&format!("{side}_toe"))],
                );
                for a in 0..3 {
                    let mid = (heel[a] + toe[a]) / 2.0;
                    let centre = s.soles[leg].center_m[a];
                    assert!(
                        (mid - centre).abs() < 1e-5,
                        "t {} {side} axis {a}: {mid} vs {centre}",
                        s.t_s
                    );
                }
            }
        }
    }
}
