//! The rapier multibody and the balance-core model agree: mass, CoM,
//! joint order and every frame placement of the
//! bundled robot at several configurations.

use balance_core::model::{center_of_mass, forward_kinematics};
use balance_sim::multibody::{MultibodySettings, MultibodySim};
use nalgebra::DVector;
use rand_distr::{Distribution, Normal, Uniform};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

fn configurations(sim: &MultibodySim) -> Vec<DVector<f64>> {
    let model = sim.model();
    let nominal = balance_core::robots::hoap2_nominal_q(model).unwrap();
    let mut out = vec![nominal.clone()];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let mut noise = |sigma: f64| Normal::new(0.0, sigma).unwrap().sample(&mut rng);
    let mut samples = Vec::new();
    for _ in 0..3 {
        samples.push([
            noise(0.1),
            noise(0.1),
            noise(0.1),
            noise(0.3),
            noise(0.3),
            noise(1.0),
        ]);
    }
    let unit = Uniform::new(0.0, 1.0).unwrap();
    for [dx, dy, dz, roll, pitch, yaw] in samples {
        let mut q = nominal.clone();
        q[0] += dx;
        q[1] += dy;
        q[2] += 0.3 + dz;
        let quat = nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        q[3] = quat.i;
        q[4] = quat.j;
        q[5] = quat.k;
        q[6] = quat.w;
        for i in 7..model.nq {
            let (lo, hi) = (model.lower_position_limit[i], model.upper_position_limit[i]);
            q[i] = lo + (hi - lo) * unit.sample(&mut rng);
        }
        out.push(q);
    }
    out
}

#[test]
fn joint_order_matches_model() {
    let sim = MultibodySim::hoap2(|_| {}).unwrap();
    let names: Vec<String> = sim.model().joint_names().map(String::from).collect();
    assert_eq!(names.len(), 25);
    assert_eq!(sim.rapier_joint_order(), names);
}

#[test]
fn mass_com_and_frames_agree_at_several_configurations() {
    // No gravity and no ground: one step leaves the configuration unchanged
    // to round-off and makes rapier compute its world mass properties.
    let mut sim = MultibodySim::hoap2(|s| {
        s.gravity = nalgebra::Vector3::zeros();
        s.ground = false;
    })
    .unwrap();
    let model = sim.model().clone();
    let mut data = model.create_data();
    for q in configurations(&sim) {
        let v = DVector::zeros(model.nv);
        sim.set_state(q.as_slice(), v.as_slice()).unwrap();
        // State round trip in Pinocchio's convention.
        let (q2, _) = sim.state().unwrap();
        for i in 0..model.nq {
            assert!((q2[i] - q[i]).abs() < 1e-9, "q[{i}] {} vs {}", q2[i], q[i]);
        }
        let c_ref = *center_of_mass(&model, &mut data, q.as_slice()).unwrap();
        let c = sim.com();
        assert!((c - c_ref).norm() < 1e-9, "CoM {c} vs {c_ref}");
        forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
        for (f, x_ref) in data.world_from_frame.iter().enumerate() {
            let (r, p) = sim.frame_placement(f).unwrap();
            assert!((p - x_ref.translation).norm() < 1e-9, "frame {f}");
            assert!((r.to_rotation_matrix().matrix() - x_ref.rotation).norm() < 1e-9);
        }
        let tau = vec![0.0; sim.num_joints()];
        sim.step_torque(&tau).unwrap();
        let (m, c_rapier) = sim.rapier_mass_com();
        assert!((m - model.total_mass()).abs() < 1e-9, "mass {m}");
        assert!((m - 7.0).abs() < 1e-9);
        let c_ref = *center_of_mass(&model, &mut data, sim.state().unwrap().0.as_slice()).unwrap();
        assert!(
            (c_rapier - c_ref).norm() < 1e-9,
            "rapier CoM {c_rapier} vs {c_ref}"
        );
    }
    let _ = MultibodySettings::default();
}
