//! What PyBullet tolerates in a URDF, tolerated here with a warning: the text is repaired
//! before the schema parser sees it, keeping every line where it was so that later errors
//! still point at the right line.
//!
//! Repaired, each with a [`UrdfWarning`] naming file, line and element:
//! - an XML declaration that is not at the very start, and trailing NUL bytes;
//! - commas as separators and more than three numbers in `xyz`, `rpy`, `scale` and `size`;
//! - a second `<axis>` in a joint (the first counts);
//! - a `<limit>` without `effort` or `velocity` (unbounded, as PyBullet's 0 means);
//! - visual elements: praxis draws and collides with the collision shapes only, so every
//!   `<visual>` is dropped before parsing; those with a fault PyBullet would skip (a
//!   `plane`, a negative mesh scale, a `<texture>` without a file name, no geometry) are
//!   reported;
//! - `plane` collision geometry (praxis's floor is the z = 0 plane of the collision
//!   checker), dropped;
//! - a number with trailing junk (`lower="-1.57."`): read as its longest leading number, as
//!   PyBullet's stream parser reads it;
//! - an unexpanded xacro substitution in an `xyz` or `rpy` (`rpy="$(optenv …)"`): zeros, as
//!   PyBullet keeps the default of a vector it cannot read;
//! - elements praxis does not read (`<verbose value="Yes">` in a collision, a pinocchio
//!   `<capsule name="test"/>` in `<collision_checking>`): their faults are reported, not
//!   refused, since they cannot change the model.
//!
//! Refused with file, line and element: a joint type that is not URDF's, and every fault of
//! an element the model is built from. The model builder then warns about (and loads) what
//! it cannot represent: spherical, floating and planar joints (fixed), a limit whose lower
//! bound is above its upper one (unlimited, Bullet's convention), a mimic of a joint the URDF
//! lacks, and diagonal inertias within 1e-12 kg·m² below zero.

use std::ops::Range;

use roxmltree::{Document, Node};

use crate::error::{ModelError, SourceLocation};

/// A fault in a URDF that praxis repaired or skipped, as PyBullet does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfWarning {
    /// Where (file, element, line).
    pub at: SourceLocation,
    /// What was wrong and what praxis did.
    pub message: String,
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "warning: {}: {}", self.at, self.message)
    }
}

/// The joint types of the URDF specification.
const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// Attributes holding vectors of three numbers.
const VECTORS: [&str; 4] = ["xyz", "rpy", "scale", "size"];

struct Repair<'t> {
    text: &'t str,
    source: &'t str,
    edits: Vec<(Range<usize>, String)>,
    warnings: Vec<UrdfWarning>,
}

impl Repair<'_> {
    fn line(&self, pos: usize) -> usize {
        self.text[..pos.min(self.text.len())].matches('\n').count() + 1
    }

    fn at(&self, node: Node, pos: usize) -> SourceLocation {
        let tag = node.tag_name().name();
        let element = match node.attribute("name") {
            Some(n) => format!("{tag} '{n}'"),
            None => {
                // The nearest named ancestor gives the element a place.
                let owner = node
                    .ancestors()
                    .skip(1)
                    .find(|a| a.is_element() && a.attribute("name").is_some());
                match owner {
                    Some(o) => format!(
                        "<{tag}> in {} '{}'",
                        o.tag_name().name(),
                        o.attribute("name").unwrap_or_default()
                    ),
                    None => format!("<{tag}>"),
                }
            }
        };
        SourceLocation {
            source: self.source.to_owned(),
            element,
            line: Some(self.line(pos)),
        }
    }

    fn warn(&mut self, node: Node, message: String) {
        let at = self.at(node, node.range().start);
        self.warnings.push(UrdfWarning { at, message });
    }

    /// Blank a range: spaces, its newlines kept, so line numbers do not move.
    fn blank(&mut self, range: Range<usize>) {
        let kept: String = self.text[range.clone()]
            .chars()
            .map(|c| if c == '\n' { '\n' } else { ' ' })
            .collect();
        self.edits.push((range, kept));
    }

    fn apply(mut self) -> (String, Vec<UrdfWarning>) {
        self.edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
        let mut out = self.text.to_owned();
        let mut last_start = usize::MAX;
        for (r, with) in self.edits {
            // Nested edits (an attribute inside a dropped element): the outer one wins.
            if r.end > last_start {
                continue;
            }
            last_start = r.start;
            out.replace_range(r, &with);
        }
        (out, self.warnings)
    }
}

/// Repair what PyBullet tolerates; return the repaired text (same lines) and the warnings.
pub(crate) fn repair(text: &str, source: &str) -> Result<(String, Vec<UrdfWarning>), ModelError> {
    let mut warnings = Vec::new();
    let whole = |line: usize, message: &str| UrdfWarning {
        at: SourceLocation {
            source: source.to_owned(),
            element: "the document".into(),
            line: Some(line),
        },
        message: message.to_owned(),
    };
    let mut text = text.trim_start_matches('\u{feff}').to_owned();
    let end = text
        .trim_end_matches(|c: char| c == '\0' || c.is_whitespace())
        .len();
    if text[end..].contains('\0') {
        let line = text[..end].matches('\n').count() + 1;
        text.truncate(end);
        warnings.push(whole(line, "trailing NUL bytes ignored"));
    }
    if let Some(pos) = text.find("<?xml").filter(|&p| p > 0) {
        let end = text[pos..].find("?>").map_or(text.len(), |e| pos + e + 2);
        let line = text[..pos].matches('\n').count() + 1;
        let kept: String = text[pos..end]
            .chars()
            .map(|c| if c == '\n' { '\n' } else { ' ' })
            .collect();
        text.replace_range(pos..end, &kept);
        warnings.push(whole(
            line,
            "the XML declaration is not at the start of the file; ignored",
        ));
    }
    let doc = Document::parse(&text).map_err(|e| ModelError::Parse {
        source_name: source.to_owned(),
        message: e.to_string(),
    })?;
    let mut r = Repair {
        text: &text,
        source,
        edits: Vec::new(),
        warnings,
    };
    for node in doc.descendants().filter(Node::is_element) {
        match node.tag_name().name() {
            "joint" if node.parent().is_some_and(|p| p.has_tag_name("robot")) => {
                joint(&mut r, node)?;
            }
            "visual" => visual(&mut r, node),
            "collision" => {
                let plane = node
                    .children()
                    .find(|c| c.has_tag_name("geometry"))
                    .and_then(|g| g.children().find(|c| c.has_tag_name("plane")));
                if plane.is_some() {
                    r.warn(
                        node,
                        "plane collision geometry dropped (praxis's floor is the z = 0 plane of \
                         the collision checker)"
                            .into(),
                    );
                    r.blank(node.range());
                }
            }
            "texture" if node.attribute("filename").is_none_or(str::is_empty) => {
                r.warn(node, "<texture> without a file name ignored".into());
                r.blank(node.range());
            }
            _ => {}
        }
        for name in VECTORS {
            if let Some(attr) = node.attribute_node(name) {
                vector(&mut r, node, attr);
            }
        }
        if in_model(node) {
            if read_by_praxis(node) {
                let repaired = numbers(&mut r, node);
                schema(&r, node, &repaired)?;
            } else if let Err(ModelError::Schema { why, .. }) = schema(&r, node, &[]) {
                let tag = node.tag_name().name();
                r.warn(
                    node,
                    format!("{why}: praxis does not read <{tag}> here, so it is ignored"),
                );
            }
        }
    }
    let (out, mut warnings) = r.apply();
    warnings.sort_by_key(|w| w.at.line);
    Ok((out, warnings))
}

/// The numbers of an attribute as text: split at whitespace and commas (PyBullet takes
/// both as separators).
fn pieces(value: &str) -> Vec<&str> {
    value
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .collect()
}

/// Commas and extra numbers in a vector attribute.
fn vector(r: &mut Repair, node: Node, attr: roxmltree::Attribute) {
    let value = attr.value();
    if value.contains("$(") {
        // An unexpanded xacro substitution: `numbers` reads it as zeros.
        return;
    }
    let parts = pieces(value);
    let commas = value.contains(',');
    if !commas && parts.len() <= 3 {
        return;
    }
    let mut why = Vec::new();
    if commas {
        why.push("commas as separators".to_owned());
    }
    if parts.len() > 3 {
        why.push(format!("{} numbers, the first three used", parts.len()));
    }
    r.warn(
        node,
        format!("{}=\"{value}\": {}", attr.name(), why.join("; ")),
    );
    let range = attr.range_value();
    r.edits.push((range, parts[..parts.len().min(3)].join(" ")));
}

fn joint(r: &mut Repair, node: Node) -> Result<(), ModelError> {
    let kind = node.attribute("type").unwrap_or("");
    if !JOINT_TYPES.contains(&kind) {
        return Err(ModelError::UnsupportedJoint {
            at: r.at(node, node.range().start),
            kind: format!("'{kind}' (URDF's types: {})", JOINT_TYPES.join(", ")),
        });
    }
    let axes: Vec<Node> = node.children().filter(|c| c.has_tag_name("axis")).collect();
    for extra in axes.iter().skip(1) {
        r.warn(
            *extra,
            "a second <axis> in the joint; the first one counts".into(),
        );
        r.blank(extra.range());
    }
    if let Some(limit) = node.children().find(|c| c.has_tag_name("limit")) {
        let missing: Vec<&str> = ["effort", "velocity"]
            .into_iter()
            .filter(|a| limit.attribute(*a).is_none())
            .collect();
        if !missing.is_empty() {
            r.warn(
                limit,
                format!("<limit> without {}: unbounded", missing.join(" or ")),
            );
            // Insert the attributes right after the tag name.
            let at = limit.range().start + "<limit".len();
            let added: String = missing.iter().map(|a| format!(" {a}=\"0\"")).collect();
            r.edits.push((at..at, added));
        }
    }
    Ok(())
}

/// Every visual is dropped (praxis uses the collision shapes); faults are reported.
fn visual(r: &mut Repair, node: Node) {
    let geometry = node.children().find(|c| c.has_tag_name("geometry"));
    let shape = geometry.and_then(|g| g.children().find(Node::is_element));
    let fault = match shape {
        None => Some("no geometry".to_owned()),
        Some(s) if s.has_tag_name("plane") => Some("plane geometry".to_owned()),
        Some(s) if s.has_tag_name("mesh") => {
            let negative = s.attribute("scale").is_some_and(|v| {
                pieces(v)
                    .iter()
                    .filter_map(|x| x.parse::<f64>().ok())
                    .any(|x| x < 0.0)
            });
            if s.attribute("filename").is_none_or(str::is_empty) {
                Some("a mesh without a file name".to_owned())
            } else if negative {
                Some("a negative (mirrored) mesh scale".to_owned())
            } else {
                None
            }
        }
        Some(_) => None,
    };
    if let Some(f) = fault {
        r.warn(node, format!("visual with {f} dropped"));
    }
    r.blank(node.range());
}

/// Required attributes of the URDF elements praxis reads (visuals are dropped unread).
const REQUIRED: [(&str, &[&str]); 12] = [
    ("link", &["name"]),
    ("joint", &["name", "type"]),
    ("parent", &["link"]),
    ("child", &["link"]),
    ("box", &["size"]),
    ("cylinder", &["radius", "length"]),
    ("capsule", &["radius", "length"]),
    ("sphere", &["radius"]),
    ("mesh", &["filename"]),
    ("mass", &["value"]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
    ("mimic", &["joint"]),
];

/// Attributes that hold numbers, and how many.
const NUMERIC: [(&str, usize); 20] = [
    ("xyz", 3),
    ("rpy", 3),
    ("scale", 3),
    ("size", 3),
    ("radius", 1),
    ("length", 1),
    ("value", 1),
    ("ixx", 1),
    ("ixy", 1),
    ("ixz", 1),
    ("iyy", 1),
    ("iyz", 1),
    ("izz", 1),
    ("lower", 1),
    ("upper", 1),
    ("effort", 1),
    ("velocity", 1),
    ("multiplier", 1),
    ("offset", 1),
    ("damping", 1),
];

/// Whether praxis builds its model from `node`: the URDF elements it reads, each where the
/// specification puts it (a `<capsule>` in a pinocchio `<collision_checking>` is not one).
fn read_by_praxis(node: Node) -> bool {
    let parent = node.parent().map(|p| p.tag_name().name()).unwrap_or("");
    match node.tag_name().name() {
        "link" | "joint" => parent == "robot",
        "inertial" | "collision" => parent == "link",
        "origin" => matches!(parent, "inertial" | "collision" | "joint"),
        "mass" | "inertia" => parent == "inertial",
        "geometry" => parent == "collision",
        "box" | "cylinder" | "capsule" | "sphere" | "mesh" => parent == "geometry",
        "axis" | "limit" | "mimic" | "dynamics" | "parent" | "child" | "safety_controller"
        | "calibration" => parent == "joint",
        _ => false,
    }
}

/// The longest leading part of `text` that is a number, as a C++ stream reads `-1.57.`.
fn leading_number(text: &str) -> Option<&str> {
    (1..text.len())
        .rev()
        .filter(|&k| text.is_char_boundary(k))
        .map(|k| &text[..k])
        .find(|p| p.parse::<f64>().is_ok_and(f64::is_finite) && !p.ends_with(['e', 'E']))
}

/// What PyBullet's number parsing tolerates in an element praxis reads: trailing junk after a
/// number, and an unexpanded xacro substitution in an `xyz` or `rpy` (read as zeros).
/// Returns the names of the attributes it repaired.
fn numbers<'n>(r: &mut Repair, node: Node<'n, '_>) -> Vec<&'n str> {
    let mut repaired = Vec::new();
    for attr in node.attributes() {
        let Some((_, n)) = NUMERIC.iter().find(|(a, _)| *a == attr.name()) else {
            continue;
        };
        let value = attr.value();
        if matches!(attr.name(), "xyz" | "rpy") && value.contains("$(") {
            r.warn(
                node,
                format!(
                    "{}=\"{value}\": an unexpanded xacro substitution; read as 0 0 0, as PyBullet \
                     keeps the default of a vector it cannot read (run xacro first)",
                    attr.name()
                ),
            );
            r.edits.push((attr.range_value(), "0 0 0".into()));
            repaired.push(attr.name());
            continue;
        }
        let parts = pieces(value);
        if parts.len() < *n || parts.iter().all(|p| p.parse::<f64>().is_ok()) {
            continue;
        }
        let read: Option<Vec<&str>> = parts
            .iter()
            .take(*n)
            .map(|p| {
                if p.parse::<f64>().is_ok() {
                    Some(*p)
                } else {
                    leading_number(p)
                }
            })
            .collect();
        if let Some(read) = read {
            let fixed = read.join(" ");
            r.warn(
                node,
                format!(
                    "{}=\"{value}\" read as \"{fixed}\" (the leading number, as PyBullet's parser reads it)",
                    attr.name()
                ),
            );
            r.edits.push((attr.range_value(), fixed));
            repaired.push(attr.name());
        }
    }
    repaired
}

/// What the schema parser would refuse without saying where: refused here with the line.
fn schema(r: &Repair, node: Node, repaired: &[&str]) -> Result<(), ModelError> {
    let tag = node.tag_name().name();
    let bad = |why: String| ModelError::Schema {
        at: r.at(node, node.range().start),
        why,
    };
    if let Some((_, attrs)) = REQUIRED.iter().find(|(t, _)| *t == tag) {
        // `<limit>`'s effort and velocity are filled in by the repair; `mass`/`inertia`
        // only inside `<inertial>`; `parent`/`child` only inside a joint.
        let applies = match tag {
            "parent" | "child" => node.parent().is_some_and(|p| p.has_tag_name("joint")),
            "mass" | "inertia" => node.parent().is_some_and(|p| p.has_tag_name("inertial")),
            _ => true,
        };
        if applies && let Some(missing) = attrs.iter().find(|a| node.attribute(**a).is_none()) {
            return Err(bad(format!("<{tag}> lacks the attribute '{missing}'")));
        }
    }
    if tag == "joint" && node.parent().is_some_and(|p| p.has_tag_name("robot")) {
        for child in ["parent", "child"] {
            if !node.children().any(|c| c.has_tag_name(child)) {
                return Err(bad(format!("the joint has no <{child}> element")));
            }
        }
    }
    if tag == "collision" && !node.children().any(|c| c.has_tag_name("geometry")) {
        return Err(bad("<collision> without <geometry>".into()));
    }
    for attr in node.attributes() {
        let Some((_, n)) = NUMERIC.iter().find(|(a, _)| *a == attr.name()) else {
            continue;
        };
        if repaired.contains(&attr.name()) {
            continue;
        }
        // A joint's `type` or a link's `name` are not numbers; only these attributes are.
        let parts = pieces(attr.value());
        if parts.len() < *n || parts.iter().take(*n).any(|p| p.parse::<f64>().is_err()) {
            return Err(bad(format!(
                "{}=\"{}\" is not {} number{}",
                attr.name(),
                attr.value(),
                n,
                if *n == 1 { "" } else { "s" }
            )));
        }
    }
    Ok(())
}

/// Whether `node` is part of a link or joint that praxis reads (not a visual, not a
/// simulator's or controller's extension such as `<gazebo>` or `<ros2_control>`).
fn in_model(node: Node) -> bool {
    let mut owner = false;
    for a in node.ancestors().filter(Node::is_element) {
        match a.tag_name().name() {
            "visual" | "gazebo" | "transmission" | "ros2_control" | "plugin" => return false,
            "link" | "joint" if a.parent().is_some_and(|p| p.has_tag_name("robot")) => {
                owner = true;
            }
            _ => {}
        }
    }
    owner
}
