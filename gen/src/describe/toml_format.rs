//! The native TOML description format (see `docs/description-format.md`).
//!
//! The document is parsed into `toml::de::DeTable` (every key and value keeps its byte span) and
//! walked by hand, so that every error points at the offending key or value and says what is
//! allowed.

use toml::de::{DeArray, DeTable, DeValue};
use toml::Spanned;

use super::raw::{
    self, check_inertia, check_mass, check_sign, check_uq, closest, Ctx, Limit, PerJoint, RawArm,
    RawInertial, RawKind, RawLink, RawRegion, Span, Spec, StdUq, Uq,
};
use super::{MAX_LINKS, MAX_TOML_BYTES};
use crate::diag::Diagnostic;
use crate::model::{Arm, Elasticity, Motor, Pose, INERTIAL_NAMES};

pub(super) type Val<'i> = Spanned<DeValue<'i>>;

pub(super) fn sp(s: &std::ops::Range<usize>) -> Span {
    (s.start, s.end)
}

pub(super) fn type_name(v: &DeValue) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// A table being read, with what to call it in messages.
pub(super) struct Table<'a, 'i> {
    pub t: &'a DeTable<'i>,
    pub span: Span,
    pub what: String,
}

impl<'a, 'i> Table<'a, 'i> {
    /// Refuses keys outside `allowed` (the first one in the file).
    pub fn keys(&self, ctx: &Ctx, allowed: &[&str]) -> Result<(), Diagnostic> {
        let first = self
            .t
            .iter()
            .map(|(k, _)| k)
            .filter(|k| !allowed.contains(&k.get_ref().as_ref()))
            .min_by_key(|k| k.span().start);
        if let Some(k) = first {
            let name = k.get_ref().as_ref();
            let list: Vec<String> = allowed.iter().map(|a| format!("`{a}`")).collect();
            let mut help = format!("allowed keys: {}", list.join(", "));
            if let Some(c) = closest(name, allowed.iter().copied()) {
                help = format!("did you mean `{c}`? {help}");
            }
            return Err(ctx
                .err(
                    sp(&k.span()),
                    format!("unknown key `{name}` in {}", self.what),
                )
                .help(help));
        }
        Ok(())
    }

    pub fn get(&self, key: &str) -> Option<&'a Val<'i>> {
        self.t.get(key)
    }

    pub fn key_span(&self, key: &str) -> Span {
        self.t
            .get_key_value(key)
            .map_or(self.span, |(k, _)| sp(&k.span()))
    }

    pub fn require(&self, ctx: &Ctx, key: &str, help: &str) -> Result<&'a Val<'i>, Diagnostic> {
        self.get(key).ok_or_else(|| {
            ctx.err(self.span, format!("{} has no `{key}`", self.what))
                .help(help.to_string())
        })
    }
}

pub(super) fn as_table<'a, 'i>(
    ctx: &Ctx,
    v: &'a Val<'i>,
    what: String,
    help: &str,
) -> Result<Table<'a, 'i>, Diagnostic> {
    match v.get_ref() {
        DeValue::Table(t) => Ok(Table {
            t,
            span: sp(&v.span()),
            what,
        }),
        other => Err(ctx
            .err(
                sp(&v.span()),
                format!("{what} must be a table, found {}", type_name(other)),
            )
            .help(help.to_string())),
    }
}

/// A finite number, checked against [`Limit::ANY`].
pub(super) fn num(ctx: &Ctx, v: &Val, what: &str) -> Result<f64, Diagnostic> {
    Limit::ANY.check(ctx, finite(ctx, v, what)?, sp(&v.span()), what)
}

/// A finite number, not yet checked against a limit (the caller checks a tighter one).
pub(super) fn finite(ctx: &Ctx, v: &Val, what: &str) -> Result<f64, Diagnostic> {
    let span = sp(&v.span());
    let value = match v.get_ref() {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .ok()
            .map(|i| i as f64),
        DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
        other => {
            return Err(ctx
                .err(
                    span,
                    format!("{what} must be a number, found {}", type_name(other)),
                )
                .help("write a number in SI units, e.g. `1.5`"))
        }
    };
    match value {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(ctx
            .err(
                span,
                format!(
                    "{what} is not a finite number (`{}`)",
                    &ctx.src[span.0..span.1]
                ),
            )
            .help("write a finite number in SI units; `nan` and `inf` are not allowed")),
    }
}

/// `control_velocity` and `control_delay` of a top-level table (native format and overlay), each
/// `None` when not given.
pub(super) fn sampling_keys(
    ctx: &Ctx,
    top: &Table,
) -> Result<(Option<crate::model::Velocity>, Option<bool>), Diagnostic> {
    let velocity = match top.get("control_velocity") {
        Some(v) => {
            let s = string(
                ctx,
                v,
                "`control_velocity`",
                "write `control_velocity = \"measured\"` or `\"difference\"`",
            )?;
            Some(raw::check_velocity(ctx, s, sp(&v.span()))?)
        }
        None => None,
    };
    let delay = match top.get("control_delay") {
        Some(v) => {
            let d = finite(ctx, v, "`control_delay`")?;
            Some(raw::check_delay(ctx, d, sp(&v.span()))?)
        }
        None => None,
    };
    Ok((velocity, delay))
}

pub(super) fn string<'a>(
    ctx: &Ctx,
    v: &'a Val,
    what: &str,
    help: &str,
) -> Result<&'a str, Diagnostic> {
    match v.get_ref() {
        DeValue::String(s) => Ok(s.as_ref()),
        other => Err(ctx
            .err(
                sp(&v.span()),
                format!("{what} must be a string, found {}", type_name(other)),
            )
            .help(help.to_string())),
    }
}

pub(super) fn array<'a, 'i>(
    ctx: &Ctx,
    v: &'a Val<'i>,
    what: &str,
    help: &str,
) -> Result<&'a DeArray<'i>, Diagnostic> {
    match v.get_ref() {
        DeValue::Array(a) => Ok(a),
        other => Err(ctx
            .err(
                sp(&v.span()),
                format!("{what} must be an array, found {}", type_name(other)),
            )
            .help(help.to_string())),
    }
}

pub(super) fn numbers<const N: usize>(
    ctx: &Ctx,
    v: &Val,
    what: &str,
    shape: &str,
    limit: Limit,
) -> Result<[f64; N], Diagnostic> {
    let help = format!("write {N} numbers: `{what} = {shape}`");
    let a = array(ctx, v, &format!("`{what}`"), &help)?;
    if a.len() != N {
        return Err(ctx
            .err(
                sp(&v.span()),
                format!("`{what}` must have {N} entries {shape}, found {}", a.len()),
            )
            .help(help));
    }
    let mut out = [0.0; N];
    for (o, e) in out.iter_mut().zip(a.iter()) {
        let entry = format!("an entry of `{what}`");
        *o = limit.check(ctx, finite(ctx, e, &entry)?, sp(&e.span()), &entry)?;
    }
    Ok(out)
}

fn opt_num(ctx: &Ctx, t: &Table, key: &str, default: f64, limit: Limit) -> Result<f64, Diagnostic> {
    t.get(key).map_or(Ok(default), |v| {
        let what = format!("`{key}`");
        limit.check(ctx, finite(ctx, v, &what)?, sp(&v.span()), &what)
    })
}

/// A known number, or `{ nominal, min, max }`. Returns the value and the spans of nominal, min, max.
fn uq(ctx: &Ctx, v: &Val, key: &str) -> Result<(Uq, [Span; 3]), Diagnostic> {
    let span = sp(&v.span());
    match v.get_ref() {
        DeValue::Table(_) => {
            let t = as_table(ctx, v, format!("`{key}`"), "")?;
            t.keys(ctx, &["nominal", "min", "max"])?;
            let help = format!("an uncertain value is written `{key} = {{ nominal = 1.0, min = 0.5, max = 1.5 }}`");
            let n = t.require(ctx, "nominal", &help)?;
            let lo = t.require(ctx, "min", &help)?;
            let hi = t.require(ctx, "max", &help)?;
            let nominal = finite(ctx, n, "`nominal`")?;
            let min = finite(ctx, lo, "`min`")?;
            let max = finite(ctx, hi, "`max`")?;
            Ok((Uq { nominal, range: Some((min, max)), span }, [sp(&n.span()), sp(&lo.span()), sp(&hi.span())]))
        }
        DeValue::Integer(_) | DeValue::Float(_) => {
            let nominal = finite(ctx, v, &format!("`{key}`"))?;
            Ok((Uq { nominal, range: None, span }, [span; 3]))
        }
        other => Err(ctx
            .err(span, format!("`{key}` must be a number or a table `{{ nominal, min, max }}`, found {}", type_name(other)))
            .help(format!("write `{key} = 1.0` (known) or `{key} = {{ nominal = 1.0, min = 0.5, max = 1.5 }}` (uncertain)"))),
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Convention {
    Dh,
    Mdh,
    Origin,
}

const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "gravity",
    "control_period",
    "control_velocity",
    "control_delay",
    "kinematics",
    "link",
    "region",
];
const LINK_KEYS: &[&str] = &[
    "name",
    "joint",
    "type",
    "parent",
    "dh",
    "mdh",
    "origin",
    "axis",
    "limits",
    "mass",
    "com",
    "inertia",
    "uncertain",
    "friction",
    "armature",
    "motor",
    "elasticity",
];

/// Parses a TOML document (a description or an overlay), refusing one longer than
/// [`MAX_TOML_BYTES`] before parsing.
pub(super) fn parse_document<'i>(
    ctx: &Ctx,
    source: &'i str,
) -> Result<Spanned<DeTable<'i>>, Diagnostic> {
    if source.len() > MAX_TOML_BYTES {
        let at = source.floor_char_boundary(MAX_TOML_BYTES);
        return Err(ctx
            .err(
                (at, at),
                format!(
                    "the description is too long ({} bytes, the limit is {MAX_TOML_BYTES}); it is refused before parsing",
                    source.len()
                ),
            )
            .help(format!(
                "arm descriptions are small (a {MAX_LINKS}-link arm needs well under 200 kB); remove what is not a description"
            )));
    }
    DeTable::parse(source).map_err(|e| {
        let span = e.span().map_or((0, 0), |s| sp(&s));
        ctx.err(span, format!("invalid TOML: {}", e.message().trim()))
            .help("fix the TOML syntax; see docs/description-format.md for the format")
    })
}

/// Parses a TOML arm description.
pub fn parse_toml(file_label: &str, source: &str) -> Result<Arm, Diagnostic> {
    let warnings = std::cell::RefCell::new(Vec::new());
    let ctx = Ctx {
        file: file_label,
        src: source,
        warnings: &warnings,
        second: None,
    };
    let doc = parse_document(&ctx, source)?;
    let top = Table {
        t: doc.get_ref(),
        span: (0, 0),
        what: "the top level".to_string(),
    };
    top.keys(&ctx, TOP_KEYS)?;

    let name = string(
        &ctx,
        top.require(&ctx, "name", "start the file with `name = \"my_arm\"`")?,
        "`name`",
        "write `name = \"my_arm\"`",
    )?
    .to_string();
    let description = match top.get("description") {
        Some(v) => string(&ctx, v, "`description`", "write `description = \"…\"`")?.to_string(),
        None => String::new(),
    };
    let gravity = numbers::<3>(
        &ctx,
        top.require(
            &ctx,
            "gravity",
            "write e.g. `gravity = [0.0, 0.0, -9.81]` (m/s², base coordinates), or `[0, 0, 0]`",
        )?,
        "gravity",
        "[x, y, z]",
        Limit::GRAVITY,
    )?;
    let control_period = match top.get("control_period") {
        Some(v) => {
            let t = finite(&ctx, v, "`control_period`")?;
            Some(raw::check_period(&ctx, t, sp(&v.span()))?)
        }
        None => None,
    };
    let (velocity, delay) = sampling_keys(&ctx, &top)?;
    let sampling = crate::model::Sampling {
        velocity: velocity.unwrap_or_default(),
        delay: delay.unwrap_or(false),
    };
    let kin_help = "write `kinematics = \"dh\"` (standard Denavit–Hartenberg), `\"mdh\"` (modified DH, Craig) or \
                    `\"origin\"` (URDF-style `origin` + `axis`)";
    let kin_v = top.require(&ctx, "kinematics", kin_help)?;
    let conv = match string(&ctx, kin_v, "`kinematics`", kin_help)? {
        "dh" => Convention::Dh,
        "mdh" => Convention::Mdh,
        "origin" => Convention::Origin,
        other => {
            let mut help = kin_help.to_string();
            if let Some(c) = closest(other, ["dh", "mdh", "origin"]) {
                help = format!("did you mean `{c}`? {help}");
            }
            return Err(ctx
                .err(
                    sp(&kin_v.span()),
                    format!("unknown kinematics convention `{other}`"),
                )
                .help(help));
        }
    };

    let link_help = "describe each link in a `[[link]]` table";
    let links_v = top.require(&ctx, "link", link_help)?;
    let links_a = match links_v.get_ref() {
        DeValue::Array(a) => a,
        other => {
            return Err(ctx
                .err(
                    sp(&links_v.span()),
                    format!(
                        "`link` must be an array of tables, found {}",
                        type_name(other)
                    ),
                )
                .help("write each link as `[[link]]` (double brackets)"))
        }
    };
    if links_a.is_empty() {
        return Err(ctx
            .err(sp(&links_v.span()), "the arm has no links")
            .help(link_help));
    }
    if links_a.len() > MAX_LINKS {
        return Err(raw::too_many_links(
            &ctx,
            sp(&links_a[MAX_LINKS].span()),
            links_a.len(),
        ));
    }
    let mut links: Vec<RawLink> = Vec::with_capacity(links_a.len());
    for (i, v) in links_a.iter().enumerate() {
        let prev = links.last().map(|l: &RawLink| l.name.clone());
        let link = parse_link(&ctx, v, i, conv, prev)?;
        links.push(link);
        raw::check_size(&ctx, &links)?;
    }

    let region = match top.get("region") {
        Some(v) => parse_region(&ctx, v)?,
        None => RawRegion::default(),
    };
    let span = links.first().map_or((0, 0), |l| l.span);
    let arm = RawArm {
        name,
        description,
        gravity,
        control_period,
        sampling,
        links,
        region,
        span,
    };
    raw::build(&ctx, arm, file_label)
}

fn parse_link(
    ctx: &Ctx,
    v: &Val,
    index: usize,
    conv: Convention,
    prev: Option<String>,
) -> Result<RawLink, Diagnostic> {
    let t = as_table(
        ctx,
        v,
        "a `[[link]]` table".to_string(),
        "write each link as a `[[link]]` table",
    )?;
    let span = t.span;
    let t = match t.get("name").map(|n| n.get_ref()) {
        Some(DeValue::String(n)) => Table {
            what: format!("link `{n}`"),
            ..t
        },
        _ => t,
    };
    t.keys(ctx, LINK_KEYS)?;
    let name_v = t.require(ctx, "name", "give the link a name: `name = \"upper_arm\"`")?;
    let name = string(
        ctx,
        name_v,
        "the link `name`",
        "write `name = \"upper_arm\"`",
    )?
    .to_string();
    let name_span = sp(&name_v.span());
    if name == "base" {
        return Err(ctx
            .err(
                name_span,
                "the link name `base` is reserved for the fixed base",
            )
            .help("choose another name; `parent = \"base\"` attaches a link to the base"));
    }
    if name.trim().is_empty() {
        return Err(ctx
            .err(name_span, "the link name is empty")
            .help("write `name = \"upper_arm\"`"));
    }
    let what = format!("link `{name}`");

    let (joint_name, joint_span) = match t.get("joint") {
        Some(j) => (
            string(ctx, j, "`joint`", "write `joint = \"shoulder\"`")?.to_string(),
            sp(&j.span()),
        ),
        None => (format!("joint{}", index + 1), name_span),
    };
    let kind_help = "joint types are `revolute`, `continuous` (revolute without limits), `prismatic` and `fixed`";
    let kind = match t.get("type") {
        None => RawKind::Revolute,
        Some(k) => match string(ctx, k, "`type`", kind_help)? {
            "revolute" => RawKind::Revolute,
            "continuous" => RawKind::Continuous,
            "prismatic" => RawKind::Prismatic,
            "fixed" => RawKind::Fixed,
            s @ ("floating" | "planar") => {
                return Err(ctx
                    .err(sp(&k.span()), format!("`{s}` joints are not supported"))
                    .help(format!(
                        "armgen models arms fixed to the ground; {kind_help}"
                    )))
            }
            other => {
                let mut help = kind_help.to_string();
                if let Some(c) = closest(other, ["revolute", "continuous", "prismatic", "fixed"]) {
                    help = format!("did you mean `{c}`? {help}");
                }
                return Err(ctx
                    .err(sp(&k.span()), format!("unknown joint type `{other}`"))
                    .help(help));
            }
        },
    };
    let parent = match t.get("parent") {
        Some(p) => {
            let s = string(
                ctx,
                p,
                "`parent`",
                "write the parent link's name, or `parent = \"base\"`",
            )?;
            (s != "base").then(|| (s.to_string(), sp(&p.span())))
        }
        None => prev.map(|p| (p, span)),
    };

    // Kinematics.
    let (conv_key, others) = match conv {
        Convention::Dh => ("dh", ["mdh", "origin"]),
        Convention::Mdh => ("mdh", ["dh", "origin"]),
        Convention::Origin => ("origin", ["dh", "mdh"]),
    };
    for o in others {
        if t.get(o).is_some() {
            return Err(ctx
                .err(t.key_span(o), format!("{what} has a `{o}` table, but the arm uses `kinematics = \"{conv_key}\"`"))
                .help(format!(
                    "all links use the arm's convention: write `{conv_key} = {{ … }}` or change `kinematics`"
                )));
        }
    }
    if conv != Convention::Origin && t.get("axis").is_some() {
        return Err(ctx
            .err(
                t.key_span("axis"),
                format!("{what} has an `axis`, but DH joints always move about their z axis"),
            )
            .help("remove `axis`, or use `kinematics = \"origin\"`"));
    }
    let (pre, axis, post, offset) = match conv {
        Convention::Dh | Convention::Mdh => {
            let shape = if conv == Convention::Dh {
                "`dh = { a = 0.5, alpha = 0.0, d = 0.0, theta = 0.0 }`"
            } else {
                "`mdh = { a = 0.5, alpha = 0.0, d = 0.0, theta = 0.0 }`"
            };
            let dv = t.get(conv_key).ok_or_else(|| {
                ctx.err(span, format!("{what} has no `{conv_key}` table, which `kinematics = \"{conv_key}\"` needs"))
                    .help(format!("write {shape} (m and rad; missing entries are 0)"))
            })?;
            let d = as_table(ctx, dv, format!("`{conv_key}`"), &format!("write {shape}"))?;
            d.keys(ctx, &["a", "alpha", "d", "theta"])?;
            let a = opt_num(ctx, &d, "a", 0.0, Limit::LENGTH)?;
            let alpha = opt_num(ctx, &d, "alpha", 0.0, Limit::ANY)?;
            let dd = opt_num(ctx, &d, "d", 0.0, Limit::LENGTH)?;
            let theta = opt_num(ctx, &d, "theta", 0.0, Limit::ANY)?;
            let z = [0.0, 0.0, 1.0];
            let tz = raw::translation_z(dd);
            let rz = Pose::rot_z(theta);
            let txa = raw::translation_x(a).compose(&Pose::rot_x(alpha));
            let rxa = Pose::rot_x(alpha).compose(&raw::translation_x(a));
            match (conv, kind) {
                (Convention::Dh, RawKind::Prismatic) => (rz, z, txa, dd),
                (Convention::Dh, RawKind::Fixed) => {
                    (rz.compose(&tz).compose(&txa), z, Pose::IDENTITY, 0.0)
                }
                (Convention::Dh, _) => (tz, z, txa, theta),
                (_, RawKind::Prismatic) => (rxa.compose(&rz), z, Pose::IDENTITY, dd),
                (_, RawKind::Fixed) => (rxa.compose(&rz).compose(&tz), z, Pose::IDENTITY, 0.0),
                (_, _) => (rxa.compose(&tz), z, Pose::IDENTITY, theta),
            }
        }
        Convention::Origin => {
            let pre = match t.get("origin") {
                None => Pose::IDENTITY,
                Some(o) => {
                    let ot = as_table(
                        ctx,
                        o,
                        "`origin`".to_string(),
                        "write `origin = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, 0.0] }`",
                    )?;
                    ot.keys(ctx, &["xyz", "rpy"])?;
                    let xyz = ot.get("xyz").map_or(Ok([0.0; 3]), |v| {
                        numbers::<3>(ctx, v, "xyz", "[x, y, z]", Limit::LENGTH)
                    })?;
                    let rpy = ot.get("rpy").map_or(Ok([0.0; 3]), |v| {
                        numbers::<3>(ctx, v, "rpy", "[roll, pitch, yaw]", Limit::ANY)
                    })?;
                    Pose::from_xyz_rpy(xyz, rpy)
                }
            };
            let axis = match t.get("axis") {
                None => [0.0, 0.0, 1.0],
                Some(a) => {
                    let v = numbers::<3>(ctx, a, "axis", "[x, y, z]", Limit::ANY)?;
                    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if n < 1e-9 {
                        return Err(ctx
                            .err(sp(&a.span()), format!("the joint axis of {what} is zero"))
                            .help("give a non-zero direction, e.g. `axis = [0.0, 0.0, 1.0]`; it is normalised"));
                    }
                    [v[0] / n, v[1] / n, v[2] / n]
                }
            };
            (pre, axis, Pose::IDENTITY, 0.0)
        }
    };

    // Limits.
    let (mut limits, mut velocity, mut effort) = (None, None, None);
    if let Some(lv) = t.get("limits") {
        if kind == RawKind::Fixed {
            return Err(ctx
                .err(
                    t.key_span("limits"),
                    format!("{what} has a fixed joint, which has no `limits`"),
                )
                .help("remove `limits`"));
        }
        let lt = as_table(
            ctx,
            lv,
            "`limits`".to_string(),
            "write `limits = { lower = -3.14, upper = 3.14, velocity = 2.0, effort = 50.0 }`",
        )?;
        lt.keys(ctx, &["lower", "upper", "velocity", "effort"])?;
        match (lt.get("lower"), lt.get("upper")) {
            (None, None) => {}
            (Some(lo), Some(hi)) => {
                if kind == RawKind::Continuous {
                    return Err(ctx
                        .err(sp(&lo.span()), format!("{what} has a continuous joint, which has no `lower`/`upper` limits"))
                        .help("remove `lower` and `upper`, or make the joint `revolute`"));
                }
                let limit = if kind == RawKind::Prismatic {
                    Limit::LENGTH
                } else {
                    Limit::ANY
                };
                let l = limit.check(ctx, finite(ctx, lo, "`lower`")?, sp(&lo.span()), "`lower`")?;
                let u = limit.check(ctx, finite(ctx, hi, "`upper`")?, sp(&hi.span()), "`upper`")?;
                if l >= u {
                    return Err(ctx
                        .err(sp(&lo.span()), format!("the `lower` limit ({l}) of {what} is not below its `upper` limit ({u})"))
                        .help("write `lower` < `upper`"));
                }
                limits = Some([l, u]);
            }
            (Some(x), None) | (None, Some(x)) => {
                return Err(ctx
                    .err(
                        sp(&x.span()),
                        format!("{what} has only one of `lower` and `upper`"),
                    )
                    .help("give both position limits, or neither"));
            }
        }
        if let Some(v) = lt.get("velocity") {
            let x = num(ctx, v, "`velocity`")?;
            check_sign(ctx, x, sp(&v.span()), "velocity", true)?;
            velocity = Some(x);
        }
        if let Some(v) = lt.get("effort") {
            let x = num(ctx, v, "`effort`")?;
            check_sign(ctx, x, sp(&v.span()), "effort", true)?;
            effort = Some(x);
        }
    }

    // Inertials.
    let mass_v = t.require(
        ctx,
        "mass",
        "give the link's mass in kg: `mass = 1.5`, or `mass = { nominal = 1.5, min = 1.0, max = 2.0 }` if uncertain",
    )?;
    let (mass, mass_spans) = uq(ctx, mass_v, "mass")?;
    check_mass(ctx, &mass, &format!("mass of {what}"), mass_spans)?;
    Limit::MASS.check_uq(ctx, &mass, mass_spans, &format!("the mass of {what}"))?;
    let com = t.get("com").map_or(Ok([0.0; 3]), |v| {
        numbers::<3>(ctx, v, "com", "[x, y, z]", Limit::LENGTH)
    })?;
    let inertia_c = match t.get("inertia") {
        None => None,
        Some(iv) => match iv.get_ref() {
            DeValue::String(s) if s == "point" => None,
            DeValue::Table(_) => {
                let it = as_table(ctx, iv, "`inertia`".to_string(), "")?;
                it.keys(ctx, &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])?;
                let h = "write `inertia = { ixx = 0.1, iyy = 0.1, izz = 0.05 }` (kg·m² about the CoM; `ixy`, `ixz`, \
                         `iyz` default to 0)";
                let g = |k: &str| -> Result<f64, Diagnostic> { num(ctx, it.require(ctx, k, h)?, &format!("`{k}`")) };
                let (ixx, iyy, izz) = (g("ixx")?, g("iyy")?, g("izz")?);
                let ixy = opt_num(ctx, &it, "ixy", 0.0, Limit::ANY)?;
                let ixz = opt_num(ctx, &it, "ixz", 0.0, Limit::ANY)?;
                let iyz = opt_num(ctx, &it, "iyz", 0.0, Limit::ANY)?;
                check_inertia(ctx, &name, [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], sp(&iv.span()))?
            }
            other => {
                return Err(ctx
                    .err(sp(&iv.span()), format!("`inertia` must be a table or `\"point\"`, found {}", type_name(other)))
                    .help("write `inertia = { ixx = 0.1, iyy = 0.1, izz = 0.05 }` or `inertia = \"point\"`"))
            }
        },
    };
    let mut uncertain = Vec::new();
    if let Some(uv) = t.get("uncertain") {
        let ut = as_table(
            ctx,
            uv,
            "`uncertain`".to_string(),
            "write `uncertain = { izz = { min = 0.01, max = 0.02 } }`",
        )?;
        ut.keys(ctx, &INERTIAL_NAMES)?;
        let mut entries: Vec<_> = ut.t.iter().collect();
        entries.sort_by_key(|(k, _)| k.span().start);
        for (k, v) in entries {
            let key = k.get_ref().as_ref();
            let which = INERTIAL_NAMES
                .iter()
                .position(|n| *n == key)
                .expect("checked keys");
            if which == 0 && mass.range.is_some() {
                return Err(ctx
                    .err(sp(&k.span()), format!("{what} has an uncertain `mass` table and also `uncertain.m`"))
                    .help("declare the mass uncertain once: either `mass = { nominal, min, max }` or `uncertain.m`"));
            }
            let e = as_table(
                ctx,
                v,
                format!("`uncertain.{key}`"),
                &format!("write `{key} = {{ nominal = 0.1, min = 0.05, max = 0.2 }}` (`nominal` is optional)"),
            )?;
            e.keys(ctx, &["nominal", "min", "max"])?;
            let h = format!("write `{key} = {{ min = 0.05, max = 0.2 }}`; `nominal` defaults to the computed value");
            let min = finite(ctx, e.require(ctx, "min", &h)?, "`min`")?;
            let max = finite(ctx, e.require(ctx, "max", &h)?, "`max`")?;
            let nominal = e
                .get("nominal")
                .map(|n| finite(ctx, n, "`nominal`"))
                .transpose()?;
            {
                let spans = [
                    e.get("nominal").map_or(sp(&k.span()), |n| sp(&n.span())),
                    e.get("min").map_or(sp(&k.span()), |n| sp(&n.span())),
                    e.get("max").map_or(sp(&k.span()), |n| sp(&n.span())),
                ];
                let uq = Uq {
                    nominal: nominal.unwrap_or(min),
                    range: Some((min, max)),
                    span: spans[0],
                };
                let limit = if which == 0 { Limit::MASS } else { Limit::ANY };
                limit.check_uq(ctx, &uq, spans, &format!("`uncertain.{key}` of {what}"))?;
            }
            uncertain.push(StdUq {
                which,
                nominal,
                min,
                max,
                span: sp(&k.span()),
                nominal_span: e.get("nominal").map_or(sp(&k.span()), |n| sp(&n.span())),
            });
        }
    }

    // Friction and actuators.
    let (mut viscous, mut coulomb) = (None, None);
    if let Some(fv) = t.get("friction") {
        let ft = as_table(
            ctx,
            fv,
            "`friction`".to_string(),
            "write `friction = { viscous = 0.1, coulomb = 0.2 }`",
        )?;
        ft.keys(ctx, &["viscous", "coulomb"])?;
        for (key, slot) in [("viscous", &mut viscous), ("coulomb", &mut coulomb)] {
            if let Some(v) = ft.get(key) {
                let (u, spans) = uq(ctx, v, key)?;
                check_uq(ctx, &u, &format!("{key} friction of {what}"), false, spans)?;
                Limit::ANY.check_uq(ctx, &u, spans, &format!("the {key} friction of {what}"))?;
                *slot = Some(u);
            }
        }
    }
    let armature = match t.get("armature") {
        None => None,
        Some(v) => {
            let (u, spans) = uq(ctx, v, "armature")?;
            check_uq(ctx, &u, &format!("armature of {what}"), false, spans)?;
            Limit::ANY.check_uq(ctx, &u, spans, &format!("the armature of {what}"))?;
            Some(u)
        }
    };
    let motor = match t.get("motor") {
        None => None,
        Some(mv) => {
            let h = "write `motor = { inductance = 25e-3, resistance = 5.0, back_emf = 0.9, torque_constant = 0.9 }` \
                     (H, Ω, V·s/rad, N·m/A; `gear_ratio` defaults to 1)";
            let mt = as_table(ctx, mv, "`motor`".to_string(), h)?;
            mt.keys(
                ctx,
                &[
                    "inductance",
                    "resistance",
                    "back_emf",
                    "torque_constant",
                    "gear_ratio",
                ],
            )?;
            let g = |k: &str, default: Option<f64>| -> Result<f64, Diagnostic> {
                let v = match (mt.get(k), default) {
                    (Some(v), _) => v,
                    (None, Some(d)) => return Ok(d),
                    (None, None) => mt.require(ctx, k, h)?,
                };
                let x = num(ctx, v, &format!("`{k}`"))?;
                check_sign(ctx, x, sp(&v.span()), k, true)?;
                Ok(x)
            };
            Some((
                Motor {
                    inductance: g("inductance", None)?,
                    resistance: g("resistance", None)?,
                    back_emf: g("back_emf", None)?,
                    torque_constant: g("torque_constant", None)?,
                    gear_ratio: g("gear_ratio", Some(1.0))?,
                },
                t.key_span("motor"),
            ))
        }
    };
    let elasticity = match t.get("elasticity") {
        None => None,
        Some(ev) => {
            let h = "write `elasticity = { stiffness = 100.0, rotor_inertia = 1.0, damping = 0.5 }` (N·m/rad, kg·m², \
                     N·m·s/rad)";
            let et = as_table(ctx, ev, "`elasticity`".to_string(), h)?;
            et.keys(ctx, &["stiffness", "rotor_inertia", "damping"])?;
            let g = |k: &str, strict: bool| -> Result<f64, Diagnostic> {
                let v = et.require(ctx, k, h)?;
                let x = num(ctx, v, &format!("`{k}`"))?;
                check_sign(ctx, x, sp(&v.span()), k, strict)?;
                Ok(x)
            };
            Some((
                Elasticity {
                    stiffness: g("stiffness", true)?,
                    rotor_inertia: g("rotor_inertia", true)?,
                    damping: g("damping", false)?,
                },
                t.key_span("elasticity"),
            ))
        }
    };

    Ok(RawLink {
        name,
        name_span,
        joint_name,
        joint_span,
        kind,
        parent,
        pre,
        axis,
        post,
        offset,
        limits,
        velocity,
        effort,
        inertial: Some(RawInertial {
            mass,
            com,
            inertia_c,
            uncertain,
        }),
        viscous,
        coulomb,
        armature,
        motor,
        elasticity,
        payload: None,
        span,
    })
}

pub(super) fn parse_region(ctx: &Ctx, v: &Val) -> Result<RawRegion, Diagnostic> {
    let t = as_table(
        ctx,
        v,
        "`[region]`".to_string(),
        "write `[region]` with `q`, `qd` and `[region.trajectory]`",
    )?;
    t.keys(ctx, &["q", "qd", "trajectory"])?;
    let mut r = RawRegion::default();
    if let Some(q) = t.get("q") {
        r.q = Some(per_joint(ctx, q, "`[region] q`", Entry::Interval)?);
    }
    if let Some(qd) = t.get("qd") {
        r.qd = Some(per_joint(ctx, qd, "`[region] qd`", Entry::Positive)?);
    }
    if let Some(tv) = t.get("trajectory") {
        let tt = as_table(
            ctx,
            tv,
            "`[region.trajectory]`".to_string(),
            "write `[region.trajectory]` with `q`, `qd`, `qdd` bounds",
        )?;
        tt.keys(ctx, &["q", "qd", "qdd"])?;
        if let Some(q) = tt.get("q") {
            r.traj_q = Some(per_joint(ctx, q, "`[region.trajectory] q`", Entry::Bound)?);
        }
        if let Some(qd) = tt.get("qd") {
            r.traj_qd = Some(per_joint(
                ctx,
                qd,
                "`[region.trajectory] qd`",
                Entry::NonNegative,
            )?);
        }
        if let Some(qdd) = tt.get("qdd") {
            r.traj_qdd = Some(per_joint(
                ctx,
                qdd,
                "`[region.trajectory] qdd`",
                Entry::NonNegative,
            )?);
        }
    }
    Ok(r)
}

/// What one per-joint entry looks like.
#[derive(Clone, Copy, PartialEq)]
enum Entry {
    /// `[lo, hi]` with lo < hi.
    Interval,
    /// `b` (meaning `[-b, b]`) or `[lo, hi]`.
    Bound,
    /// A number > 0.
    Positive,
    /// A number ≥ 0.
    NonNegative,
}

trait FromEntry: Sized + Clone {
    fn read(ctx: &Ctx, v: &Val, kind: Entry, label: &str) -> Result<Self, Diagnostic>;
}

impl FromEntry for f64 {
    fn read(ctx: &Ctx, v: &Val, kind: Entry, label: &str) -> Result<f64, Diagnostic> {
        let x = num(ctx, v, &format!("an entry of {label}"))?;
        let strict = kind == Entry::Positive;
        if (strict && x <= 0.0) || x < 0.0 {
            let need = if strict { "> 0" } else { "≥ 0" };
            return Err(ctx
                .err(
                    sp(&v.span()),
                    format!("the bounds in {label} must be {need}, found {x}"),
                )
                .help("bounds are magnitudes: |q̇| ≤ qd, |q̈| ≤ qdd (rad/s, rad/s² or m/s, m/s²)"));
        }
        Ok(x)
    }
}

impl FromEntry for [f64; 2] {
    fn read(ctx: &Ctx, v: &Val, kind: Entry, label: &str) -> Result<[f64; 2], Diagnostic> {
        if kind == Entry::Bound && matches!(v.get_ref(), DeValue::Integer(_) | DeValue::Float(_)) {
            let b = f64::read(ctx, v, Entry::NonNegative, label)?;
            return Ok([-b, b]);
        }
        let shape = if kind == Entry::Bound {
            "a bound `1.0` (meaning ±1.0) or an interval `[lo, hi]`"
        } else {
            "an interval `[lo, hi]`"
        };
        let a = array(
            ctx,
            v,
            &format!("each entry of {label}"),
            &format!("write {shape}"),
        )?;
        if a.len() != 2 {
            return Err(ctx
                .err(
                    sp(&v.span()),
                    format!(
                        "each entry of {label} must be {shape}, found {} numbers",
                        a.len()
                    ),
                )
                .help(format!("write {shape}")));
        }
        let lo = num(ctx, &a[0], &format!("the lower end in {label}"))?;
        let hi = num(ctx, &a[1], &format!("the upper end in {label}"))?;
        if lo >= hi {
            return Err(ctx
                .err(
                    sp(&v.span()),
                    format!("the interval [{lo}, {hi}] in {label} is empty"),
                )
                .help("write `[lo, hi]` with lo < hi"));
        }
        Ok([lo, hi])
    }
}

/// One value for all joints, an array in joint order, or a table keyed by joint name.
fn per_joint<T: FromEntry>(
    ctx: &Ctx,
    v: &Val,
    label: &str,
    kind: Entry,
) -> Result<Spec<T>, Diagnostic> {
    let span = sp(&v.span());
    let value = match v.get_ref() {
        DeValue::Table(t) => {
            let mut entries: Vec<_> = t.iter().collect();
            entries.sort_by_key(|(k, _)| k.span().start);
            let mut out = Vec::with_capacity(entries.len());
            for (k, e) in entries {
                out.push((k.get_ref().to_string(), sp(&k.span()), T::read(ctx, e, kind, label)?));
            }
            PerJoint::ByName(out)
        }
        DeValue::Array(a) => {
            let flat_pair = kind == Entry::Interval
                && a.len() == 2
                && a.iter().all(|e| matches!(e.get_ref(), DeValue::Integer(_) | DeValue::Float(_)));
            if flat_pair {
                PerJoint::All(T::read(ctx, v, kind, label)?)
            } else {
                let mut out = Vec::with_capacity(a.len());
                for e in a.iter() {
                    out.push((T::read(ctx, e, kind, label)?, sp(&e.span())));
                }
                PerJoint::List(out)
            }
        }
        _ if kind != Entry::Interval => PerJoint::All(T::read(ctx, v, kind, label)?),
        other => {
            return Err(ctx
                .err(span, format!("{label} must be an array of intervals, found {}", type_name(other)))
                .help("write `q = [[-3.14, 3.14], [-2.0, 2.0]]` (one per moving joint) or `q = { joint1 = [-1.0, 1.0] }`"))
        }
    };
    Ok(Spec {
        value,
        span,
        label: label.to_string(),
    })
}
