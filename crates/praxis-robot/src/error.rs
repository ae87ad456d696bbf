//! The error type of robot loading and validation.

use std::path::PathBuf;

/// Where in a URDF document an error was found.
///
/// `element` names the XML element (for example `joint 'panda_joint4'`); `line` is the
/// 1-based line of that element in the source text when it could be located.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceLocation {
    /// The file the URDF came from, or `<string>` / `<bundled NAME>`.
    pub source: String,
    /// The element, as `kind 'name'`.
    pub element: String,
    /// The 1-based line of the element, when known.
    pub line: Option<usize>,
}

impl std::fmt::Display for SourceLocation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.source, line, self.element),
            None => write!(f, "{}: {}", self.source, self.element),
        }
    }
}

/// Everything that can go wrong while building a [`crate::RobotModel`].
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The URDF file could not be read.
    #[error("cannot read URDF file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The document is not well-formed XML or does not follow the URDF schema.
    #[error("{source_name}: malformed URDF: {message}")]
    Parse {
        /// The file or string name.
        source_name: String,
        /// The parser's message.
        message: String,
    },
    /// An element lacks a required attribute or child, or an attribute is not the number(s)
    /// URDF wants.
    #[error("{at}: {why}")]
    Schema {
        /// Where.
        at: SourceLocation,
        /// What is wrong.
        why: String,
    },
    /// The model has no links at all.
    #[error("{source_name}: the robot has no links")]
    NoLinks {
        /// The file or string name.
        source_name: String,
    },
    /// Two links or two joints share a name.
    #[error("{at}: duplicate name")]
    DuplicateName {
        /// Where.
        at: SourceLocation,
    },
    /// A joint names a parent or child link that does not exist.
    #[error("{at}: unknown {role} link '{link}'")]
    UnknownLink {
        /// Where.
        at: SourceLocation,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link's name.
        link: String,
    },
    /// A link is the child of more than one joint, or the joints form a cycle.
    #[error("{at}: kinematic loop: link '{link}' {why}")]
    KinematicLoop {
        /// Where.
        at: SourceLocation,
        /// The link on the loop.
        link: String,
        /// What closes the loop.
        why: String,
    },
    /// More than one link has no parent joint.
    #[error("{source_name}: the links do not form one tree: roots {roots:?}")]
    MultipleRoots {
        /// The file or string name.
        source_name: String,
        /// The parentless links.
        roots: Vec<String>,
    },
    /// A joint type praxis does not model (floating, planar, spherical).
    #[error(
        "{at}: unsupported joint type '{kind}' (praxis supports revolute, continuous, prismatic and fixed)"
    )]
    UnsupportedJoint {
        /// Where.
        at: SourceLocation,
        /// The URDF type.
        kind: String,
    },
    /// A numeric field is NaN, infinite, negative where it must not be, or inconsistent.
    #[error("{at}: invalid {field} = {value}: {why}")]
    InvalidValue {
        /// Where.
        at: SourceLocation,
        /// The attribute, e.g. `limit velocity`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is invalid.
        why: &'static str,
    },
    /// A joint axis of zero length.
    #[error("{at}: joint axis has zero length")]
    ZeroAxis {
        /// Where.
        at: SourceLocation,
    },
    /// A mimic joint refers to a joint that is missing, fixed or itself a mimic.
    #[error("{at}: bad mimic of '{joint}': {why}")]
    BadMimic {
        /// Where.
        at: SourceLocation,
        /// The mimicked joint's name.
        joint: String,
        /// What is wrong.
        why: &'static str,
    },
    /// A collision mesh file does not exist.
    #[error("{at}: mesh file '{filename}' not found (looked for {})", tried.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    MissingMesh {
        /// Where.
        at: SourceLocation,
        /// The filename as written in the URDF.
        filename: String,
        /// Every path it was looked for at, in order.
        tried: Vec<PathBuf>,
    },
    /// A collision mesh exists but cannot be used.
    #[error("{at}: cannot use mesh '{resolved}': {why}")]
    BadMesh {
        /// Where.
        at: SourceLocation,
        /// The resolved path.
        resolved: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// A name given by the caller (allowed-contact pair, alias) does not exist.
    #[error("unknown link '{name}'")]
    UnknownLinkName {
        /// The name.
        name: String,
    },
    /// A robot named neither a bundled robot nor an existing URDF file.
    #[error("unknown robot '{spec}': not a bundled robot ({known}) and no such URDF file")]
    UnknownRobot {
        /// The name or path given.
        spec: String,
        /// The bundled robots, comma separated.
        known: String,
    },
}

/// Errors of name and dimension look-ups on a built model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LookupError {
    /// No link has this name.
    #[error("unknown link '{name}' (links: {known})")]
    UnknownLink {
        /// The name asked for.
        name: String,
        /// The model's links, comma separated.
        known: String,
    },
    /// No movable joint has this name or alias.
    #[error("unknown joint '{name}' (movable joints: {known})")]
    UnknownJoint {
        /// The name asked for.
        name: String,
        /// The model's movable joints and aliases.
        known: String,
    },
    /// A joint vector of the wrong length.
    #[error("expected {expected} joint values, got {got}")]
    WrongLength {
        /// The number of values wanted.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A joint value that is NaN or infinite.
    #[error("joint value {index} ('{joint}') is not finite: {value}")]
    NotFinite {
        /// Position in the vector.
        index: usize,
        /// The joint's name.
        joint: String,
        /// The value.
        value: f64,
    },
    /// A joint value outside its limits.
    #[error("joint '{joint}' = {value} is outside its limits [{lower}, {upper}]")]
    OutOfLimits {
        /// The joint's name.
        joint: String,
        /// The value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
}
