//! Small hand-written URDFs whose dynamics are known or exercise every
//! joint type, and the element builders they are made of.

/// `<link>` with a box-like inertia: `mass` (kg) at `com` (m), principal
/// moments `i` (kg m^2) about axes rotated by rpy (0.1, -0.2, 0.3), a small
/// product of inertia `ixy`.
pub fn link(name: &str, mass: f64, com: [f64; 3], i: [f64; 3]) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{} {} {}" rpy="0.1 -0.2 0.3"/><mass value="{mass}"/><inertia ixx="{}" ixy="0.0001" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial></link>"#,
        com[0], com[1], com[2], i[0], i[1], i[2]
    )
}

/// The origin orientation (rpy, rad) [`joint`] gives a joint: skewed, so no
/// joint axis is a coordinate axis of its parent.
pub const SKEWED_RPY: [f64; 3] = [0.05, 0.1, -0.2];

/// One moving joint of a URDF: name, type (`revolute`, `continuous`,
/// `prismatic`), parent link, child link, origin `xyz` (m), axis.
pub type JointSpec<'a> = (&'a str, &'a str, &'a str, &'a str, [f64; 3], [f64; 3]);

/// `<joint>` with origin `xyz` (m) and orientation `rpy` (rad), `axis`,
/// limits [-2, 2], effort 10, velocity 5.
pub fn joint_rpy(spec: JointSpec<'_>, rpy: [f64; 3]) -> String {
    let (name, kind, parent, child, xyz, axis) = spec;
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="{} {} {}" rpy="{} {} {}"/><axis xyz="{} {} {}"/><limit lower="-2" upper="2" effort="10" velocity="5"/></joint>"#,
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], axis[0], axis[1], axis[2]
    )
}

/// [`joint_rpy`] with the [`SKEWED_RPY`] origin orientation.
pub fn joint(spec: JointSpec<'_>) -> String {
    joint_rpy(spec, SKEWED_RPY)
}

/// A `fixed` joint with origin `xyz` (m) and orientation `rpy` (rad).
pub fn fixed_joint(name: &str, parent: &str, child: &str, xyz: [f64; 3], rpy: [f64; 3]) -> String {
    format!(
        r#"<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/><origin xyz="{} {} {}" rpy="{} {} {}"/></joint>"#,
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
    )
}

/// Planar pendulum: point-like mass `m` (kg) at distance `l` (m) below a
/// revolute joint about y (link inertia `i_c` about its CoM on the y axis).
pub fn pendulum_urdf(m: f64, l: f64, i_c: f64) -> String {
    format!(
        r#"<robot name="pendulum">
<link name="world"/>
<link name="arm"><inertial><origin xyz="0 0 {}"/><mass value="{m}"/><inertia ixx="{i_c}" ixy="0" ixz="0" iyy="{i_c}" iyz="0" izz="{i_c}"/></inertial></link>
<joint name="hinge" type="revolute"><parent link="world"/><child link="arm"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="4"/></joint>
</robot>"#,
        -l
    )
}

/// Planar double pendulum about y: links of mass `m1`, `m2`, CoM at `lc1`,
/// `lc2` below their joints, second joint at `l1` below the first; inertias
/// about the CoMs `i1`, `i2` (about y).
pub fn double_pendulum_urdf(
    m1: f64,
    m2: f64,
    l1: f64,
    lc1: f64,
    lc2: f64,
    i1: f64,
    i2: f64,
) -> String {
    format!(
        r#"<robot name="double_pendulum">
<link name="world"/>
<link name="upper"><inertial><origin xyz="0 0 {}"/><mass value="{m1}"/><inertia ixx="{i1}" ixy="0" ixz="0" iyy="{i1}" iyz="0" izz="{i1}"/></inertial></link>
<link name="lower"><inertial><origin xyz="0 0 {}"/><mass value="{m2}"/><inertia ixx="{i2}" ixy="0" ixz="0" iyy="{i2}" iyz="0" izz="{i2}"/></inertial></link>
<link name="tip"/>
<joint name="shoulder" type="revolute"><parent link="world"/><child link="upper"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="4"/></joint>
<joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0 0 {}"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="4"/></joint>
<joint name="tip_fixed" type="fixed"><parent link="lower"/><child link="tip"/><origin xyz="0 0 -0.4"/></joint>
</robot>"#,
        -lc1, -lc2, -l1
    )
}

/// A small tree exercising every joint type: revolute, continuous,
/// prismatic, fixed (with a massive fixed child, `camera`, merged into
/// `slider`), skew axes; a massless `sole` frame under `foot`. 8 links,
/// 6.4 kg in total.
pub fn small_tree_urdf() -> String {
    #[rustfmt::skip]
    let links: [(&str, f64, [f64; 3], [f64; 3]); 7] = [
        ("base", 3.0, [0.01, 0.02, -0.03], [0.05, 0.06, 0.07]),
        ("thigh", 1.2, [0.0, 0.01, -0.1], [0.02, 0.021, 0.005]),
        ("shin", 0.8, [0.01, 0.0, -0.12], [0.015, 0.014, 0.004]),
        ("foot", 0.4, [0.03, 0.0, -0.01], [0.001, 0.002, 0.0025]),
        ("wheel", 0.3, [0.0, 0.0, 0.0], [0.001, 0.001, 0.0015]),
        ("slider", 0.5, [0.0, 0.05, 0.0], [0.002, 0.001, 0.002]),
        ("camera", 0.2, [0.02, 0.0, 0.0], [0.0004, 0.0003, 0.0003]),
    ];
    #[rustfmt::skip]
    let legs: [JointSpec<'_>; 3] = [
        ("hip", "revolute", "base", "thigh", [0.0, 0.1, -0.05], [0.0, 1.0, 0.0]),
        ("knee", "revolute", "thigh", "shin", [0.0, 0.0, -0.3], [0.2, 1.0, 0.1]),
        ("ankle", "revolute", "shin", "foot", [0.0, 0.0, -0.3], [1.0, 0.0, 0.0]),
    ];
    #[rustfmt::skip]
    let others: [JointSpec<'_>; 2] = [
        ("wheel_joint", "continuous", "base", "wheel", [0.1, -0.1, 0.0], [0.0, 0.0, 1.0]),
        ("slide", "prismatic", "base", "slider", [0.0, 0.0, 0.2], [0.3, 0.0, 1.0]),
    ];
    let mut s = String::from(r#"<robot name="small">"#);
    for (name, mass, com, i) in links {
        s += &link(name, mass, com, i);
    }
    s += r#"<link name="sole"/>"#;
    s.extend(legs.map(joint));
    s += &fixed_joint(
        "sole_fixed",
        "foot",
        "sole",
        [0.02, 0.0, -0.04],
        [0.0, 0.0, 0.3],
    );
    s.extend(others.map(joint));
    s += &fixed_joint(
        "camera_mount",
        "slider",
        "camera",
        [0.05, 0.0, 0.1],
        [0.2, 0.0, 0.0],
    );
    s += "</robot>";
    s
}

/// A chain and a branch whose joints are about +-x, +-y, +-z (one
/// continuous, one prismatic), all but `jc` with unrotated placements: the
/// coordinate-axis fast paths of the rigid-body algorithms.
pub fn aligned_urdf() -> String {
    #[rustfmt::skip]
    let joints: [(JointSpec<'_>, [f64; 3]); 6] = [
        (("ja", "revolute", "base", "a", [0.0, 0.1, -0.05], [1.0, 0.0, 0.0]), [0.0; 3]),
        (("jb", "revolute", "a", "b", [0.0, 0.0, -0.3], [0.0, -1.0, 0.0]), [0.0; 3]),
        (("jc", "revolute", "b", "c", [0.1, 0.0, -0.3], [0.0, 0.0, 1.0]), SKEWED_RPY),
        (("jd", "continuous", "base", "d", [0.1, -0.1, 0.0], [0.0, 0.0, -1.0]), [0.0; 3]),
        (("je", "prismatic", "d", "e", [0.0, 0.0, 0.2], [0.0, 1.0, 0.0]), [0.0; 3]),
        (("jf", "revolute", "e", "f", [0.0, 0.05, 0.1], [-1.0, 0.0, 0.0]), [0.0; 3]),
    ];
    #[rustfmt::skip]
    let masses = [("base", 3.0), ("a", 1.2), ("b", 0.8), ("c", 0.4), ("d", 0.3), ("e", 0.5), ("f", 0.2)];
    let mut s = String::from(r#"<robot name="aligned">"#);
    for (name, mass) in masses {
        s += &link(name, mass, [0.01, -0.02, 0.05], [0.02, 0.03, 0.025]);
    }
    s.extend(joints.map(|(spec, rpy)| joint_rpy(spec, rpy)));
    s += "</robot>";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_prints_as_zero_in_the_urdf_numbers() {
        // The builders print f64 with `Display`: 0.0 as "0", -0.04 as "-0.04".
        let j = fixed_joint("f", "a", "b", [0.02, 0.0, -0.04], [0.0, 0.0, 0.3]);
        assert!(
            j.contains(r#"<origin xyz="0.02 0 -0.04" rpy="0 0 0.3"/>"#),
            "{j}"
        );
    }
}
