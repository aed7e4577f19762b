//! TOML overlays: a vendor URDF used without editing it. The overlay names the URDF
//! (`urdf = "…"`, relative to the overlay's folder) and says in TOML what the URDF's `<armgen>`
//! element could say (`[[mass]]`, `[[param]]`, `[[friction]]`, `[[armature]]`, `[[motor]]`,
//! `[[elasticity]]` with the element's attributes as keys), plus `[region]` as in the native
//! format, `lock` (joints frozen at a position), `[payload]` (an uncertain point mass at a link),
//! `gravity`, `control_period`, `control_velocity`, `control_delay` and `description`. Where the overlay and the URDF's `<armgen>`
//! both say something, the overlay wins. The format is documented in
//! `docs/description-format.md`.
//!
//! Both files are read with one [`Ctx`]: the overlay's spans are shifted past the URDF's text
//! ([`raw::SecondFile`]), so every diagnostic names the file, line and column it is about.

use toml::de::DeValue;

use super::raw::{self, Ctx, Limit, PerJoint, RawPayload, RawRegion, Span, Spec};
use super::toml_format::{
    array, as_table, finite, numbers, parse_document, parse_region, sp, string, type_name, Table,
    Val,
};
use super::urdf::{parse_urdf_overlaid, OvEntry, UrdfOverlay};
use super::UrdfOptions;
use crate::diag::Diagnostic;
use crate::model::Arm;

/// The top-level keys of an overlay.
pub const OVERLAY_KEYS: &[&str] = &[
    "urdf",
    "description",
    "gravity",
    "control_period",
    "control_velocity",
    "control_delay",
    "lock",
    "payload",
    "region",
    "mass",
    "param",
    "friction",
    "armature",
    "motor",
    "elasticity",
];

/// The `<armgen>` elements an overlay may write as `[[tag]]` tables (`<region>` and
/// `<trajectory>` are written as the native format's `[region]`, `<description>` as a string).
const ENTRY_TAGS: &[&str] = &[
    "mass",
    "param",
    "friction",
    "armature",
    "motor",
    "elasticity",
];

/// The attributes whose values are names (strings); every other attribute is a number.
const NAME_KEYS: &[&str] = &["link", "joint", "name"];

/// Whether TOML text is an overlay: a document with a top-level `urdf` key. Text that does not
/// parse is not (the native reader reports its syntax error).
pub fn is_overlay(source: &str) -> bool {
    source.len() <= super::MAX_TOML_BYTES
        && toml::de::DeTable::parse(source).is_ok_and(|d| d.get_ref().contains_key("urdf"))
}

/// The `urdf` value of an overlay: the path as written and its span. Errors are the overlay's.
pub fn urdf_path(label: &str, source: &str) -> Result<(String, (usize, usize)), Diagnostic> {
    let warnings = Default::default();
    let ctx = Ctx {
        file: label,
        src: source,
        warnings: &warnings,
        second: None,
    };
    let doc = parse_document(&ctx, source)?;
    let top = top_table(&doc);
    top.keys(&ctx, OVERLAY_KEYS)?;
    let v = top.require(&ctx, "urdf", URDF_HELP)?;
    let path = string(&ctx, v, "`urdf`", URDF_HELP)?;
    let span = sp(&v.span());
    let lower = path.to_ascii_lowercase();
    if lower.ends_with(".xacro") {
        return Err(ctx
            .err(
                span,
                format!("`urdf` names a xacro file (`{path}`), which is not read directly"),
            )
            .help("expand it first (`xacro arm.urdf.xacro > arm.urdf`) and name the `.urdf`"));
    }
    if !lower.ends_with(".urdf") {
        return Err(ctx
            .err(
                span,
                format!("`urdf` must name a `.urdf` file, found `{path}`"),
            )
            .help(URDF_HELP));
    }
    Ok((path.to_string(), span))
}

const URDF_HELP: &str =
    "write `urdf = \"robot.urdf\"`: the vendor's URDF, relative to this overlay's folder";

fn top_table<'a, 'i>(doc: &'a toml::Spanned<toml::de::DeTable<'i>>) -> Table<'a, 'i> {
    Table {
        t: doc.get_ref(),
        span: (0, 0),
        what: "the overlay's top level".to_string(),
    }
}

/// Parses an overlay (`label`, `source`) over the URDF it names (`urdf_label`, `urdf_source`,
/// already read). The arm's `source` is the overlay.
pub fn parse_overlay(
    label: &str,
    source: &str,
    urdf_label: &str,
    urdf_source: &str,
    opts: &UrdfOptions,
) -> Result<Arm, Diagnostic> {
    let warnings = Default::default();
    let ctx = Ctx {
        file: label,
        src: source,
        warnings: &warnings,
        second: None,
    };
    urdf_path(label, source)?;
    let doc = parse_document(&ctx, source)?;
    let top = top_table(&doc);
    // The overlay's spans go past the URDF's text (and one byte more, so that an error at the
    // URDF's very end stays in the URDF).
    let base = urdf_source.len() + 1;
    let shift = |s: Span| (s.0 + base, s.1 + base);

    let description = top
        .get("description")
        .map(|v| {
            string(&ctx, v, "`description`", "write `description = \"…\"`").map(str::to_string)
        })
        .transpose()?;
    let gravity = top
        .get("gravity")
        .map(|v| numbers::<3>(&ctx, v, "gravity", "[x, y, z]", Limit::GRAVITY))
        .transpose()?;
    let control_period = match top.get("control_period") {
        Some(v) => {
            let t = finite(&ctx, v, "`control_period`")?;
            Some(raw::check_period(&ctx, t, sp(&v.span()))?)
        }
        None => None,
    };
    let (control_velocity, control_delay) = super::toml_format::sampling_keys(&ctx, &top)?;

    let mut locks = Vec::new();
    if let Some(v) = top.get("lock") {
        let help = "write `lock = { finger_joint1 = 0.02, finger_joint2 = 0.02 }` (rad or m)";
        let t = as_table(&ctx, v, "`lock`".to_string(), help)?;
        let mut items: Vec<_> = t.t.iter().collect();
        items.sort_by_key(|(k, _)| k.span().start);
        for (k, v) in items {
            let name = k.get_ref().as_ref();
            let value = finite(&ctx, v, &format!("the lock value of joint `{name}`"))?;
            locks.push((
                name.to_string(),
                value,
                shift(sp(&k.span())),
                shift(sp(&v.span())),
            ));
        }
    }
    let lock_anchor = shift(if top.get("lock").is_some() {
        top.key_span("lock")
    } else {
        sp(&top.get("urdf").expect("checked by urdf_path").span())
    });

    let mut entries = Vec::new();
    for tag in ENTRY_TAGS {
        let Some(v) = top.get(tag) else { continue };
        let help = format!("write each entry as a `[[{tag}]]` table with the keys of `<{tag}>`");
        let tables: Vec<&Val> = match v.get_ref() {
            DeValue::Array(a) => a.iter().collect(),
            DeValue::Table(_) => vec![v],
            other => {
                return Err(ctx
                    .err(
                        sp(&v.span()),
                        format!(
                            "`{tag}` must be a table or an array of tables, found {}",
                            type_name(other)
                        ),
                    )
                    .help(help))
            }
        };
        for t in tables {
            entries.push(entry(&ctx, tag, t, &help, shift)?);
        }
    }

    let mut region = match top.get("region") {
        Some(v) => parse_region(&ctx, v)?,
        None => RawRegion::default(),
    };
    shift_region(&mut region, base);

    let payload = top
        .get("payload")
        .map(|v| parse_payload(&ctx, v))
        .transpose()?
        .map(|(link, link_span, mut p)| {
            p.span = shift(p.span);
            (link, shift(link_span), p)
        });

    let ov = UrdfOverlay {
        file: label,
        src: source,
        base,
        locks,
        lock_anchor,
        entries,
        region,
        gravity,
        control_period,
        control_velocity,
        control_delay,
        description,
        payload,
    };
    let mut arm = parse_urdf_overlaid(urdf_label, urdf_source, opts, Some(&ov))?;
    arm.source = label.to_string();
    Ok(arm)
}

/// One `[[tag]]` table as an `<armgen>` entry: names stay strings, numbers become their
/// shortest round-tripping decimal text (read back exactly by the element reader).
fn entry(
    ctx: &Ctx,
    tag: &str,
    v: &Val,
    help: &str,
    shift: impl Fn(Span) -> Span,
) -> Result<OvEntry, Diagnostic> {
    let t = as_table(ctx, v, format!("a `[[{tag}]]` entry"), help)?;
    let mut items: Vec<_> = t.t.iter().collect();
    items.sort_by_key(|(k, _)| k.span().start);
    let mut attrs = Vec::with_capacity(items.len());
    for (k, v) in items {
        let key = k.get_ref().as_ref();
        // A string where a number belongs is left to the element reader, after its check of the
        // keys: an unknown key is reported as such whatever its value.
        let text = match v.get_ref() {
            DeValue::String(s) if !NAME_KEYS.contains(&key) => s.to_string(),
            _ if NAME_KEYS.contains(&key) => string(
                ctx,
                v,
                &format!("`{key}` in `[[{tag}]]`"),
                &format!("write `{key} = \"…\"` (a name, or `\"*\"` for all)"),
            )?
            .to_string(),
            _ => format!("{:?}", finite(ctx, v, &format!("`{key}` in `[[{tag}]]`"))?),
        };
        attrs.push((
            key.to_string(),
            shift(sp(&k.span())),
            text,
            shift(sp(&v.span())),
        ));
    }
    Ok(OvEntry {
        tag: tag.to_string(),
        span: shift(t.span),
        attrs,
    })
}

fn shift_spec<T>(spec: &mut Option<Spec<T>>, base: usize) {
    let Some(s) = spec else { return };
    let sh = |x: &mut Span| *x = (x.0 + base, x.1 + base);
    sh(&mut s.span);
    match &mut s.value {
        PerJoint::All(_) => {}
        PerJoint::List(items) => items.iter_mut().for_each(|(_, x)| sh(x)),
        PerJoint::ByName(items) => items.iter_mut().for_each(|(_, x, _)| sh(x)),
    }
}

fn shift_region(r: &mut RawRegion, base: usize) {
    shift_spec(&mut r.q, base);
    shift_spec(&mut r.qd, base);
    shift_spec(&mut r.traj_q, base);
    shift_spec(&mut r.traj_qd, base);
    shift_spec(&mut r.traj_qdd, base);
}

const PAYLOAD_HELP: &str = "write `payload = { link = \"tool0\", mass = [0.0, 3.0], com = [[-0.05, 0.05], \
                            [-0.05, 0.05], [0.0, 0.1]] }` (kg; m in the link's frame; a number where known)";

/// A number, or `[min, max]` with min ≤ max; `what` names it.
fn range(ctx: &Ctx, v: &Val, what: &str, limit: Limit) -> Result<[f64; 2], Diagnostic> {
    let one = |v: &Val| -> Result<f64, Diagnostic> {
        limit.check(ctx, finite(ctx, v, what)?, sp(&v.span()), what)
    };
    match v.get_ref() {
        DeValue::Array(_) => {
            let a = array(ctx, v, what, PAYLOAD_HELP)?;
            if a.len() != 2 {
                return Err(ctx
                    .err(
                        sp(&v.span()),
                        format!(
                            "{what} must be a number or a range `[min, max]`, found {} entries",
                            a.len()
                        ),
                    )
                    .help(PAYLOAD_HELP));
            }
            let (lo, hi) = (one(&a[0])?, one(&a[1])?);
            if lo > hi {
                return Err(ctx
                    .err(
                        sp(&v.span()),
                        format!("the range [{lo}, {hi}] of {what} is empty"),
                    )
                    .help("write `[min, max]` with min ≤ max"));
            }
            Ok([lo, hi])
        }
        _ => {
            let x = one(v)?;
            Ok([x, x])
        }
    }
}

/// `[payload]`: the link name, its span, and the payload (spans not yet shifted).
fn parse_payload(ctx: &Ctx, v: &Val) -> Result<(String, Span, RawPayload), Diagnostic> {
    let t = as_table(ctx, v, "`[payload]`".to_string(), PAYLOAD_HELP)?;
    t.keys(ctx, &["link", "mass", "com", "nominal_mass", "nominal_com"])?;
    let lv = t.require(ctx, "link", PAYLOAD_HELP)?;
    let link = string(ctx, lv, "the payload's `link`", PAYLOAD_HELP)?.to_string();
    let mv = t.require(ctx, "mass", PAYLOAD_HELP)?;
    let mass = range(ctx, mv, "the payload's `mass`", Limit::MASS)?;
    if mass[0] < 0.0 || mass[1] <= 0.0 {
        return Err(ctx
            .err(
                sp(&mv.span()),
                format!(
                    "the payload's mass [{}, {}] kg is not physical: it must be ≥ 0 and its upper end > 0",
                    mass[0], mass[1]
                ),
            )
            .help("write the mass in kg, e.g. `mass = [0.0, 3.0]` (0: no payload) or `mass = 2.0`"));
    }
    let mut com = [[0.0; 2]; 3];
    if let Some(cv) = t.get("com") {
        let a = array(ctx, cv, "the payload's `com`", PAYLOAD_HELP)?;
        if a.len() != 3 {
            return Err(ctx
                .err(
                    sp(&cv.span()),
                    format!(
                        "the payload's `com` must have 3 entries (x, y, z), found {}",
                        a.len()
                    ),
                )
                .help(PAYLOAD_HELP));
        }
        for (k, (c, e)) in com.iter_mut().zip(a.iter()).enumerate() {
            let axis = ["x", "y", "z"][k];
            *c = range(
                ctx,
                e,
                &format!("the payload's `com` {axis}"),
                Limit::LENGTH,
            )?;
        }
    }
    let nominal_mass = match t.get("nominal_mass") {
        None => 0.5 * (mass[0] + mass[1]),
        Some(v) => {
            let m = finite(ctx, v, "`nominal_mass`")?;
            if m < mass[0] || m > mass[1] {
                return Err(ctx
                    .err(
                        sp(&v.span()),
                        format!(
                            "the payload's nominal mass {m} kg is outside its range [{}, {}] kg",
                            mass[0], mass[1]
                        ),
                    )
                    .help("write a `nominal_mass` within `mass`, or leave it out (the middle)"));
            }
            m
        }
    };
    let mut nominal_com = com.map(|[lo, hi]| 0.5 * (lo + hi));
    if let Some(v) = t.get("nominal_com") {
        nominal_com = numbers::<3>(ctx, v, "nominal_com", "[x, y, z]", Limit::LENGTH)?;
        for k in 0..3 {
            let [lo, hi] = com[k];
            if nominal_com[k] < lo || nominal_com[k] > hi {
                return Err(ctx
                    .err(
                        sp(&v.span()),
                        format!(
                            "the payload's nominal centre of mass has {} = {} m, outside its range [{lo}, {hi}] m",
                            ["x", "y", "z"][k],
                            nominal_com[k]
                        ),
                    )
                    .help("write a `nominal_com` inside the `com` box, or leave it out (the centre)"));
            }
        }
    }
    Ok((
        link,
        sp(&lv.span()),
        RawPayload {
            mass,
            com,
            nominal_mass,
            nominal_com,
            span: t.span,
        },
    ))
}
