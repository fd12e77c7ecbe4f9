//! The files of the repository that the code writes: the user guide's settings table, the fuzz
//! seed of the default plan and the 12-DOF quarter-turn example plan. The test computes each one;
//! a file that differs is rewritten and the test fails naming it, so that `cargo test --test
//! generated` is the one command that regenerates them (then review the diff and commit).

#![cfg(not(target_arch = "wasm32"))]

use std::f64::consts::FRAC_PI_2;
use std::path::Path;
use zmpwalk::Plan;
use zmpwalk::footsteps::{self, Turn};
use zmpwalk::plan::schema;
use zmpwalk::robot::Robot;

/// The 90° left turn in place, as the generator makes it for the default robot with hip yaw: a
/// plan a 12-DOF builder can start from, and the MuJoCo cross-check's turning plan
/// (`tests/mujoco/crosscheck.py`).
fn quarter_turn() -> Plan {
    let robot = Robot {
        hip_yaw: true,
        ..Robot::default()
    };
    Plan {
        footprints: footsteps::turn_in_place(FRAC_PI_2, Turn::Left, 0.08, &robot).unwrap(),
        robot,
        ..Plan::default()
    }
}

#[test]
fn generated_files_are_what_the_code_writes() {
    let files = [
        ("docs/book/src/generated/settings.md", schema::markdown()),
        (
            "fuzz/corpus/plan/seed-default.json",
            Plan::default().to_json(),
        ),
        ("examples/plans/quarter_turn.json", quarter_turn().to_json()),
    ];
    let mut stale = Vec::new();
    for (path, fresh) in files {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        if std::fs::read_to_string(&file).ok().as_deref() != Some(fresh.as_str()) {
            std::fs::write(&file, fresh).unwrap();
            stale.push(path);
        }
    }
    assert!(
        stale.is_empty(),
        "regenerated {}: review and commit",
        stale.join(", ")
    );
}
