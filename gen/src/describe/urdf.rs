//! URDF import, with the optional `<armgen>` extension element (see `docs/description-format.md`).
//!
//! Visual, collision and mesh elements are ignored and never opened. The root link is the fixed
//! base; every other link becomes a body moved by its parent joint (fixed joints are merged).

use std::collections::{BTreeMap, HashMap};

use roxmltree::{Document, Node, ParsingOptions};

use super::raw::{
    self, check_inertia, check_mass, check_sign, check_uq, suggest, Ctx, Limit, PerJoint, RawArm,
    RawInertial, RawKind, RawLink, RawRegion, Span, Spec, StdUq, Uq,
};
use super::{UrdfOptions, MAX_LINKS};
use crate::diag::Diagnostic;
use crate::model::{Arm, Elasticity, JointKind, Motor, Pose, WarningKind, INERTIAL_NAMES};

/// Default gravity for URDF descriptions (z up), m/s².
pub const URDF_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// One entry of the `<armgen>` extension: an XML element of the URDF, or the same entry written
/// as a table of a TOML overlay ([`OvEntry`]). The extension's reader sees only this, so both
/// spellings say the same things with the same checks.
pub(super) trait Elem: Copy {
    /// The element's name (`mass`, `friction`, …).
    fn tag(&self) -> &str;
    /// How messages name the entry: "`<mass>`" or "`[[mass]]`".
    fn label(&self) -> String;
    /// "attribute" or "key".
    fn word(&self) -> &'static str;
    /// The text of an attribute (a TOML number as its shortest decimal).
    fn attribute(&self, name: &str) -> Option<&str>;
    /// The entry as a whole (the opening tag, the table).
    fn el_span(&self) -> Span;
    /// An attribute's value, or the entry if it has no such attribute.
    fn attr_span(&self, name: &str) -> Span;
    /// Every attribute: name and the span of the name.
    fn attr_names(&self) -> Vec<(&str, Span)>;
    /// The element's text content (`<description>`).
    fn text(&self) -> Option<&str>;
}

impl Elem for Node<'_, '_> {
    fn tag(&self) -> &str {
        self.tag_name().name()
    }
    fn label(&self) -> String {
        format!("`<{}>`", self.tag_name().name())
    }
    fn word(&self) -> &'static str {
        "attribute"
    }
    fn attribute(&self, name: &str) -> Option<&str> {
        Node::attribute(self, name)
    }
    fn el_span(&self) -> Span {
        let start = self.range().start;
        (start, start + 1 + self.tag_name().name().len())
    }
    fn attr_span(&self, name: &str) -> Span {
        self.attribute_node(name).map_or_else(
            || Elem::el_span(self),
            |a| (a.range_value().start, a.range_value().end),
        )
    }
    fn attr_names(&self) -> Vec<(&str, Span)> {
        self.attributes()
            .map(|a| {
                (
                    a.name(),
                    (a.range().start, a.range().start + a.name().len()),
                )
            })
            .collect()
    }
    fn text(&self) -> Option<&str> {
        Node::text(self)
    }
}

/// An `<armgen>` entry written in a TOML overlay: `[[mass]]`, `[[friction]]`, … with the
/// element's attributes as keys. Spans are already in the overlay's shifted range (see
/// [`raw::SecondFile`]).
#[derive(Clone, Debug)]
pub(super) struct OvEntry {
    pub tag: String,
    pub span: Span,
    /// Name, span of the name, value as text, span of the value.
    pub attrs: Vec<(String, Span, String, Span)>,
}

impl Elem for &OvEntry {
    fn tag(&self) -> &str {
        &self.tag
    }
    fn label(&self) -> String {
        format!("`[[{}]]`", self.tag)
    }
    fn word(&self) -> &'static str {
        "key"
    }
    fn attribute(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|a| a.0 == name)
            .map(|a| a.2.as_str())
    }
    fn el_span(&self) -> Span {
        self.span
    }
    fn attr_span(&self, name: &str) -> Span {
        self.attrs
            .iter()
            .find(|a| a.0 == name)
            .map_or(self.span, |a| a.3)
    }
    fn attr_names(&self) -> Vec<(&str, Span)> {
        self.attrs.iter().map(|a| (a.0.as_str(), a.1)).collect()
    }
    fn text(&self) -> Option<&str> {
        None
    }
}

/// The opening tag of an element (or the overlay table), for locations.
fn el_span<E: Elem>(n: E) -> Span {
    n.el_span()
}

fn attr_span<E: Elem>(n: E, name: &str) -> Span {
    n.attr_span(name)
}

fn elements<'a, 'i>(n: Node<'a, 'i>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    n.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}

fn require_attr<'a>(
    ctx: &Ctx,
    n: Node<'a, '_>,
    name: &str,
    help: &str,
) -> Result<&'a str, Diagnostic> {
    n.attribute(name).ok_or_else(|| {
        ctx.err(
            el_span(n),
            format!("`<{}>` has no `{name}` attribute", n.tag_name().name()),
        )
        .help(help.to_string())
    })
}

/// [`require_attr`] of any [`Elem`].
fn require<E: Elem>(ctx: &Ctx, n: E, name: &str, help: &str) -> Result<String, Diagnostic> {
    n.attribute(name).map(str::to_string).ok_or_else(|| {
        ctx.err(
            el_span(n),
            format!("{} has no `{name}` {}", n.label(), n.word()),
        )
        .help(help.to_string())
    })
}

/// A finite number, checked against [`Limit::ANY`].
fn parse_num<E: Elem>(ctx: &Ctx, n: E, name: &str, text: &str) -> Result<f64, Diagnostic> {
    let x = parse_finite(ctx, n, name, text)?;
    Limit::ANY.check(ctx, x, attr_span(n, name), &format!("`{name}`"))
}

/// A finite number, not yet checked against a limit (the caller checks a tighter one).
fn parse_finite<E: Elem>(ctx: &Ctx, n: E, name: &str, text: &str) -> Result<f64, Diagnostic> {
    let span = attr_span(n, name);
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(ctx
            .err(
                span,
                format!("`{name}` is not a finite number (`{}`)", text.trim()),
            )
            .help("write a finite number in SI units; `nan` and `inf` are not allowed")),
        Err(_) => Err(ctx
            .err(
                span,
                format!("`{name}` must be a number, found `{}`", text.trim()),
            )
            .help("write a number in SI units, e.g. `1.5`")),
    }
}

fn num_attr<E: Elem>(ctx: &Ctx, n: E, name: &str) -> Result<Option<f64>, Diagnostic> {
    n.attribute(name)
        .map(|t| parse_num(ctx, n, name, t))
        .transpose()
}

fn vec_attr<const N: usize>(
    ctx: &Ctx,
    n: Node,
    name: &str,
    default: [f64; N],
    limit: Limit,
) -> Result<[f64; N], Diagnostic> {
    let Some(text) = n.attribute(name) else {
        return Ok(default);
    };
    let span = attr_span(n, name);
    let parts: Vec<&str> = text.split_whitespace().collect();
    if parts.len() != N {
        return Err(ctx
            .err(
                span,
                format!(
                    "`{name}` must have {N} numbers separated by spaces, found {}",
                    parts.len()
                ),
            )
            .help(format!(
                "write e.g. `{name}=\"{}\"`",
                vec!["0"; N].join(" ")
            )));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = limit.check(
            ctx,
            parse_finite(ctx, n, name, p)?,
            span,
            &format!("`{name}`"),
        )?;
    }
    Ok(out)
}

fn origin(ctx: &Ctx, parent: Node) -> Result<Pose, Diagnostic> {
    match child(parent, "origin") {
        None => Ok(Pose::IDENTITY),
        Some(o) => Ok(Pose::from_xyz_rpy(
            vec_attr(ctx, o, "xyz", [0.0; 3], Limit::LENGTH)?,
            vec_attr(ctx, o, "rpy", [0.0; 3], Limit::ANY)?,
        )),
    }
}

/// Refuses attributes outside `allowed`.
fn check_attrs<E: Elem>(ctx: &Ctx, n: E, allowed: &[&str]) -> Result<(), Diagnostic> {
    for (name, span) in n.attr_names() {
        if !allowed.contains(&name) {
            let list: Vec<String> = allowed.iter().map(|a| format!("`{a}`")).collect();
            let prep = if n.word() == "key" { "in" } else { "on" };
            let help = if list.is_empty() {
                format!("{} takes no {}s", n.label(), n.word())
            } else {
                format!(
                    "the {}s allowed {prep} {} are {}",
                    n.word(),
                    n.label(),
                    list.join(", ")
                )
            };
            return Err(ctx
                .err(
                    span,
                    format!("unknown {} `{name}` {prep} {}", n.word(), n.label()),
                )
                .help(help));
        }
    }
    Ok(())
}

fn xml_error(ctx: &Ctx, e: roxmltree::Error) -> Diagnostic {
    let pos = e.pos();
    // Byte offset of (row, col), both 1-based, col in characters.
    let mut offset = 0;
    for (i, line) in ctx.src.split_inclusive('\n').enumerate() {
        if i + 1 == pos.row as usize {
            offset += line
                .char_indices()
                .nth((pos.col as usize).saturating_sub(1))
                .map_or(line.len(), |(b, _)| b);
            break;
        }
        offset += line.len();
    }
    let text = e.to_string();
    let message = text
        .rsplit_once(" at ")
        .map_or(text.as_str(), |(m, _)| m)
        .replace('\'', "`");
    ctx.err((offset, offset), format!("malformed XML: {message}"))
        .help("fix the XML syntax (every element closed, attribute values quoted)")
}

/// What a TOML overlay says about the URDF it names (read by `overlay.rs`). Its spans are in
/// the overlay's shifted range (see [`raw::SecondFile`]), so errors point into the overlay.
pub(super) struct UrdfOverlay<'a> {
    pub file: &'a str,
    pub src: &'a str,
    /// Where the overlay's spans start ([`raw::SecondFile::base`]).
    pub base: usize,
    /// `lock`: joint name, value (rad or m), span of the name, span of the value.
    pub locks: Vec<(String, f64, Span, Span)>,
    /// Where an unlocked mimic joint is reported: the `lock` table, else the `urdf` key.
    pub lock_anchor: Span,
    /// `[[mass]]`, `[[friction]]`, …: the `<armgen>` entries, applied after the URDF's own.
    pub entries: Vec<OvEntry>,
    /// `[region]`: each setting given replaces the URDF's.
    pub region: RawRegion,
    pub gravity: Option<[f64; 3]>,
    pub control_period: Option<f64>,
    pub control_velocity: Option<crate::model::Velocity>,
    pub control_delay: Option<bool>,
    pub description: Option<String>,
    /// `[payload]`: the link name, the span of the name, the payload.
    pub payload: Option<(String, Span, raw::RawPayload)>,
}

/// Parses a URDF description.
pub fn parse_urdf(file_label: &str, source: &str, opts: &UrdfOptions) -> Result<Arm, Diagnostic> {
    parse_urdf_overlaid(file_label, source, opts, None)
}

/// [`parse_urdf`] with what a TOML overlay adds; the overlay wins where both say something.
pub(super) fn parse_urdf_overlaid(
    file_label: &str,
    source: &str,
    opts: &UrdfOptions,
    overlay: Option<&UrdfOverlay>,
) -> Result<Arm, Diagnostic> {
    let warnings = std::cell::RefCell::new(Vec::new());
    let ctx = Ctx {
        file: file_label,
        src: source,
        warnings: &warnings,
        second: overlay.map(|o| raw::SecondFile {
            file: o.file,
            src: o.src,
            base: o.base,
        }),
    };
    let doc = Document::parse_with_options(
        source,
        ParsingOptions {
            allow_dtd: false,
            nodes_limit: 1_000_000,
            ..Default::default()
        },
    )
    .map_err(|e| xml_error(&ctx, e))?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(ctx
            .err(
                el_span(robot),
                format!(
                    "the root element is `<{}>`, not `<robot>`",
                    robot.tag_name().name()
                ),
            )
            .help("a URDF file has one `<robot name=\"…\">` element around its links and joints"));
    }

    // Links.
    let link_nodes: Vec<Node> = elements(robot, "link").collect();
    if link_nodes.len() > MAX_LINKS + 1 {
        return Err(raw::too_many_links(
            &ctx,
            el_span(link_nodes[MAX_LINKS + 1]),
            link_nodes.len(),
        ));
    }
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in link_nodes.iter().enumerate() {
        let name = require_attr(&ctx, *l, "name", "write `<link name=\"…\">`")?;
        if let Some(&first) = link_index.get(name) {
            let line = crate::diag::location_of(source, link_nodes[first].range().start).line;
            return Err(ctx
                .err(
                    attr_span(*l, "name"),
                    format!("duplicate link name `{name}`"),
                )
                .help(format!(
                    "the first link named `{name}` is at line {line}; give every link its own name"
                )));
        }
        link_index.insert(name, i);
    }
    let link_names: Vec<&str> = link_nodes
        .iter()
        .map(|l| l.attribute("name").unwrap_or(""))
        .collect();

    // Joints: parent and child of each, one parent joint per link.
    let joint_nodes: Vec<Node> = elements(robot, "joint").collect();
    let mut parent_joint: Vec<Option<usize>> = vec![None; link_nodes.len()];
    let mut joint_parent: Vec<usize> = Vec::with_capacity(joint_nodes.len());
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    for (j, jn) in joint_nodes.iter().enumerate() {
        let name = require_attr(
            &ctx,
            *jn,
            "name",
            "write `<joint name=\"…\" type=\"revolute\">`",
        )?;
        if let Some(&first) = joint_names.get(name) {
            let line = crate::diag::location_of(source, joint_nodes[first].range().start).line;
            return Err(ctx
                .err(attr_span(*jn, "name"), format!("duplicate joint name `{name}`"))
                .help(format!("the first joint named `{name}` is at line {line}; give every joint its own name")));
        }
        joint_names.insert(name, j);
        let mut ends = [0usize; 2];
        for (k, tag) in ["parent", "child"].into_iter().enumerate() {
            let e = child(*jn, tag).ok_or_else(|| {
                ctx.err(el_span(*jn), format!("joint `{name}` has no `<{tag}>`"))
                    .help(format!("write `<{tag} link=\"…\"/>` inside the joint"))
            })?;
            let target = require_attr(&ctx, e, "link", &format!("write `<{tag} link=\"…\"/>`"))?;
            ends[k] = *link_index.get(target).ok_or_else(|| {
                ctx.err(
                    attr_span(e, "link"),
                    format!("joint `{name}` names a {tag} link `{target}` that does not exist"),
                )
                .help(suggest(target, &link_names, "link"))
            })?;
        }
        let [p, c] = ends;
        if let Some(first) = parent_joint[c] {
            let cn = child(*jn, "child").expect("checked");
            return Err(ctx
                .err(
                    attr_span(cn, "link"),
                    format!(
                        "closed kinematic loop: link `{}` is the child of joint `{}` and of joint `{name}`",
                        link_names[c],
                        joint_nodes[first].attribute("name").unwrap_or("")
                    ),
                )
                .help("armgen handles serial chains and trees: every link has at most one parent joint"));
        }
        parent_joint[c] = Some(j);
        joint_parent.push(p);
    }
    let roots: Vec<usize> = (0..link_nodes.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] if link_nodes.is_empty() => {
            return Err(ctx.err(el_span(robot), "the robot has no links").help("describe the links with `<link>`"))
        }
        [] => {
            return Err(ctx
                .err(el_span(robot), "closed kinematic loop: every link is the child of a joint, so there is no base")
                .help("the base (root) link must not be the child of any joint"))
        }
        [r] => *r,
        [a, b, ..] => {
            return Err(ctx
                .err(
                    attr_span(link_nodes[*b], "name"),
                    format!(
                        "the robot has more than one root link: `{}` and `{}` are not the child of any joint",
                        link_names[*a], link_names[*b]
                    ),
                )
                .help(format!("connect `{}` to the arm with a joint, or remove it", link_names[*b])))
        }
    };

    // The overlay's locks: each names a joint of the file.
    let mut locks: HashMap<&str, &(String, f64, Span, Span)> = HashMap::new();
    if let Some(ov) = overlay {
        let mut names: Vec<&str> = joint_names.keys().copied().collect();
        names.sort_by_key(|n| joint_names[n]);
        for lk in &ov.locks {
            if !joint_names.contains_key(lk.0.as_str()) {
                return Err(ctx
                    .err(
                        lk.2,
                        format!(
                            "`lock` names a joint `{}` that `{file_label}` does not have",
                            lk.0
                        ),
                    )
                    .help(suggest(&lk.0, &names, "joint")));
            }
            locks.insert(lk.0.as_str(), lk);
        }
    }
    let locked = |j: usize| {
        joint_nodes[j]
            .attribute("name")
            .is_some_and(|n| locks.contains_key(n))
    };

    // Which links are rigidly attached to the base (through fixed or locked joints only)?
    // A `floating` joint from the root is read as fixed (see `parse_joint`).
    let is_fixed = |j: usize| match joint_nodes[j].attribute("type") {
        Some("fixed") => true,
        Some("floating") => joint_parent[j] == root,
        _ => locked(j),
    };
    let on_base = |mut l: usize| -> bool {
        for _ in 0..link_nodes.len() {
            if l == root {
                return true;
            }
            match parent_joint[l] {
                Some(j) if is_fixed(j) => l = joint_parent[j],
                _ => return false,
            }
        }
        false
    };

    let ext = elements(robot, "armgen").collect::<Vec<_>>();
    if let Some(second) = ext.get(1) {
        return Err(ctx
            .err(el_span(*second), "more than one `<armgen>` element")
            .help("merge them into one"));
    }
    let ext = ext.first().copied();

    // Raw links, one per joint (file order of the joints).
    let mut links: Vec<RawLink> = Vec::with_capacity(joint_nodes.len());
    let mut by_link: HashMap<&str, usize> = HashMap::new();
    for (j, jn) in joint_nodes.iter().enumerate() {
        let c = (0..link_nodes.len())
            .find(|&l| parent_joint[l] == Some(j))
            .expect("every joint has a child");
        let lock = jn.attribute("name").and_then(|n| locks.get(n)).copied();
        let before = ctx.warnings.borrow().len();
        let mut l = parse_joint(
            &ctx,
            *jn,
            link_nodes[c],
            (joint_parent[j] != root).then(|| joint_parent[j]),
            &link_names,
            match (lock, overlay) {
                (Some(_), _) => Mimic::Locked,
                (None, Some(o)) => Mimic::Overlay(
                    o.lock_anchor,
                    child(*jn, "mimic")
                        .and_then(|m| m.attribute("joint"))
                        .and_then(|leader| locks.get(leader))
                        .map(|lk| lk.1),
                ),
                (None, None) => Mimic::Urdf,
            },
        )?;
        if let Some(lk) = lock {
            // A locked joint no longer moves: what was said about its limits is moot.
            ctx.warnings.borrow_mut().truncate(before);
            lock_joint(&ctx, &mut l, lk)?;
        }
        by_link.insert(link_names[c], links.len());
        links.push(l);
        raw::check_size(&ctx, &links)?;
    }

    let mut gravity = URDF_GRAVITY;
    let mut control_period = None;
    let mut sampling = crate::model::Sampling::default();
    let mut description = String::new();
    let mut region = RawRegion::default();
    if let Some(ext) = ext {
        check_attrs(
            &ctx,
            ext,
            &[
                "gravity",
                "control_period",
                "control_velocity",
                "control_delay",
            ],
        )?;
        gravity = vec_attr(&ctx, ext, "gravity", gravity, Limit::GRAVITY)?;
        if let Some(t) = num_attr(&ctx, ext, "control_period")? {
            control_period = Some(raw::check_period(&ctx, t, el_span(ext))?);
        }
        if let Some(v) = ext.attribute("control_velocity") {
            sampling.velocity = raw::check_velocity(&ctx, v, attr_span(ext, "control_velocity"))?;
        }
        if let Some(d) = num_attr(&ctx, ext, "control_delay")? {
            sampling.delay = raw::check_delay(&ctx, d, attr_span(ext, "control_delay"))?;
        }
        apply_extension(
            &ctx,
            ext.children().filter(|c| c.is_element()).collect(),
            &mut links,
            &by_link,
            &on_base,
            &link_index,
            &mut description,
            &mut region,
        )?;
    }
    if let Some(ov) = overlay {
        if let Some(g) = ov.gravity {
            gravity = g;
        }
        if let Some(t) = ov.control_period {
            control_period = Some(t);
        }
        if let Some(v) = ov.control_velocity {
            sampling.velocity = v;
        }
        if let Some(d) = ov.control_delay {
            sampling.delay = d;
        }
        if let Some(d) = &ov.description {
            description.clone_from(d);
        }
        apply_extension(
            &ctx,
            ov.entries.iter().collect(),
            &mut links,
            &by_link,
            &on_base,
            &link_index,
            &mut description,
            &mut region,
        )?;
        let r = ov.region.clone();
        region.q = r.q.or(region.q.take());
        region.qd = r.qd.or(region.qd.take());
        region.traj_q = r.traj_q.or(region.traj_q.take());
        region.traj_qd = r.traj_qd.or(region.traj_qd.take());
        region.traj_qdd = r.traj_qdd.or(region.traj_qdd.take());
        if let Some((link, span, payload)) = &ov.payload {
            let Some(&l) = link_index.get(link.as_str()) else {
                return Err(ctx
                    .err(
                        *span,
                        format!(
                            "the payload is at a link `{link}` that `{file_label}` does not have"
                        ),
                    )
                    .help(suggest(link, &link_names, "link")));
            };
            if on_base(l) {
                return Err(ctx
                    .err(
                        *span,
                        format!(
                            "the payload is at link `{link}`, which is fixed to the base, so it cannot affect the dynamics"
                        ),
                    )
                    .help("put the payload at a link the joints move (the tool flange, e.g. `tool0`)"));
            }
            links[by_link[link.as_str()]].payload = Some(payload.clone());
        }
    }
    if let Some(g) = opts.gravity {
        if let Some(x) = g
            .iter()
            .find(|x| !x.is_finite() || x.abs() > super::MAX_GRAVITY)
        {
            return Err(Diagnostic::file(
                "<options>",
                format!(
                    "the gravity option has a component {x:e}: it must be finite and at most {:e} m/s² in magnitude",
                    super::MAX_GRAVITY
                ),
            )
            .help("give gravity in m/s², e.g. [0, 0, -9.81]"));
        }
        gravity = g;
    }
    let name = match &opts.name {
        Some(n) => n.clone(),
        None => robot.attribute("name").unwrap_or("robot").to_string(),
    };
    let arm = RawArm {
        name,
        description,
        gravity,
        control_period,
        sampling,
        links,
        region,
        span: el_span(robot),
    };
    raw::build(&ctx, arm, file_label)
}

/// How a `<mimic>` joint is read.
#[derive(Clone, Copy, PartialEq)]
enum Mimic {
    /// The overlay locks it: it is fixed, what it mimics does not matter.
    Locked,
    /// Refused at the overlay's `lock` (or `urdf`) key: the fix is there. With the value the
    /// overlay locks the leader at, if it does.
    Overlay(Span, Option<f64>),
    /// Refused at the `<mimic>` element.
    Urdf,
}

fn parse_joint(
    ctx: &Ctx,
    jn: Node,
    link: Node,
    parent: Option<usize>,
    link_names: &[&str],
    mimic: Mimic,
) -> Result<RawLink, Diagnostic> {
    let name = jn.attribute("name").unwrap_or("").to_string();
    let types = "joint types are `revolute`, `continuous`, `prismatic` and `fixed`";
    let ty = require_attr(
        ctx,
        jn,
        "type",
        &format!("write `type=\"revolute\"`; {types}"),
    )?;
    let kind = match ty {
        "revolute" => RawKind::Revolute,
        "continuous" => RawKind::Continuous,
        "prismatic" => RawKind::Prismatic,
        "fixed" => RawKind::Fixed,
        "floating" if parent.is_none() => {
            ctx.warn(
                WarningKind::FloatingBase,
                attr_span(jn, "type"),
                format!(
                    "joint `{name}` is `floating` from the root link: the arm's base is read as fixed to the root"
                ),
                "armgen models fixed-base arms; write `type=\"fixed\"` to say so and silence this warning",
            );
            RawKind::Fixed
        }
        "floating" => {
            return Err(ctx
                .err(
                    attr_span(jn, "type"),
                    format!("joint `{name}` is `floating` between two links of the arm, which armgen does not support"),
                )
                .help("a `floating` joint is read as a fixed base only from the root link; make this one `fixed`, \
                       or split the description into one arm per floating body"))
        }
        "planar" => {
            return Err(ctx
                .err(
                    attr_span(jn, "type"),
                    format!("joint `{name}` is `{ty}`, which armgen does not support"),
                )
                .help(format!("armgen models arms fixed to the ground; {types}")))
        }
        other => {
            return Err(ctx
                .err(
                    attr_span(jn, "type"),
                    format!("unknown joint type `{other}` for joint `{name}`"),
                )
                .help(suggest(
                    other,
                    &["revolute", "continuous", "prismatic", "fixed"],
                    "joint type",
                )))
        }
    };
    if let Some(m) = child(jn, "mimic") {
        if kind != RawKind::Fixed && mimic != Mimic::Locked {
            let leader = m.attribute("joint").unwrap_or("?");
            if let Mimic::Overlay(anchor, leader_lock) = mimic {
                let line = crate::diag::location_of(ctx.src, m.range().start).line;
                // Where the coupling would hold it: multiplier · leader + offset; else the
                // position nearest 0 within its limits.
                let attr = |n: Node, k: &str, d: f64| {
                    n.attribute(k)
                        .and_then(|t| t.trim().parse::<f64>().ok())
                        .filter(|x| x.is_finite())
                        .unwrap_or(d)
                };
                let at = match leader_lock {
                    Some(v) => attr(m, "multiplier", 1.0) * v + attr(m, "offset", 0.0),
                    None => child(jn, "limit").map_or(0.0, |l| {
                        let (lo, hi) = (attr(l, "lower", 0.0), attr(l, "upper", 0.0));
                        if lo > 0.0 {
                            lo
                        } else if hi < 0.0 {
                            hi
                        } else {
                            0.0
                        }
                    }),
                };
                return Err(ctx
                    .err(
                        anchor,
                        format!(
                            "joint `{name}` of `{}` (line {line}) mimics joint `{leader}`, and coupled (mimic) joints \
                             are not supported",
                            ctx.file
                        ),
                    )
                    .help(format!(
                        "lock it at a position: add `{name} = {at}` (rad or m, within its limits) to `lock`"
                    )));
            }
            return Err(ctx
                .err(
                    el_span(m),
                    format!("joint `{name}` mimics joint `{leader}`: coupled (mimic) joints are not supported"),
                )
                .help(format!(
                    "lock joint `{name}` without editing the file: a TOML overlay with `lock = {{ {name} = 0.0 }}` \
                     (see docs/description-format.md); or make it `type=\"fixed\"` (its `<origin>` is then the \
                     locked position; a gripper finger usually is), or remove `<mimic>` to make it an independent joint"
                )));
        }
    }
    let pre = origin(ctx, jn)?;
    let mut axis = [1.0, 0.0, 0.0];
    if let Some(a) = child(jn, "axis") {
        let v = vec_attr(ctx, a, "xyz", axis, Limit::ANY)?;
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n < 1e-9 && kind != RawKind::Fixed {
            return Err(ctx
                .err(
                    attr_span(a, "xyz"),
                    format!("the axis of joint `{name}` is zero"),
                )
                .help(
                    "give a non-zero direction, e.g. `<axis xyz=\"0 0 1\"/>`; it is normalised",
                ));
        }
        if n >= 1e-9 {
            axis = [v[0] / n, v[1] / n, v[2] / n];
        }
    }
    let (mut limits, mut velocity, mut effort) = (None, None, None);
    if let Some(lim) = child(jn, "limit") {
        if matches!(kind, RawKind::Revolute | RawKind::Prismatic) {
            let limit = if kind == RawKind::Prismatic {
                Limit::LENGTH
            } else {
                Limit::ANY
            };
            let bound = |key: &str| -> Result<f64, Diagnostic> {
                match lim.attribute(key) {
                    None => Ok(0.0),
                    Some(t) => parse_finite(ctx, lim, key, t),
                }
            };
            let lo = bound("lower")?;
            let hi = bound("upper")?;
            let unit = if kind == RawKind::Prismatic {
                "m"
            } else {
                "rad"
            };
            if lo.abs() > limit.max || hi.abs() > limit.max {
                // Vendor files write ±1e16 (or similar) for "no limit".
                ctx.warn(
                    WarningKind::UnboundedLimit,
                    el_span(lim),
                    format!(
                        "the limits [{lo:e}, {hi:e}] {unit} of joint `{name}` exceed {:e}{}, so they are read as \
                         \"no position limit\"",
                        limit.max, limit.unit
                    ),
                    if kind == RawKind::Prismatic {
                        "write the real travel as `lower`/`upper`, or give the region in `<armgen><region joint=\"…\" q=\"lo hi\"/>`"
                    } else {
                        "write the real limits, or `type=\"continuous\"`; the region defaults to [-π, π]"
                    },
                );
            } else if lo == hi && kind == RawKind::Revolute {
                // `lower="0" upper="0"` (or no `lower`/`upper` at all) is a common way to write
                // "no limit" for a revolute joint.
                ctx.warn(
                    WarningKind::UnboundedLimit,
                    el_span(lim),
                    format!(
                        "the limits of revolute joint `{name}` are equal (`lower` = `upper` = {lo}), so they are \
                         read as \"no position limit\""
                    ),
                    "write the real limits, or `type=\"continuous\"`; the region defaults to [-π, π]",
                );
            } else if lo >= hi {
                return Err(ctx
                    .err(el_span(lim), format!("the `lower` limit ({lo}) of joint `{name}` is not below its `upper` limit ({hi})"))
                    .help("write `lower` < `upper` (rad or m); use `type=\"continuous\"` for a joint without limits"));
            } else {
                limits = Some([lo, hi]);
            }
        }
        if kind != RawKind::Fixed {
            for (key, slot) in [("velocity", &mut velocity), ("effort", &mut effort)] {
                let Some(t) = lim.attribute(key) else {
                    continue;
                };
                let v = parse_finite(ctx, lim, key, t)?;
                if v.abs() > Limit::ANY.max {
                    ctx.warn(
                        WarningKind::UnboundedLimit,
                        attr_span(lim, key),
                        format!(
                            "the `{key}` limit {v:e} of joint `{name}` exceeds {:e}, so it is read as \"not given\"",
                            Limit::ANY.max
                        ),
                        "write the real limit (rad/s or m/s, N·m or N)",
                    );
                    continue;
                }
                // URDF writes 0 for "not given" fairly often: treat 0 as absent.
                if v != 0.0 {
                    check_sign(ctx, v, attr_span(lim, key), key, true)?;
                    *slot = Some(v);
                }
            }
        }
    } else if kind == RawKind::Revolute {
        return Err(ctx
            .err(el_span(jn), format!("revolute joint `{name}` has no `<limit>`"))
            .help("write `<limit lower=\"…\" upper=\"…\" effort=\"…\" velocity=\"…\"/>`, or use `type=\"continuous\"`"));
    }
    let (mut viscous, mut coulomb) = (None, None);
    if let Some(d) = child(jn, "dynamics") {
        if kind != RawKind::Fixed {
            for (key, slot) in [("damping", &mut viscous), ("friction", &mut coulomb)] {
                if let Some(v) = num_attr(ctx, d, key)? {
                    let span = attr_span(d, key);
                    check_sign(ctx, v, span, key, false)?;
                    *slot = Some(Uq {
                        nominal: v,
                        range: None,
                        span,
                    });
                }
            }
        }
    }
    let inertial = parse_inertial(ctx, link)?;
    let parent_span = child(jn, "parent").map_or(el_span(jn), |p| attr_span(p, "link"));
    Ok(RawLink {
        name: link.attribute("name").unwrap_or("").to_string(),
        name_span: attr_span(link, "name"),
        joint_name: name,
        joint_span: attr_span(jn, "name"),
        kind,
        parent: parent.map(|p| (link_names[p].to_string(), parent_span)),
        pre,
        axis,
        post: Pose::IDENTITY,
        offset: 0.0,
        limits,
        velocity,
        effort,
        inertial,
        viscous,
        coulomb,
        armature: None,
        motor: None,
        elasticity: None,
        payload: None,
        span: el_span(jn),
    })
}

/// Fixes a joint the overlay locks at its value: the joint becomes a fixed joint whose transform
/// is the moving one's at that position, so its subtree is merged into the parent like any fixed
/// joint's.
fn lock_joint(
    ctx: &Ctx,
    l: &mut RawLink,
    lock: &(String, f64, Span, Span),
) -> Result<(), Diagnostic> {
    let (name, v, key_span, value_span) = (&lock.0, lock.1, lock.2, lock.3);
    let kind = match l.kind.joint_kind() {
        Some(k) => k,
        None => {
            return Err(ctx
                .err(
                    key_span,
                    format!("joint `{name}` is already fixed, so there is nothing to lock"),
                )
                .help("remove it from `lock`"))
        }
    };
    let (limit, unit) = match kind {
        JointKind::Prismatic => (Limit::LENGTH, "m"),
        JointKind::Revolute => (Limit::ANY, "rad"),
    };
    limit.check(
        ctx,
        v,
        value_span,
        &format!("the lock value of joint `{name}`"),
    )?;
    if let Some([lo, hi]) = l.limits {
        if v < lo || v > hi {
            return Err(ctx
                .err(
                    value_span,
                    format!("the lock value {v} {unit} of joint `{name}` is outside its limits [{lo}, {hi}] {unit}"),
                )
                .help(format!("lock the joint at a position within [{lo}, {hi}] {unit}")));
        }
    }
    let motion = Pose::joint_motion(kind, l.axis, v + l.offset);
    l.pre = l.pre.compose(&motion).compose(&l.post);
    l.post = Pose::IDENTITY;
    l.offset = 0.0;
    l.kind = RawKind::Fixed;
    l.limits = None;
    l.velocity = None;
    l.effort = None;
    l.viscous = None;
    l.coulomb = None;
    Ok(())
}

fn parse_inertial(ctx: &Ctx, link: Node) -> Result<Option<RawInertial>, Diagnostic> {
    let Some(inn) = child(link, "inertial") else {
        return Ok(None);
    };
    let lname = link.attribute("name").unwrap_or("");
    let frame = origin(ctx, inn)?;
    let mass_el = child(inn, "mass").ok_or_else(|| {
        ctx.err(
            el_span(inn),
            format!("the `<inertial>` of link `{lname}` has no `<mass>`"),
        )
        .help("write `<mass value=\"1.0\"/>` (kg), or remove `<inertial>` for a massless link")
    })?;
    let mv = require_attr(ctx, mass_el, "value", "write `<mass value=\"1.0\"/>` (kg)")?;
    let m = parse_finite(ctx, mass_el, "value", mv)?;
    let mspan = attr_span(mass_el, "value");
    let mass = Uq {
        nominal: m,
        range: None,
        span: mspan,
    };
    check_mass(ctx, &mass, &format!("mass of link `{lname}`"), [mspan; 3])?;
    Limit::MASS.check(ctx, m, mspan, &format!("the mass of link `{lname}`"))?;
    let inertia_c = match child(inn, "inertia") {
        None => {
            return Err(ctx
                .err(el_span(inn), format!("the `<inertial>` of link `{lname}` has no `<inertia>`"))
                .help("write `<inertia ixx=\"…\" ixy=\"0\" ixz=\"0\" iyy=\"…\" iyz=\"0\" izz=\"…\"/>` (kg·m² about the CoM)"))
        }
        Some(i) => {
            let g = |k: &str| -> Result<f64, Diagnostic> { Ok(num_attr(ctx, i, k)?.unwrap_or(0.0)) };
            let (ixx, ixy, ixz, iyy, iyz, izz) = (g("ixx")?, g("ixy")?, g("ixz")?, g("iyy")?, g("iyz")?, g("izz")?);
            let ic = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
            check_inertia(ctx, lname, ic, el_span(i))?.map(|ic| {
                // Rotate from the inertial frame into the link frame: R I Rᵀ.
                let r = frame.rot;
                let mut out = [[0.0; 3]; 3];
                for (a, row) in out.iter_mut().enumerate() {
                    for (b, v) in row.iter_mut().enumerate() {
                        *v = (0..3).flat_map(|k| (0..3).map(move |l| (k, l))).map(|(k, l)| r[a][k] * ic[k][l] * r[b][l]).sum();
                    }
                }
                out
            })
        }
    };
    Ok(Some(RawInertial {
        mass,
        com: frame.trans,
        inertia_c,
        uncertain: Vec::new(),
    }))
}

/// Reads `min`/`max` (and optionally `nominal`) of an `<armgen>` entry.
fn range_attrs<E: Elem>(
    ctx: &Ctx,
    n: E,
    prefix: &str,
) -> Result<Option<(Option<f64>, f64, f64)>, Diagnostic> {
    let k = |s: &str| {
        if prefix.is_empty() {
            s.to_string()
        } else {
            format!("{prefix}_{s}")
        }
    };
    let min = num_attr(ctx, n, &k("min"))?;
    let max = num_attr(ctx, n, &k("max"))?;
    match (min, max) {
        (None, None) => Ok(None),
        (Some(lo), Some(hi)) => Ok(Some((num_attr(ctx, n, &k("nominal"))?, lo, hi))),
        _ => Err(ctx
            .err(
                el_span(n),
                format!("{} needs both `{}` and `{}`", n.label(), k("min"), k("max")),
            )
            .help("an uncertain value has a range `[min, max]`")),
    }
}

fn target<E: Elem>(
    ctx: &Ctx,
    n: E,
    attr: &str,
    names: &[&str],
    what: &str,
) -> Result<String, Diagnostic> {
    let spelled = if n.word() == "key" {
        format!("`{attr} = \"…\"`")
    } else {
        format!("`{attr}=\"…\"`")
    };
    let t = require(
        ctx,
        n,
        attr,
        &format!("write {spelled} (a {what} name, or `*` for all)"),
    )?;
    if t != "*" && !names.contains(&t.as_str()) {
        return Err(ctx
            .err(
                attr_span(n, attr),
                format!("{} names a {what} `{t}` that does not exist", n.label()),
            )
            .help(suggest(&t, names, what)));
    }
    Ok(t)
}

#[allow(clippy::too_many_arguments)]
fn apply_extension<E: Elem>(
    ctx: &Ctx,
    entries: Vec<E>,
    links: &mut [RawLink],
    by_link: &HashMap<&str, usize>,
    on_base: &dyn Fn(usize) -> bool,
    link_index: &HashMap<&str, usize>,
    description: &mut String,
    region: &mut RawRegion,
) -> Result<(), Diagnostic> {
    let link_names: Vec<&str> = by_link.keys().copied().collect::<Vec<_>>();
    let mut link_names_sorted = link_names.clone();
    link_names_sorted.sort_by_key(|n| by_link[n]);
    let moving: Vec<String> = links
        .iter()
        .filter(|l| l.kind != RawKind::Fixed)
        .map(|l| l.joint_name.clone())
        .collect();
    let moving_refs: Vec<&str> = moving.iter().map(String::as_str).collect();
    let joint_index: HashMap<String, usize> = links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.joint_name.clone(), i))
        .collect();
    let mut region_q: BTreeMap<usize, ([f64; 2], Span)> = BTreeMap::new();
    let mut region_qd: BTreeMap<usize, (f64, Span)> = BTreeMap::new();
    let mut traj: [BTreeMap<usize, ([f64; 2], Span)>; 3] = Default::default();
    let mut traj_span: [Option<Span>; 3] = [None; 3];
    let mut region_span: [Option<Span>; 2] = [None; 2];
    const TAGS: &[&str] = &[
        "description",
        "mass",
        "param",
        "friction",
        "armature",
        "motor",
        "elasticity",
        "region",
        "trajectory",
    ];

    // (link, standard parameter) made uncertain by this call's entries, the mass as 0: a later
    // layer (an overlay) replaces an earlier layer's declaration, one layer may not repeat itself.
    let mut declared: std::collections::HashSet<(usize, usize)> = Default::default();
    // Entries naming `*` come first so that named entries override them.
    let mut entries = entries;
    entries.sort_by_key(|e| {
        let all = ["link", "joint"]
            .iter()
            .any(|a| e.attribute(a) == Some("*"));
        (!all, e.el_span().0)
    });
    for e in entries {
        let tag = e.tag().to_string();
        // A help's example in the spelling of the entry: XML in a URDF, TOML in an overlay.
        let spell = |xml: &str, toml: &str| -> String {
            if e.word() == "key" {
                toml.to_string()
            } else {
                xml.to_string()
            }
        };
        let targets_links = |t: &str| -> Vec<usize> {
            if t == "*" {
                (0..links.len())
                    .filter(|&i| {
                        // Massless frames (no `<inertial>`, or mass 0) have no mass to vary.
                        links[i]
                            .inertial
                            .as_ref()
                            .is_some_and(|m| m.mass.nominal > 0.0)
                            && !on_base(link_index[links[i].name.as_str()])
                    })
                    .collect()
            } else {
                vec![by_link[t]]
            }
        };
        let targets_joints = |t: &str| -> Vec<usize> {
            if t == "*" {
                (0..links.len())
                    .filter(|&i| links[i].kind != RawKind::Fixed)
                    .collect()
            } else {
                joint_index.get(t).copied().into_iter().collect()
            }
        };
        match tag.as_str() {
            "description" => {
                check_attrs(ctx, e, &[])?;
                *description = e.text().unwrap_or("").trim().to_string();
            }
            "mass" => {
                check_attrs(
                    ctx,
                    e,
                    &["link", "nominal", "min", "max", "min_factor", "max_factor"],
                )?;
                let t = target(ctx, e, "link", &link_names_sorted, "moving link")?;
                let abs = range_attrs(ctx, e, "")?;
                let rel = (
                    num_attr(ctx, e, "min_factor")?,
                    num_attr(ctx, e, "max_factor")?,
                );
                for i in targets_links(&t) {
                    let l = &mut links[i];
                    let lname = l.name.clone();
                    let Some(inertial) = l.inertial.as_mut() else {
                        return Err(ctx
                            .err(attr_span(e, "link"), format!("link `{lname}` has no `<inertial>`, so no mass to make uncertain"))
                            .help("give the link an `<inertial>` with a `<mass>`"));
                    };
                    if !declared.contains(&(i, 0)) {
                        inertial.uncertain.retain(|u| u.which != 0);
                    }
                    declared.insert((i, 0));
                    let m = inertial.mass.nominal;
                    if m == 0.0 && rel != (None, None) {
                        return Err(ctx
                            .err(el_span(e), format!("link `{lname}` is massless (mass 0), so `min_factor` and `max_factor` give no range"))
                            .help("give the range in kg (`min=\"…\" max=\"…\" nominal=\"…\"`), or the link's mass in its `<inertial>`"));
                    }
                    let (nominal, min, max) = match (abs, rel) {
                        (Some((n, lo, hi)), (None, None)) => (n.unwrap_or(m), lo, hi),
                        (None, (Some(a), Some(b))) => (m, a * m, b * m),
                        _ => {
                            return Err(ctx
                                .err(el_span(e), format!("{} needs either `min` and `max` (kg) or `min_factor` and `max_factor`", e.label()))
                                .help(spell(
                                    "e.g. `<mass link=\"*\" min_factor=\"0.8\" max_factor=\"1.2\"/>`",
                                    "e.g. `[[mass]]` with `link = \"*\"`, `min_factor = 0.8`, `max_factor = 1.2`",
                                )))
                        }
                    };
                    let span = el_span(e);
                    inertial.mass = Uq {
                        nominal,
                        range: Some((min, max)),
                        span,
                    };
                    let nspan = if e.attribute("nominal").is_some() {
                        attr_span(e, "nominal")
                    } else {
                        span
                    };
                    let lo_span = if e.attribute("min").is_some() {
                        attr_span(e, "min")
                    } else {
                        attr_span(e, "min_factor")
                    };
                    let hi_span = if e.attribute("max").is_some() {
                        attr_span(e, "max")
                    } else {
                        attr_span(e, "max_factor")
                    };
                    check_uq(
                        ctx,
                        &inertial.mass,
                        &format!("mass of link `{lname}`"),
                        true,
                        [nspan, lo_span, lo_span],
                    )?;
                    Limit::MASS.check_uq(
                        ctx,
                        &inertial.mass,
                        [nspan, lo_span, hi_span],
                        &format!("the mass of link `{lname}`"),
                    )?;
                }
            }
            "param" => {
                check_attrs(ctx, e, &["link", "name", "nominal", "min", "max"])?;
                let t = target(ctx, e, "link", &link_names_sorted, "moving link")?;
                let pname = require(ctx, e, "name", "write `name=\"izz\"`")?;
                let which = INERTIAL_NAMES
                    .iter()
                    .position(|n| *n == pname)
                    .ok_or_else(|| {
                        ctx.err(
                            attr_span(e, "name"),
                            format!("unknown inertial parameter `{pname}`"),
                        )
                        .help(suggest(
                            &pname,
                            &INERTIAL_NAMES,
                            "standard parameter",
                        ))
                    })?;
                let Some((nominal, min, max)) = range_attrs(ctx, e, "")? else {
                    return Err(ctx
                        .err(el_span(e), format!("{} needs `min` and `max`", e.label()))
                        .help(spell(
                            "e.g. `<param link=\"l7\" name=\"izz\" min=\"0.01\" max=\"0.02\"/>`",
                            "e.g. `[[param]]` with `link = \"l7\"`, `name = \"izz\"`, `min = 0.01`, `max = 0.02`",
                        )));
                };
                for i in targets_links(&t) {
                    let l = &mut links[i];
                    let lname = l.name.clone();
                    let Some(inertial) = l.inertial.as_mut() else {
                        return Err(ctx
                            .err(
                                attr_span(e, "link"),
                                format!("link `{lname}` has no `<inertial>`"),
                            )
                            .help("give the link an `<inertial>` first"));
                    };
                    // What an earlier layer (the URDF, under an overlay) declared, this one replaces.
                    if !declared.contains(&(i, 0)) && which == 0 && inertial.mass.range.is_some() {
                        inertial.mass.range = None;
                    }
                    if !declared.contains(&(i, which)) {
                        inertial.uncertain.retain(|u| u.which != which);
                    }
                    declared.insert((i, which));
                    if which == 0 && inertial.mass.range.is_some() {
                        return Err(ctx
                            .err(attr_span(e, "name"), spell(
                                &format!("link `{lname}` has an uncertain `<mass>` and also `<param name=\"m\">`"),
                                &format!("link `{lname}` has an uncertain `[[mass]]` and also a `[[param]]` with `name = \"m\"`"),
                            ))
                            .help("declare the mass uncertain once"));
                    }
                    if inertial.uncertain.iter().any(|u| u.which == which) {
                        return Err(ctx
                            .err(
                                el_span(e),
                                format!("`{pname}` of link `{lname}` is declared uncertain twice"),
                            )
                            .help("declare each parameter once"));
                    }
                    let nominal_span = if nominal.is_some() {
                        attr_span(e, "nominal")
                    } else {
                        el_span(e)
                    };
                    inertial.uncertain.push(StdUq {
                        which,
                        nominal,
                        min,
                        max,
                        span: el_span(e),
                        nominal_span,
                    });
                }
            }
            "friction" => {
                let keys = [
                    "joint",
                    "viscous",
                    "viscous_min",
                    "viscous_max",
                    "coulomb",
                    "coulomb_min",
                    "coulomb_max",
                ];
                check_attrs(ctx, e, &keys)?;
                let t = target(ctx, e, "joint", &moving_refs, "moving joint")?;
                for i in targets_joints(&t) {
                    for key in ["viscous", "coulomb"] {
                        let base = num_attr(ctx, e, key)?;
                        let range = range_attrs(ctx, e, key)?;
                        let old = if key == "viscous" {
                            &links[i].viscous
                        } else {
                            &links[i].coulomb
                        };
                        let nominal = match (base, old) {
                            (Some(v), _) => v,
                            (None, Some(o)) => o.nominal,
                            (None, None) if range.is_some() => {
                                return Err(ctx
                                    .err(
                                        el_span(e),
                                        format!(
                                            "{} gives a range for `{key}` but no nominal value",
                                            e.label()
                                        ),
                                    )
                                    .help(format!("write `{key}=\"…\"` too")))
                            }
                            (None, None) => continue,
                        };
                        if base.is_none() && range.is_none() {
                            continue;
                        }
                        let span = if base.is_some() {
                            attr_span(e, key)
                        } else {
                            el_span(e)
                        };
                        let uq = Uq {
                            nominal,
                            range: range.map(|(_, lo, hi)| (lo, hi)),
                            span,
                        };
                        let lo_span = attr_span(e, &format!("{key}_min"));
                        check_uq(
                            ctx,
                            &uq,
                            &format!("{key} friction of joint `{}`", links[i].joint_name),
                            false,
                            [span, lo_span, lo_span],
                        )?;
                        if key == "viscous" {
                            links[i].viscous = Some(uq);
                        } else {
                            links[i].coulomb = Some(uq);
                        }
                    }
                }
            }
            "armature" => {
                check_attrs(ctx, e, &["joint", "value", "min", "max"])?;
                let t = target(ctx, e, "joint", &moving_refs, "moving joint")?;
                let help = spell(
                    "write `<armature joint=\"…\" value=\"0.2\"/>` (kg·m², J_m·G²), \
                     with `min=\"…\" max=\"…\"` if uncertain",
                    "write `value = 0.2` (kg·m², J_m·G²), with `min` and `max` if uncertain",
                );
                let Some(nominal) = num_attr(ctx, e, "value")? else {
                    return Err(ctx
                        .err(el_span(e), format!("{} has no `value`", e.label()))
                        .help(help));
                };
                let range = range_attrs(ctx, e, "")?;
                let span = attr_span(e, "value");
                let uq = Uq {
                    nominal,
                    range: range.map(|(_, lo, hi)| (lo, hi)),
                    span,
                };
                for i in targets_joints(&t) {
                    check_uq(
                        ctx,
                        &uq,
                        &format!("armature of joint `{}`", links[i].joint_name),
                        false,
                        [span, attr_span(e, "min"), attr_span(e, "max")],
                    )?;
                    links[i].armature = Some(uq.clone());
                }
            }
            "motor" => {
                check_attrs(
                    ctx,
                    e,
                    &[
                        "joint",
                        "inductance",
                        "resistance",
                        "back_emf",
                        "torque_constant",
                        "gear_ratio",
                    ],
                )?;
                let t = target(ctx, e, "joint", &moving_refs, "moving joint")?;
                let h = spell(
                    "write `<motor joint=\"…\" inductance=\"…\" resistance=\"…\" back_emf=\"…\" torque_constant=\"…\"/>`",
                    "give `joint`, `inductance`, `resistance`, `back_emf` and `torque_constant` (and optionally `gear_ratio`)",
                );
                let g = |k: &str, default: Option<f64>| -> Result<f64, Diagnostic> {
                    let v = match (num_attr(ctx, e, k)?, default) {
                        (Some(v), _) => v,
                        (None, Some(d)) => return Ok(d),
                        (None, None) => {
                            return Err(ctx
                                .err(el_span(e), format!("{} has no `{k}`", e.label()))
                                .help(h.clone()))
                        }
                    };
                    check_sign(ctx, v, attr_span(e, k), k, true)?;
                    Ok(v)
                };
                let m = Motor {
                    inductance: g("inductance", None)?,
                    resistance: g("resistance", None)?,
                    back_emf: g("back_emf", None)?,
                    torque_constant: g("torque_constant", None)?,
                    gear_ratio: g("gear_ratio", Some(1.0))?,
                };
                for i in targets_joints(&t) {
                    links[i].motor = Some((m.clone(), el_span(e)));
                }
            }
            "elasticity" => {
                check_attrs(ctx, e, &["joint", "stiffness", "rotor_inertia", "damping"])?;
                let t = target(ctx, e, "joint", &moving_refs, "moving joint")?;
                let g = |k: &str, strict: bool| -> Result<f64, Diagnostic> {
                    let v = num_attr(ctx, e, k)?.ok_or_else(|| {
                        ctx.err(el_span(e), format!("{} has no `{k}`", e.label()))
                            .help(spell(
                                "write `<elasticity joint=\"…\" stiffness=\"…\" rotor_inertia=\"…\" damping=\"…\"/>`",
                                "give `joint`, `stiffness`, `rotor_inertia` and `damping`",
                            ))
                    })?;
                    check_sign(ctx, v, attr_span(e, k), k, strict)?;
                    Ok(v)
                };
                let el = Elasticity {
                    stiffness: g("stiffness", true)?,
                    rotor_inertia: g("rotor_inertia", true)?,
                    damping: g("damping", false)?,
                };
                for i in targets_joints(&t) {
                    links[i].elasticity = Some((el.clone(), el_span(e)));
                }
            }
            "region" => {
                check_attrs(ctx, e, &["joint", "q", "qd"])?;
                let t = target(ctx, e, "joint", &moving_refs, "moving joint")?;
                let q = interval_attr(ctx, e, "q", false)?;
                let qd = num_attr(ctx, e, "qd")?;
                if let Some(v) = qd {
                    check_sign(ctx, v, attr_span(e, "qd"), "qd", true)?;
                }
                for i in targets_joints(&t) {
                    if let Some(q) = q {
                        region_q.insert(i, (q, attr_span(e, "q")));
                        region_span[0].get_or_insert(el_span(e));
                    }
                    if let Some(v) = qd {
                        region_qd.insert(i, (v, attr_span(e, "qd")));
                        region_span[1].get_or_insert(el_span(e));
                    }
                }
            }
            "trajectory" => {
                check_attrs(ctx, e, &["joint", "q", "qd", "qdd"])?;
                let t = target(ctx, e, "joint", &moving_refs, "moving joint")?;
                let q = interval_attr(ctx, e, "q", true)?;
                let mut vals = [q, None, None];
                for (k, key) in [(1, "qd"), (2, "qdd")] {
                    if let Some(v) = num_attr(ctx, e, key)? {
                        check_sign(ctx, v, attr_span(e, key), key, false)?;
                        vals[k] = Some([v, v]);
                    }
                }
                for i in targets_joints(&t) {
                    for (k, key) in ["q", "qd", "qdd"].into_iter().enumerate() {
                        if let Some(v) = vals[k] {
                            traj[k].insert(i, (v, attr_span(e, key)));
                            traj_span[k].get_or_insert(el_span(e));
                        }
                    }
                }
            }
            other => {
                let list: Vec<String> = TAGS.iter().map(|t| format!("`<{t}>`")).collect();
                return Err(ctx
                    .err(
                        el_span(e),
                        format!("unknown element `<{other}>` in `<armgen>`"),
                    )
                    .help(format!("`<armgen>` may contain {}", list.join(", "))));
            }
        }
    }
    let by_name = |m: &BTreeMap<usize, ([f64; 2], Span)>| -> PerJoint<[f64; 2]> {
        PerJoint::ByName(
            m.iter()
                .map(|(&i, (v, s))| (links[i].joint_name.clone(), *s, *v))
                .collect(),
        )
    };
    let by_name1 = |m: &BTreeMap<usize, (f64, Span)>| -> PerJoint<f64> {
        PerJoint::ByName(
            m.iter()
                .map(|(&i, (v, s))| (links[i].joint_name.clone(), *s, *v))
                .collect(),
        )
    };
    if let Some(span) = region_span[0] {
        region.q = Some(Spec {
            value: by_name(&region_q),
            span,
            label: "`<region q>`".into(),
        });
    }
    if let Some(span) = region_span[1] {
        region.qd = Some(Spec {
            value: by_name1(&region_qd),
            span,
            label: "`<region qd>`".into(),
        });
    }
    if let Some(span) = traj_span[0] {
        region.traj_q = Some(Spec {
            value: by_name(&traj[0]),
            span,
            label: "`<trajectory q>`".into(),
        });
    }
    for (k, slot) in [(1, &mut region.traj_qd), (2, &mut region.traj_qdd)] {
        if let Some(span) = traj_span[k] {
            let m: BTreeMap<usize, (f64, Span)> =
                traj[k].iter().map(|(&i, (v, s))| (i, (v[0], *s))).collect();
            let label = if k == 1 {
                "`<trajectory qd>`"
            } else {
                "`<trajectory qdd>`"
            };
            *slot = Some(Spec {
                value: by_name1(&m),
                span,
                label: label.into(),
            });
        }
    }
    Ok(())
}

/// `"lo hi"`, or (if `bound`) also `"b"` meaning `[-b, b]`.
fn interval_attr<E: Elem>(
    ctx: &Ctx,
    n: E,
    name: &str,
    bound: bool,
) -> Result<Option<[f64; 2]>, Diagnostic> {
    let Some(text) = n.attribute(name) else {
        return Ok(None);
    };
    let parts: Vec<&str> = text.split_whitespace().collect();
    let span = attr_span(n, name);
    let v = match parts.as_slice() {
        [b] if bound => {
            let b = parse_num(ctx, n, name, b)?;
            check_sign(ctx, b, span, name, false)?;
            [-b, b]
        }
        [lo, hi] => [parse_num(ctx, n, name, lo)?, parse_num(ctx, n, name, hi)?],
        _ => {
            let shape = if bound {
                "a bound `b` or an interval `lo hi`"
            } else {
                "an interval `lo hi`"
            };
            return Err(ctx
                .err(
                    span,
                    format!("`{name}` must be {shape}, found {} numbers", parts.len()),
                )
                .help(format!("write e.g. `{name}=\"-1.5 1.5\"`")));
        }
    };
    if v[0] >= v[1] && !(bound && parts.len() == 1) {
        return Err(ctx
            .err(
                span,
                format!("the interval [{}, {}] in `{name}` is empty", v[0], v[1]),
            )
            .help("write `lo hi` with lo < hi"));
    }
    Ok(Some(v))
}
