//! URDF loading (feature `urdf`, urdf-rs 0.10). Meshes are ignored.
//!
//! The tree is walked depth-first from the root link, a link's children in
//! the byte order of their joint names (as Pinocchio, through urdfdom); fixed joints merge the child's
//! inertia into the moving body while the child stays a named frame.
//! A link without `<inertial>` is massless (urdf-rs cannot tell a missing
//! inertial from a zero one; Pinocchio treats both the same way).

use super::{Frame, Joint, JointType, Mimic, Model, ModelError, inertia_tensor};
use crate::Vec3;
use crate::math::spatial::{Inertia, Se3};
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;
use std::collections::HashMap;

/// Options of [`Model::from_urdf_str_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UrdfOptions {
    /// Add a free flyer (`root_joint`) above the root link; otherwise the
    /// root link is fixed to the world.
    pub floating_base: bool,
    /// Reject rotational inertias whose principal moments violate the
    /// triangle inequality (`I1 + I2 >= I3`), which no physical body does.
    /// Default `true`; some published URDFs (Romeo's `RShoulderYawLink`) need
    /// `false`, as Pinocchio does not check it.
    pub check_triangle_inequality: bool,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        Self {
            floating_base: true,
            check_triangle_inequality: true,
        }
    }
}

impl Model {
    /// Loads a URDF document with every check on. `floating_base` adds a
    /// free flyer (`root_joint`) above the root link; otherwise the root link
    /// is fixed to the world.
    pub fn from_urdf_str(text: &str, floating_base: bool) -> Result<Model, ModelError> {
        Model::from_urdf_str_with(
            text,
            &UrdfOptions {
                floating_base,
                ..UrdfOptions::default()
            },
        )
    }

    /// Loads a URDF document with explicit [`UrdfOptions`].
    pub fn from_urdf_str_with(text: &str, options: &UrdfOptions) -> Result<Model, ModelError> {
        let stripped = strip_geometry(text);
        let robot = urdf_rs::read_from_string(&stripped).map_err(|e| {
            let message = e.to_string();
            if message.contains("unknown variant") && message.contains("revolute") {
                ModelError::UnknownJointType { message }
            } else {
                ModelError::MalformedXml { message }
            }
        })?;
        build(&robot, options)
    }

    /// Loads a URDF file (see [`Model::from_urdf_str`]).
    pub fn from_urdf_file(
        path: impl AsRef<std::path::Path>,
        floating_base: bool,
    ) -> Result<Model, ModelError> {
        Model::from_urdf_file_with(
            path,
            &UrdfOptions {
                floating_base,
                ..UrdfOptions::default()
            },
        )
    }

    /// Loads a URDF file with explicit [`UrdfOptions`].
    pub fn from_urdf_file_with(
        path: impl AsRef<std::path::Path>,
        options: &UrdfOptions,
    ) -> Result<Model, ModelError> {
        let p = path.as_ref();
        let text = std::fs::read_to_string(p).map_err(|e| ModelError::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        })?;
        Model::from_urdf_str_with(&text, options)
    }
}

/// Removes `<visual>` and `<collision>` elements (meshes, materials): the
/// model needs none of them, and urdf-rs rejects some harmless variants
/// (e.g. iCub's empty `<texture />`).
fn strip_geometry(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    'outer: loop {
        // Earliest opening tag of either element.
        let mut best: Option<(usize, &str)> = None;
        for tag in ["visual", "collision"] {
            let mut from = 0;
            while let Some(k) = rest.get(from..).and_then(|r| r.find('<')).map(|k| k + from) {
                let after = rest.get(k + 1..).unwrap_or("");
                if after.starts_with(tag)
                    && after
                        .as_bytes()
                        .get(tag.len())
                        .is_some_and(|c| matches!(c, b'>' | b'/' | b' ' | b'\t' | b'\n' | b'\r'))
                {
                    if best.is_none_or(|(b, _)| k < b) {
                        best = Some((k, tag));
                    }
                    break;
                }
                from = k + 1;
            }
        }
        let Some((start, tag)) = best else {
            out.push_str(rest);
            break 'outer;
        };
        out.push_str(rest.get(..start).unwrap_or(""));
        let tail = rest.get(start..).unwrap_or("");
        let open_end = tail.find('>').unwrap_or(tail.len());
        let self_closing = tail.get(..open_end).is_some_and(|t| t.ends_with('/'));
        let end = if self_closing {
            open_end + 1
        } else {
            let close = alloc::format!("</{tag}>");
            match tail.find(close.as_str()) {
                Some(c) => c + close.len(),
                // Unclosed: keep the text so that the parser reports it.
                None => {
                    out.push_str(tail);
                    break 'outer;
                }
            }
        };
        rest = tail.get(end.min(tail.len())..).unwrap_or("");
    }
    out
}

fn finite3(name: &str, field: &'static str, x: &[f64; 3]) -> Result<(), ModelError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFinite {
            name: name.to_string(),
            field,
        })
    }
}

fn pose(name: &str, p: &urdf_rs::Pose) -> Result<Se3, ModelError> {
    finite3(name, "origin xyz", &p.xyz.0)?;
    finite3(name, "origin rpy", &p.rpy.0)?;
    Ok(Se3::from_xyz_rpy(p.xyz.0, p.rpy.0))
}

fn link_inertia(link: &urdf_rs::Link, triangle: bool) -> Result<Inertia, ModelError> {
    let bad = |reason| ModelError::InvalidInertial {
        link: link.name.clone(),
        reason,
    };
    let inl = &link.inertial;
    let m = inl.mass.value;
    let t = &inl.inertia;
    let vals = [m, t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
    if !vals.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFinite {
            name: link.name.clone(),
            field: "inertial",
        });
    }
    if m < 0.0 {
        return Err(bad("negative mass"));
    }
    let i = inertia_tensor(t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz);
    let scale = i.abs().max();
    if m == 0.0 {
        if scale > 0.0 {
            return Err(bad("zero mass with nonzero rotational inertia"));
        }
        return Ok(Inertia::ZERO);
    }
    if scale > 0.0 {
        let ev = i.symmetric_eigenvalues();
        let mut e = [ev.x, ev.y, ev.z];
        e.sort_by(f64::total_cmp);
        let [e0, e1, e2] = e;
        // Absolute floor: exporters write round-off like 1e-20 off-diagonals
        // with zero moments (iCub); 1e-12 kg m^2 is far below any real body.
        let tol = 1e-9 * scale + 1e-12;
        if e0 < -tol {
            return Err(bad("rotational inertia is not positive semidefinite"));
        }
        if triangle && e0 + e1 < e2 - 1e-6 * scale - 1e-12 {
            return Err(ModelError::TriangleInequality {
                link: link.name.clone(),
            });
        }
    }
    let x = pose(&link.name, &inl.origin)?;
    Ok(Inertia::new(
        m,
        x.translation,
        x.rotation * i * x.rotation.transpose(),
    ))
}

/// Walk entry: (link, parent model joint, placement in that joint's frame,
/// moving URDF joint to create).
type StackEntry = (usize, usize, Se3, Option<(usize, JointType)>);

fn build(robot: &urdf_rs::Robot, options: &UrdfOptions) -> Result<Model, ModelError> {
    let floating_base = options.floating_base;
    let nl = robot.links.len();
    if nl == 0 {
        return Err(ModelError::NoLinks);
    }
    let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(nl);
    for (k, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), k).is_some() {
            return Err(ModelError::DuplicateName {
                name: l.name.clone(),
                kind: "link",
            });
        }
    }
    let mut joint_index: HashMap<&str, usize> = HashMap::with_capacity(robot.joints.len());
    // Parent joint of each link; children joints of each link in file order.
    let mut parent_of: Vec<Option<usize>> = vec![None; nl];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nl];
    let mut ends: Vec<(usize, usize)> = Vec::with_capacity(robot.joints.len());
    for (k, j) in robot.joints.iter().enumerate() {
        if joint_index.insert(j.name.as_str(), k).is_some() {
            return Err(ModelError::DuplicateName {
                name: j.name.clone(),
                kind: "joint",
            });
        }
        let find = |name: &str| {
            link_index
                .get(name)
                .copied()
                .ok_or_else(|| ModelError::MissingLink {
                    joint: j.name.clone(),
                    link: name.to_string(),
                })
        };
        let p = find(&j.parent.link)?;
        let c = find(&j.child.link)?;
        let slot = parent_of.get_mut(c).ok_or(ModelError::InvalidTree {
            reason: "link index",
        })?;
        if slot.is_some() || p == c {
            return Err(ModelError::KinematicLoop {
                link: j.child.link.clone(),
            });
        }
        *slot = Some(k);
        if let Some(ch) = children.get_mut(p) {
            ch.push(k);
        }
        ends.push((p, c));
    }
    // Pinocchio walks the tree of urdfdom, whose children lists follow the
    // joint names in byte order (a `std::map`), not the file order.
    for ch in children.iter_mut() {
        ch.sort_by(|&a, &b| {
            let name = |k: usize| robot.joints.get(k).map(|j| j.name.as_str());
            name(a).cmp(&name(b))
        });
    }
    let mut roots = parent_of
        .iter()
        .enumerate()
        .filter(|(_, p)| p.is_none())
        .map(|(k, _)| k);
    let root = match roots.next() {
        Some(r) => r,
        None => {
            return Err(ModelError::KinematicLoop {
                link: robot
                    .links
                    .first()
                    .map(|l| l.name.clone())
                    .unwrap_or_default(),
            });
        }
    };
    if let Some(second) = roots.next() {
        let name = |k: usize| {
            robot
                .links
                .get(k)
                .map(|l| l.name.clone())
                .unwrap_or_default()
        };
        return Err(ModelError::MultipleRoots {
            first: name(root),
            second: name(second),
        });
    }

    // The universe and the free flyer: at the world origin, massless until
    // the links attached to them add their inertias below.
    let world_child = |name: &str, kind| Joint {
        name: name.to_string(),
        kind,
        parent: 0,
        placement: Se3::IDENTITY,
        axis: Vec3::zeros(),
        idx_q: 0,
        idx_v: 0,
        inertia: Inertia::ZERO,
    };
    let mut joints = vec![world_child("universe", JointType::Universe)];
    let mut frames: Vec<Frame> = Vec::with_capacity(nl);
    // Per model joint: the URDF joint it came from (for limits and mimic).
    let mut urdf_of_joint: Vec<Option<usize>> = vec![None];
    let root_joint = if floating_base {
        joints.push(world_child("root_joint", JointType::FreeFlyer));
        urdf_of_joint.push(None);
        1
    } else {
        0
    };
    // Depth-first walk with an explicit stack. Entry: (link, parent model
    // joint, placement in that joint's frame, moving URDF joint to create).
    let mut stack: Vec<StackEntry> = vec![(root, root_joint, Se3::IDENTITY, None)];
    let mut seen = vec![false; nl];
    while let Some((lk, parent, x, via)) = stack.pop() {
        if let Some(s) = seen.get_mut(lk) {
            *s = true;
        }
        let (jid, x_link) = match via {
            None => (parent, x),
            Some((uj, kind)) => {
                let uj_ = robot.joints.get(uj).ok_or(ModelError::NoLinks)?;
                finite3(&uj_.name, "axis", &uj_.axis.xyz.0)?;
                let a = uj_.axis.xyz.0;
                joints.push(Joint {
                    name: uj_.name.clone(),
                    kind,
                    parent,
                    placement: x,
                    axis: Vec3::new(a[0], a[1], a[2]),
                    idx_q: 0,
                    idx_v: 0,
                    inertia: Inertia::ZERO,
                });
                urdf_of_joint.push(Some(uj));
                (joints.len() - 1, Se3::IDENTITY)
            }
        };
        let link = robot.links.get(lk).ok_or(ModelError::NoLinks)?;
        let y = link_inertia(link, options.check_triangle_inequality)?;
        if let Some(j) = joints.get_mut(jid) {
            j.inertia += x_link.act_inertia(&y);
        }
        frames.push(Frame {
            name: link.name.clone(),
            parent_joint: jid,
            placement: x_link,
        });
        let kids = children.get(lk).map(Vec::as_slice).unwrap_or(&[]);
        // Push in reverse so the first child (by joint name) is processed first.
        for &uj in kids.iter().rev() {
            let uj_ = robot.joints.get(uj).ok_or(ModelError::NoLinks)?;
            let (_, child) = ends.get(uj).copied().ok_or(ModelError::NoLinks)?;
            let origin = x_link.compose(&pose(&uj_.name, &uj_.origin)?);
            let kind = match uj_.joint_type {
                urdf_rs::JointType::Fixed => None,
                urdf_rs::JointType::Revolute => Some(JointType::Revolute),
                urdf_rs::JointType::Continuous => Some(JointType::RevoluteUnbounded),
                urdf_rs::JointType::Prismatic => Some(JointType::Prismatic),
                urdf_rs::JointType::Floating | urdf_rs::JointType::Planar => {
                    return Err(ModelError::FloatingJointInTree {
                        joint: uj_.name.clone(),
                    });
                }
                urdf_rs::JointType::Spherical => {
                    return Err(ModelError::UnsupportedJointType {
                        joint: uj_.name.clone(),
                        kind: "spherical",
                    });
                }
            };
            match kind {
                None => stack.push((child, jid, origin, None)),
                Some(kind) => stack.push((child, jid, origin, Some((uj, kind)))),
            }
        }
    }
    if let Some(lost) = seen.iter().position(|s| !s) {
        // Links unreachable from the root sit on a cycle.
        return Err(ModelError::KinematicLoop {
            link: robot
                .links
                .get(lost)
                .map(|l| l.name.clone())
                .unwrap_or_default(),
        });
    }
    let mut model = Model::from_parts(robot.name.clone(), joints, frames)?;
    limits_and_mimic(&mut model, robot, &urdf_of_joint, &joint_index)?;
    Ok(model)
}

fn limits_and_mimic(
    model: &mut Model,
    robot: &urdf_rs::Robot,
    urdf_of_joint: &[Option<usize>],
    joint_index: &HashMap<&str, usize>,
) -> Result<(), ModelError> {
    for (jid, uj) in urdf_of_joint.iter().enumerate() {
        let Some(uj) = uj.and_then(|k| robot.joints.get(k)) else {
            continue;
        };
        let Some(j) = model.joints.get(jid) else {
            continue;
        };
        let (iq, iv, kind) = (j.idx_q, j.idx_v, j.kind);
        let l = &uj.limit;
        for (x, field) in [(l.lower, "limit lower"), (l.upper, "limit upper")] {
            if x.is_nan() {
                return Err(ModelError::NonFinite {
                    name: uj.name.clone(),
                    field,
                });
            }
        }
        // urdf-rs turns a missing <limit> into zeros: zero means "none".
        let vel = if l.velocity > 0.0 {
            l.velocity
        } else {
            f64::INFINITY
        };
        let eff = if l.effort > 0.0 {
            l.effort
        } else {
            f64::INFINITY
        };
        if let Some(x) = model.velocity_limit.get_mut(iv) {
            *x = vel;
        }
        if let Some(x) = model.effort_limit.get_mut(iv) {
            *x = eff;
        }
        match kind {
            JointType::Revolute | JointType::Prismatic if l.lower < l.upper => {
                if let Some(x) = model.lower_position_limit.get_mut(iq) {
                    *x = l.lower;
                }
                if let Some(x) = model.upper_position_limit.get_mut(iq) {
                    *x = l.upper;
                }
            }
            JointType::RevoluteUnbounded => {
                for k in iq..iq + 2 {
                    if let Some(x) = model.lower_position_limit.get_mut(k) {
                        *x = -1.0;
                    }
                    if let Some(x) = model.upper_position_limit.get_mut(k) {
                        *x = 1.0;
                    }
                }
            }
            _ => {}
        }
        if let Some(m) = &uj.mimic {
            let mimicked = model
                .joint_id(&m.joint)
                .filter(|_| joint_index.contains_key(m.joint.as_str()))
                .ok_or_else(|| ModelError::MissingMimicJoint {
                    joint: uj.name.clone(),
                    mimicked: m.joint.clone(),
                })?;
            let multiplier = m.multiplier.unwrap_or(1.0);
            let offset = m.offset.unwrap_or(0.0);
            if !multiplier.is_finite() || !offset.is_finite() {
                return Err(ModelError::NonFinite {
                    name: uj.name.clone(),
                    field: "mimic",
                });
            }
            if let Some(slot) = model.mimics.get_mut(jid) {
                *slot = Some(Mimic {
                    mimicked,
                    multiplier,
                    offset,
                });
            }
        }
    }
    Ok(())
}
