//! The physics replay: the joint table played on the robot's servos in a rigid-body simulation
//! (rapier3d), and whether the robot walks.
//!
//! **Packaging.** A crate of its own over the core (`zmpwalk`), so that rapier3d is a dependency
//! of what replays, the CLI and the page's physics module, and not of the page's planner module.
//! rapier3d's default features (`dim3`, `f32`, `std`) are the ones it needs (none to turn off);
//! `enhanced-determinism` makes its arithmetic the same on every target.
//!
//! **Robot** ([`zmpwalk::body`]). The pelvis is a free-floating rigid body and the root of a
//! reduced-coordinate multibody (rapier's `MultibodyJointSet`, Featherstone's articulated
//! bodies): per leg five revolute joints (six with the hip yaw) with the plan's limits, each link with the mass and
//! inertia `body` gives it. The soles are boxes on the foot links, the only colliders: contacts
//! between the links are off (they are not modelled as shapes), and so is every joint's
//! contact between the two bodies it joins; the two soles may touch each other (a swing foot
//! that knocks the stance foot is a real failure). The floor is a fixed half-space `z ≤ 0`;
//! floor and soles both have the Coulomb friction `sim.friction` (their average is what rapier
//! applies) and no restitution.
//!
//! **Servos** (the law both simulators implement: `tests/mujoco/crosscheck.py` plays it in MuJoCo). Each joint has a position
//! motor (`MotorModel::ForceBased`, so its gains are in N·m/rad and N·m·s/rad) with the numbers
//! of [`zmpwalk::body::Joint::position_servo`]:
//!
//! ```text
//! τ = kp·(q_cmd − q) − kv·q̇,   |τ| ≤ τs          (kp, kv, stall torque τs; no limit for ideal)
//! |Δq_cmd| ≤ ω₀·(1 − |τ|/τs)·dt                   the command slewed by the torque–speed line
//! q_target(t) = q_table(t − d)                     the command delay d, to the physics step
//! |τ_f| ≤ F                                        the gear train's dry friction
//! ```
//!
//! The dry friction is rapier's per-degree-of-freedom joint friction (`Multibody::frictions`,
//! which rapier documents as MuJoCo's `frictionloss`): a constraint that drives the joint's
//! speed to zero with an impulse bounded by `F·dt`, solved with the motor and the contacts. So a
//! joint whose other torques stay within F does not move (tests/physics.rs), and a moving one
//! loses F of torque, as MuJoCo's `frictionloss` does. An explicit `−F·sign(q̇)` would instead
//! chatter about zero speed and never hold. The friction is not in the reported torque: that is
//! the motor's. The delay is `round(d / dt)` steps: each joint's servo receives the target the
//! replay gave it that many steps before (row 0's command before the first), read from the table
//! at that step rather than kept in flight, so a long delay costs no memory.
//!
//! rapier solves the motor implicitly: the impulse it applies over a step is
//! `dt·(kp·(q_cmd − q⁺) − kv·q̇⁺)`, clamped to `±τs·dt`, with `q⁺ = q + dt·q̇⁺` and `q̇⁺` the
//! state at the end of the step (its soft-constraint coefficients `erp = kp/(dt·kp + kv)` and
//! `cfm = 1/(dt²·kp + dt·kv)`). rapier does not report the impulses of a multibody's internal
//! constraints, so the torque reported ([`Sample::torque_nm`], the loads) is this law
//! evaluated on the state after each step and clamped: the torque applied, as far as the
//! solver converges (standing, the knee torques equal the planner's inverse dynamics within
//! 5 %, tests/physics.rs). `q_cmd` moves towards the table's value by at most the
//! torque–speed line's step at the previous step's torque.
//!
//! The rotor inertia J is rapier's per-degree-of-freedom armature (it adds J to the joint's
//! diagonal of the mass matrix, as MuJoCo's `armature` does): on the default XM430-W350,
//! 3.75·10⁻³ kg·m², three thousand times the foot link's own 1.1·10⁻⁶ kg·m² about the ankle.
//! Backlash (`robot.servo.backlash_rad`) is not modelled: neither rapier's joints nor MuJoCo's
//! have gear play. rapier's default joint damping (0.1 N·m·s/rad on every angular degree of
//! freedom of a multibody, the free pelvis's included) is set to zero: the servo's damper is
//! the only one.
//!
//! **Commands.** The servos are commanded the table's command columns (`*_cmd_rad`, what the
//! firmware plays: the planned angles with the servos' give compensated, [`zmpwalk::compliance`]).
//! The robot starts in row 0's planned pose (pelvis at the row's pelvis position, upright and at
//! the row's heading, soles flat on the floor), holds row 0's command for `sim.settle_s`, then
//! plays the rows:
//! `sim.command` `hold` commands row k from `t_k` to `t_k + export_period_s` (zero-order hold,
//! the firmware's `gait_tick`), `linear` moves from row k to row k + 1 over that period. The
//! table already ends with the plan's `timing.end_s` of standing (the plan's duration includes
//! it), so the replay ends at the last row's time with no further hold. The physics step is
//! `sim.dt_s` (≤ 1 ms, `export_period_s` a multiple of it).
//!
//! **Result.** One [`Sample`] per row at the row's time: pelvis and sole poses, each sole's
//! contact ([`Contact`]: `flat` when three or more of its contact points carry load, `tilted`
//! on an edge or a corner, `off`), its centre of pressure (the contact points weighted by the
//! solver's normal impulses) and normal force, and each joint's measured angle, tracking error
//! (the row's angle minus the measured one) and motor torque. Per joint, the peak torque and
//! the time at the torque limit over the walk (the settle excluded).
//!
//! **Verdict** ([`Verdict`], thresholds in the plan's `sim` section), checked at every row:
//!
//! - `falls`: the pelvis drops more than `max_pelvis_drop_m` below the plan's pelvis height,
//!   or tilts more than `max_pelvis_tilt_rad` from upright. The replay stops there: the robot
//!   has no colliders but its soles, and what follows is no longer the table's walk.
//! - `rocks`: a sole that the plan has on the ground tilts more than `max_sole_tilt_rad`.
//! - `slips`: such a sole slides more than `max_sole_slip_m` from where it stood when it first
//!   carried load in that stance, or the final pelvis lies more than `max_final_error_m`
//!   (horizontally) from the plan's, or its heading more than `max_final_heading_error_rad`
//!   from the plan's (a turn the soles did not follow: they twisted on the floor).
//! - `walks` otherwise.
//!
//! The verdict is the most severe kind that occurred (falls, then rocks, then slips);
//! [`Simulation::first_failure`] is the first failure of that kind and
//! [`Simulation::failures`] the first of each kind. A fall is a result, not an error.
//!
//! **Determinism.** The replay is pure (no I/O, no clocks) and rapier runs with
//! `enhanced-determinism`: the same plan gives the same bytes of `sim.csv` natively and in
//! wasm32 (a test pins the digest of the default walk's).
//!
//! Sources: rapier's user guide (multibody joints, joint motors) and its source for the motor
//! and armature formulas above; R. Featherstone, *Rigid Body Dynamics Algorithms* (2008), for
//! reduced coordinates; the MuJoCo documentation's `position` actuator and `armature`.

mod answer;
mod figure;
pub mod fix;
pub mod imu;
mod model;
mod outcome;
mod push;
mod report;

use imu::ImuModel;
use model::Model;
use zmpwalk::body::{self, MIN_ARMATURE_KG_M2};
use zmpwalk::error::{FieldPath, InputError};
use zmpwalk::export::firmware::{Firmware, Quantizer};
use zmpwalk::footsteps::wrap_angle;
use zmpwalk::kinematics::ALL_JOINT_NAMES;
use zmpwalk::kinematics::PerJoint;
use zmpwalk::plan::{MAX_SIM_STEPS, SimCommand};
use zmpwalk::stabilizer::{ImuCounts, Stabilizer};
use zmpwalk::table::{self, FIRST_JOINT, JointTable};
use zmpwalk::walk::Walk;
use zmpwalk::{Plan, PlanError};

pub use answer::Answer;
pub use figure::{SIM_FIGURE_POINTS, figure};
pub use outcome::{
    Cause, Contact, Failure, JointLoad, Sample, Simulation, Sole, Stabilized, Verdict,
};
pub use push::{Axis, MAX_PUSH_IMPULSE_NS, PUSH_DURATION_S, Push, PushError, Tolerance, tolerance};
pub use report::{SIM_FORMAT, sample_columns, sample_values, sim_csv, sim_json};

/// What the physics replay needs beyond the `sim` fields' ranges (checked with the plan):
/// every servo model's rotor inertia at least [`MIN_ARMATURE_KG_M2`],
/// `timing.export_period_s` a whole number of physics steps, and at most [`MAX_SIM_STEPS`]
/// of them. Checked when the replay runs ([`simulate`]), so that a plan
/// that is never simulated is not refused for its table period. Call after
/// [`Plan::validate`].
pub fn check_plan(plan: &Plan) -> Result<(), InputError> {
    let (period_s, dt_s) = (plan.timing.export_period_s, plan.sim.dt_s);
    let ratio = period_s / dt_s;
    if (ratio - ratio.round()).abs() > 1e-9 * ratio {
        return Err(InputError::SimStep {
            export_period_s: period_s,
            dt_s,
        });
    }
    // Each servo model's armature (the ideal stand-in has its own, zmpwalk::body).
    let joints = plan.robot.joints();
    let servo = &plan.robot.servo;
    let overrides = servo.joints.as_array();
    for (&joint, p) in joints.names().iter().zip(&servo.params(joints)) {
        if p.stiffness_nm_per_rad.is_finite() && p.rotor_inertia_kg_m2 < MIN_ARMATURE_KG_M2 {
            // The field that set it: the joint's own override, else the one for all joints.
            let own = ALL_JOINT_NAMES
                .iter()
                .position(|&n| n == joint)
                .and_then(|i| overrides[i])
                .is_some_and(|o| o.rotor_inertia_kg_m2.is_some());
            let field = if own {
                FieldPath::new("robot.servo.joints").key(joint)
            } else {
                FieldPath::new("robot.servo")
            };
            return Err(InputError::SimArmature {
                field: field.key("rotor_inertia_kg_m2"),
                joint,
                value: p.rotor_inertia_kg_m2,
                limit: MIN_ARMATURE_KG_M2,
            });
        }
    }
    let steps = ((plan.sim.settle_s + plan.duration_s()) / dt_s).ceil();
    if steps > MAX_SIM_STEPS as f64 {
        return Err(InputError::TooManySimSteps {
            steps,
            settle_s: plan.sim.settle_s,
            duration_s: plan.duration_s(),
            dt_s,
            limit: MAX_SIM_STEPS,
        });
    }
    Ok(())
}

/// Replays `table` (the joint table of `walk`) on the robot of `walk.plan`. A plan the replay
/// cannot step ([`check_plan`]) is an error, and so is, with the stabilizer on, a table the
/// firmware export refuses; a fall is a result.
pub fn simulate(walk: &Walk, table: &JointTable) -> Result<Simulation, PlanError> {
    simulate_with_progress(walk, table, &mut |_| {})
}

/// [`simulate`], calling `progress` with the fraction of the rows done after each row.
pub fn simulate_with_progress(
    walk: &Walk,
    table: &JointTable,
    progress: &mut dyn FnMut(f64),
) -> Result<Simulation, PlanError> {
    simulate_offset(walk, table, [0.0; 3], progress)
}

/// [`simulate_with_progress`] on a robot whose pelvis's centre of mass lies
/// `pelvis_com_offset_m` (in the pelvis's frame) from where the plan has it: a build that is
/// not the plan's model, which the table was not planned for (the robustness test of
/// [`crate::fix`]).
pub fn simulate_offset(
    walk: &Walk,
    table: &JointTable,
    pelvis_com_offset_m: [f64; 3],
    progress: &mut dyn FnMut(f64),
) -> Result<Simulation, PlanError> {
    let perturbation = Perturbation {
        pelvis_com_offset_m,
        ..Perturbation::default()
    };
    simulate_perturbed(walk, table, &perturbation, progress).map_err(|e| match e {
        ReplayError::Plan(e) => e,
        ReplayError::Push(e) => unreachable!("a replay without pushes refused one: {e}"),
    })
}

/// What the replay does to the robot that the plan does not: the world not being the model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Perturbation {
    /// Where the pelvis's centre of mass lies from the plan's, in the pelvis's frame \[m\].
    pub pelvis_com_offset_m: [f64; 3],
    /// Pushes of the pelvis ([`Push`]), each checked against the walk ([`Push::check`]).
    pub pushes: Vec<Push>,
}

/// Why a perturbed replay cannot run: the plan ([`check_plan`]) or a push ([`Push::check`]).
#[derive(Debug, Clone, PartialEq)]
pub enum ReplayError {
    /// The plan's: what [`check_plan`] refuses, and with the stabilizer on (it plays the
    /// table's integers) what the firmware export refuses.
    Plan(PlanError),
    Push(PushError),
}

impl std::fmt::Display for ReplayError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReplayError::Plan(e) => e.fmt(f),
            ReplayError::Push(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ReplayError {}

impl From<InputError> for ReplayError {
    fn from(e: InputError) -> ReplayError {
        ReplayError::Plan(e.into())
    }
}

impl From<PushError> for ReplayError {
    fn from(e: PushError) -> ReplayError {
        ReplayError::Push(e)
    }
}

/// [`simulate_with_progress`] with a [`Perturbation`]: the pelvis's mass moved, and pushes.
pub fn simulate_perturbed(
    walk: &Walk,
    table: &JointTable,
    perturbation: &Perturbation,
    progress: &mut dyn FnMut(f64),
) -> Result<Simulation, ReplayError> {
    let Perturbation {
        pelvis_com_offset_m,
        pushes,
    } = perturbation;
    let plan = &walk.plan;
    check_plan(plan)?;
    let rows: Vec<&[f64]> = table.rows().collect();
    let duration_s = rows[rows.len() - 1][0];
    for p in pushes {
        p.check(duration_s)?;
    }
    let sim = &plan.sim;
    let mut robot = body::Robot::new(plan);
    for (com, &offset) in robot.pelvis.com_m.iter_mut().zip(pelvis_com_offset_m) {
        *com += offset;
    }
    let names = plan.robot.joints().names();
    // The servos are commanded the command columns; the robot starts in the planned pose.
    let first_command = table::first_command(plan.robot.joints());
    let commands =
        |row: &[f64]| -> Vec<f64> { row[first_command..first_command + names.len()].to_vec() };
    // The pelvis's x, y, z follow the joint angles.
    let pelvis_x = FIRST_JOINT + names.len();
    let pelvis =
        |row: &[f64]| -> [f64; 3] { [row[pelvis_x], row[pelvis_x + 1], row[pelvis_x + 2]] };
    let mut model = Model::new(
        &robot,
        pelvis(rows[0]),
        walk.poses[0].pelvis_yaw_rad,
        &rows[0][FIRST_JOINT..FIRST_JOINT + names.len()],
        sim.friction,
        sim.dt_s,
    );
    let start = commands(rows[0]);
    let mut servos: Vec<JointServo> = robot
        .joints
        .iter()
        .zip(&start)
        .map(|(joint, &q)| JointServo::new(joint.position_servo(), q, sim.dt_s))
        .collect();
    let dt = sim.dt_s;
    let per_row = plan.sim_steps_per_row();
    let n = names.len();
    // What each row commands: the table's command columns, or with the stabilizer on, what it
    // made of the row (its codes decoded), written as each row's time comes.
    let mut played: Vec<f64> = rows.iter().flat_map(|row| commands(row)).collect();
    // The target the replay gives joint `i` at step `j` of the walk (0 the first step after
    // the settle): row 0's command before it, then between rows k − 1 and k (steps
    // (k − 1)·per_row up to k·per_row) row k − 1's command held or moved linearly towards row
    // k's (with the stabilizer's correction of row k − 1 kept).
    let given = |j: isize, i: usize, played: &[f64]| -> f64 {
        let Ok(j) = usize::try_from(j) else {
            return start[i];
        };
        let (k, s) = (j / per_row + 1, j % per_row);
        let a = played[(k - 1) * n + i];
        let b = rows[k][first_command + i] + (a - rows[k - 1][first_command + i]);
        match sim.command {
            SimCommand::Hold => a,
            SimCommand::Linear => a + (b - a) * (s as f64 / per_row as f64),
        }
    };
    // What arrives at step `j`: each joint's target given its command delay before.
    let arrived = |j: isize, servos: &[JointServo], played: &[f64]| -> Vec<f64> {
        servos
            .iter()
            .enumerate()
            .map(|(i, s)| given(j - s.delay_steps as isize, i, played))
            .collect()
    };
    let period_s = plan.timing.export_period_s;
    let mut feedback = if plan.stabilizer.enabled {
        let firmware = Firmware::encode(plan, table).map_err(ReplayError::Plan)?;
        let (_, v) = model.pelvis_motion(sim.imu.position_m);
        Some(Feedback {
            stabilizer: Stabilizer::new(walk, &firmware),
            imu: ImuModel::new(&sim.imu, period_s, v),
            quantizers: firmware.quantizers,
            out: vec![0; n],
            clamped: 0,
            readings: Vec::with_capacity(rows.len()),
        })
    } else {
        None
    };
    let mut steps = 0;
    let settle_steps = (sim.settle_s / dt).round() as usize;
    for j in 0..settle_steps {
        let target = arrived(j as isize - settle_steps as isize, &servos, &played);
        step(&mut model, &mut servos, &target, dt, false);
        steps += 1;
        if let Some(f) = &mut feedback {
            // Readings every row period, the last at the settle's end (row 0's time).
            f.accumulate(&model);
            if (settle_steps - j - 1) % per_row == 0 {
                f.read(&model, period_s);
            }
        }
    }

    let mut judge = Judge::new(walk);
    let mut samples = Vec::with_capacity(rows.len());
    // The force on the pelvis now [N].
    let mut pushing_n = [0.0; 2];
    for (k, row) in rows.iter().enumerate() {
        if k > 0 {
            for s in 0..per_row {
                let j = (k - 1) * per_row + s;
                let target = arrived(j as isize, &servos, &played);
                // The pushes acting on this step, from its start.
                let t_s = j as f64 * dt;
                let force_n = pushes
                    .iter()
                    .filter(|p| p.acts_at(t_s))
                    .fold([0.0; 2], |f, p| {
                        let push = p.force_n();
                        [f[0] + push[0], f[1] + push[1]]
                    });
                // Set only when it changes: touching the pelvis body marks it modified for
                // rapier's pipeline, which changes the digits of a replay without pushes.
                if force_n != pushing_n {
                    model.push_pelvis(force_n);
                    pushing_n = force_n;
                }
                step(&mut model, &mut servos, &target, dt, true);
                steps += 1;
                if let Some(f) = &mut feedback {
                    f.accumulate(&model);
                }
            }
            if let Some(f) = &mut feedback {
                f.read(&model, period_s);
            }
        }
        let torques: Vec<f64> = servos.iter().map(|s| s.torque_nm).collect();
        let sample = sample(&model, row, &torques);
        let fell = judge.sample(k, &sample, pelvis(row));
        samples.push(sample);
        progress((k + 1) as f64 / rows.len() as f64);
        if fell {
            break;
        }
        if let Some(f) = &mut feedback {
            // Row k's command, from the reading the IMU delivers now.
            f.step(k, &mut played[k * n..(k + 1) * n]);
        }
    }

    let last = samples.len() - 1;
    let final_pelvis_m = samples[last].pelvis_m;
    let planned_pelvis_m = pelvis(rows[last]);
    let final_pelvis_yaw_rad = samples[last].pelvis_rpy_rad[2];
    let planned_pelvis_yaw_rad = walk.poses[last * plan.export_stride()].pelvis_yaw_rad;
    if judge.failure(Verdict::Falls).is_none() {
        let error = (final_pelvis_m[0] - planned_pelvis_m[0])
            .hypot(final_pelvis_m[1] - planned_pelvis_m[1]);
        judge.check(
            samples[last].t_s,
            Cause::FinalError,
            error,
            sim.max_final_error_m,
            None,
        );
        judge.check(
            samples[last].t_s,
            Cause::FinalHeading,
            wrap_angle(final_pelvis_yaw_rad - planned_pelvis_yaw_rad).abs(),
            sim.max_final_heading_error_rad,
            None,
        );
    }
    let joints = names
        .iter()
        .zip(&servos)
        .map(|(&name, s)| JointLoad {
            name,
            peak_torque_nm: s.peak_torque_nm,
            time_at_limit_s: s.steps_at_limit as f64 * dt,
            limit_nm: s.params.max_torque_nm,
        })
        .collect();
    let verdict = [Verdict::Falls, Verdict::Rocks, Verdict::Slips]
        .into_iter()
        .find(|&v| judge.failure(v).is_some())
        .unwrap_or(Verdict::Walks);
    let first_failure = judge.failure(verdict);
    let mut failures = judge.failures;
    failures.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Ok(Simulation {
        samples,
        verdict,
        first_failure,
        failures,
        final_pelvis_m,
        planned_pelvis_m,
        final_pelvis_yaw_rad,
        planned_pelvis_yaw_rad,
        joints,
        steps,
        pushes: pushes.clone(),
        stabilized: feedback.map(|f| Stabilized {
            latency_rows: f.imu.latency_rows(),
            clamped: f.clamped,
            readings: f.readings,
        }),
    })
}

/// The stabilizer in the loop: the IMU, the law, and the format its codes are in.
struct Feedback {
    stabilizer: Stabilizer,
    imu: ImuModel,
    quantizers: PerJoint<Quantizer>,
    out: Vec<i32>,
    /// Joint-rows whose correction was kept within the limits so far.
    clamped: usize,
    /// The reading each row's step got.
    readings: Vec<ImuCounts>,
}

impl Feedback {
    fn accumulate(&mut self, model: &Model) {
        let (omega, _) = model.pelvis_motion(self.imu.position_m());
        self.imu.accumulate(omega);
    }

    fn read(&mut self, model: &Model, period_s: f64) {
        let (_, rotation) = model.pelvis();
        let (_, v) = model.pelvis_motion(self.imu.position_m());
        self.imu.read(&imu::matrix(rotation), v, period_s);
    }

    /// Row `k`'s commands from the stabilizer's codes \[rad\].
    fn step(&mut self, k: usize, commands: &mut [f64]) {
        let reading = self.imu.delivered();
        let c = self.stabilizer.step(k, &reading, &mut self.out);
        self.clamped += c.clamped;
        self.readings.push(reading);
        for ((q, &code), cmd) in self.quantizers.iter().zip(&self.out).zip(commands) {
            *cmd = q.decode(code.into());
        }
    }
}

/// One joint's servo during the replay: its command delay, its command, its last torque, and
/// its load so far.
#[derive(Debug, Clone, Copy)]
struct JointServo {
    params: body::PositionServo,
    /// The command delay in steps, `round(d / dt)`: the target given at step j arrives at
    /// step j + `delay_steps`.
    delay_steps: usize,
    /// The commanded angle, slewed towards the target that arrived \[rad\].
    q_cmd: f64,
    /// The torque the motor applied in the last step \[N·m\].
    torque_nm: f64,
    /// Over the steps counted as load (the walk, not the settle): the largest |τ| and the
    /// steps at the stall torque.
    peak_torque_nm: f64,
    steps_at_limit: usize,
}

impl JointServo {
    /// A servo commanded to `q`, with the replay's step `dt`.
    fn new(params: body::PositionServo, q: f64, dt: f64) -> JointServo {
        JointServo {
            params,
            delay_steps: (params.command_delay_s / dt).round() as usize,
            q_cmd: q,
            torque_nm: 0.0,
            peak_torque_nm: 0.0,
            steps_at_limit: 0,
        }
    }

    /// Moves the command towards the target that arrived by at most the torque–speed line's
    /// step at the last torque: `ω₀·(1 − |τ|/τs)·dt`.
    fn slew(&mut self, arrived: f64, dt: f64) {
        let wanted = arrived - self.q_cmd;
        let p = &self.params;
        self.q_cmd += match (p.no_load_speed_rad_s, p.max_torque_nm) {
            (Some(w0), Some(stall)) => {
                let max = w0 * (1.0 - self.torque_nm.abs() / stall).max(0.0) * dt;
                wanted.clamp(-max, max)
            }
            (Some(w0), None) => wanted.clamp(-w0 * dt, w0 * dt),
            (None, _) => wanted,
        };
    }

    /// Takes the torque the motor applied in a step that ended at angle `q` and speed `qd`:
    /// the servo law, clamped to the stall torque (the module doc); with `load`,
    /// counts it in the peak and the time at the limit.
    fn applied(&mut self, q: f64, qd: f64, load: bool) {
        let p = &self.params;
        let law = p.stiffness_nm_per_rad * (self.q_cmd - q) - p.damping_nm_s_per_rad * qd;
        let (torque, at_limit) = match p.max_torque_nm {
            Some(stall) => (law.clamp(-stall, stall), law.abs() >= stall),
            None => (law, false),
        };
        self.torque_nm = torque;
        if load {
            self.peak_torque_nm = self.peak_torque_nm.max(torque.abs());
            self.steps_at_limit += usize::from(at_limit);
        }
    }
}

/// Slews every command towards the target that arrived, steps the model, and takes the
/// motors' torques.
fn step(model: &mut Model, servos: &mut [JointServo], target: &[f64], dt: f64, load: bool) {
    for (s, &t) in servos.iter_mut().zip(target) {
        s.slew(t, dt);
    }
    let commands: Vec<f64> = servos.iter().map(|s| s.q_cmd).collect();
    model.command(&commands);
    model.step();
    let (q, qd) = model.joints();
    for (s, (&q, &qd)) in servos.iter_mut().zip(q.iter().zip(&qd)) {
        s.applied(q, qd, load);
    }
}

/// The sample of `model` at `row`'s time, with the motors' last torques.
fn sample(model: &Model, row: &[f64], torque_nm: &[f64]) -> Sample {
    let (pelvis_m, rotation) = model.pelvis();
    let soles = model.soles().map(|s| Sole {
        center_m: s.center_m,
        rpy_rad: s.rpy_rad,
        contact: match s.loaded_points {
            0 => Contact::Off,
            1 | 2 => Contact::Tilted,
            _ => Contact::Flat,
        },
        cop_m: s.cop_m,
        normal_force_n: s.normal_force_n,
    });
    let (angle_rad, _) = model.joints();
    Sample {
        t_s: row[0],
        pelvis_m,
        pelvis_rpy_rad: model::rpy(rotation),
        soles,
        error_rad: angle_rad
            .iter()
            .enumerate()
            .map(|(j, q)| row[FIRST_JOINT + j] - q)
            .collect(),
        angle_rad,
        torque_nm: torque_nm.to_vec(),
    }
}

/// The angle of a body's z axis from the vertical, from its roll, pitch, yaw \[rad\]: the
/// z axis of `Rz(yaw)·Ry(pitch)·Rx(roll)` has the vertical component `cos roll · cos pitch`.
pub fn tilt_rad([roll, pitch, _]: [f64; 3]) -> f64 {
    libm::acos((libm::cos(roll) * libm::cos(pitch)).clamp(-1.0, 1.0))
}

/// The verdict's bookkeeping: the first failure of each kind, and where each standing sole
/// first carried load in its current stance.
struct Judge<'a> {
    walk: &'a Walk,
    /// Each sole's position `[x, y]` when it first carried load in its current stance.
    anchor_m: [Option<[f64; 2]>; 2],
    failures: Vec<Failure>,
}

impl<'a> Judge<'a> {
    fn new(walk: &'a Walk) -> Judge<'a> {
        Judge {
            walk,
            anchor_m: [None; 2],
            failures: Vec::new(),
        }
    }

    fn failure(&self, verdict: Verdict) -> Option<Failure> {
        self.failures
            .iter()
            .find(|f| f.cause.verdict() == verdict)
            .copied()
    }

    /// Records a failure of `cause` when `value` exceeds `limit` and none of its kind is
    /// recorded yet; true when it exceeds.
    fn check(
        &mut self,
        t_s: f64,
        cause: Cause,
        value: f64,
        limit: f64,
        sole: Option<&'static str>,
    ) -> bool {
        let failed = value > limit;
        if failed && self.failure(cause.verdict()).is_none() {
            self.failures.push(Failure {
                t_s,
                cause,
                value,
                limit,
                sole,
            });
        }
        failed
    }

    /// Which soles the plan has on the ground at row `k`, `[right, left]`.
    fn standing(&self, k: usize) -> [bool; 2] {
        self.walk.standing(k * self.walk.plan.export_stride())
    }

    /// Checks row `k`'s sample against the thresholds; true when the robot fell.
    fn sample(&mut self, k: usize, s: &Sample, planned_pelvis_m: [f64; 3]) -> bool {
        let sim = &self.walk.plan.sim;
        let t = s.t_s;
        let drop_m = planned_pelvis_m[2] - s.pelvis_m[2];
        let fell = self.check(t, Cause::PelvisDrop, drop_m, sim.max_pelvis_drop_m, None)
            | self.check(
                t,
                Cause::PelvisTilt,
                tilt_rad(s.pelvis_rpy_rad),
                sim.max_pelvis_tilt_rad,
                None,
            );
        let standing = self.standing(k);
        for (side, sole) in s.soles.iter().enumerate() {
            let name = if side == 0 { "right" } else { "left" };
            if !standing[side] {
                self.anchor_m[side] = None;
                continue;
            }
            let tilt = tilt_rad(sole.rpy_rad);
            self.check(t, Cause::SoleTilt, tilt, sim.max_sole_tilt_rad, Some(name));
            let xy = [sole.center_m[0], sole.center_m[1]];
            if sole.contact == Contact::Off {
                continue;
            }
            let anchor = *self.anchor_m[side].get_or_insert(xy);
            let slid_m = (xy[0] - anchor[0]).hypot(xy[1] - anchor[1]);
            self.check(t, Cause::SoleSlip, slid_m, sim.max_sole_slip_m, Some(name));
        }
        fell
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use zmpwalk::Plan;
    use zmpwalk::kinematics::Joints;

    #[test]
    fn each_cause_is_in_the_unit_of_its_threshold_and_slips_falls_or_rocks() {
        let causes = [
            Cause::PelvisDrop,
            Cause::PelvisTilt,
            Cause::SoleTilt,
            Cause::SoleSlip,
            Cause::FinalError,
            Cause::FinalHeading,
        ];
        for cause in causes {
            let field = cause.threshold_field();
            assert!(
                field.ends_with(&format!("_{}", cause.unit())),
                "{cause:?}: {field}"
            );
            assert!(field.starts_with("sim.max_"), "{field}");
            assert_ne!(cause.verdict(), Verdict::Walks);
            assert!(!cause.description().is_empty());
        }
    }

    #[test]
    fn the_pelvis_columns_follow_the_joints() {
        for hip_yaw in [false, true] {
            let joints = Joints { hip_yaw };
            let columns = zmpwalk::table::columns(joints);
            let x = FIRST_JOINT + joints.count();
            assert_eq!(
                &columns[x..x + 3],
                &["pelvis_x_m", "pelvis_y_m", "pelvis_z_m"]
            );
        }
    }

    #[test]
    fn dropped_above_the_floor_the_robot_falls_with_g_and_keeps_its_pose() {
        // Soles 5 cm above the floor: 0.1 s of free fall moves them 4.9 cm, no contact. Each
        // step is semi-implicit Euler (v += g·dt, then z += v·dt): after n steps the pelvis has
        // dropped g·dt²·n(n+1)/2 (f32: within 0.1 %), and gravity, acting on every link alike,
        // bends no joint (within 10 µrad).
        let plan = Plan::default();
        let robot = body::Robot::new(&plan);
        let angles = [0.0, -0.3, 0.6, -0.3, 0.0, 0.0, -0.3, 0.6, -0.3, 0.0];
        let dt = plan.sim.dt_s;
        let start_m = [0.0, 0.0, 0.3];
        let mut model = Model::new(&robot, start_m, 0.0, &angles, plan.sim.friction, dt);
        let n = 100;
        for _ in 0..n {
            model.command(&angles);
            model.step();
        }
        let (pelvis_m, _) = model.pelvis();
        let drop_m = start_m[2] - pelvis_m[2];
        let expected_m = 9.81 * dt * dt * (n * (n + 1)) as f64 / 2.0;
        assert!(
            (drop_m - expected_m).abs() < 1e-3 * expected_m,
            "{drop_m} vs {expected_m}"
        );
        assert!(
            pelvis_m[0].abs() < 1e-6 && pelvis_m[1].abs() < 1e-6,
            "{pelvis_m:?}"
        );
        let (q, _) = model.joints();
        for (a, b) in q.iter().zip(angles) {
            assert!((a - b).abs() < 1e-5, "{q:?}");
        }
        for s in model.soles() {
            assert_eq!(s.loaded_points, 0);
            assert!(s.center_m[2] > 0.0, "{s:?}");
        }
    }

    #[test]
    fn a_push_adds_its_impulse_to_the_robots_momentum() {
        // In the air (no contact), a push of the pelvis changes the whole robot's horizontal
        // momentum by its impulse: the joints pass it on and nothing else acts horizontally.
        // rapier's f32 arithmetic: within 0.2 % (measured: under 0.01 %); nothing along y.
        let plan = Plan::default();
        let robot = body::Robot::new(&plan);
        let angles = [0.0, -0.3, 0.6, -0.3, 0.0, 0.0, -0.3, 0.6, -0.3, 0.0];
        let dt = plan.sim.dt_s;
        let mut model = Model::new(&robot, [0.0, 0.0, 0.5], 0.0, &angles, 0.8, dt);
        let push = Push {
            t_s: 0.0,
            axis: Axis::PlusX,
            impulse_ns: 0.5,
        };
        let before = model.momentum();
        let steps = (2.0 * PUSH_DURATION_S / dt).round() as usize;
        for j in 0..steps {
            let on = push.acts_at(j as f64 * dt);
            model.push_pelvis(if on { push.force_n() } else { [0.0; 2] });
            model.command(&angles);
            model.step();
        }
        let after = model.momentum();
        let dp = [after[0] - before[0], after[1] - before[1]];
        assert!((dp[0] - 0.5).abs() < 2e-3 * 0.5, "{dp:?}");
        assert!(dp[1].abs() < 1e-6, "{dp:?}");
        for s in model.soles() {
            assert_eq!(s.loaded_points, 0, "in the air");
        }
    }

    #[test]
    fn roll_pitch_yaw_and_tilt_read_a_rotation() {
        use rapier3d::prelude::Rotation;
        let (roll, pitch, yaw) = (0.1f32, -0.2f32, 0.3f32);
        let q = Rotation::from_euler(rapier3d::glamx::EulerRot::ZYX, yaw, pitch, roll);
        let rpy = model::rpy(q);
        for (a, b) in rpy.iter().zip([roll, pitch, yaw]) {
            assert!((a - f64::from(b)).abs() < 1e-6, "{rpy:?}");
        }
        // The z axis's angle from the vertical: acos of its z component.
        let z = q * rapier3d::prelude::Vector::Z;
        let tilt = f64::from(z.z).acos();
        assert!((tilt_rad(rpy) - tilt).abs() < 1e-5, "{tilt}");
    }
}
