//! Native benchmark of every pipeline stage: `cargo run --release -p zmpwalk-cli --example bench`.
//!
//! Times each stage (ZMP reference, each COM generator, swing, IK + FK check, support margins,
//! multi-mass ZMP, servo loads: the joints' torques and speeds and their servo checks, exports)
//! and the whole pipeline for the default walk, a 20-step walk and a 12-DOF half turn in place
//! (hip yaw, issue 15) at dt = 5 ms, and the O(N) preview recursion against the direct N × N_L
//! sum; then the physics replay (`zmpwalk_physics::simulate`) of the default and the 20-step
//! walk, per step and as a real-time factor. Each number is the fastest of several
//! batches (the least disturbed by the rest of the machine). It prints numbers and ratios
//! measured in this one run; nothing is asserted about time.
//!
//! Native only: on wasm32 (`wasm-pack test` builds every target) it compiles to nothing.

#![cfg_attr(target_arch = "wasm32", no_main)]
#![cfg(not(target_arch = "wasm32"))]

use std::hint::black_box;
use std::time::{Duration, Instant};
use zmpwalk::com::preview::PreviewControl;
use zmpwalk::com::{self, CartTable};
use zmpwalk::dynamics::{Body, joint_loads};
use zmpwalk::export::{Exports, File};
use zmpwalk::footsteps::{self, Direction, Timeline};
use zmpwalk::plan::ControllerKind;
use zmpwalk::pose::solve_poses;
use zmpwalk::support::SupportPolygon;
use zmpwalk::table::JointTable;
use zmpwalk::verify::MultiBody;
use zmpwalk::walk::{contacts, support_margins};
use zmpwalk::zmp_reference::ZmpReference;
use zmpwalk::{Plan, servo, swing};
use zmpwalk_physics as physics;

/// The CLI's allocator, so that the numbers are the CLI's (see Cargo.toml).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Microseconds per call of `f`: the fastest of 11 batches of about 30 ms each.
fn time_us(mut f: impl FnMut()) -> f64 {
    f();
    let start = Instant::now();
    let mut reps = 0u32;
    while start.elapsed() < Duration::from_millis(30) {
        f();
        reps += 1;
    }
    let reps = reps.max(1);
    (0..11)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                f();
            }
            t.elapsed().as_secs_f64() * 1e6 / f64::from(reps)
        })
        .fold(f64::INFINITY, f64::min)
}

fn row(stage: &str, us: f64, samples: usize) {
    println!(
        "  {stage:<34} {us:>10.1} µs {:>9.1} ns/sample",
        us * 1e3 / samples as f64
    );
}

/// Benchmarks one walk; returns the whole pipeline's µs per run.
fn bench_walk(name: &str, plan: &Plan) -> f64 {
    let walk = zmpwalk::plan(plan).expect("the benchmark walks plan");
    let n = walk.t_s.len();
    println!("\n{name}: {n} samples at dt {} s", plan.timing.dt_s);
    let dt = plan.timing.dt_s;
    let model = CartTable {
        dt_s: dt,
        zc_m: plan.robot.com_height_m,
    };

    let reference_us = time_us(|| {
        let timeline = Timeline::new(&plan.footprints, plan.step_timing());
        black_box(ZmpReference::sample(&timeline, dt, n, 0.0));
    });
    row("ZMP reference", reference_us, n);
    let reference = ZmpReference::sample(&walk.timeline, dt, n, 0.0);
    let zmp = [&reference.zmp[0][..], &reference.zmp[1][..]];
    for kind in ControllerKind::ALL {
        let mut p = plan.clone();
        p.controller.kind = kind;
        let us = time_us(|| {
            black_box(com::generate(&p.controller, model, zmp).unwrap());
        });
        row(&format!("COM: {} (gains + both axes)", kind.name()), us, n);
    }
    let swing_us = time_us(|| {
        black_box(swing::ankle_targets(
            plan,
            &walk.timeline,
            &reference.t_s,
            &reference.phase,
        ));
    });
    row("swing feet", swing_us, n);
    let ankles = swing::ankle_targets(plan, &walk.timeline, &reference.t_s, &reference.phase);
    let ik_us = time_us(|| {
        black_box(solve_poses(plan, &reference.t_s, &walk.com, &ankles).unwrap());
    });
    row("IK + FK check (both legs)", ik_us, n);
    let support: Vec<SupportPolygon> = walk.support.clone();
    let margin_us = time_us(|| {
        black_box(support_margins(&support, &reference.phase, &walk.com));
    });
    row("support margins", margin_us, n);
    let multibody_us = time_us(|| {
        black_box(MultiBody::new(
            plan,
            &walk.com,
            &walk.poses,
            &support,
            &reference.phase,
        ));
    });
    row("multi-mass ZMP", multibody_us, n);
    let contacts = contacts(plan, &walk.timeline, &walk.phase);
    let joints = plan.robot.joints();
    let servos = plan.robot.servo.params(joints);
    let rotor_inertia_kg_m2 = servos.map(|p| p.rotor_inertia_kg_m2);
    let pelvis_m: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            [
                walk.com[0].com[k],
                walk.com[1].com[k],
                plan.robot.com_height_m,
            ]
        })
        .collect();
    let body = Body {
        dt_s: dt,
        mass_kg: &plan.robot.mass_kg,
        pelvis_m: &pelvis_m,
        poses: &walk.poses,
        contacts: &contacts,
        joints,
        rotor_inertia_kg_m2: &rotor_inertia_kg_m2,
    };
    let loads_us = time_us(|| {
        let loads = joint_loads(black_box(&body));
        black_box(servo::check(
            joints,
            &servos,
            plan.verify.torque_fraction,
            &loads.torque_nm,
            &loads.speed_rad_s,
        ));
    });
    row("servo loads (dynamics + checks)", loads_us, n);
    let whole_us = time_us(|| {
        black_box(zmpwalk::plan(black_box(plan)).unwrap());
    });
    row(
        &format!(
            "whole pipeline ({}, walk::plan)",
            plan.controller.kind.name()
        ),
        whole_us,
        n,
    );
    let table_us = time_us(|| {
        black_box(JointTable::new(&walk));
    });
    row("joint table (export rate)", table_us, n);
    let table = JointTable::new(&walk);
    let exports = Exports::new(&walk, &table).unwrap();
    for file in File::ALL {
        let us = time_us(|| {
            black_box(exports.file(file));
        });
        row(&format!("export {}", file.name()), us, n);
    }
    let encode_us = time_us(|| {
        black_box(Exports::new(&walk, &table).unwrap());
    });
    row("export: firmware encoding", encode_us, n);

    let steps = (plan.controller.preview_s / dt).round() as usize;
    let pc = PreviewControl::new(model, plan.controller.qe, plan.controller.r, steps).unwrap();
    let mut out = vec![0.0; n];
    let recursive_us =
        time_us(|| pc.preview_sums([black_box(&reference.zmp[1][..])], [&mut out[..]]));
    let direct_us = time_us(|| pc.preview_sums_direct(black_box(&reference.zmp[1]), &mut out));
    println!(
        "  preview sums, one axis ({steps} preview samples): recursive {recursive_us:.1} µs, direct {direct_us:.1} µs, direct / recursive = {:.1}",
        direct_us / recursive_us
    );
    whole_us
}

/// Times the physics replay of `plan`: the fastest of 5 runs (a run is a fraction of a second).
/// Returns the seconds per run.
fn bench_physics(name: &str, plan: &Plan) -> f64 {
    let walk = zmpwalk::plan(plan).expect("the benchmark walks plan");
    let table = JointTable::new(&walk);
    let first = physics::simulate(&walk, &table).expect("the benchmark walks simulate");
    let s = (0..5)
        .map(|_| {
            let t = Instant::now();
            black_box(physics::simulate(black_box(&walk), &table).unwrap());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    let simulated_s = plan.sim.settle_s + first.samples.last().map_or(0.0, |x| x.t_s);
    println!(
        "  {name:<34} {:>8.1} ms, {} steps, {:>5.1} µs/step, real-time factor {:.1} ({:.2} s simulated), verdict {}",
        s * 1e3,
        first.steps,
        s * 1e6 / first.steps as f64,
        simulated_s / s,
        simulated_s,
        first.verdict.name()
    );
    s
}

fn main() {
    println!("zmpwalk native benchmark (release build; fastest of 11 batches per number)");
    let default = Plan::default();
    bench_walk("default walk (8 steps + closing step)", &default);
    let twenty = Plan {
        footprints: footsteps::generate(20, 0.05, 0.08, Direction::Forward),
        ..Plan::default()
    };
    let whole_us = bench_walk("20-step walk", &twenty);
    let robot = zmpwalk::robot::Robot {
        hip_yaw: true,
        ..zmpwalk::robot::Robot::default()
    };
    let turn = Plan {
        footprints: footsteps::turn_in_place(
            std::f64::consts::PI,
            footsteps::Turn::Left,
            0.08,
            &robot,
        )
        .expect("the half turn is within the default robot's limits"),
        robot,
        ..Plan::default()
    };
    bench_walk("12-DOF half turn in place (hip yaw)", &turn);
    println!(
        "\ngoal: whole pipeline for the 20-step walk <= 500 µs native: {whole_us:.1} µs ({:.2} of the goal)",
        whole_us / 500.0
    );
    println!(
        "\nphysics replay (rapier3d, sim.dt_s {} s, fastest of 5 runs)",
        default.sim.dt_s
    );
    let default_s = bench_physics("default walk", &default);
    bench_physics("20-step walk", &twenty);
    println!(
        "goal: the default walk's replay <= 0.2 s native: {:.3} s ({:.2} of the goal)",
        default_s,
        default_s / 0.2
    );
    let wasm = std::path::Path::new("web/pkg/zmpwalk_bg.wasm");
    match std::fs::metadata(wasm) {
        Ok(m) => println!(
            "\n.wasm size: {} bytes ({:.1} KiB), {}",
            m.len(),
            m.len() as f64 / 1024.0,
            wasm.display()
        ),
        Err(_) => println!(
            "\n.wasm size: {} not built (scripts/build-web.sh)",
            wasm.display()
        ),
    }
}
