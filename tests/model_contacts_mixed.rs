//! Contact Jacobians (point and plane contacts, stacked, with `J_dot v`) and
//! the mixed quasivelocity `V_M = [v_C; omega_B; theta_dot]` with the
//! dynamics expressed in it ((5.88)-(5.91), (5.104), (5.109), (5.146),
//! (5.158)-(5.159)), on a hand-written tree and on real humanoids.

mod model_support;

use balance_core::Error;
use balance_core::model::{
    self as m, Contact, ContactJacobians, MixedDynamics, MixedTransform, Model, ReferenceFrame,
};
use model_support::*;
use nalgebra::{DMatrix, DVector, Vector3};

fn floating_models() -> Vec<(String, Model)> {
    let mut v = vec![
        (
            "small floating".to_string(),
            Model::from_urdf_str(&small_tree_urdf(), true).unwrap(),
        ),
        (
            "bundled hoap2".to_string(),
            balance_core::models::hoap2().unwrap(),
        ),
    ];
    v.extend(humanoids());
    v
}

/// Two frames deep in the tree (the last frame and one in the middle).
fn test_frames(model: &Model) -> [usize; 2] {
    let n = model.frames.len();
    [n - 1, n / 2]
}

fn contacts_for(model: &Model) -> Vec<Contact> {
    let [a, b] = test_frames(model);
    vec![
        Contact::point(a),
        Contact::point_at(b, Vector3::new(0.05, -0.03, 0.02)),
        Contact::plane(a),
        Contact::plane_in(b, ReferenceFrame::LocalWorldAligned),
    ]
}

fn dv(x: &DVector<f64>) -> &[f64] {
    x.as_slice()
}

#[test]
fn contact_rows_equal_frame_jacobians() {
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let mut cj = ContactJacobians::new(&model, 4);
        let cs = contacts_for(&model);
        cj.set_contacts(&model, &cs).unwrap();
        assert_eq!(cj.rows(), 3 + 3 + 6 + 6);
        assert_eq!(cj.row_offset(2), Some(6));
        assert_eq!(cj.row_offset(3), Some(12));
        assert_eq!(cj.row_offset(4), None);
        let [a, b] = test_frames(&model);
        let mut rng = Rng(3);
        for _ in 0..3 {
            let q = rng.config(&model);
            let v = rng.vector(model.nv, 1.0);
            cj.compute(&model, &mut d, dv(&q), dv(&v)).unwrap();
            let j = cj.jacobian().clone_owned();
            let ja =
                m::frame_jacobian(&model, &mut d, dv(&q), a, ReferenceFrame::LocalWorldAligned)
                    .unwrap()
                    .clone();
            let jal = m::frame_jacobian(&model, &mut d, dv(&q), a, ReferenceFrame::Local)
                .unwrap()
                .clone();
            let jb =
                m::frame_jacobian(&model, &mut d, dv(&q), b, ReferenceFrame::LocalWorldAligned)
                    .unwrap()
                    .clone();
            let err_point = (j.rows(0, 3) - ja.rows(0, 3)).amax();
            let err_local = (j.rows(6, 6) - &jal).amax();
            let err_world = (j.rows(12, 6) - &jb).amax();
            assert!(
                err_point < 1e-13 && err_local < 1e-13 && err_world < 1e-13,
                "{name}: point {err_point:e}, plane local {err_local:e}, plane world {err_world:e}"
            );
            // Offset point: v_p = v_o + omega x (R r).
            let r = d.world_from_frame[b].rotation * Vector3::new(0.05, -0.03, 0.02);
            let vb = &jb * &v;
            let expect =
                Vector3::new(vb[0], vb[1], vb[2]) + Vector3::new(vb[3], vb[4], vb[5]).cross(&r);
            let got = j.rows(3, 3) * &v;
            assert!((got - expect).amax() < 1e-12, "{name}: offset point");
            // World-aligned plane bias is the frame's classical J_dot v.
            let jdv = m::frame_jdot_v(&model, &mut d, dv(&q), dv(&v), b).unwrap();
            let bias = &cj.jdot_v()[12..18];
            let e = bias
                .iter()
                .zip(jdv.iter())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(e < 1e-12, "{name}: plane bias vs frame_jdot_v {e:e}");
        }
    }
}

/// Position of the contact point of `Contact::point_at(frame, r)`.
fn point_position(model: &Model, q: &DVector<f64>, frame: usize, r: Vector3<f64>) -> Vector3<f64> {
    let mut d = model.create_data();
    let o = *m::frame_placement(model, &mut d, dv(q), frame).unwrap();
    o.translation + o.rotation * r
}

#[test]
fn point_contact_jacobian_matches_finite_differences_of_the_point() {
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let [_, b] = test_frames(&model);
        let r = Vector3::new(0.05, -0.03, 0.02);
        let mut cj = ContactJacobians::new(&model, 1);
        cj.push(&model, Contact::point_at(b, r)).unwrap();
        let mut rng = Rng(5);
        let q = rng.config(&model);
        let v = rng.vector(model.nv, 1.0);
        cj.compute(&model, &mut d, dv(&q), dv(&v)).unwrap();
        let h = 1e-6;
        let fd = (point_position(&model, &step(&model, &q, &v, h), b, r)
            - point_position(&model, &step(&model, &q, &v, -h), b, r))
            / (2.0 * h);
        let jv = cj.jacobian() * &v;
        assert!((jv - fd).amax() < 1e-8, "{name}");
    }
}

#[test]
fn contact_jdot_v_matches_finite_differences_of_jacobian_times_v() {
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let mut cj = ContactJacobians::new(&model, 6);
        cj.set_contacts(&model, &contacts_for(&model)).unwrap();
        let mut rng = Rng(9);
        for _ in 0..2 {
            let q = rng.config(&model);
            let v = rng.vector(model.nv, 1.5);
            cj.compute(&model, &mut d, dv(&q), dv(&v)).unwrap();
            let bias = DVector::from_column_slice(cj.jdot_v());
            let h = 1e-6;
            let mut jv = |t: f64| {
                cj.compute(&model, &mut d, dv(&step(&model, &q, &v, t)), dv(&v))
                    .unwrap();
                cj.jacobian() * &v
            };
            let fd = (jv(h) - jv(-h)) / (2.0 * h);
            let err = (&fd - &bias).amax();
            assert!(
                err < 1e-6 * (1.0 + bias.amax()),
                "{name}: J_dot v error {err:e} (|bias| {})",
                bias.amax()
            );
        }
    }
}

#[test]
fn contact_set_errors_are_typed_and_leave_no_partial_set() {
    let model = Model::from_urdf_str(&small_tree_urdf(), true).unwrap();
    let mut cj = ContactJacobians::new(&model, 2);
    let sole = model.frame_id("sole").unwrap();
    let three = [Contact::plane(sole); 3];
    assert!(matches!(
        cj.set_contacts(&model, &three),
        Err(Error::CapacityExceeded { capacity: 2, .. })
    ));
    assert_eq!(cj.rows(), 0);
    assert!(matches!(
        cj.push(&model, Contact::point(model.frames.len())),
        Err(Error::DimensionMismatch { name: "frame", .. })
    ));
    assert!(matches!(
        cj.push(
            &model,
            Contact::point_at(sole, Vector3::new(f64::NAN, 0.0, 0.0))
        ),
        Err(Error::NonFinite { .. })
    ));
    cj.push(&model, Contact::plane(sole)).unwrap();
    let mut d = model.create_data();
    let q = model.neutral();
    let v = vec![0.0; model.nv];
    assert!(matches!(
        cj.compute(&model, &mut d, &q.as_slice()[1..], &v),
        Err(Error::DimensionMismatch { name: "q", .. })
    ));
    let mut bad = v.clone();
    bad[0] = f64::INFINITY;
    assert!(matches!(
        cj.compute(&model, &mut d, q.as_slice(), &bad),
        Err(Error::NonFinite { name: "v" })
    ));
    // A zero-velocity state has zero bias.
    cj.compute(&model, &mut d, q.as_slice(), &v).unwrap();
    assert!(cj.jdot_v().iter().all(|x| x.abs() < 1e-15));
}

// ------------------------------------------------------------- mixed

#[test]
fn mixed_map_round_trips_and_has_com_velocity_and_world_angular_velocity() {
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let mut t = MixedTransform::new(&model).unwrap();
        let mut rng = Rng(13);
        for _ in 0..3 {
            let q = rng.config(&model);
            let v = rng.vector(model.nv, 1.0);
            t.update(&model, &mut d, dv(&q)).unwrap();
            let mut vm = vec![0.0; model.nv];
            let mut back = vec![0.0; model.nv];
            t.to_mixed(dv(&v), &mut vm).unwrap();
            t.to_base(&vm, &mut back).unwrap();
            assert!(max_abs(&back, v.iter()) < 1e-13, "{name}: v -> V_M -> v");
            let mut again = vec![0.0; model.nv];
            t.to_mixed(&back, &mut again).unwrap();
            assert!(max_abs(&again, &vm) < 1e-13, "{name}: V_M -> v -> V_M");
            let vc = *m::center_of_mass_velocity(&model, &mut d, dv(&q), dv(&v)).unwrap();
            let w = t.base_rotation() * Vector3::new(v[3], v[4], v[5]);
            assert!(max_abs(&vm[..3], vc.iter()) < 1e-13, "{name}: v_C");
            assert!(max_abs(&vm[3..6], w.iter()) < 1e-13, "{name}: omega_B");
            assert_eq!(&vm[6..], &v.as_slice()[6..]);
        }
    }
}

#[test]
fn mixed_mass_matrix_preserves_kinetic_energy_and_decouples_the_com() {
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let mut md = MixedDynamics::new(&model).unwrap();
        let mut rng = Rng(17);
        let mass = model.total_mass();
        for _ in 0..3 {
            let q = rng.config(&model);
            let v = rng.vector(model.nv, 1.0);
            md.compute(&model, &mut d, dv(&q), dv(&v)).unwrap();
            let mm = md.mass_matrix().clone();
            let scale = mm.amax();
            assert!(
                (&mm - mm.transpose()).amax() < 1e-12 * scale,
                "{name}: symmetric"
            );
            let mut vm = vec![0.0; model.nv];
            md.transform().to_mixed(dv(&v), &mut vm).unwrap();
            let vm = DVector::from_vec(vm);
            let e_mixed = 0.5 * vm.dot(&(&mm * &vm));
            let e = m::kinetic_energy(&model, &mut d, dv(&q), dv(&v)).unwrap();
            assert!(
                (e_mixed - e).abs() < 1e-11 * (1.0 + e),
                "{name}: energy {e_mixed} vs {e}"
            );
            // CoM block M E, decoupled from omega_B and theta_dot.
            let top = mm.view((0, 0), (3, 3)) - DMatrix::<f64>::identity(3, 3) * mass;
            assert!(top.amax() < 1e-12 * mass, "{name}: M E block");
            let off = mm.view((0, 3), (3, model.nv - 3)).amax();
            assert!(off < 1e-12 * scale, "{name}: CoM coupling {off:e}");
            // Gravity acts on the CoM rows only: g_M = [0, 0, M g; 0...].
            let g = md.gravity();
            assert!((g[2] - mass * 9.81).abs() < 1e-11 * mass, "{name}: g_f");
            let rest = g
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != 2)
                .map(|(_, x)| x.abs())
                .fold(0.0, f64::max);
            assert!(
                rest < 1e-10 * mass,
                "{name}: gravity off the CoM rows {rest:e}"
            );
        }
    }
}

#[test]
fn crb_inertia_equals_centroidal_map_base_columns_in_mixed_coordinates() {
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let mut md = MixedDynamics::new(&model).unwrap();
        let mut rng = Rng(19);
        let nj = model.nv - 6;
        let (mut hc, mut jw) = (DMatrix::zeros(3, nj), DMatrix::zeros(3, nj));
        for _ in 0..3 {
            let q = rng.config(&model);
            let v = rng.vector(model.nv, 1.0);
            md.compute(&model, &mut d, dv(&q), dv(&v)).unwrap();
            let ag = m::centroidal_momentum_matrix(&model, &mut d, dv(&q))
                .unwrap()
                .clone();
            let mut ag_m = DMatrix::zeros(6, model.nv);
            md.transform().jacobian_to_mixed(&ag, &mut ag_m).unwrap();
            let crb = md.crb_inertia().clone_owned();
            let scale = crb.amax();
            // A_G T^-1 = [M_C, H_CM] with H_CM = [0; H_C] ((5.88), (4.97)).
            assert!(
                (ag_m.columns(0, 6) - &crb).amax() < 1e-12 * scale,
                "{name}: A_G base columns vs CRB inertia"
            );
            let cd = m::centroidal_dynamics(&model, &mut d, dv(&q), dv(&v)).unwrap();
            assert!(
                (md.locked_inertia() - cd.locked_inertia).amax() < 1e-12 * scale,
                "{name}: I_C"
            );
            assert!(crb.view((0, 3), (3, 3)).amax() < 1e-12 * scale);
            m::coupling_inertia(&model, &mut d, dv(&q), &mut hc, &mut jw).unwrap();
            assert!(ag_m.view((0, 6), (3, nj)).amax() < 1e-12 * scale);
            assert!((ag_m.view((3, 6), (3, nj)) - &hc).amax() < 1e-12 * scale);
            assert!(
                (md.coupling_inertia() - &hc).amax() < 1e-12 * scale,
                "{name}: H_C"
            );
        }
    }
}

#[test]
fn mixed_equation_of_motion_holds_along_a_trajectory() {
    // M_M d/dt(V_M) + h_M = T^-T tau, with d/dt(V_M) by central differences
    // along q(t) = q (+) (v t + a t^2 / 2), v(t) = v + a t, tau = rnea(q, v, a).
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let mut md = MixedDynamics::new(&model).unwrap();
        let mut t = MixedTransform::new(&model).unwrap();
        let mut rng = Rng(23);
        let q = rng.config(&model);
        let v = rng.vector(model.nv, 1.0);
        let a = rng.vector(model.nv, 1.0);
        let tau = m::rnea(&model, &mut d, dv(&q), dv(&v), dv(&a))
            .unwrap()
            .clone();
        md.compute(&model, &mut d, dv(&q), dv(&v)).unwrap();
        let mut vm_at = |s: f64| {
            let qs = step(&model, &q, &(&v * s + &a * (0.5 * s * s)), 1.0);
            let vs = &v + &a * s;
            t.update(&model, &mut d, dv(&qs)).unwrap();
            let mut out = vec![0.0; model.nv];
            t.to_mixed(dv(&vs), &mut out).unwrap();
            DVector::from_vec(out)
        };
        let h = 1e-5;
        let vm_dot = (vm_at(h) - vm_at(-h)) / (2.0 * h);
        let lhs = md.mass_matrix() * &vm_dot + md.nonlinear_effects();
        let mut rhs = vec![0.0; model.nv];
        md.transform().forces_to_mixed(dv(&tau), &mut rhs).unwrap();
        let err = max_abs(lhs.iter(), &rhs);
        let scale = 1.0 + tau.amax();
        assert!(
            err < 1e-6 * scale,
            "{name}: mixed EoM residual {err:e} (scale {scale})"
        );
        // CoM rows: M v_C_dot = f_C - g_f (5.158), f_C the base force in world axes.
        let mass = model.total_mass();
        for k in 0..3 {
            assert!(
                (mass * vm_dot[k] + md.nonlinear_effects()[k] - rhs[k]).abs() < 1e-6 * scale,
                "{name}: (5.158)"
            );
        }
    }
}

#[test]
fn mixed_jacobian_maps_mixed_velocity_to_the_same_twist() {
    for (name, model) in floating_models() {
        let mut d = model.create_data();
        let mut cj = ContactJacobians::new(&model, 4);
        cj.set_contacts(&model, &contacts_for(&model)).unwrap();
        let mut t = MixedTransform::new(&model).unwrap();
        let mut rng = Rng(29);
        let q = rng.config(&model);
        let v = rng.vector(model.nv, 1.0);
        cj.compute(&model, &mut d, dv(&q), dv(&v)).unwrap();
        t.update(&model, &mut d, dv(&q)).unwrap();
        let mut jm = DMatrix::zeros(24, model.nv);
        t.jacobian_to_mixed(&cj.jacobian(), &mut jm).unwrap();
        let mut vm = vec![0.0; model.nv];
        t.to_mixed(dv(&v), &mut vm).unwrap();
        let jv = cj.jacobian() * &v;
        let jmv = jm.rows(0, cj.rows()) * DVector::from_vec(vm);
        assert!((jv - jmv).amax() < 1e-12, "{name}");
    }
}

#[test]
fn mixed_rejects_fixed_base_and_bad_sizes() {
    let fixed = Model::from_urdf_str(&small_tree_urdf(), false).unwrap();
    assert!(matches!(
        MixedDynamics::new(&fixed),
        Err(Error::InvalidSetting { .. })
    ));
    let model = Model::from_urdf_str(&small_tree_urdf(), true).unwrap();
    let t = MixedTransform::new(&model).unwrap();
    let mut out = vec![0.0; model.nv];
    assert!(matches!(
        t.to_mixed(&vec![0.0; model.nv - 1], &mut out),
        Err(Error::DimensionMismatch { name: "v", .. })
    ));
    assert!(matches!(
        t.to_base(&vec![f64::NAN; model.nv], &mut out),
        Err(Error::NonFinite { name: "v_mixed" })
    ));
    let mut md = MixedDynamics::new(&model).unwrap();
    let mut d = fixed.create_data();
    let q = model.neutral();
    assert!(
        md.compute(&model, &mut d, q.as_slice(), &vec![0.0; model.nv])
            .is_err()
    );
}
