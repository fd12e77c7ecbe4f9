//! What the page draws, in metres and seconds: the stick figure at every exported sample, the
//! ranges of the plotted quantities and the tick spacing of an axis (the support polygon of every
//! phase is `Walk::support`). The page only maps these numbers to pixels.
//!
//! The figure is the robot of [`crate::kinematics`]: the pelvis centre (the COM) at height `zc`,
//! the hip joints `hip_width / 2` to either side (turned with the pelvis's heading, with hip
//! yaw), knees and ankles as the IK places them, and each flat sole `ankle_height` below its
//! ankle, `foot_length × foot_width` about it at the sole's heading.

use crate::walk::Walk;
use serde::Serialize;

/// The stick figure's points, each `[x, y, z]` \[m\] in the world frame; per foot the back,
/// front, right and left edge midpoints of the sole (turned with it); last the model ZMP on the
/// ground.
pub const FIGURE_POINTS: [&str; 16] = [
    "pelvis",
    "r_hip",
    "r_knee",
    "r_ankle",
    "r_heel",
    "r_toe",
    "r_sole_right",
    "r_sole_left",
    "l_hip",
    "l_knee",
    "l_ankle",
    "l_heel",
    "l_toe",
    "l_sole_right",
    "l_sole_left",
    "zmp",
];

/// The stick figure at sample `k` of the walk, in [`FIGURE_POINTS`] order.
pub fn figure(walk: &Walk, k: usize) -> [[f64; 3]; 16] {
    let robot = &walk.plan.robot;
    let (hl, hw) = (robot.foot_length_m / 2.0, robot.foot_width_m / 2.0);
    let pose = &walk.poses[k];
    let mut points = [[0.0; 3]; 16];
    points[0] = [walk.com[0].com[k], walk.com[1].com[k], robot.com_height_m];
    for leg in 0..2 {
        let [x, y, z] = pose.ankle[leg];
        let sole_z = z - robot.ankle_height_m;
        // The sole's forward (c, s) and left (−s, c) directions: (1, 0) and (0, 1) at heading 0.
        let (s, c) = libm::sincos(pose.foot_yaw_rad[leg]);
        points[1 + 7 * leg..8 + 7 * leg].copy_from_slice(&[
            pose.hip[leg],
            pose.knee[leg],
            pose.ankle[leg],
            [x - hl * c, y - hl * s, sole_z],
            [x + hl * c, y + hl * s, sole_z],
            [x + hw * s, y - hw * c, sole_z],
            [x - hw * s, y + hw * c, sole_z],
        ]);
    }
    points[15] = [walk.com[0].zmp[k], walk.com[1].zmp[k], 0.0];
    points
}

/// The stick figure at every exported sample, flat: `3 · FIGURE_POINTS.len()` values per row.
pub fn figure_rows(walk: &Walk) -> Vec<f64> {
    walk.export_indices()
        .flat_map(|k| figure(walk, k))
        .flatten()
        .collect()
}

/// Ranges of what the page plots, over the exported samples: `[min, max]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bounds {
    /// Ground area covered by the soles, the COM path and both ZMPs: `[x_min, x_max, y_min,
    /// y_max]` \[m\].
    pub ground_m: [f64; 4],
    /// x of the ZMP reference, the model ZMP, the multi-mass ZMP and the COM \[m\].
    pub x_m: [f64; 2],
    /// y of the ZMP reference, the model ZMP, the multi-mass ZMP and the COM \[m\].
    pub y_m: [f64; 2],
    /// Support margins of the model and the multi-mass ZMP, with zero and the required margin
    /// `verify.min_margin_m` \[m\].
    pub margin_m: [f64; 2],
    /// The joint angles \[rad\].
    pub joints_rad: [f64; 2],
    /// The joints' torques: their peaks and usable torques, symmetric about zero \[N·m\].
    pub torque_nm: [f64; 2],
    /// The joints' speeds: their peaks and speed limits, symmetric about zero \[rad/s\].
    pub speed_rad_s: [f64; 2],
    /// Highest point of the figure \[m\].
    pub height_m: f64,
}

/// `±` the largest of `values` (the finite ones), a little wider to leave room for the curve
/// at the top; `±1` when none is above zero.
fn symmetric(values: impl IntoIterator<Item = f64>) -> [f64; 2] {
    let m = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        * 1.08;
    let m = if m > 0.0 { m } else { 1.0 };
    [-m, m]
}

fn widen(range: &mut [f64; 2], v: f64) {
    range[0] = range[0].min(v);
    range[1] = range[1].max(v);
}

impl Bounds {
    pub fn new(walk: &Walk) -> Bounds {
        let empty = [f64::INFINITY, f64::NEG_INFINITY];
        let (mut gx, mut gy, mut x, mut y, mut joints) = (empty, empty, empty, empty, empty);
        let mut height_m: f64 = 0.0;
        let mut margin = [0.0, walk.plan.verify.min_margin_m];
        let robot = &walk.plan.robot;
        for f in &walk.plan.footprints {
            for [cx, cy] in crate::footsteps::sole_corners(
                f.xy(),
                f.yaw_rad,
                robot.foot_length_m,
                robot.foot_width_m,
            ) {
                widen(&mut gx, cx);
                widen(&mut gy, cy);
            }
        }
        for k in walk.export_indices() {
            for axis in 0..2 {
                let range = if axis == 0 { &mut x } else { &mut y };
                let ground = if axis == 0 { &mut gx } else { &mut gy };
                for v in [
                    walk.zmp_ref[axis][k],
                    walk.com[axis].zmp[k],
                    walk.multibody.zmp_m[axis][k],
                    walk.com[axis].com[k],
                ] {
                    widen(range, v);
                    widen(ground, v);
                }
            }
            widen(&mut margin, walk.support_margin_m[k]);
            widen(&mut margin, walk.multibody.margin_m[k]);
            for &q in &walk.poses[k].joints {
                widen(&mut joints, q);
            }
            for p in figure(walk, k) {
                height_m = height_m.max(p[2]);
            }
        }
        let servo = &walk.verification.servo;
        Bounds {
            ground_m: [gx[0], gx[1], gy[0], gy[1]],
            x_m: x,
            y_m: y,
            margin_m: margin,
            joints_rad: joints,
            torque_nm: symmetric(
                servo
                    .peak_torque_nm
                    .iter()
                    .copied()
                    .chain(servo.usable_torque_nm.iter().flatten().copied()),
            ),
            speed_rad_s: symmetric(
                servo
                    .peak_speed_rad_s
                    .iter()
                    .copied()
                    .chain(servo.speed_limit_rad_s.iter().flatten().copied()),
            ),
            height_m,
        }
    }
}

/// An axis with round tick marks: `min` and `max` are multiples of `step`, and `step` is 1, 2 or
/// 5 times a power of ten.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Axis {
    pub min: f64,
    pub max: f64,
    pub step: f64,
}

/// The axis with the smallest round step that covers `[lo, hi]` in at most `max_ticks` steps
/// (at least one). An empty range is widened by 5 % of `1 + |value|` to either side.
pub fn nice_axis(lo: f64, hi: f64, max_ticks: usize) -> Axis {
    let (mut lo, mut hi) = (lo.min(hi), lo.max(hi));
    let scale = 1.0 + lo.abs().max(hi.abs());
    if hi - lo < 1e-12 * scale {
        lo -= 0.05 * scale;
        hi += 0.05 * scale;
    }
    let raw = (hi - lo) / max_ticks.max(1) as f64;
    let magnitude = libm::pow(10.0, libm::floor(libm::log10(raw)));
    let step = [1.0, 2.0, 5.0, 10.0]
        .map(|m| m * magnitude)
        .into_iter()
        .find(|s| *s >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * magnitude);
    let min = libm::floor(lo / step) * step;
    let max = (libm::ceil(hi / step) * step).max(min + step);
    Axis { min, max, step }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Plan;
    use crate::table::JointTable;

    #[test]
    fn figure_joins_the_pose_and_the_table() {
        let walk = crate::plan(&Plan::default()).unwrap();
        let table = JointTable::new(&walk);
        let rows = figure_rows(&walk);
        let width = 3 * FIGURE_POINTS.len();
        assert_eq!(rows.len(), table.len() * width);
        let column = |name: &str| table.columns().iter().position(|c| *c == name).unwrap();
        let point = |name: &str| 3 * FIGURE_POINTS.iter().position(|c| *c == name).unwrap();
        for (fig, row) in rows.chunks_exact(width).zip(table.rows()) {
            for (p, c) in [
                ("pelvis", "pelvis_x_m"),
                ("r_ankle", "r_ankle_x_m"),
                ("l_ankle", "l_ankle_x_m"),
            ] {
                assert_eq!(&fig[point(p)..point(p) + 3], &row[column(c)..column(c) + 3]);
            }
            assert_eq!(fig[point("zmp")], row[column("zmp_x_m")]);
            assert_eq!(fig[point("zmp") + 1], row[column("zmp_y_m")]);
            // Soles are flat, one ankle height below the ankle, foot length and width wide.
            for leg in ["r", "l"] {
                let ankle = &fig[point(&format!("{leg}_ankle"))..][..3];
                let heel = &fig[point(&format!("{leg}_heel"))..][..3];
                let toe = &fig[point(&format!("{leg}_toe"))..][..3];
                let right = &fig[point(&format!("{leg}_sole_right"))..][..3];
                let left = &fig[point(&format!("{leg}_sole_left"))..][..3];
                assert!((toe[0] - heel[0] - 0.09).abs() < 1e-12);
                assert!((left[1] - right[1] - 0.05).abs() < 1e-12);
                assert!((ankle[2] - heel[2] - 0.03).abs() < 1e-12);
            }
        }
        // Hips: half the hip width beside the pelvis, at its height.
        let fig = figure(&walk, 0);
        assert!((fig[0][1] - fig[1][1] - 0.04).abs() < 1e-12);
        assert!((fig[8][1] - fig[0][1] - 0.04).abs() < 1e-12);
        assert_eq!(fig[1][2], 0.20);
    }

    #[test]
    fn bounds_cover_the_soles_and_the_paths() {
        let walk = crate::plan(&Plan::default()).unwrap();
        let b = Bounds::new(&walk);
        // Default walk: soles from x −0.045 to 0.445, y −0.065 to 0.065.
        assert!((b.ground_m[0] + 0.045).abs() < 1e-12 && (b.ground_m[1] - 0.445).abs() < 1e-12);
        assert!((b.ground_m[2] + 0.065).abs() < 1e-12 && (b.ground_m[3] - 0.065).abs() < 1e-12);
        assert!(b.x_m[0] >= b.ground_m[0] && b.x_m[1] <= b.ground_m[1]);
        assert!(b.joints_rad[0] < 0.0 && b.joints_rad[1] > 0.0);
        assert!((b.height_m - 0.20).abs() < 1e-12);
        // Both margins, zero and the required margin, and nothing wider.
        let margins = walk
            .export_indices()
            .flat_map(|k| [walk.support_margin_m[k], walk.multibody.margin_m[k]]);
        let (lo, hi) = margins.fold((0.0f64, walk.plan.verify.min_margin_m), |(lo, hi), m| {
            (lo.min(m), hi.max(m))
        });
        assert_eq!(b.margin_m, [lo, hi]);
        for k in walk.export_indices() {
            let [x, y] = [0, 1].map(|a| walk.multibody.zmp_m[a][k]);
            assert!(b.x_m[0] <= x && x <= b.x_m[1] && b.y_m[0] <= y && y <= b.y_m[1]);
        }
    }

    #[test]
    fn nice_axis_covers_the_range_in_round_steps() {
        for (lo, hi, n) in [
            (0.0, 7.5, 8),
            (-0.0431, 0.0437, 5),
            (0.3, 0.3, 4),
            (-2.2, 1.1, 1),
            (5.0, -5.0, 10),
        ] {
            let a = nice_axis(lo, hi, n);
            assert!(a.min <= lo.min(hi) && a.max >= lo.max(hi), "{a:?}");
            let ticks = (a.max - a.min) / a.step;
            assert!(
                ticks <= n as f64 + 2.0 + 1e-9 && ticks >= 1.0 - 1e-9,
                "{a:?}"
            );
            let mantissa = a.step / libm::pow(10.0, libm::floor(libm::log10(a.step)));
            assert!(
                [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
                "{a:?}"
            );
        }
        assert_eq!(
            nice_axis(0.0, 7.5, 8),
            Axis {
                min: 0.0,
                max: 8.0,
                step: 1.0
            }
        );
    }
}
