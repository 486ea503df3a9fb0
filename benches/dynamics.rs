//! Criterion benches of the rigid-body layer: forward kinematics
//! (joints and every frame), CRBA, RNEA, the centroidal momentum map, plus
//! the contact Jacobians of two plane contacts, the mixed-quasivelocity
//! dynamics and one RAM/V step (5.97), on the bundled HOAP-2-like robot (nominal stance) and on Unitree G1 (35 DoF,
//! from `BALANCE_TEST_ROBOTS`; skipped with a message when missing).
//!
//! Inputs are seeded (the tests' xoshiro256++ stream, seed 42) and written to
//! `target/dynamics_bench_inputs.json` (or `$BALANCE_BENCH_INPUTS`) so that
//! `benches/pinocchio_timing.py` times Pinocchio on identical inputs.

use balance_core::Vec3;
use balance_core::contact::{ContactAxes, ContactJacobians, ContactSet};
use balance_core::model::{self as m, MixedDynamics, Model, UrdfOptions};
use balance_core::wholebody::{RamV, RamVSettings, RamVTarget};
use balance_testkit::Rng;
use balance_testkit::contacts::{contact_set, foot};
use balance_testkit::robots::{HUMANOIDS, robots_path};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;

struct Case {
    name: String,
    urdf: PathBuf,
    model: Model,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    feet: [&'static str; 2],
}

fn case(
    name: &str,
    urdf: PathBuf,
    model: Model,
    q0: Option<Vec<f64>>,
    feet: [&'static str; 2],
) -> Case {
    let mut rng = Rng::new(42);
    let q = q0.unwrap_or_else(|| rng.config(&model).as_slice().to_vec());
    let v = rng.values(model.nv, 1.0);
    let a = rng.values(model.nv, 1.0);
    Case {
        name: name.to_string(),
        urdf,
        model,
        q,
        v,
        a,
        feet,
    }
}

fn cases() -> Vec<Case> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    // The bundled robot in its nominal stance.
    let hoap2 = balance_core::robots::hoap2().expect("bundled robot loads");
    let q0 = balance_core::robots::hoap2_nominal_q(&hoap2)
        .expect("nominal configuration")
        .as_slice()
        .to_vec();
    out.push(case(
        "hoap2",
        root.join("crates/balance-core/robots/hoap2.urdf"),
        hoap2,
        Some(q0),
        ["r_sole", "l_sole"],
    ));
    let g1 = robots_path().join(HUMANOIDS[0]);
    let opts = UrdfOptions {
        floating_base: true,
        check_triangle_inequality: true,
    };
    if let Ok(model) = Model::from_urdf_file_with(&g1, &opts) {
        out.push(case(
            "g1",
            g1,
            model,
            None,
            ["left_ankle_roll_link", "right_ankle_roll_link"],
        ));
    } else {
        eprintln!(
            "!!!!! SKIPPING g1: {} not found (set BALANCE_TEST_ROBOTS, see scripts/fetch-test-robots)",
            g1.display()
        );
    }
    out
}

fn write_inputs(cases: &[Case]) {
    let path = std::env::var("BALANCE_BENCH_INPUTS")
        .unwrap_or_else(|_| "target/dynamics_bench_inputs.json".to_string());
    let robots: serde_json::Map<String, serde_json::Value> = cases
        .iter()
        .map(|c| {
            (
                c.name.clone(),
                serde_json::json!({
                    "urdf": c.urdf.display().to_string(),
                    "nq": c.model.nq,
                    "nv": c.model.nv,
                    "q": c.q, "v": c.v, "a": c.a,
                }),
            )
        })
        .collect();
    let text = serde_json::Value::Object(robots).to_string();
    if let Some(dir) = std::path::Path::new(&path).parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    match std::fs::write(&path, text) {
        Ok(()) => eprintln!("bench inputs written to {path}"),
        Err(e) => eprintln!("could not write {path}: {e}"),
    }
}

fn dynamics(c: &mut Criterion) {
    let cases = cases();
    write_inputs(&cases);
    for k in &cases {
        let model = &k.model;
        let mut d = model.create_data();
        let (q, v, a) = (&k.q, &k.v, &k.a);
        let mut g = c.benchmark_group(format!("{}_{}dof", k.name, model.nv));
        g.bench_function("fk_frames", |b| {
            b.iter(|| {
                m::forward_kinematics(model, &mut d, black_box(q)).expect("fk");
            })
        });
        g.bench_function("crba", |b| {
            b.iter(|| m::crba(model, &mut d, black_box(q)).expect("crba")[(0, 0)])
        });
        g.bench_function("rnea", |b| {
            b.iter(|| {
                m::rnea(model, &mut d, black_box(q), black_box(v), black_box(a)).expect("rnea")[0]
            })
        });
        g.bench_function("centroidal_map", |b| {
            b.iter(|| {
                m::centroidal_momentum_matrix(model, &mut d, black_box(q)).expect("ccrba")[(0, 0)]
            })
        });
        g.bench_function("forward_dynamics", |b| {
            b.iter(|| {
                m::forward_dynamics(model, &mut d, black_box(q), black_box(v), black_box(a))
                    .expect("fd")[0]
            })
        });
        let feet: Vec<usize> = k.feet.iter().filter_map(|f| model.frame_id(f)).collect();
        if feet.len() == 2 {
            let frames = [feet[0], feet[1]];
            let mut cj =
                ContactJacobians::new(model, frames, ContactAxes::Contact).expect("contacts");
            let mut set: ContactSet<2> = contact_set([foot(0.0, 0.0); 2]);
            cj.poses_from_kinematics(model, &mut d, q, &mut set)
                .expect("poses");
            g.bench_function("contact_jacobians_2planes", |b| {
                b.iter(|| {
                    cj.update_with_bias(model, &mut d, black_box(q), black_box(v), &set)
                        .expect("contacts");
                    cj.bias()[0][0]
                })
            });
            // RAM/V (5.97) in double stance, system angular momentum
            // conserved (5.98): one velocity-level balance step.
            let mut ramv = RamV::new(model, &frames, &[], RamVSettings::default()).expect("RAM/V");
            let target = RamVTarget {
                base_angular_velocity: Vec3::new(0.0, 0.0, 0.5),
                ..RamVTarget::new(Vec3::new(0.0, 0.0, 0.25))
            };
            // Alternating between q and q moved by 5 mrad on every joint (a
            // 5 ms tick at 1 rad/s): the warm-started decompositions see a
            // changed matrix on every call, as in a control loop.
            let mut q2 = q.to_vec();
            for x in &mut q2[7..] {
                *x += 0.005;
            }
            let qs = [q.to_vec(), q2];
            let mut tick = 0usize;
            g.bench_function("ramv_step_double_stance", |b| {
                b.iter(|| {
                    tick += 1;
                    let q = &qs[tick % 2];
                    ramv.step(model, &mut d, black_box(q), &target)
                        .expect("ramv");
                    ramv.joint_velocity()[0]
                })
            });
        } else {
            eprintln!("{}: foot frames {:?} not found", k.name, k.feet);
        }
        let mut md = MixedDynamics::new(model).expect("floating base");
        g.bench_function("mixed_dynamics", |b| {
            b.iter(|| {
                md.compute(model, &mut d, black_box(q), black_box(v))
                    .expect("mixed");
                md.mass_matrix()[(0, 0)]
            })
        });
        g.finish();
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
