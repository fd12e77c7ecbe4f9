//! The page's second module: [`zmpwalk_physics`] (rapier3d) and the export files for the
//! browser, every `#[wasm_bindgen]` item of this artifact in this one file (built for `wasm32`
//! only). The page fetches it on the first Simulate or the first download, never on its first
//! load, which only needs the planner's module.
//!
//! The export files: [`export_file`] (`joints.csv`, `gait.h`, … as `zmpwalk plan --out` writes
//! them) and [`firmware_bundle`] (the CLI's `--bundle`), each from the plan JSON text, called on
//! the page's main thread; the planner module no longer carries their code (docs/engineering.md,
//! Module size).
//!
//! The replay: [`simulate`], run in a Web Worker: the plan goes in as the plan JSON text the CLI
//! reads; the result comes back once, as a plain object (serde-wasm-bindgen) whose bulk numbers
//! are one `Float64Array`:
//!
//! | key | value |
//! |---|---|
//! | `verdict` | `"walks"`, `"falls"`, `"rocks"` or `"slips"` |
//! | `verdict_text` | the verdict in one line, as the CLI prints it ([`zmpwalk_physics::Simulation::verdict_text`]) |
//! | `first_failure`, `failures` | `{ t_s, cause, description, unit, value, limit, sole }` (`null` / `[]` when it walks) |
//! | `final_pelvis_m`, `planned_pelvis_m` | `[x, y, z]` |
//! | `joints` | per joint `{ name, peak_torque_nm, time_at_limit_s, limit_nm }` |
//! | `steps` | physics steps taken |
//! | `columns` | [`zmpwalk_physics::sample_columns`] (= `sim.csv`'s header) |
//! | `samples` | `Float64Array`, one row of `columns.length` per sample ([`zmpwalk_physics::sample_values`]: a contact as 0 flat, 1 tilted, 2 off) |
//! | `figure_points` | the simulated stick figure's points ([`zmpwalk::scene::FIGURE_POINTS`] without `zmp`) |
//! | `figure` | `Float64Array`, per sample `figure_points.length` × `point` values `[x, y, z]` \[m\] ([`zmpwalk_physics::figure`]) |
//! | `contact_off`, `point` | the layouts: the `*_contact` code of a sole off the floor, the values per point of `figure` |
//! | `sim_csv`, `sim_json` | the files, byte-identical to `zmpwalk simulate --out` |
//! | `robot_xml`, `robot_urdf` | the plan's robot models ([`zmpwalk::export::ROBOT_MODELS`]), byte-identical to `zmpwalk plan --out` |
//! | `answer` | `{ verdict, headline, meaning, usual_causes, why: [line], advice, lines: [line] }`, the CLI's answer ([`zmpwalk_physics::Answer`]; `lines` as the CLI prints it, [`zmpwalk_physics::Answer::lines`]) |
//!
//! The way to yes: [`fix`] (`zmpwalk fix`), run in the same worker: it posts `{ type: "start",
//! candidates, text }` first (`text` what the search tries, [`zmpwalk_physics::fix::SEARCHING`]), then
//! `{ type: "candidate", tried, candidates, status, text }` after each candidate (`status`
//! `tried 3 of 61`, `text` the CLI's line for it), and returns `{ candidates, tried: [{ text,
//! size, outcome }], found, plan_json, text }` (`found` the index of the candidate found in
//! `tried`, or `null`; `plan_json` its plan, or `null`; `text` the search's conclusion,
//! [`zmpwalk_physics::fix::Fix::conclusion`]).
//!
//! While it runs inside a dedicated worker it posts `{ type: "progress", fraction }` to the
//! page (web-sys's `DedicatedWorkerGlobalScope::post_message`) after every
//! [`PROGRESS_ROWS`] rows; elsewhere (the main thread, a test) it posts nothing. Cancelling is
//! the page's `worker.terminate()`. A plan that is refused, or that the replay cannot step,
//! throws the planner module's error (the binding layer's, crate/bind: named `PlanError`, the
//! CLI's message, the plan field's path in `field`, the footprint's index in `footprint`).

#![cfg(target_arch = "wasm32")]

use serde::Serialize;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use zmpwalk::export::{Exports, File, bundle};
use zmpwalk::table::JointTable;
use zmpwalk::{Plan, PlanError, Walk};
use zmpwalk_bind::{error, plan_error, to_js};
use zmpwalk_physics::{self as physics, Failure, JointLoad};

/// Rows between two progress messages (8 % of the default walk's 751).
pub const PROGRESS_ROWS: usize = 60;

#[derive(Serialize)]
struct Summary<'a> {
    verdict: &'static str,
    /// The verdict in one line, the CLI's words ([`physics::Simulation::verdict_text`]).
    verdict_text: String,
    first_failure: Option<&'a Failure>,
    failures: &'a [Failure],
    final_pelvis_m: [f64; 3],
    planned_pelvis_m: [f64; 3],
    joints: &'a [JointLoad],
    steps: usize,
    columns: Vec<String>,
    /// The code of a sole off the floor in the `*_contact` columns ([`physics::Contact::code`]).
    contact_off: f64,
    figure_points: &'static [&'static str],
    /// Values per point of `figure`: x, y, z.
    point: usize,
    sim_csv: String,
    sim_json: String,
    robot_xml: String,
    robot_urdf: String,
    /// The answer to "will it walk?" ([`physics::Answer`]), with its lines.
    answer: AnswerView,
}

/// The answer and its lines as the CLI prints them.
#[derive(Serialize)]
struct AnswerView {
    #[serde(flatten)]
    answer: physics::Answer,
    lines: Vec<String>,
}

/// A refused plan, export or replay, in the binding layer's one error shape.
fn refused(e: impl Into<PlanError>) -> js_sys::Error {
    plan_error(&e.into())
}

/// The plan read from its JSON text, its walk and the walk's joint table, as the CLI makes them.
fn planned(plan_json: &str) -> Result<(Plan, Walk, JointTable), js_sys::Error> {
    let plan = Plan::from_json(plan_json).map_err(refused)?;
    let walk = zmpwalk::plan(&plan).map_err(refused)?;
    let table = JointTable::new(&walk);
    Ok((plan, walk, table))
}

/// The text of the export file `name` (one of the planner module's `export_file_names()`) of
/// the plan's walk, byte for byte `zmpwalk plan --out`'s. Throws the CLI's message when the plan
/// is refused, the firmware table cannot be encoded, or no file has that name.
#[wasm_bindgen]
pub fn export_file(plan_json: &str, name: &str) -> Result<String, js_sys::Error> {
    let file =
        File::from_name(name).ok_or_else(|| error(&format!("no export file named \"{name}\"")))?;
    let (_, walk, table) = planned(plan_json)?;
    let exports = Exports::new(&walk, &table).map_err(refused)?;
    Ok(exports.file(file))
}

/// The firmware bundle of the plan's walk, a `.zip` byte for byte the CLI's `--bundle`.
/// `examples`: the texts of the planner module's `firmware_examples()` in order, each ended by
/// a NUL character (one string crosses into the module; no text file holds a NUL). Throws the
/// CLI's message when it cannot be made.
#[wasm_bindgen]
pub fn firmware_bundle(plan_json: &str, examples: &str) -> Result<Vec<u8>, js_sys::Error> {
    let texts: Vec<&str> = examples.split_terminator('\0').collect();
    let (_, walk, table) = planned(plan_json)?;
    Exports::new(&walk, &table)
        .and_then(|exports| bundle::firmware_zip(&exports, &texts))
        .map_err(refused)
}

/// Replays the plan's joint table (`zmpwalk simulate`): see the module doc for the result.
#[wasm_bindgen]
pub fn simulate(plan_json: &str) -> Result<JsValue, js_sys::Error> {
    let (plan, walk, table) = planned(plan_json)?;
    let worker = js_sys::global()
        .dyn_into::<web_sys::DedicatedWorkerGlobalScope>()
        .ok();
    let rows = table.len();
    let mut posted = 0;
    let mut progress = |fraction: f64| {
        let done = (fraction * rows as f64).round() as usize;
        if worker.is_some() && done >= posted + PROGRESS_ROWS {
            posted = done;
            post(
                worker.as_ref(),
                &[("type", "progress".into()), ("fraction", fraction.into())],
            );
        }
    };
    let sim = physics::simulate_with_progress(&walk, &table, &mut progress).map_err(refused)?;
    let summary = Summary {
        verdict: sim.verdict.name(),
        verdict_text: sim.verdict_text(),
        first_failure: sim.first_failure.as_ref(),
        failures: &sim.failures,
        final_pelvis_m: sim.final_pelvis_m,
        planned_pelvis_m: sim.planned_pelvis_m,
        joints: &sim.joints,
        steps: sim.steps,
        columns: physics::sample_columns(&sim),
        contact_off: physics::Contact::Off.code(),
        figure_points: &zmpwalk::scene::FIGURE_POINTS[..physics::SIM_FIGURE_POINTS],
        point: 3,
        sim_csv: physics::sim_csv(&sim),
        sim_json: physics::sim_json(&plan, &sim),
        robot_xml: zmpwalk::export::mjcf::robot_xml(&plan),
        robot_urdf: zmpwalk::export::urdf::robot_urdf(&plan),
        answer: {
            let answer = physics::Answer::new(&walk, &sim);
            AnswerView {
                lines: answer.lines(),
                answer,
            }
        },
    };
    let result = to_js(&summary)?;
    let mut values = Vec::with_capacity(sim.samples.len() * summary.columns.len());
    for s in &sim.samples {
        physics::sample_values(s, &mut values);
    }
    let samples = js_sys::Float64Array::new_with_length(values.len() as u32);
    samples.copy_from(&values);
    js_sys::Reflect::set(&result, &"samples".into(), &samples)
        .map_err(|_| error("the result object takes a new property"))?;
    let robot = zmpwalk::body::Robot::new(&plan);
    let points: Vec<f64> = sim
        .samples
        .iter()
        .flat_map(|s| physics::figure(&robot, s))
        .flatten()
        .collect();
    let figure = js_sys::Float64Array::new_with_length(points.len() as u32);
    figure.copy_from(&points);
    js_sys::Reflect::set(&result, &"figure".into(), &figure)
        .map_err(|_| error("the result object takes a new property"))?;
    Ok(result)
}

/// One candidate as the page lists it: the CLI's words, its size and its outcome.
#[derive(Serialize)]
struct CandidateView {
    text: String,
    size: f64,
    outcome: zmpwalk_physics::fix::Outcome,
}

#[derive(Serialize)]
struct FixView {
    candidates: usize,
    tried: Vec<CandidateView>,
    found: Option<usize>,
    plan_json: Option<String>,
    /// The search's conclusion in words.
    text: String,
}

/// Posts `fields` as one plain object to the page, when running in a dedicated worker.
fn post(worker: Option<&web_sys::DedicatedWorkerGlobalScope>, fields: &[(&str, JsValue)]) {
    let Some(w) = worker else { return };
    let message = js_sys::Object::new();
    for (key, value) in fields {
        // Setting a property of a new plain object cannot fail.
        let _ = js_sys::Reflect::set(&message, &(*key).into(), value);
    }
    // A page that has gone away cannot be told; the replay or search goes on.
    let _ = w.post_message(&message);
}

/// Searches the nearest plan that walks (`zmpwalk fix`): see the module doc for the messages
/// and the result. Throws the CLI's message when the plan is refused or cannot be replayed.
#[wasm_bindgen]
pub fn fix(plan_json: &str) -> Result<JsValue, js_sys::Error> {
    let plan = Plan::from_json(plan_json).map_err(refused)?;
    let worker = js_sys::global()
        .dyn_into::<web_sys::DedicatedWorkerGlobalScope>()
        .ok();
    let mut tried = 0;
    let text = |c: &zmpwalk_physics::fix::Candidate| c.line(&plan);
    if worker.is_some() {
        let candidates = zmpwalk_physics::fix::candidates(&plan).len();
        post(
            worker.as_ref(),
            &[
                ("type", "start".into()),
                ("candidates", candidates.into()),
                ("text", zmpwalk_physics::fix::SEARCHING.into()),
            ],
        );
    }
    let result = zmpwalk_physics::fix::fix(&plan, |c, candidates| {
        tried += 1;
        post(
            worker.as_ref(),
            &[
                ("type", "candidate".into()),
                ("tried", tried.into()),
                ("candidates", candidates.into()),
                ("status", format!("tried {tried} of {candidates}").into()),
                ("text", text(c).into()),
            ],
        );
    })
    .map_err(refused)?;
    let view = FixView {
        candidates: result.candidates,
        found: result.found().map(|_| result.tried.len() - 1),
        tried: result
            .tried
            .iter()
            .map(|c| CandidateView {
                text: text(c),
                size: c.size,
                outcome: c.outcome.clone(),
            })
            .collect(),
        plan_json: result.plan.as_ref().map(Plan::to_json),
        text: result.conclusion(&plan),
    };
    to_js(&view)
}
