//! Cross-check against Pinocchio 4 on Unitree G1 and Talos (free flyer):
//! M(q), RNEA, h, g, CoM, CoM velocity and Jacobian, A_G, kinetic energy,
//! frame placements and world-aligned frame Jacobians.
//!
//! Reference values come from `benches/pinocchio_compare.py`, written to
//! `$BALANCE_PINOCCHIO_REFERENCE` (default `target/pinocchio_reference.json`
//! under `CARGO_TARGET_DIR`); `scripts/test` installs `pin` into its
//! virtual environment and writes the file before running the Rust tests.
//! Without the file the test fails, unless `BALANCE_SKIP_PINOCCHIO=1` (then
//! it says loudly that nothing was compared).
//!
//! Agreement measured with Pinocchio 4.1.0, 4 random states per robot
//! (max absolute difference): G1 (nv 35) M 1.0e-14, rnea 8.5e-14, h 1.1e-13,
//! g 5.7e-14, CoM/vCoM 4.8e-16, J_com 1.1e-16, A_G 7.5e-15, KE 1.4e-14,
//! oMf 5.6e-16, frame J 3.9e-16; Talos reduced (nv 38) M 7.1e-14, rnea
//! 3.4e-13, h 2.8e-13, g 3.4e-13, CoM 6.7e-16, J_com 3.3e-16, A_G 2.8e-14,
//! KE 1.1e-13, oMf 6.0e-16, frame J 5.0e-16. Joint order identical.

use balance_core::model::{self as m, Model, ReferenceFrame};
use balance_testkit::dynamics::max_abs;
use balance_testkit::pinocchio::{matrix, reference, vector};
use balance_testkit::robots::robots_dir;

#[test]
fn matches_pinocchio_on_g1_and_talos() {
    let Some(doc) = reference() else { return };
    let Some(dir) = robots_dir() else { return };
    for (key, r) in doc["robots"].as_object().unwrap() {
        let model = Model::from_urdf_file(dir.join(r["urdf"].as_str().unwrap()), true).unwrap();
        assert_eq!(model.nq as u64, r["nq"].as_u64().unwrap(), "{key} nq");
        assert_eq!(model.nv as u64, r["nv"].as_u64().unwrap(), "{key} nv");
        let names: Vec<&str> = model.joint_names().collect();
        let pin_names: Vec<&str> = r["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_str().unwrap())
            .collect();
        assert_eq!(names, pin_names, "{key} joint order");
        assert!((model.total_mass() - r["mass"].as_f64().unwrap()).abs() < 1e-9);
        let mut data = model.create_data();
        let mut worst = [0.0f64; 10];
        for s in r["samples"].as_array().unwrap() {
            let (q, v, a) = (vector(&s["q"]), vector(&s["v"]), vector(&s["a"]));
            let mm = m::crba(&model, &mut data, &q).unwrap();
            let pm = matrix(&s["mass_matrix"]);
            let e = (0..model.nv)
                .flat_map(|i| (0..model.nv).map(move |j| (i, j)))
                .map(|(i, j)| (mm[(i, j)] - pm[i][j]).abs())
                .fold(0.0, f64::max);
            worst[0] = worst[0].max(e);
            let tau = m::rnea(&model, &mut data, &q, &v, &a).unwrap();
            worst[1] = worst[1].max(max_abs(tau.iter(), vector(&s["rnea"]).iter()));
            let h = m::nonlinear_effects(&model, &mut data, &q, &v).unwrap();
            worst[2] = worst[2].max(max_abs(h.iter(), vector(&s["nle"]).iter()));
            let g = m::gravity_torques(&model, &mut data, &q).unwrap();
            worst[3] = worst[3].max(max_abs(g.iter(), vector(&s["gravity"]).iter()));
            let c = *m::center_of_mass(&model, &mut data, &q).unwrap();
            worst[4] = worst[4].max(max_abs(c.iter(), vector(&s["com"]).iter()));
            let vc = *m::center_of_mass_velocity(&model, &mut data, &q, &v).unwrap();
            worst[4] = worst[4].max(max_abs(vc.iter(), vector(&s["com_velocity"]).iter()));
            let jc = m::com_jacobian(&model, &mut data, &q).unwrap();
            let pj = matrix(&s["com_jacobian"]);
            for i in 0..3 {
                for j in 0..model.nv {
                    worst[5] = worst[5].max((jc[(i, j)] - pj[i][j]).abs());
                }
            }
            let ag = m::centroidal_momentum_matrix(&model, &mut data, &q).unwrap();
            let pa = matrix(&s["centroidal_momentum_matrix"]);
            for i in 0..6 {
                for j in 0..model.nv {
                    worst[6] = worst[6].max((ag[(i, j)] - pa[i][j]).abs());
                }
            }
            let ke = m::kinetic_energy(&model, &mut data, &q, &v).unwrap();
            worst[7] = worst[7].max((ke - s["kinetic_energy"].as_f64().unwrap()).abs());
            for (name, fr) in s["frames"].as_object().unwrap() {
                let fid = model
                    .frame_id(name)
                    .unwrap_or_else(|| panic!("{key}: frame {name}"));
                let x = m::frame_placement(&model, &mut data, &q, fid)
                    .unwrap()
                    .to_homogeneous();
                let px = matrix(&fr["placement"]);
                for i in 0..4 {
                    for j in 0..4 {
                        worst[8] = worst[8].max((x[(i, j)] - px[i][j]).abs());
                    }
                }
                let jac = m::frame_jacobian(
                    &model,
                    &mut data,
                    &q,
                    fid,
                    ReferenceFrame::LocalWorldAligned,
                )
                .unwrap();
                let pj = matrix(&fr["jacobian"]);
                for i in 0..6 {
                    for j in 0..model.nv {
                        worst[9] = worst[9].max((jac[(i, j)] - pj[i][j]).abs());
                    }
                }
            }
        }
        eprintln!(
            "{key}: max |diff| vs Pinocchio {}: M {:.1e}, rnea {:.1e}, nle {:.1e}, g {:.1e}, com/vcom {:.1e}, Jcom {:.1e}, A_G {:.1e}, KE {:.1e}, oMf {:.1e}, J_frame {:.1e}",
            doc["pinocchio_version"],
            worst[0],
            worst[1],
            worst[2],
            worst[3],
            worst[4],
            worst[5],
            worst[6],
            worst[7],
            worst[8],
            worst[9]
        );
        for (k, w) in worst.iter().enumerate() {
            assert!(
                *w < 1e-9,
                "{key}: quantity {k} differs from Pinocchio by {w}"
            );
        }
    }
}
