//! Push tolerance of a walk in the physics replay, by bisection (issue 29): `cargo run --release
//! -p zmpwalk-cli --example push_tolerance -- [PLAN.json] [T]`.
//!
//! For each of +x, −x, +y, −y (or those of the environment's `AXES`, `AXES=+x,-x`), the largest push of the pelvis at `T` s of the table (default
//! 3.0; 0.1 s long, [`zmpwalk_physics::PUSH_DURATION_S`]) that the robot survives (does not
//! fall), to 0.02 N·s, with the plan as given. A measurement, not a test: the replay runs about
//! thirty times per direction.
//!
//! Native only: on wasm32 it compiles to nothing.

#![cfg_attr(target_arch = "wasm32", no_main)]
#![cfg(not(target_arch = "wasm32"))]

use std::time::Instant;
use zmpwalk::Plan;
use zmpwalk::table::JointTable;
use zmpwalk_physics::{self as physics, Axis, Perturbation, Verdict};

/// The bisection's resolution \[N·s\] (issue 29).
const RESOLUTION_NS: f64 = 0.02;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let plan = match args.first() {
        Some(path) => {
            let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
            Plan::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
        }
        None => Plan::default(),
    };
    let t_s: f64 = args
        .get(1)
        .map_or(3.0, |t| t.parse().expect("T is a number"));
    let walk = zmpwalk::plan(&plan).expect("the plan plans");
    let table = JointTable::new(&walk);
    let start = Instant::now();
    let mut runs = 0;
    // AXES=+x,-x limits the search to those axes.
    let axes = std::env::var("AXES").unwrap_or_default();
    for axis in Axis::ALL
        .into_iter()
        .filter(|a| axes.is_empty() || axes.split(',').any(|n| n == a.name()))
    {
        let tolerance = physics::tolerance(t_s, axis, RESOLUTION_NS, |push| {
            runs += 1;
            let perturbation = Perturbation {
                pushes: vec![*push],
                ..Perturbation::default()
            };
            physics::simulate_perturbed(&walk, &table, &perturbation, &mut |_| {})
                .map(|sim| sim.verdict != Verdict::Falls)
        })
        .unwrap_or_else(|e| panic!("{e}"));
        println!(
            "{:>3} at t = {t_s} s: survives {:.3} N·s, falls at {}",
            axis.name(),
            tolerance.survived_ns,
            tolerance
                .fell_ns
                .map_or("none up to the maximum".to_string(), |f| format!(
                    "{f:.3} N·s"
                ))
        );
    }
    println!("{runs} replays in {:.1} s", start.elapsed().as_secs_f64());
}
