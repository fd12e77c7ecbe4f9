//! The browser binding: every `#[wasm_bindgen]` item of the page's planner module (built for
//! `wasm32` only; natively the crate is empty).
//!
//! The plan goes in once, as the same JSON text the CLI reads ([`plan_walk`]); the walk comes
//! back as a [`PlannedWalk`] whose bulk numbers leave Rust as typed arrays (`Float64Array`,
//! row-major, fixed column order) and whose summary is a small plain object. A refused plan
//! throws the binding layer's error (crate/bind, shared with the physics module): named
//! `PlanError`, the CLI's text as `message`, the plan field's path in `field` and the offending
//! footprint's index in `footprint` when there is one.
//!
//! | method | rows | columns |
//! |---|---|---|
//! | `table()` | export samples | `table_columns()` (= `joints.csv`) |
//! | `figure()` | export samples | [`figure_points`] × `[x, y, z]` |
//! | `margins()` | export samples | support margin of the model ZMP \[m\] |
//! | `phases()` (`Uint32Array`) | export samples | phase index into `support_polygons()` |
//! | `support_polygons()` | phases | `start_s, end_s, n`, then 8 vertices `x, y` (first `n` used) |
//! | `multibody()` | export samples | multi-mass ZMP `x, y` \[m\], its support margin \[m\] |
//! | `loads()` | export samples | per joint (joints.csv order, 10 or 12) torque \[N·m\], speed \[rad/s\] (= `loads.csv`), then the torque–speed line at that torque \[rad/s\] (`Infinity`: ideal) |
//!
//! The verification ([`PlannedWalk::verification`]) and the fastest stable gait ([`frontier`],
//! [`frontier_plan`]) come back as small plain objects, from the same core functions as the
//! CLI's summary and its `frontier` subcommand. The answer panel's words for the times it has no
//! answer of the physics module to show are [`answer_texts`], the footprint editor's hints
//! [`editor_hints`], and every other label, note and status line the page writes
//! [`page_texts`] (web/ places them; none is written in its modules).
#![cfg(target_arch = "wasm32")]

use serde::Serialize;
use wasm_bindgen::prelude::*;
use zmpwalk::compare;
use zmpwalk::error::{InputError, PlanError};
use zmpwalk::export::firmware::{servo_ranges, table_bytes};
use zmpwalk::export::{Exports, File, board, bundle};
use zmpwalk::footsteps::MAX_FOOTPRINTS;
use zmpwalk::footsteps::sole_corners;
use zmpwalk::footsteps::{self, Direction, Footprint, Turn};
use zmpwalk::frontier::{self, Bracket, Probe};
use zmpwalk::kinematics::{ALL_JOINT_NAMES, Joints, joint_words};
use zmpwalk::names::by_name;
use zmpwalk::plan::{ControllerKind, Plan, schema};
use zmpwalk::robot::Masses;
use zmpwalk::scene::{self, Bounds, FIGURE_POINTS};
use zmpwalk::servo::{Preset, ServoSummary};
use zmpwalk::summary;
use zmpwalk::table::JointTable;
use zmpwalk::verify::{Verdict, Verification};
use zmpwalk::walk::{self, Metrics, Walk};
use zmpwalk_bind::{error, from_js, plan_error, to_js, typed_error};

/// Vertices per row of `support_polygons()` (the first `n` used).
const POLYGON_VERTICES: usize = 8;
/// Values per row of `support_polygons()`: start, end, vertex count and the vertices.
const POLYGON_STRIDE: usize = 3 + 2 * POLYGON_VERTICES;
/// The values of a `multibody()` row: the multi-mass ZMP and its support margin.
const MULTIBODY_COLUMNS: [&str; 3] = ["multibody_x_m", "multibody_y_m", "multibody_margin_m"];
const MULTIBODY_STRIDE: usize = MULTIBODY_COLUMNS.len();
/// The values per joint of `calibration()`: the servo's commands and when, its range, whether
/// each end fits (1 or 0), its zero and sign.
const CALIBRATION_COLUMNS: [&str; 10] = [
    "lowest",
    "lowest_t_s",
    "highest",
    "highest_t_s",
    "min",
    "max",
    "lowest_fits",
    "highest_fits",
    "zero",
    "sign",
];
const CALIBRATION_STRIDE: usize = CALIBRATION_COLUMNS.len();
/// The blocks of a `loads()` row, each one value per joint.
const LOADS_BLOCKS: [&str; 3] = ["torque_nm", "speed_rad_s", "speed_limit_rad_s"];
/// Values per point of `figure()`: x, y, z.
const POINT: usize = 3;
/// Values per footprint going into `sole_rectangles()`: x, y, yaw.
const POSE: usize = 3;
/// Corners per footprint coming out of `sole_rectangles()`, each x, y.
const SOLE_CORNERS: usize = 4;

/// The layouts of the typed arrays (the table above), for web/adapter.js to read them by.
#[derive(Serialize)]
struct Layout {
    polygon_vertices: usize,
    polygon_stride: usize,
    multibody: [&'static str; MULTIBODY_STRIDE],
    calibration: [&'static str; CALIBRATION_STRIDE],
    loads: [&'static str; 3],
    point: usize,
    pose: usize,
    sole_corners: usize,
}

/// The arrays' layouts ([`Layout`]): `{ polygon_vertices, polygon_stride, multibody,
/// calibration, loads, point, pose, sole_corners }`, the named ones as their column names in
/// order.
#[wasm_bindgen]
pub fn layout() -> Result<JsValue, js_sys::Error> {
    to_js(&Layout {
        polygon_vertices: POLYGON_VERTICES,
        polygon_stride: POLYGON_STRIDE,
        multibody: MULTIBODY_COLUMNS,
        calibration: CALIBRATION_COLUMNS,
        loads: LOADS_BLOCKS,
        point: POINT,
        pose: POSE,
        sole_corners: SOLE_CORNERS,
    })
}

/// The plan's settings in their groups, for the page's form (see [`zmpwalk::plan::schema`]): an
/// array of `{ id, legend, note, fields: [{ path, label, unit, kind: "number" | "integer" |
/// "boolean" | "enum", options, default, min, min_exclusive, max, step, doc, applies: { path,
/// values } | null }] }`.
#[wasm_bindgen]
pub fn plan_schema() -> Result<JsValue, js_sys::Error> {
    to_js(&schema::groups())
}

/// A JS array of the names (one conversion for the name lists below).
fn strings(names: &[&str]) -> js_sys::Array {
    names.iter().map(|n| JsValue::from_str(n)).collect()
}

/// The default plan (9 steps: 8 forward of 5 cm and the closing step) as pretty JSON.
#[wasm_bindgen]
pub fn default_plan_json() -> String {
    Plan::default().to_json()
}

/// `footprints` (an array of footprints, as the plan's) without the one at `index`, the sides
/// still alternating (`footsteps::without`), as an array of footprints.
#[wasm_bindgen]
pub fn delete_footprint(footprints: JsValue, index: usize) -> Result<JsValue, js_sys::Error> {
    let footprints: Vec<Footprint> = from_js(footprints, "footprints")?;
    to_js(&footsteps::without(&footprints, index))
}

/// Footprints of a straight walk (see `footsteps::generate`), as an array of
/// `{ side, x_m, y_m }`. `direction` is `forward`, `backward`, `left` or `right`.
#[wasm_bindgen]
pub fn generate_footprints(
    steps: u32,
    stride_m: f64,
    step_width_m: f64,
    direction: &str,
) -> Result<JsValue, js_sys::Error> {
    let steps = step_count(steps)?;
    to_js(&footsteps::generate(
        steps,
        stride_m,
        step_width_m,
        direction_named(direction)?,
    ))
}

/// A generator's direction read as the plan JSON reads a name, with its message.
fn direction_named(name: &str) -> Result<Direction, js_sys::Error> {
    by_name(&Direction::ALL, Direction::name, name).map_err(|e| error(&format!("direction: {e}")))
}

/// How far the straight walk of `generate_footprints` with these arguments goes \[m\]
/// (`footsteps::walked_m`): the generator shows it beside its steps and stride.
#[wasm_bindgen]
pub fn generated_distance_m(
    steps: u32,
    stride_m: f64,
    step_width_m: f64,
    direction: &str,
) -> Result<f64, js_sys::Error> {
    let footprints = footsteps::generate(
        step_count(steps)?,
        stride_m,
        step_width_m,
        direction_named(direction)?,
    );
    Ok(footsteps::walked_m(&footprints))
}

/// The footprint generator's words: what its stride and distance mean (`{ stride, distance }`,
/// the fields' titles).
#[derive(Serialize)]
struct GeneratorTexts {
    stride: &'static str,
    distance: &'static str,
}

/// [`GeneratorTexts`].
#[wasm_bindgen]
pub fn generator_texts() -> Result<JsValue, js_sys::Error> {
    to_js(&GeneratorTexts {
        stride: "the longest step: forward, from one foot to the other; sideways, each foot's \
                 move",
        distance: "how far the walk goes, from the middle of the first stance to the middle of \
                   the last; typed in, it sets the steps: the fewest of at most the stride, \
                   which shrinks to make the distance exact",
    })
}

/// `[steps, stride_m]`: the fewest steps of at most `stride_m` whose straight walk covers
/// `distance_m`, and the stride that makes it exact (`footsteps::steps_for_distance`); throws
/// a `PlanError` for a distance or stride not above 0 or a walk too long for a plan.
#[wasm_bindgen]
pub fn steps_for_distance(
    distance_m: f64,
    stride_m: f64,
    step_width_m: f64,
    direction: &str,
) -> Result<Vec<f64>, js_sys::Error> {
    let (steps, stride_m) = footsteps::steps_for_distance(
        distance_m,
        stride_m,
        step_width_m,
        direction_named(direction)?,
    )
    .map_err(|e| plan_error(&PlanError::Input(e)))?;
    Ok(vec![steps as f64, stride_m])
}

/// Footprints that turn in place (see `footsteps::turn_in_place`) by `angle_rad` toward `turn`
/// (`left` or `right`), checked for the plan's robot, as an array of `{ side, x_m, y_m,
/// yaw_rad }`; throws a `PlanError` when no number of steps keeps them within the checks.
#[wasm_bindgen]
pub fn turn_footprints(
    plan_json: &str,
    angle_rad: f64,
    turn: &str,
    step_width_m: f64,
) -> Result<JsValue, js_sys::Error> {
    let (plan, turn) = generator_input(plan_json, turn)?;
    let footprints = footsteps::turn_in_place(angle_rad, turn, step_width_m, &plan.robot)
        .map_err(|e| plan_error(&e.into()))?;
    to_js(&footprints)
}

/// Footprints along an arc of `radius_m` toward `turn` (see `footsteps::arc`), checked for the
/// plan's robot, as an array of `{ side, x_m, y_m, yaw_rad }`.
#[wasm_bindgen]
pub fn arc_footprints(
    plan_json: &str,
    steps: u32,
    stride_m: f64,
    radius_m: f64,
    turn: &str,
    step_width_m: f64,
) -> Result<JsValue, js_sys::Error> {
    let (plan, turn) = generator_input(plan_json, turn)?;
    let footprints = footsteps::arc(
        step_count(steps)?,
        stride_m,
        radius_m,
        turn,
        step_width_m,
        &plan.robot,
    )
    .map_err(|e| plan_error(&e.into()))?;
    to_js(&footprints)
}

/// A generator's steps, refused when they make more footprints than a plan may list (the
/// initial stance comes on top of the steps, the closing step is one of them).
fn step_count(steps: u32) -> Result<usize, js_sys::Error> {
    let count = steps as usize + 2;
    if count > MAX_FOOTPRINTS {
        return Err(plan_error(&PlanError::Input(
            InputError::TooManyFootprints {
                count,
                limit: MAX_FOOTPRINTS,
            },
        )));
    }
    Ok(steps as usize)
}

/// The plan (for its robot) and the turn's direction of a generator call.
fn generator_input(plan_json: &str, turn: &str) -> Result<(Plan, Turn), js_sys::Error> {
    let plan = Plan::from_json(plan_json).map_err(|e| plan_error(&e))?;
    let turn = by_name(&Turn::ALL, Turn::name, turn).map_err(|e| error(&format!("turn: {e}")))?;
    Ok((plan, turn))
}

/// Sole rectangles of footprints at `poses` (`x, y, yaw` triples \[m\], \[rad\]): 4 corners
/// `x, y` per footprint, counter-clockwise from the back right one.
#[wasm_bindgen]
pub fn sole_rectangles(poses: &[f64], foot_length_m: f64, foot_width_m: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * SOLE_CORNERS * poses.len() / POSE);
    for p in poses.chunks_exact(POSE) {
        for corner in sole_corners([p[0], p[1]], p[2], foot_length_m, foot_width_m) {
            out.extend(corner);
        }
    }
    out
}

/// A round axis over `[lo, hi]` with at most `max_ticks` steps: `[min, max, step]`.
#[wasm_bindgen]
pub fn nice_axis(lo: f64, hi: f64, max_ticks: u32) -> Vec<f64> {
    let a = scene::nice_axis(lo, hi, max_ticks as usize);
    vec![a.min, a.max, a.step]
}

/// Every joint a robot may have, in `joints.csv` order (`r_hip_yaw`, …): a robot without hip
/// yaw (`robot.hip_yaw` false) has them without the two yaws.
#[wasm_bindgen]
pub fn all_joint_names() -> js_sys::Array {
    strings(&ALL_JOINT_NAMES)
}

/// Each of [`all_joint_names`] in words, as the core's messages name it (`r_knee` is `right
/// knee`, [`joint_words`]).
#[wasm_bindgen]
pub fn all_joint_words() -> js_sys::Array {
    ALL_JOINT_NAMES
        .iter()
        .map(|n| JsValue::from_str(&joint_words(n)))
        .collect()
}

/// Point names of `figure()`; each point is three values `x, y, z` \[m\].
#[wasm_bindgen]
pub fn figure_points() -> js_sys::Array {
    strings(&FIGURE_POINTS)
}

/// Names of the files the physics module's `export_file` writes (the page's second module,
/// crate/physics-web, which carries the export files' code), as the CLI writes them.
#[wasm_bindgen]
pub fn export_file_names() -> js_sys::Array {
    strings(&File::ALL.map(File::name))
}

/// A servo preset's numbers (`robot.servo.preset`, one of the schema's options): `{
/// stall_torque_nm, no_load_speed_rad_s, rotor_inertia_kg_m2, stiffness_nm_per_rad,
/// damping_nm_s_per_rad, backlash_rad, coulomb_friction_nm, command_delay_s }`, `null` where the
/// preset has no limit (`ideal`).
#[wasm_bindgen]
pub fn servo_preset(name: &str) -> Result<JsValue, js_sys::Error> {
    // Read as the plan JSON reads `robot.servo.preset`, with its message.
    let preset = by_name(&Preset::ALL, Preset::name, name)
        .map_err(|e| error(&format!("robot.servo.preset: {e}")))?;
    let p = preset.params();
    let finite = |v: f64| v.is_finite().then_some(v);
    to_js(&PresetView {
        stall_torque_nm: finite(p.stall_torque_nm),
        no_load_speed_rad_s: finite(p.no_load_speed_rad_s),
        rotor_inertia_kg_m2: finite(p.rotor_inertia_kg_m2),
        stiffness_nm_per_rad: finite(p.stiffness_nm_per_rad),
        damping_nm_s_per_rad: finite(p.damping_nm_s_per_rad),
        backlash_rad: finite(p.backlash_rad),
        coulomb_friction_nm: finite(p.coulomb_friction_nm),
        command_delay_s: finite(p.command_delay_s),
    })
}

#[derive(Serialize)]
struct PresetView {
    stall_torque_nm: Option<f64>,
    no_load_speed_rad_s: Option<f64>,
    rotor_inertia_kg_m2: Option<f64>,
    stiffness_nm_per_rad: Option<f64>,
    damping_nm_s_per_rad: Option<f64>,
    backlash_rad: Option<f64>,
    coulomb_friction_nm: Option<f64>,
    command_delay_s: Option<f64>,
}

/// A number as typed into a field of `unit` (a schema field's unit; `°` for the page's own
/// fields in degrees), in that unit (see [`schema::read_number`]: "10cm" in a field in m is
/// 0.1); throws an `Error` named `TypedError` whose `message` says why the text is refused.
#[wasm_bindgen]
pub fn read_number(text: &str, unit: &str) -> Result<f64, js_sys::Error> {
    schema::read_number(text, unit).map_err(|e| typed_error(&e.to_string()))
}

/// `value` (in `unit`) as a field shows it (see [`schema::shown_number`]: to the millimetre in
/// m, the millisecond in s, the tenth of a degree in °; every digit in other units).
#[wasm_bindgen]
pub fn shown_number(value: f64, unit: &str) -> String {
    schema::shown_number(value, unit)
}

/// Parses, validates and plans a walk from plan JSON (format `zmpwalk-plan/1`).
#[wasm_bindgen]
pub fn plan_walk(plan_json: &str) -> Result<PlannedWalk, js_sys::Error> {
    let plan = Plan::from_json(plan_json).map_err(|e| plan_error(&e))?;
    let walk = walk::plan(&plan).map_err(|e| plan_error(&e))?;
    let table = JointTable::new(&walk);
    Ok(PlannedWalk { walk, table })
}

#[derive(Serialize)]
struct ComparisonRow {
    controller: &'static str,
    /// Largest |model ZMP − reference| per axis `[x, y]` \[m\].
    max_zmp_error_m: Option<[f64; 2]>,
    min_support_margin_m: Option<f64>,
    /// The largest of the joints' peak speeds \[rad/s\].
    peak_joint_speed_rad_s: Option<f64>,
    /// Smallest margin of the multi-mass ZMP \[m\] and whether the verdict is stable.
    multibody_margin_m: Option<f64>,
    stable: Option<bool>,
    /// The verdict and the multi-mass margin in millimetres, the table's cell (`stable (12.3)`).
    verdict_text: Option<String>,
    /// The largest peak torque / usable torque over the joints (`null` for ideal servos or a
    /// refused walk).
    worst_torque_ratio: Option<f64>,
    /// Why this controller's walk was refused.
    error: Option<String>,
}

/// Plans the footprints with each of the three controllers: an array of `{ controller,
/// max_zmp_error_m: [x, y], min_support_margin_m, peak_joint_speed_rad_s, multibody_margin_m,
/// stable, verdict_text, worst_torque_ratio, error }` (the others `null` and `error` set when that controller's walk is refused).
#[wasm_bindgen]
pub fn compare_controllers(plan_json: &str) -> Result<JsValue, js_sys::Error> {
    let plan = Plan::from_json(plan_json).map_err(|e| plan_error(&e))?;
    let rows = compare::compare(&plan).map(|(kind, result)| match result {
        Ok(row) => ComparisonRow {
            controller: kind.name(),
            max_zmp_error_m: Some(row.metrics.max_zmp_error_m),
            min_support_margin_m: Some(row.metrics.min_support_margin_m),
            peak_joint_speed_rad_s: Some(
                row.metrics
                    .peak_joint_speed_rad_s
                    .iter()
                    .fold(0.0, |a: f64, b| a.max(*b)),
            ),
            multibody_margin_m: Some(row.verification.multibody.min_margin_m),
            stable: Some(row.verification.verdict.is_stable()),
            verdict_text: Some(format!(
                "{} ({:.1})",
                if row.verification.verdict.is_stable() {
                    "stable"
                } else {
                    "UNSTABLE"
                },
                row.verification.multibody.min_margin_m * 1e3
            )),
            worst_torque_ratio: row.verification.servo.worst_torque_ratio(),
            error: None,
        },
        Err(e) => ComparisonRow {
            controller: kind.name(),
            max_zmp_error_m: None,
            min_support_margin_m: None,
            peak_joint_speed_rad_s: None,
            multibody_margin_m: None,
            stable: None,
            verdict_text: None,
            worst_torque_ratio: None,
            error: Some(e.to_string()),
        },
    });
    to_js(&rows)
}

/// The answer panel's own words (web/answer.js), for the times it has no answer from the
/// physics module to show; the answer itself, the search's lines and its conclusion come from
/// that module (crate/physics-web).
#[derive(Serialize)]
struct AnswerTexts {
    /// No replay of this plan has run (the page has just opened it).
    not_yet: &'static str,
    /// Its replay is waiting for the edit to settle, or running.
    replaying: &'static str,
    /// The edited plan is refused: there is nothing to replay.
    refused: &'static str,
    /// Before the replay's own error message.
    failed: &'static str,
    /// While the physics module loads for a search.
    loading: &'static str,
    /// The search's result is of a plan that is no longer the one on screen.
    fix_stale: &'static str,
    /// The search was cancelled.
    fix_cancelled: &'static str,
    /// The found plan has been put in.
    fix_applied: &'static str,
    /// Above the list of every candidate a search tried.
    fix_tried: &'static str,
}

/// The answer panel's words ([`AnswerTexts`]): `{ not_yet, replaying, refused, failed,
/// loading, fix_stale, fix_cancelled, fix_applied, fix_tried }`.
#[wasm_bindgen]
pub fn answer_texts() -> Result<JsValue, js_sys::Error> {
    to_js(&AnswerTexts {
        not_yet: "No answer yet for this plan: its physics replay on its own servos runs a \
                  second after each edit; Replay now runs it at once.",
        replaying: "Replaying the walk on the robot's servos in the physics simulation …",
        refused: "No answer: the edited plan is refused (the message at the bottom says why).",
        failed: "The physics replay could not run:",
        loading: "Loading the physics module …",
        fix_stale: "The plan has changed since this search: Make it walk searches again from \
                    the plan on screen.",
        fix_cancelled: "Search cancelled; the plan is unchanged.",
        fix_applied: "Applied the change found; Undo brings back the plan as it was.",
        fix_tried: "Every candidate tried, with what it gave",
    })
}

/// The footprint editor's hint (web/editor.js puts it under the top view's title), in the
/// gestures of the pointer the page has: `*…*` is shown in bold, `[…]` as a key.
#[derive(Serialize)]
struct EditorHints {
    /// A mouse or a touchpad: clicks, the keyboard, the wheel.
    mouse: &'static str,
    /// A touch screen (a coarse pointer): taps, one finger dragging, two pinching, the buttons.
    touch: &'static str,
}

/// The footprint editor's hints ([`EditorHints`]): `{ mouse, touch }`.
#[wasm_bindgen]
pub fn editor_hints() -> Result<JsValue, js_sys::Error> {
    to_js(&EditorHints {
        mouse: "*Double-click* the ground to add a footprint · click a foot to select it, drag it \
                to move it · click the ground or [Esc] to deselect · [Delete] removes the selected \
                one · [Ctrl]+[Z] undo, [Ctrl]+[Shift]+[Z] redo · drag the ground to pan, wheel to \
                zoom",
        touch: "*Double-tap* the ground to add a footprint · tap a foot to select it, drag it to \
                move it · tap the ground to deselect · the Delete button under the view removes the \
                selected one · the Undo and Redo buttons above the view · drag the ground with one finger to \
                pan, pinch with two to zoom",
    })
}

/// The words of the robot's drawing and its total mass (web/robot.js); the drawing's labels are
/// the schema's, of the fields it marks.
#[derive(Serialize)]
struct RobotTexts {
    /// The drawing's title.
    title: &'static str,
    /// The drawing's name, for a screen reader.
    drawing: &'static str,
    /// Above the leg seen from its side.
    side: &'static str,
    /// Above the hips seen from ahead.
    front: &'static str,
    /// The total mass's label, beside the masses' fields.
    total_mass: &'static str,
    /// Its tooltip: what it adds up, and what to check it against.
    total_mass_doc: &'static str,
}

/// The robot drawing's and total mass's words ([`RobotTexts`]): `{ title, drawing, side, front,
/// total_mass, total_mass_doc }`.
#[wasm_bindgen]
pub fn robot_texts() -> Result<JsValue, js_sys::Error> {
    to_js(&RobotTexts {
        title: "What each length is",
        drawing: "What each length of the robot is: a leg from the side and the hips from the \
                  front, each length numbered as in the list beside it",
        side: "a leg, from the side",
        front: "the hips, from the front",
        total_mass: "total mass",
        total_mass_doc: "The pelvis and both legs' hips, knees and ankles: put the built robot on \
                         a scale, it should read this.",
    })
}

/// The page's own words, one group per module of web/ that shows them (`page_texts()`): the
/// labels, notes and status lines the page writes. A text with `{name}` in it is a template:
/// the page puts in the number or name it has there (a count or a time it measured, a file's
/// name, a message of the core's, a time the core gave formatted as the page already formats
/// it) and nothing else (web/words.js `fill`).
const PAGE_TEXTS: &[(&str, &[(&str, &str)])] = &[
    (
        "downloads",
        &[
            (
                "fetching",
                "{what}: fetching the module that writes the files (once)…",
            ),
            ("download", "Download {name}"),
            ("file_failed", "{name}: {message}"),
            (
                "off",
                "Downloads are off: the edited plan is refused (see the status line). Fix it \
                 or Undo.",
            ),
            ("on", "The files of the walk shown, as the CLI writes them."),
            ("generator_failed", "Generator: {message}"),
            (
                "generated",
                "Generator: {footprints} footprints ({steps} steps).",
            ),
        ],
    ),
    (
        "legend",
        &[
            ("zmp_ref", "ZMP reference"),
            ("zmp", "model ZMP"),
            ("multibody", "ZMP of all masses (multi-mass)"),
            ("com", "COM"),
            ("support", "support area now"),
            ("hips", "hips, heading now"),
            ("right_foot", "right foot"),
            ("left_foot", "left foot"),
            ("sim_pelvis", "simulated pelvis"),
            ("soles", "soles as they landed"),
            ("falls", "falls, t = {t} s"),
            ("failure", "first failure, t = {t} s"),
            ("refused", "plan refused: paths show the last valid walk"),
        ],
    ),
    (
        "figure",
        &[
            ("side", "side (x–z)"),
            ("front", "front (y–z)"),
            ("key", "▲ model ZMP  ● COM"),
            ("fell", "simulated: fell at t = {t} s; faint: planned"),
            ("simulated", "simulated; faint: planned"),
            ("heading", "pelvis heading {angle}"),
            ("torque_limit", "◉ {joint}: servo torque limit"),
            ("speed_limit", "◉ {joint}: servo speed limit"),
        ],
    ),
    (
        "plots",
        &[
            ("x", "x [m]"),
            ("y", "y [m]"),
            ("angle", "joint angle [rad]"),
            ("torque", "torque [N·m]"),
            ("speed", "speed [rad/s]"),
            ("margin", "margin [m]"),
            ("sim_torque", "sim. τ [N·m]"),
            ("pelvis", "pelvis [rad]"),
            ("time", "t [s]"),
            ("simulated", "simulated"),
            ("stall", "stall ±{torques} N·m"),
            ("roll", "roll"),
            ("pitch", "pitch"),
            ("threshold", "threshold ±{rad} rad"),
            ("zmp_margin", "model ZMP margin"),
            ("multibody_margin", "margin of the ZMP of all masses"),
            ("required_margin", "required margin"),
            ("right_leg", "right leg"),
            ("left_leg", "left leg"),
            ("fails", "{joint} fails (thick)"),
            ("usable", "usable ±{torques} N·m"),
            ("limit", "limit ({joint})"),
            ("ideal", "ideal servos: no limit"),
        ],
    ),
    (
        "export",
        &[
            (
                "zero",
                "the command at angle 0: the servo centre plus the horn trim",
            ),
            ("sign", "+1, or -1 for a servo mounted the other way round"),
            ("min", "the smallest command the servo takes"),
            ("max", "the largest command the servo takes"),
            ("field", "{path}: {doc}; empty: the servo's value"),
            ("no_hip_yaw", "no hip yaw joints (Your robot)"),
            ("below", "{command} at t = {t} s, below min {min}"),
            ("above", "{command} at t = {t} s, above max {max}"),
            ("fail", "commands {fails}"),
            (
                "within",
                "commands {lowest} … {highest}, within {min} … {max}",
            ),
            (
                "refused",
                "The edited plan is refused (see the status line): the bundle is the last \
                 valid walk's, off until it is fixed.",
            ),
            ("bundle", "Firmware bundle"),
            ("bundle_failed", "Firmware bundle: {message}"),
            (
                "downloaded",
                "Downloaded the firmware bundle for {board} ({bytes} bytes).",
            ),
        ],
    ),
    (
        "sim",
        &[
            ("progress", "Simulating: {percent} % of the walk …"),
            ("done", "Simulated {steps} physics steps in {seconds} s."),
            ("worker_failed", "The physics worker failed: {message}"),
            ("cancelled", "Simulation cancelled."),
            ("refused", "REFUSED"),
            (
                "stale",
                "the plan has changed since the last simulation: Simulate again",
            ),
            ("not_yet", "not simulated yet: press Simulate"),
        ],
    ),
    (
        "panels",
        &[
            ("unopened", "From the {where}: {message}"),
            (
                "copied",
                "Copied the {chars} characters of the plan that could not be opened.",
            ),
            (
                "highlighted",
                "{message} (footprint {footprint} highlighted)",
            ),
            ("no_selection", "no footprint selected"),
            ("selection", "footprint {number} ({side})"),
            ("select", "click a footprint to edit it here"),
            ("searching", "Searching: dozens of walks per controller …"),
            (
                "search_progress",
                "Searching {controller} ({number} of {controllers}): walk {trial}, {time} s \
                 {result} …",
            ),
            ("search_cancelled", "Search cancelled."),
            ("searched", "{trials} walks planned."),
            ("faster", "faster: {note}"),
            ("use", "Use {controller} with single support {single} s"),
            (
                "applied",
                "Applied {controller}: single support {single} s, double support {double} s.",
            ),
            ("comparing", "comparing …"),
            ("compare_refused", "refused: {message}"),
        ],
    ),
    (
        "summary",
        &[
            // The terms of the summary's rows, by their keys ([`summary::Key`]).
            ("controller", "controller"),
            ("footprints", "footprints"),
            ("duration", "duration"),
            ("samples", "samples"),
            ("zmp-error", "max |ZMP − ref|"),
            ("margin", "support margin"),
            ("mb-error", "ZMP of all masses (multi-mass)"),
            ("mb-margin", "its margin"),
            ("verdict", "verdict"),
            ("correction", "correction"),
            ("hint", "try"),
            ("com-end", "COM at the end"),
            ("peak-speed", "peak joint speed"),
            ("servo", "servos"),
            ("fk", "Table rows checked by FK"),
            ("flash", "flash fit"),
            // The row above them while the edited plan is refused, and the verdict then.
            ("stale", "shown"),
            (
                "stale_text",
                "the last valid walk (the edited plan is refused)",
            ),
            (
                "refused_stable",
                "REFUSED: the edited plan cannot be planned (see the status line); the last \
                 valid walk was stable",
            ),
            (
                "refused_unstable",
                "REFUSED: the edited plan cannot be planned (see the status line); the last \
                 valid walk was unstable",
            ),
        ],
    ),
    (
        "settings",
        &[
            ("joints", "Per-joint servo values"),
            ("joint", "joint"),
            (
                "joint_field",
                "{path}: {joint}'s {label}; empty: the value for all joints",
            ),
            ("set", "Per joint: {set} set (empty: the value above)"),
            ("none", "none"),
        ],
    ),
    (
        "state",
        &[
            (
                "import_refused",
                "Import of {name} refused, the current plan is unchanged: {message}",
            ),
            ("imported", "Imported {name}."),
            ("storage", "browser storage"),
            ("link", "the link"),
            ("link_where", "link"),
            (
                "stored_unopened",
                "The plan in this browser's storage could not be opened ({message}); it is \
                 kept aside, showing the default walk.",
            ),
            (
                "link_unopened_stored",
                "The plan in the link could not be opened ({message}); your stored plan is \
                 open, unchanged.",
            ),
            (
                "link_unopened",
                "The plan in the link could not be opened ({message}); showing the default \
                 walk.",
            ),
            (
                "link_opened",
                "Opened the plan in the link; Undo brings back the plan this browser had.",
            ),
            (
                "link_unread",
                "The plan in the link could not be read ({message}); the current plan is \
                 unchanged.",
            ),
            ("not_lists", "not two lists of plans"),
            (
                "history_unread",
                "The undo history in this browser's storage could not be read ({message}); it \
                 starts empty.",
            ),
            (
                "history_unkept",
                "The undo history could not be kept in this browser's storage ({message}).",
            ),
            (
                "plan_unkept",
                "The plan could not be kept in this browser's storage ({message}); the link \
                 still has it.",
            ),
        ],
    ),
    (
        "start",
        &[
            ("failed", "The playground could not start: {message}"),
            ("worker_failed", "the background worker failed: {message}"),
        ],
    ),
];

/// The page's own words ([`PAGE_TEXTS`]): `{ group: { name: text } }`, a group per module of
/// web/ (`downloads`, `legend`, `figure`, `plots`, `export`, `sim`, `panels`, `summary`,
/// `settings`, `state`, `start`).
#[wasm_bindgen]
pub fn page_texts() -> Result<JsValue, js_sys::Error> {
    let groups: std::collections::BTreeMap<&str, std::collections::BTreeMap<&str, &str>> =
        PAGE_TEXTS
            .iter()
            .map(|(group, texts)| (*group, texts.iter().copied().collect()))
            .collect();
    to_js(&groups)
}

#[derive(Serialize)]
struct TotalMass {
    kg: f64,
    shown: String,
}

/// The robot's total mass ([`Masses::total_kg`]) of `robot.mass_kg` (an absent mass at its
/// default): `{ kg, shown }`, `shown` to the gram.
#[wasm_bindgen]
pub fn total_mass(masses: JsValue) -> Result<JsValue, js_sys::Error> {
    let masses: Masses = from_js(masses, "robot.mass_kg")?;
    let kg = masses.total_kg();
    to_js(&TotalMass {
        kg,
        shown: format!("{kg:.3}"),
    })
}

/// The default search bracket of [`frontier`]: `[min_s, max_s]` of the single support \[s\].
#[wasm_bindgen]
pub fn frontier_bracket() -> Vec<f64> {
    frontier::DEFAULT_BRACKET_S.to_vec()
}

#[derive(Serialize)]
struct FrontierRow<'a> {
    controller: &'static str,
    /// The shortest stable single support found, `null` when none in the bracket is stable.
    fastest: Option<&'a Probe>,
    /// The fastest time tried that is not stable, or (none stable) the bracket's slowest end;
    /// `null` when the bracket's fastest end is stable.
    nearest_not_stable: Option<&'a Probe>,
    /// `nearest_not_stable` in words, the last column of the CLI's table.
    note: String,
    /// Walks planned for this controller.
    trials: usize,
}

#[derive(Serialize)]
struct TrialProgress<'a> {
    controller: &'static str,
    /// The controller's place in the search (0-based) and how many are searched.
    index: usize,
    controllers: usize,
    /// Walks planned for this controller so far (1-based) and at most (`Bracket::max_trials`).
    trial: usize,
    trials_max: usize,
    probe: &'a Probe,
}

/// The fastest stable gait (`zmpwalk frontier`): per controller, the shortest single support
/// in `[min_s, max_s]` whose verdict is stable, by bisection to 10 ms. An array of `{
/// controller, fastest, nearest_not_stable, note, trials }` where a probe is `{
/// single_support_s, double_support_s, result: "stable" | "unstable" | "refused",
/// min_margin_m, first_failure_t_s, error }`. Plans dozens of walks; `on_trial`, if given, is
/// called after each with `{ controller, index, controllers, trial, trials_max, probe }` (an
/// exception it throws ends the search with that exception).
#[wasm_bindgen]
pub fn frontier(
    plan_json: &str,
    min_s: f64,
    max_s: f64,
    on_trial: Option<js_sys::Function>,
) -> Result<JsValue, JsValue> {
    let plan = Plan::from_json(plan_json).map_err(|e| plan_error(&e))?;
    let bracket = Bracket::new(min_s, max_s).map_err(|e| plan_error(&e.into()))?;
    let trials_max = bracket.max_trials();
    // The controller being searched, its index and the walks planned for it so far.
    let mut at: Option<(ControllerKind, usize, usize)> = None;
    let mut thrown: Option<JsValue> = None;
    let results = frontier::frontier(&plan, bracket, |kind, probe| {
        let Some(callback) = &on_trial else { return };
        if thrown.is_some() {
            return;
        }
        let (index, trial) = match at {
            Some((k, i, n)) if k == kind => (i, n + 1),
            Some((_, i, _)) => (i + 1, 1),
            None => (0, 1),
        };
        at = Some((kind, index, trial));
        let progress = TrialProgress {
            controller: kind.name(),
            index,
            controllers: ControllerKind::ALL.len(),
            trial,
            trials_max,
            probe,
        };
        let called = to_js(&progress)
            .map_err(JsValue::from)
            .and_then(|p| callback.call1(&JsValue::NULL, &p));
        if let Err(e) = called {
            thrown = Some(e);
        }
    })
    .map_err(|e| plan_error(&e))?;
    if let Some(e) = thrown {
        return Err(e);
    }
    let rows: Vec<FrontierRow> = results
        .iter()
        .map(|f| FrontierRow {
            controller: f.controller.name(),
            fastest: f.outcome.fastest(),
            nearest_not_stable: f.outcome.nearest_not_stable(),
            note: f.outcome.note(),
            trials: f.trials,
        })
        .collect();
    Ok(to_js(&rows)?)
}

/// A frontier result applied: the plan with `controller` (`lq_servo`, `preview` or `exact`) and
/// its step timing rescaled to `single_support_s` (double support and footprint overrides in
/// the same ratio), as the trial planned it; pretty JSON with every default written out.
#[wasm_bindgen]
pub fn frontier_plan(
    plan_json: &str,
    controller: &str,
    single_support_s: f64,
) -> Result<String, js_sys::Error> {
    // Read as the plan JSON reads `controller.kind`, with its message.
    let kind = by_name(&ControllerKind::ALL, ControllerKind::name, controller)
        .map_err(|e| error(&format!("controller: {e}")))?;
    let plan = Plan::from_json(plan_json).map_err(|e| plan_error(&e))?;
    plan.validate().map_err(|e| plan_error(&e))?;
    let applied = frontier::candidate(&plan, kind, single_support_s);
    applied.validate().map_err(|e| plan_error(&e))?;
    Ok(applied.to_json())
}

/// A planned walk held on the Rust side; its numbers are copied out by the methods below.
#[wasm_bindgen]
pub struct PlannedWalk {
    walk: Walk,
    table: JointTable,
}

#[derive(Serialize)]
struct Summary<'a> {
    /// The summary panel's rows, the CLI summary's facts in its words ([`summary::rows`]).
    rows: Vec<summary::Row>,
    /// The verdict for a label ([`Verdict::headline`]).
    verdict_headline: String,
    /// The steps the footprints walk ([`footsteps::steps_of`]).
    steps: usize,
    /// How far the walk goes \[m\] ([`footsteps::walked_m`]), and its steps, distance, time and
    /// turn in words ([`walk::Walked`]).
    walked_m: f64,
    walked: String,
    export_period_s: f64,
    #[serde(flatten)]
    metrics: &'a Metrics,
    bounds: Bounds,
    /// Bytes of the firmware table, and how it fits each board's flash ([`board::fits`]).
    table_bytes: u64,
    flash: [board::Fit; board::BOARDS.len()],
    /// The index in `flash` of the plan's board (`export.board`); `null` for generic C.
    board_flash: Option<usize>,
    /// The plan's board's flash fit in one line ([`board::flash_line`]).
    flash_text: String,
}

#[derive(Serialize)]
struct VerificationView<'a> {
    #[serde(flatten)]
    verification: &'a Verification,
    #[serde(skip_serializing_if = "Option::is_none")]
    failure_phase: Option<usize>,
    /// `verification.servo` per joint, the most loaded first (the CLI summary's table).
    servo_worst_first: Vec<ServoRow>,
}

/// One joint of [`ServoSummary`], with its ratios.
#[derive(Serialize)]
struct ServoRow {
    joint: &'static str,
    peak_torque_nm: f64,
    rms_torque_nm: f64,
    usable_torque_nm: Option<f64>,
    torque_ratio: Option<f64>,
    peak_speed_rad_s: f64,
    speed_limit_rad_s: Option<f64>,
    speed_ratio: Option<f64>,
}

impl ServoRow {
    fn worst_first(s: &ServoSummary, joints: Joints) -> Vec<ServoRow> {
        s.worst_first()
            .iter()
            .map(|&j| ServoRow {
                joint: joints.names()[j],
                peak_torque_nm: s.peak_torque_nm[j],
                rms_torque_nm: s.rms_torque_nm[j],
                usable_torque_nm: s.usable_torque_nm[j],
                torque_ratio: s.torque_ratio(j),
                peak_speed_rad_s: s.peak_speed_rad_s[j],
                speed_limit_rad_s: s.speed_limit_rad_s[j],
                speed_ratio: s.speed_ratio(j),
            })
            .collect()
    }
}

#[wasm_bindgen]
impl PlannedWalk {
    /// `{ rows: [{ key, value, mark: "good" | "bad" | null }], verdict_headline, steps, walked_m, walked,
    /// export_period_s, duration_s, samples, export_samples, max_zmp_error_m,
    /// min_support_margin_m, min_support_margin_t_s, peak_joint_speed_rad_s, fk_max_error_m,
    /// bounds: { ground_m, x_m, y_m, margin_m, joints_rad, height_m }, table_bytes, flash: [{
    /// board, table_flash_bytes, free_bytes, fits }], board_flash, flash_text }` (`rows`: the
    /// summary panel's facts in the CLI's words, [`summary::rows`], `key` its `data-key`;
    /// `board_flash`: the index in `flash` of the plan's board, `null` for generic C;
    /// `flash_text` its fit in words).
    pub fn summary(&self) -> Result<JsValue, js_sys::Error> {
        let plan = &self.walk.plan;
        let walked = self.walk.walked();
        let bytes = table_bytes(self.walk.metrics.export_samples, self.table.joints);
        let flash = board::fits(self.walk.metrics.export_samples, self.table.joints);
        let board_flash = board::index(plan.export.board);
        to_js(&Summary {
            rows: summary::rows(&self.walk),
            verdict_headline: self.walk.verification.verdict.headline(),
            steps: footsteps::steps_of(plan.footprints.len()),
            walked_m: walked.distance_m,
            walked: walked.to_string(),
            export_period_s: plan.timing.export_period_s,
            metrics: &self.walk.metrics,
            bounds: Bounds::new(&self.walk),
            table_bytes: bytes,
            flash,
            board_flash,
            flash_text: board::flash_line(board_flash.map(|i| &flash[i]), bytes),
        })
    }

    /// The plan as used, every default written out (pretty JSON).
    pub fn plan_json(&self) -> String {
        self.walk.plan.to_json()
    }

    /// Column names of `table()`, as in `joints.csv`: the robot's joints (10, or 12 with hip
    /// yaw) and, with hip yaw, the pelvis's and the soles' headings.
    pub fn table_columns(&self) -> js_sys::Array {
        strings(self.table.columns())
    }

    /// The joint table, row-major in `table_columns()` order.
    pub fn table(&self) -> Vec<f64> {
        self.table.data.clone()
    }

    /// The stick figure per exported sample, row-major: [`figure_points`] × `[x, y, z]`.
    pub fn figure(&self) -> Vec<f64> {
        scene::figure_rows(&self.walk)
    }

    /// Signed distance of the model ZMP to the support-area boundary per exported sample \[m\].
    pub fn margins(&self) -> Vec<f64> {
        self.walk
            .export_indices()
            .map(|k| self.walk.support_margin_m[k])
            .collect()
    }

    /// Phase index (into `support_polygons()`) per exported sample.
    pub fn phases(&self) -> Vec<u32> {
        self.walk
            .export_indices()
            .map(|k| self.walk.phase[k] as u32)
            .collect()
    }

    /// Support polygon per phase: `start_s, end_s, n, x0, y0, …, x7, y7` (19 values per row).
    pub fn support_polygons(&self) -> Vec<f64> {
        let walk = &self.walk;
        let mut out = Vec::with_capacity(walk.support.len() * POLYGON_STRIDE);
        for (phase, poly) in walk.timeline.phases.iter().zip(&walk.support) {
            let v = poly.vertices();
            out.extend_from_slice(&[phase.start_s, phase.end_s, v.len() as f64]);
            out.extend(v.iter().flatten());
            out.resize(out.len() + 2 * (POLYGON_VERTICES - v.len()), 0.0);
        }
        out
    }

    /// The multi-mass ZMP per exported sample, row-major: `x, y` \[m\] and its signed
    /// distance to the support-area boundary \[m\] (negative = outside).
    pub fn multibody(&self) -> Vec<f64> {
        let mb = &self.walk.multibody;
        let mut out = Vec::with_capacity(self.walk.metrics.export_samples * MULTIBODY_STRIDE);
        for k in self.walk.export_indices() {
            out.extend_from_slice(&[mb.zmp_m[0][k], mb.zmp_m[1][k], mb.margin_m[k]]);
        }
        out
    }

    /// The verification, as in `result.json`: `{ min_margin_m, multibody: { max_zmp_error_m,
    /// max_model_error_m, min_margin_m, min_margin_t_s, min_normal_force_n }, verdict: "stable" |
    /// "unstable", first_failure: { cause, t_s, sample, footprint, side, margin_m, zmp_m,
    /// normal_force_n, and for `torque_limit` / `speed_limit`: joint, torque_nm,
    /// usable_torque_nm, speed_rad_s, speed_limit_rad_s } (unstable only), servo: {
    /// torque_fraction, peak_torque_nm, rms_torque_nm, usable_torque_nm, peak_speed_rad_s,
    /// speed_limit_rad_s } (arrays of one per joint), correction: { passes, before, before_stable, after } |
    /// null, servo_worst_first: [{ joint, peak_torque_nm, rms_torque_nm, usable_torque_nm,
    /// torque_ratio, peak_speed_rad_s, speed_limit_rad_s, speed_ratio }] }` (a limit or ratio
    /// `null` for an ideal servo), and for an unstable walk `failure_phase` (the row of
    /// `support_polygons()` the failing sample stands on). Its words are the summary's `rows`.
    pub fn verification(&self) -> Result<JsValue, js_sys::Error> {
        let v = &self.walk.verification;
        let failure = match &v.verdict {
            Verdict::Stable => None,
            Verdict::Unstable(f) => Some(f),
        };
        to_js(&VerificationView {
            verification: v,
            failure_phase: failure.map(|f| self.walk.phase[f.sample]),
            servo_worst_first: ServoRow::worst_first(&v.servo, self.walk.plan.robot.joints()),
        })
    }

    /// The joints' loads per exported sample, row-major, three values per joint: the torques
    /// \[N·m\] and the speeds \[rad/s\] of `loads.csv`, then each joint's torque–speed line at
    /// that sample's torque \[rad/s\] (`Infinity` for an ideal servo), joints in
    /// `table_columns()` order.
    pub fn loads(&self) -> Vec<f64> {
        let walk = &self.walk;
        let joints = walk.plan.robot.joints();
        let params = walk.plan.robot.servo.params(joints);
        let mut out = Vec::with_capacity(walk.metrics.export_samples * 3 * joints.count());
        for k in walk.export_indices() {
            let torque = &walk.loads.torque_nm[k];
            out.extend_from_slice(torque);
            out.extend_from_slice(&walk.loads.speed_rad_s[k]);
            out.extend((0..joints.count()).map(|j| params[j].speed_limit_rad_s(torque[j])));
        }
        out
    }

    /// Why `gait.h` or the firmware bundle of this walk cannot be made (a `PlanError`, with
    /// the `field` it names), or `null`.
    pub fn export_error(&self) -> Option<js_sys::Error> {
        Exports::new(&self.walk, &self.table)
            .and_then(|_| Ok(bundle::check(&self.walk.plan.export)?))
            .err()
            .map(|e| plan_error(&e))
    }

    /// The calibration check, one row of [`CALIBRATION_STRIDE`] per joint (table order), in
    /// the units of the joint's servo (`export.servo`, whatever the number format): the lowest
    /// command the walk gives it (before rounding) and its time \[s\], the highest and its time,
    /// the servo's `min` and `max`, 1 when the lowest command rounds to `min` or above (else 0),
    /// 1 when the highest rounds to `max` or below, then the joint's `zero` and `sign`.
    pub fn calibration(&self) -> Vec<f64> {
        let servo = &self.walk.plan.export.servo;
        let joints = self.table.joints;
        let mut out = Vec::with_capacity(joints.count() * CALIBRATION_STRIDE);
        for (r, m) in servo_ranges(servo, &self.table)
            .iter()
            .zip(&servo.maps(joints))
        {
            out.extend_from_slice(&[
                r.lowest,
                r.lowest_t_s,
                r.highest,
                r.highest_t_s,
                r.min as f64,
                r.max as f64,
                f64::from(u8::from(r.lowest_fits)),
                f64::from(u8::from(r.highest_fits)),
                m.zero,
                f64::from(m.sign),
            ]);
        }
        out
    }

    /// The repository paths (under `examples/firmware/`) of the example files the firmware
    /// bundle of the plan's board takes, in the order the physics module's `firmware_bundle`
    /// wants their texts.
    pub fn firmware_examples(&self) -> js_sys::Array {
        let examples = bundle::examples(self.walk.plan.export.board);
        examples.paths().map(|p| JsValue::from_str(&p)).collect()
    }
}
