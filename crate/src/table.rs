//! The joint table: one row per export sample (every `export_period_s`, the paper's Tc), with
//! time, the ten joint angles, the pelvis, both ankle joints (height above the ground), the ZMP
//! reference and the model ZMP. The column order is [`COLUMNS`]; `joints.csv`, `result.json`,
//! the firmware header and the page's typed array all use it.

use crate::walk::Walk;

/// Column names, units in the suffix.
pub const COLUMNS: [&str; WIDTH] = [
    "t_s",
    "r_hip_roll_rad",
    "r_hip_pitch_rad",
    "r_knee_rad",
    "r_ankle_pitch_rad",
    "r_ankle_roll_rad",
    "l_hip_roll_rad",
    "l_hip_pitch_rad",
    "l_knee_rad",
    "l_ankle_pitch_rad",
    "l_ankle_roll_rad",
    "pelvis_x_m",
    "pelvis_y_m",
    "pelvis_z_m",
    "r_ankle_x_m",
    "r_ankle_y_m",
    "r_ankle_z_m",
    "l_ankle_x_m",
    "l_ankle_y_m",
    "l_ankle_z_m",
    "zmp_ref_x_m",
    "zmp_ref_y_m",
    "zmp_x_m",
    "zmp_y_m",
];

/// Number of columns.
pub const WIDTH: usize = 24;
/// Index of the first joint-angle column; the ten angles follow in `ALL_JOINT_NAMES` order.
pub const FIRST_JOINT: usize = 1;

/// The exported rows, flat and row-major (`WIDTH` values per row).
#[derive(Debug, Clone, PartialEq)]
pub struct JointTable {
    pub data: Vec<f64>,
}

impl JointTable {
    /// Decimates the walk's samples to the export period.
    pub fn new(walk: &Walk) -> JointTable {
        let zc = walk.plan.robot.com_height_m;
        // One row in `COLUMNS` order per export sample.
        let rows: Vec<[f64; WIDTH]> = walk
            .export_indices()
            .map(|k| {
                let pose = &walk.poses[k];
                let j = &pose.joints;
                let [[rx, ry, rz], [lx, ly, lz]] = pose.ankle;
                [
                    walk.t_s[k],
                    j[0],
                    j[1],
                    j[2],
                    j[3],
                    j[4],
                    j[5],
                    j[6],
                    j[7],
                    j[8],
                    j[9],
                    walk.com[0].com[k],
                    walk.com[1].com[k],
                    zc,
                    rx,
                    ry,
                    rz,
                    lx,
                    ly,
                    lz,
                    walk.zmp_ref[0][k],
                    walk.zmp_ref[1][k],
                    walk.com[0].zmp[k],
                    walk.com[1].zmp[k],
                ]
            })
            .collect();
        JointTable {
            data: rows.into_flattened(),
        }
    }

    /// Rows of `WIDTH` values.
    pub fn rows(&self) -> std::slice::ChunksExact<'_, f64> {
        self.data.chunks_exact(WIDTH)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / WIDTH
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
}
