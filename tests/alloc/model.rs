//! Every per-call model algorithm, and the contact Jacobians of a contact
//! set, allocates nothing once `Data` exists.

use balance_core::Vec3;
use balance_core::contact::{ContactAxes, ContactJacobians, ContactSet, Wrench};
use balance_core::model::{self as m, MixedDynamics, ReferenceFrame};
use balance_testkit::contacts::{contact_set, foot, hand};
use balance_testkit::robots::small_tree;
use balance_testkit::{Rng, allocations_in};
use nalgebra::DMatrix;

#[test]
fn model_algorithms_do_not_allocate() {
    let model = small_tree(true);
    let mut d = model.create_data();
    let mut rng = Rng::new(1);
    let (q, v) = rng.state(&model, 1.0);
    let a = rng.vector(model.nv, 1.0);
    let (q, v, a) = (
        q.as_slice().to_vec(),
        v.as_slice().to_vec(),
        a.as_slice().to_vec(),
    );
    let mut q_out = vec![0.0; model.nq];
    let mut v_out = vec![0.0; model.nv];
    let nj = model.nv - 6;
    let mut hc = DMatrix::zeros(3, nj);
    let mut jw = DMatrix::zeros(3, nj);
    let sole = model.frame_id("sole").unwrap();
    let camera = model.frame_id("camera").unwrap();
    let mut set: ContactSet<3> = contact_set([
        foot(0.0, 0.0),
        hand(Vec3::new(0.1, 0.0, 0.0)),
        foot(0.0, 0.2),
    ]);
    let mut cj = ContactJacobians::new(&model, [sole, camera, camera], ContactAxes::World).unwrap();
    let mut cl =
        ContactJacobians::new(&model, [sole, camera, camera], ContactAxes::Contact).unwrap();
    let mut rows = [0usize; 18];
    let wrenches = [Wrench::repeat(1.0); 3];
    let mut md = MixedDynamics::new(&model).unwrap();
    let mut vm = vec![0.0; model.nv];
    let mut jm = DMatrix::zeros(18, model.nv);
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for _ in 0..100 {
            m::forward_kinematics(&model, &mut d, &q).unwrap();
            acc += m::frame_placement(&model, &mut d, &q, sole)
                .unwrap()
                .translation
                .x;
            acc += m::frame_jacobian(&model, &mut d, &q, sole, ReferenceFrame::LocalWorldAligned)
                .unwrap()[(0, 0)];
            acc +=
                m::frame_jacobian(&model, &mut d, &q, sole, ReferenceFrame::Local).unwrap()[(0, 0)];
            acc += m::frame_velocity(&model, &mut d, &q, &v, sole, ReferenceFrame::Local)
                .unwrap()
                .linear
                .x;
            acc += m::frame_jdot_v(&model, &mut d, &q, &v, sole).unwrap()[0];
            acc += m::center_of_mass(&model, &mut d, &q).unwrap().x;
            acc += m::center_of_mass_velocity(&model, &mut d, &q, &v)
                .unwrap()
                .x;
            acc += m::com_jacobian(&model, &mut d, &q).unwrap()[(0, 0)];
            acc += m::crba(&model, &mut d, &q).unwrap()[(0, 0)];
            acc += m::rnea(&model, &mut d, &q, &v, &a).unwrap()[0];
            acc += m::nonlinear_effects(&model, &mut d, &q, &v).unwrap()[0];
            acc += m::gravity_torques(&model, &mut d, &q).unwrap()[0];
            acc += m::forward_dynamics(&model, &mut d, &q, &v, &a).unwrap()[0];
            acc += m::kinetic_energy(&model, &mut d, &q, &v).unwrap();
            acc += m::centroidal_momentum_matrix(&model, &mut d, &q).unwrap()[(0, 0)];
            acc += m::centroidal_dynamics(&model, &mut d, &q, &v).unwrap().mass;
            acc += m::coupling_inertia(&model, &mut d, &q, &mut hc, &mut jw).unwrap()[(0, 0)];
            m::integrate(&model, &q, &v, 0.01, &mut q_out).unwrap();
            m::difference(&model, &q, &q_out, &mut v_out).unwrap();
            acc += v_out[0];
            set.set_active(1, !set.is_active(1)).unwrap();
            cj.update(&model, &mut d, &q, &set).unwrap();
            cj.transpose_mul(&wrenches, &mut v_out).unwrap();
            acc += v_out[0] + cj.constraint_rows(&mut rows) as f64;
            cj.update_with_bias(&model, &mut d, &q, &v, &set).unwrap();
            cl.update_with_bias(&model, &mut d, &q, &v, &set).unwrap();
            acc += cj.stack()[(0, 0)] + cj.bias()[0][0] + cl.bias()[2][5];
            cl.poses_from_kinematics(&model, &mut d, &q, &mut set)
                .unwrap();
            acc += f64::from(u8::from(cj.update(&model, &mut d, &q[1..], &set).is_err()));
            md.compute(&model, &mut d, &q, &v).unwrap();
            acc += md.mass_matrix()[(0, 0)] + md.nonlinear_effects()[0] + md.gravity()[2];
            md.transform().to_mixed(&v, &mut vm).unwrap();
            md.transform().to_base(&vm, &mut v_out).unwrap();
            md.transform().forces_to_mixed(&a, &mut vm).unwrap();
            md.transform()
                .jacobian_to_mixed(cj.stack(), &mut jm)
                .unwrap();
            acc += vm[0] + v_out[0] + jm[(0, 0)] + md.coupling_inertia()[(0, 0)];
            // Error paths allocate nothing either.
            acc += f64::from(u8::from(m::rnea(&model, &mut d, &q[1..], &v, &a).is_err()));
            acc += f64::from(u8::from(m::crba(&model, &mut d, &[f64::NAN; 13]).is_err()));
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "model algorithms allocated {n} times");
}
