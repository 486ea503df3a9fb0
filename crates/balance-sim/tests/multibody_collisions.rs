//! Collision shapes of the bundled robot beyond the feet and hands:
//! the trunk (pelvis, torso), head, thighs and shanks collide with the
//! ground through their URDF visual boxes ([`MultibodySettings::visual_colliders`]).
//! With the controller off the robot collapses; the trunk must then rest on
//! the ground instead of passing through it.

use balance_sim::multibody::{MultibodySettings, MultibodySim};

const TRUNK: [&str; 2] = ["pelvis", "torso"];

/// Zero joint torque for `duration`. Returns, over the run, the lowest
/// point (m above the ground) of the trunk's collision boxes (infinite if
/// the trunk has none), the lowest trunk link origin (pelvis and torso frame
/// origins, m) and the CoM height at the end.
fn collapse(edit: impl FnOnce(&mut MultibodySettings), duration: f64) -> (f64, f64, f64) {
    let mut sim = MultibodySim::hoap2(edit).unwrap();
    let tau = vec![0.0; sim.num_joints()];
    let frames: Vec<usize> = TRUNK
        .iter()
        .map(|l| sim.model().frame_id(l).unwrap())
        .collect();
    let (mut low, mut origin) = (f64::INFINITY, f64::INFINITY);
    let steps = (duration / sim.settings().dt).round() as usize;
    for _ in 0..steps {
        sim.step_torque(&tau).unwrap();
        for l in TRUNK {
            if let Some(z) = sim.lowest_point(l) {
                low = low.min(z);
            }
        }
        for &f in &frames {
            origin = origin.min(sim.frame_placement(f).unwrap().1.z);
        }
    }
    (low, origin, sim.com().z)
}

#[test]
fn hoap2_collider_links_and_clearance_in_the_nominal_stance() {
    let sim = MultibodySim::hoap2(|_| {}).unwrap();
    let links: Vec<&str> = sim.collider_links().collect();
    for l in [
        "l_foot", "r_foot", "l_hand", "r_hand", "pelvis", "torso", "head", "l_thigh", "l_shank",
        "r_thigh", "r_shank",
    ] {
        assert!(links.contains(&l), "{l} has no collider: {links:?}");
    }
    // Standing: the soles on the ground, every added shape clear of it by
    // more than rapier's contact prediction distance (2 cm), so it generates
    // no contact and standing is unchanged (the statics test checks forces).
    for l in ["l_foot", "r_foot"] {
        assert!(sim.lowest_point(l).unwrap().abs() < 1e-6);
    }
    for l in [
        "pelvis", "torso", "head", "l_thigh", "l_shank", "r_thigh", "r_shank",
    ] {
        let z = sim.lowest_point(l).unwrap();
        println!("{l}: lowest point {z:.4} m");
        assert!(z > 0.02, "{l} at {z} m");
    }
}

#[test]
fn controller_off_fall_the_trunk_stays_above_the_ground() {
    let (low, origin, com) = collapse(|_| {}, 2.0);
    println!(
        "trunk lowest point {low:.4} m, lowest trunk origin {origin:.4} m, final CoM height {com:.4} m"
    );
    // It did fall (CoM below half the standing 0.279 m) ...
    assert!(com < 0.14, "CoM {com}");
    // ... and the trunk stays above the ground within 1 cm of penetration.
    assert!(low > -0.01, "trunk lowest point {low} m");
    assert!(origin > 0.0, "trunk origin {origin} m");
}

#[test]
fn without_trunk_colliders_the_trunk_passes_through_the_ground() {
    // The control case of the test above: with only the feet and hands
    // colliding (the build before the visual colliders), the collapsing
    // robot's trunk sinks below the ground plane.
    let (low, origin, com) = collapse(|s| s.visual_colliders.clear(), 2.0);
    println!("no trunk colliders: lowest trunk origin {origin:.4} m, CoM {com:.4} m");
    assert!(low.is_infinite());
    assert!(origin < -0.01, "trunk origin {origin} m");
}
