//! Contact Jacobians of a contact set (world-aligned and contact-frame axes,
//! with `J_dot v`) and the mixed quasivelocity `V_M = [v_C; omega_B; theta_dot]` with the
//! dynamics expressed in it ((5.88)-(5.91), (5.104), (5.109), (5.146),
//! (5.158)-(5.159)), on a hand-written tree and on real humanoids.

use balance_core::contact::{Contact, ContactAxes, ContactJacobians, ContactSet, Wrench};
use balance_core::model::{self as m, MixedDynamics, MixedTransform, Model, ReferenceFrame};
use balance_core::{Error, Vec3};
use balance_testkit::Rng;
use balance_testkit::contacts::{contact_set, foot_at};
use balance_testkit::dynamics::{max_abs, step};
use balance_testkit::robots::{each_model, floating_models, small_tree};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

/// Two frames deep in the tree (the last frame and one in the middle).
fn test_frames(model: &Model) -> [usize; 2] {
    let n = model.frames.len();
    [n - 1, n / 2]
}

fn dv(x: &DVector<f64>) -> &[f64] {
    x.as_slice()
}

/// Body-fixed offsets of the two test contacts from their frames' origins
/// (m, frame axes).
const OFFSETS: [[f64; 3]; 2] = [[0.03, -0.02, -0.01], [0.05, -0.03, 0.02]];

/// A tilted contact frame (world from contact), like a hand on an inclined
/// plate: not aligned with the world nor with the body frame.
fn tilted() -> Matrix3<f64> {
    Rotation3::from_euler_angles(0.4, -0.3, 0.9).into_inner()
}

/// The two test contacts at `q`: a plane contact on the first test frame and
/// a point contact on the second, each at the body point `o_f + R_f d`
/// (`d` = [`OFFSETS`]) with the tilted contact frame.
fn test_contacts(model: &Model, q: &DVector<f64>) -> ContactSet<2> {
    let [a, b] = test_frames(model);
    let pa = body_point(model, q, a, OFFSETS[0].into());
    let pb = body_point(model, q, b, OFFSETS[1].into());
    let point = Contact::point(pb, tilted().transpose(), 0.5).unwrap();
    contact_set([foot_at(pa, tilted()), point])
}

/// World position of the body point at offset `d` (frame axes) of `frame`.
fn body_point(model: &Model, q: &DVector<f64>, frame: usize, d: Vector3<f64>) -> Vec3 {
    let mut data = model.create_data();
    let o = *m::frame_placement(model, &mut data, dv(q), frame).unwrap();
    o.translation + o.rotation * d
}

fn jacobians(model: &Model, axes: ContactAxes) -> ContactJacobians<2> {
    ContactJacobians::new(model, test_frames(model), axes).unwrap()
}

#[test]
fn contact_jacobian_is_the_velocity_of_the_body_point_at_the_contact_origin() {
    for (name, model, mut d, mut rng) in each_model(floating_models(), 3) {
        let mut world = jacobians(&model, ContactAxes::World);
        let mut local = jacobians(&model, ContactAxes::Contact);
        for _ in 0..2 {
            let (q, v) = rng.state(&model, 1.0);
            let set = test_contacts(&model, &q);
            world.update(&model, &mut d, dv(&q), &set).unwrap();
            local.update(&model, &mut d, dv(&q), &set).unwrap();
            let jw = world.stack() * &v;
            let jl = local.stack() * &v;
            let h = 1e-6;
            for (k, frame) in test_frames(&model).into_iter().enumerate() {
                // Linear rows: the finite-difference velocity of the body point
                // (world axes), and the same rotated into the contact frame.
                let off = Vector3::from(OFFSETS[k]);
                let fd = (body_point(&model, &step(&model, &q, &v, h), frame, off)
                    - body_point(&model, &step(&model, &q, &v, -h), frame, off))
                    / (2.0 * h);
                let lin_w = jw.fixed_rows::<3>(6 * k).into_owned();
                let lin_l = jl.fixed_rows::<3>(6 * k).into_owned();
                assert!((lin_w - fd).amax() < 1e-7, "{name}: slot {k} world v_p");
                let r = set.get(k).unwrap().rotation;
                assert!(
                    (lin_l - r.transpose() * fd).amax() < 1e-7,
                    "{name}: slot {k} contact-frame v_p"
                );
                // Angular rows: the frame's angular velocity.
                let tw = m::frame_velocity(
                    &model,
                    &mut d,
                    dv(&q),
                    dv(&v),
                    frame,
                    ReferenceFrame::LocalWorldAligned,
                )
                .unwrap();
                let ang_w = jw.fixed_rows::<3>(6 * k + 3).into_owned();
                let ang_l = jl.fixed_rows::<3>(6 * k + 3).into_owned();
                assert!((ang_w - tw.angular).amax() < 1e-12, "{name}: omega");
                assert!((ang_l - r.transpose() * tw.angular).amax() < 1e-12);
                // The power of a wrench is the same number in both conventions.
                let f = Wrench::new(3.0, -1.0, 40.0, 0.2, -0.5, 0.1);
                let f_local = set.get(k).unwrap().to_local(&f);
                let p_w = f.dot(&jw.fixed_rows::<6>(6 * k));
                let p_l = f_local.dot(&jl.fixed_rows::<6>(6 * k));
                assert!(
                    (p_w - p_l).abs() < 1e-10 * (1.0 + p_w.abs()),
                    "{name}: power"
                );
            }
            // J^T F of the world wrenches is the generalized force of both.
            let wr = [
                Wrench::new(1.0, 2.0, 30.0, 0.1, -0.2, 0.05),
                Wrench::new(-1.0, 0.5, 10.0, 0.0, 0.0, 0.0),
            ];
            let wl = [
                set.get(0).unwrap().to_local(&wr[0]),
                set.get(1).unwrap().to_local(&wr[1]),
            ];
            let (mut tw, mut tl) = (vec![0.0; model.nv], vec![0.0; model.nv]);
            world.transpose_mul(&wr, &mut tw).unwrap();
            local.transpose_mul(&wl, &mut tl).unwrap();
            assert!(max_abs(&tw, &tl) < 1e-10, "{name}: J^T F");
        }
    }
}

#[test]
fn contact_bias_matches_finite_differences_of_jacobian_times_v() {
    for (name, model) in floating_models() {
        for axes in [ContactAxes::World, ContactAxes::Contact] {
            let mut d = model.create_data();
            let mut cj = jacobians(&model, axes);
            let mut rng = Rng::new(9);
            let (q, v) = rng.state(&model, 1.5);
            cj.update_with_bias(&model, &mut d, dv(&q), dv(&v), &test_contacts(&model, &q))
                .unwrap();
            let bias: Vec<f64> = cj.bias().iter().flat_map(|b| b.iter().copied()).collect();
            let bias = DVector::from_vec(bias);
            // d/dt (J v) at v_dot = 0, the contact origins moving with the body.
            let h = 1e-6;
            let mut jv = |t: f64| {
                let qt = step(&model, &q, &v, t);
                cj.update(&model, &mut d, dv(&qt), &test_contacts(&model, &qt))
                    .unwrap();
                cj.stack() * &v
            };
            let fd = (jv(h) - jv(-h)) / (2.0 * h);
            let err = (&fd - &bias).amax();
            assert!(
                err < 1e-6 * (1.0 + bias.amax()),
                "{name} {axes:?}: J_dot v error {err:e} (|bias| {})",
                bias.amax()
            );
        }
    }
}

#[test]
fn contact_jacobian_rows_constraints_and_typed_errors() {
    let model = small_tree(true);
    let sole = model.frame_id("sole").unwrap();
    assert!(matches!(
        ContactJacobians::<2>::new(&model, [sole, model.frames.len()], ContactAxes::World),
        Err(Error::InvalidSetting { .. })
    ));
    let mut cj = ContactJacobians::<2>::new(&model, [sole, sole], ContactAxes::World).unwrap();
    let q = model.neutral();
    let mut set = test_contacts(&model, &q);
    let mut d = model.create_data();
    let v = vec![0.0; model.nv];
    // A plane contact constrains six rows, a point contact three.
    cj.update(&model, &mut d, q.as_slice(), &set).unwrap();
    let mut rows = [0usize; 12];
    assert_eq!(cj.constraint_rows(&mut rows), 9);
    assert_eq!(&rows[..9], &[0, 1, 2, 3, 4, 5, 6, 7, 8]);
    // Inactive slots have zero rows and no constraint.
    set.set_active(0, false).unwrap();
    cj.update(&model, &mut d, q.as_slice(), &set).unwrap();
    assert_eq!(cj.constraint_rows(&mut rows), 3);
    assert_eq!(&rows[..3], &[6, 7, 8]);
    assert_eq!(cj.stack().rows(0, 6).amax(), 0.0);
    assert_eq!(cj.active(), &[false, true]);
    assert!(matches!(
        cj.update(&model, &mut d, &q.as_slice()[1..], &set),
        Err(Error::DimensionMismatch { name: "q", .. })
    ));
    let mut bad = v.clone();
    bad[0] = f64::INFINITY;
    assert!(matches!(
        cj.update_with_bias(&model, &mut d, q.as_slice(), &bad, &set),
        Err(Error::NonFinite { name: "v" })
    ));
    let other = small_tree(false);
    assert!(
        cj.update(
            &other,
            &mut other.create_data(),
            other.neutral().as_slice(),
            &set
        )
        .is_err()
    );
    // A zero-velocity state has zero bias.
    cj.update_with_bias(&model, &mut d, q.as_slice(), &v, &set)
        .unwrap();
    assert!(cj.bias().iter().all(|b| b.amax() < 1e-15));
    let mut out = vec![0.0; model.nv - 1];
    assert!(cj.transpose_mul(&[Wrench::zeros(); 2], &mut out).is_err());
}

// ------------------------------------------------------------- mixed

#[test]
fn mixed_map_round_trips_and_has_com_velocity_and_world_angular_velocity() {
    for (name, model, mut d, mut rng) in each_model(floating_models(), 13) {
        let mut t = MixedTransform::new(&model).unwrap();
        for _ in 0..3 {
            let (q, v) = rng.state(&model, 1.0);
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
    for (name, model, mut d, mut rng) in each_model(floating_models(), 17) {
        let mut md = MixedDynamics::new(&model).unwrap();
        let mass = model.total_mass();
        for _ in 0..3 {
            let (q, v) = rng.state(&model, 1.0);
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
    for (name, model, mut d, mut rng) in each_model(floating_models(), 19) {
        let mut md = MixedDynamics::new(&model).unwrap();
        let nj = model.nv - 6;
        let (mut hc, mut jw) = (DMatrix::zeros(3, nj), DMatrix::zeros(3, nj));
        for _ in 0..3 {
            let (q, v) = rng.state(&model, 1.0);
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
    for (name, model, mut d, mut rng) in each_model(floating_models(), 23) {
        let mut md = MixedDynamics::new(&model).unwrap();
        let mut t = MixedTransform::new(&model).unwrap();
        let (q, v) = rng.state(&model, 1.0);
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
    for (name, model, mut d, mut rng) in each_model(floating_models(), 29) {
        let mut cj = jacobians(&model, ContactAxes::Contact);
        let mut t = MixedTransform::new(&model).unwrap();
        let (q, v) = rng.state(&model, 1.0);
        cj.update(&model, &mut d, dv(&q), &test_contacts(&model, &q))
            .unwrap();
        t.update(&model, &mut d, dv(&q)).unwrap();
        let mut jm = DMatrix::zeros(12, model.nv);
        t.jacobian_to_mixed(&cj.stack().rows(0, 12), &mut jm)
            .unwrap();
        let mut vm = vec![0.0; model.nv];
        t.to_mixed(dv(&v), &mut vm).unwrap();
        let jv = cj.stack() * &v;
        let jmv = &jm * DVector::from_vec(vm);
        assert!((jv - jmv).amax() < 1e-12, "{name}");
    }
}

#[test]
fn mixed_rejects_fixed_base_and_bad_sizes() {
    let fixed = small_tree(false);
    assert!(matches!(
        MixedDynamics::new(&fixed),
        Err(Error::InvalidSetting { .. })
    ));
    let model = small_tree(true);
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
