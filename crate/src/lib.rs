//! # zmpwalk
//!
//! Walking patterns for a small 10-DOF biped (per leg: hip roll, hip pitch, knee, ankle pitch,
//! ankle roll), after Huy, Phuong, Loc & Cuong 2013, "A simple walking control method for biped
//! robot with stable gait" (Journal of Computer Science and Cybernetics 29(2)), or a 12-DOF one
//! with a hip yaw first in each leg (`robot.hip_yaw`), whose footprints turn
//! ([`kinematics::Joints`]).
//!
//! The robot is a 3D linear inverted pendulum on a horizontal plane — per axis a cart-table with
//! state `[x, ẋ, ẍ]`, input jerk and output ZMP `p = x − (zc/g)·ẍ` — whose mass sits at the
//! pelvis centre at height `zc`. Given footprints, the crate
//!
//! 1. lays out the support phases ([`footsteps`]) and the zigzag ZMP reference ([`zmp_reference`]),
//! 2. finds a COM path whose model ZMP follows it ([`com`]: the paper's LQ servo, Kajita's preview
//!    control, or the exact boundary-value solution),
//! 3. moves the swing foot ([`swing`]) and solves both legs' joint angles in closed form, the
//!    exported rows checked by forward kinematics ([`kinematics`]),
//! 4. samples the result into a joint table ([`table`]) and writes it out ([`export`]: CSV, JSON,
//!    and a C header of 16-bit integers for the robot's firmware, [`export::firmware`]),
//! 5. checks the walk with the legs' masses — multi-mass ZMP, support margins, a verdict and an
//!    optional multi-body correction ([`verify`]) — and finds the fastest stable gait per
//!    controller ([`frontier`]); [`summary`] says the walk's facts in words for the CLI and the
//!    page, [`scene`] holds the geometry the browser page draws;
//! 6. describes the robot as rigid bodies ([`body`]) for the robot-model exports and the
//!    physics replay, the crate `zmpwalk-physics` (crate/physics), which plays the joint table
//!    on the servos in rapier3d, says whether the robot walks, falls, rocks or slips, and finds
//!    the nearest plan that walks on them;
//! 7. adds IMU feedback to the table's rows in the firmware's integers ([`stabilizer`]: the
//!    pelvis's fused tilt to the support legs' ankles and hips; off by default), which the
//!    physics replay plays with a modelled IMU.
//!
//! [`walk::plan`] runs the whole pipeline. The core is pure computation: no I/O, no clocks, no
//! web types; the command-line tool (crate/cli) and the WebAssembly bindings (crate/web, the
//! page's planner module, and crate/physics-web) wrap it.

pub mod body;
pub mod com;
pub mod compare;
pub mod compliance;
pub mod dynamics;
pub mod error;
pub mod export;
pub mod footsteps;
pub mod frontier;
pub mod kinematics;
pub mod messages;
pub mod names;
pub mod plan;
pub mod pose;
pub mod random;
pub mod robot;
pub mod scene;
pub mod servo;
pub mod setting;
pub mod stabilizer;
pub mod summary;
pub mod support;
pub mod swing;
pub mod table;
pub mod verify;
pub mod walk;
pub mod zmp_reference;

/// The unit tests' property-test settings: `cases` cases from a fixed seed, so that CI is
/// reproducible. Native only: proptest does not build for wasm32.
#[cfg(all(test, not(target_arch = "wasm32")))]
fn seeded(cases: u32, seed: u64) -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}

pub use error::PlanError;
pub use plan::Plan;
pub use walk::{Walk, plan};
