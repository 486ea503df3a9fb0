//! Errors of model construction (URDF loading).

use alloc::string::String;
use core::fmt;

/// Why a model could not be built. Algorithms on a built model return
/// [`crate::Error`] (sizes, non-finite input, singular mass matrix); this
/// enum is for construction only and carries the offending names.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ModelError {
    /// The file could not be read.
    Io {
        /// Path given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The text is not well-formed URDF XML (the parser's message).
    MalformedXml {
        /// The parser's message.
        message: String,
    },
    /// A joint `type` that URDF does not define.
    UnknownJointType {
        /// The parser's message (names the bad value).
        message: String,
    },
    /// A URDF joint type the model does not support (`spherical`).
    UnsupportedJointType {
        /// Joint name.
        joint: String,
        /// The URDF type.
        kind: &'static str,
    },
    /// A floating or planar joint inside the tree (only the base may float,
    /// through `floating_base = true`).
    FloatingJointInTree {
        /// Joint name.
        joint: String,
    },
    /// A link's `<inertial>` is not physical.
    InvalidInertial {
        /// Link name.
        link: String,
        /// What is wrong (negative mass, not positive semidefinite, mass zero
        /// with nonzero inertia, ...).
        reason: &'static str,
    },
    /// A link's principal moments of inertia violate the triangle
    /// inequality `I1 + I2 >= I3` (no physical body does, but some published
    /// URDFs have it, e.g. Romeo's `RShoulderYawLink`); the check is
    /// [`super::UrdfOptions::check_triangle_inequality`], which the message
    /// names as the remedy.
    TriangleInequality {
        /// Link name.
        link: String,
    },
    /// A number (origin, axis, limit, mimic) is NaN or infinite.
    NonFinite {
        /// Joint or link name.
        name: String,
        /// Which field.
        field: &'static str,
    },
    /// A revolute or prismatic joint has a zero axis.
    InvalidAxis {
        /// Joint name.
        joint: String,
    },
    /// Two links or two joints share a name.
    DuplicateName {
        /// The name.
        name: String,
        /// `"link"` or `"joint"`.
        kind: &'static str,
    },
    /// A joint names a parent or child link that does not exist.
    MissingLink {
        /// Joint name.
        joint: String,
        /// The missing link's name.
        link: String,
    },
    /// The joints do not form a tree: a link has two parents or a cycle
    /// exists.
    KinematicLoop {
        /// A link on the loop (or with two parents).
        link: String,
    },
    /// More than one link has no parent.
    MultipleRoots {
        /// First root.
        first: String,
        /// Second root.
        second: String,
    },
    /// The robot has no link.
    NoLinks,
    /// A `<mimic>` names a joint that does not exist or has no DoF.
    MissingMimicJoint {
        /// The mimicking joint.
        joint: String,
        /// The named joint.
        mimicked: String,
    },
    /// A hand-built tree is inconsistent.
    InvalidTree {
        /// What is wrong.
        reason: &'static str,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Io { path, message } => write!(f, "cannot read {path}: {message}"),
            ModelError::MalformedXml { message } => write!(f, "malformed URDF: {message}"),
            ModelError::UnknownJointType { message } => {
                write!(f, "unknown joint type: {message}")
            }
            ModelError::UnsupportedJointType { joint, kind } => {
                write!(f, "joint {joint}: unsupported type {kind}")
            }
            ModelError::FloatingJointInTree { joint } => {
                write!(f, "joint {joint}: floating/planar joints only at the base")
            }
            ModelError::InvalidInertial { link, reason } => {
                write!(f, "link {link}: invalid inertial: {reason}")
            }
            ModelError::TriangleInequality { link } => write!(
                f,
                "link {link}: invalid inertial: principal moments violate the triangle \
                 inequality I1 + I2 >= I3; to load it anyway (as Pinocchio does), pass \
                 check_triangle_inequality=False (Python) or UrdfOptions {{ \
                 check_triangle_inequality: false, .. }} (Rust)"
            ),
            ModelError::NonFinite { name, field } => write!(f, "{name}: {field} is not finite"),
            ModelError::InvalidAxis { joint } => write!(f, "joint {joint}: zero axis"),
            ModelError::DuplicateName { name, kind } => write!(f, "duplicate {kind} name {name}"),
            ModelError::MissingLink { joint, link } => {
                write!(f, "joint {joint}: link {link} does not exist")
            }
            ModelError::KinematicLoop { link } => write!(f, "kinematic loop at link {link}"),
            ModelError::MultipleRoots { first, second } => {
                write!(f, "several root links: {first}, {second}")
            }
            ModelError::NoLinks => f.write_str("the robot has no link"),
            ModelError::MissingMimicJoint { joint, mimicked } => {
                write!(f, "joint {joint}: mimicked joint {mimicked} not found")
            }
            ModelError::InvalidTree { reason } => write!(f, "invalid tree: {reason}"),
        }
    }
}

impl core::error::Error for ModelError {}
