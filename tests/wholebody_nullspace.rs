//! The task-priority composition of `wholebody::nullspace` on the Jacobians
//! of real humanoids (the bundled robot and example-robot-data's, G1
//! included) at random configurations: a lower level never changes a higher
//! level's task velocity (to 1e-10), the tasks that fit are met exactly, and
//! the last projector annihilates every task.

use balance_core::model::{self as m, ReferenceFrame};
use balance_core::wholebody::{PinvSettings, Task, TaskPriority};
use balance_testkit::robots::{each_model, floating_models, robots_path};
use nalgebra::{DMatrix, DVector};

/// Level 1: two frames held (12 rows, as the feet of a double stance in
/// (5.92)); level 2: the CoM (3 rows, (5.93)); level 3: a third frame's
/// orientation (3 rows, as the base orientation (5.94)); level 4: a random
/// 8-row task (a posture, in conflict with the others where nv < 26).
#[test]
fn lower_levels_never_change_higher_task_velocities_on_humanoids() {
    let mut checked = Vec::new();
    for (name, model, mut data, mut rng) in each_model(floating_models(), 17) {
        if model.frames.len() < 4 {
            continue;
        }
        let nv = model.nv;
        let frames = [
            model.frames.len() - 1,
            model.frames.len() / 2,
            model.frames.len() / 3,
        ];
        let rows = [12, 3, 3, 8];
        let mut tp = TaskPriority::new(nv, &rows, PinvSettings::default()).unwrap();
        let mut prefixes: Vec<_> = (1..=rows.len())
            .map(|k| TaskPriority::new(nv, &rows[..k], PinvSettings::default()).unwrap())
            .collect();
        for _ in 0..3 {
            let q = rng.config(&model);
            let mut held = DMatrix::zeros(12, nv);
            for (k, &f) in frames[..2].iter().enumerate() {
                let j = m::frame_jacobian(
                    &model,
                    &mut data,
                    q.as_slice(),
                    f,
                    ReferenceFrame::LocalWorldAligned,
                )
                .unwrap();
                held.rows_mut(6 * k, 6).copy_from(j);
            }
            let com = m::com_jacobian(&model, &mut data, q.as_slice())
                .unwrap()
                .clone();
            let frame = m::frame_jacobian(
                &model,
                &mut data,
                q.as_slice(),
                frames[2],
                ReferenceFrame::LocalWorldAligned,
            )
            .unwrap();
            let orientation = frame.rows(3, 3).into_owned();
            let posture = DMatrix::from_fn(8, nv, |_, _| rng.next() - 0.5);
            let js = [held, com, orientation, posture];
            let xs: Vec<DVector<f64>> = rows.iter().map(|&r| rng.vector(r, 0.2)).collect();
            let tasks: Vec<Task<'_>> = js
                .iter()
                .zip(&xs)
                .map(|(j, x)| Task {
                    jacobian: j,
                    velocity: x.as_slice(),
                })
                .collect();
            let u = rng.vector(nv, 1.0);
            let full = DVector::from_column_slice(tp.solve(&tasks, Some(u.as_slice())).unwrap());
            for (k, prefix) in prefixes.iter_mut().enumerate() {
                let q_k = DVector::from_column_slice(prefix.solve(&tasks[..=k], None).unwrap());
                let rank = prefix.rank(k).unwrap();
                // Level k's task velocity is the one it set alone; the
                // levels below (and qdot_u) leave it as it was.
                let moved = (&js[k] * (&full - &q_k)).amax();
                assert!(moved < 1e-10, "{name}: level {k} moved by {moved:e}");
                // A level with full rank in what the higher ones leave is met.
                if rank == rows[k] {
                    let err = (&js[k] * &q_k - &xs[k]).amax();
                    assert!(err < 1e-10, "{name}: level {k} missed by {err:e}");
                }
            }
            let n_all = tp.null_projector();
            for j in &js {
                assert!((j * n_all).amax() < 1e-10, "{name}: N_K leaks");
            }
            checked.push(name.clone());
        }
    }
    // The bundled robot at least; G1 and the other
    // humanoids when BALANCE_TEST_ROBOTS is present.
    assert!(
        checked.iter().filter(|n| n.contains("hoap2")).count() == 3,
        "{checked:?}"
    );
    if robots_path().is_dir() {
        assert!(checked.iter().any(|n| n.contains("g1")), "{checked:?}");
    }
}
