//! Stage 5: typed reading of the merged, expanded tables into raw items (names not resolved,
//! expressions not parsed).

use crate::ast::{Pose, Provenance, SourceMap, Span, Track};
use crate::diag::Ctxt;

use crate::joints::{JointField, JointType};
use crate::laws::{Arg, EndsSyntax, Law};
use crate::limits::{exceeded, MAX_PARAMS};
use crate::parse::ModelHeader;
use crate::range::{read_range, Range};
use crate::read::{as_str, get, header_span, str_list, unknown_key, written, Section};
use crate::tree::{Key, Node, SStr, Table, Val};

#[derive(Clone, Debug)]
pub(crate) enum RawParamValue {
    Value(f64),
    Expr(SStr),
}

#[derive(Clone, Debug)]
pub(crate) struct RawParam {
    pub name: Key,
    pub value: RawParamValue,
    pub unit: String,
    pub unit_span: Span,
    pub provenance: Provenance,
    pub note: String,
    pub range: Option<Range>,
    /// `solve`: the expression the statics make zero by choosing this parameter.
    pub solve: Option<SStr>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) struct RawBody {
    pub name: SStr,
    pub mass: SStr,
    pub pitch_inertia: Option<SStr>,
    pub roll_inertia: Option<SStr>,
    pub dofs: Vec<(Pose, Span)>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) enum RawPointDef {
    OnBody {
        body: SStr,
        x: Option<SStr>,
        y: Option<SStr>,
        plus: Option<SStr>,
    },
    Expr(SStr),
}

#[derive(Clone, Debug)]
pub(crate) struct RawPoint {
    pub name: SStr,
    pub def: RawPointDef,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) struct RawJoint {
    pub name: SStr,
    pub ty: JointType,
    /// The fields given, in schema order.
    pub fields: Vec<(&'static JointField, SStr)>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) struct RawRoad {
    pub name: SStr,
    pub track: Track,
    pub offset: SStr,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) enum RawEnds {
    Between([SStr; 2]),
    Tire { wheel: SStr, road: SStr, axle: SStr },
}

#[derive(Clone, Debug)]
pub(crate) struct RawElement {
    pub name: SStr,
    pub law: Law,
    pub law_span: Span,
    pub ends: RawEnds,
    pub args: Vec<(Arg, SStr)>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub(crate) struct RawOutput {
    pub name: SStr,
    pub expr: SStr,
    pub unit: SStr,
    pub span: Span,
}

/// Everything read, before name resolution.
#[derive(Clone, Debug)]
pub(crate) struct RawSpec {
    pub name: SStr,
    pub doc: String,
    pub gravity: SStr,
    pub params: Vec<RawParam>,
    pub bodies: Vec<RawBody>,
    pub points: Vec<RawPoint>,
    pub joints: Vec<RawJoint>,
    pub roads: Vec<RawRoad>,
    pub elements: Vec<RawElement>,
    pub outputs: Vec<RawOutput>,
}

/// Rust keywords (strict and reserved), which no name may be: the generator turns names into
/// Rust identifiers.
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen",
];

/// True for a Rust keyword (which no name may be).
pub(crate) fn is_keyword(s: &str) -> bool {
    KEYWORDS.contains(&s)
}

fn is_ident(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && c.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Checks a name used in expressions: an identifier, not a keyword, not `t`.
fn check_name(cx: &mut Ctxt, name: &str, span: Span) {
    if !is_ident(name) {
        cx.error_help(
            span,
            format!("`{name}` is not a valid name"),
            Some("names are letters, digits and `_`, not starting with a digit".into()),
        );
    } else if KEYWORDS.contains(&name) {
        cx.error(
            span,
            format!("`{name}` is a Rust keyword and cannot be a name"),
        );
    } else if name == "t" {
        cx.error_help(
            span,
            "`t` is reserved for time",
            Some("choose another name".into()),
        );
    }
}

struct Reader<'a> {
    cx: &'a mut Ctxt,
    sources: &'a SourceMap,
}

impl Reader<'_> {
    /// A required string field.
    fn req(&mut self, t: &Table, key: &str, what: &str) -> Option<SStr> {
        match get(t, key) {
            Some((k, v)) => as_str(self.cx, k, v),
            None => {
                self.cx.error(
                    header_span(self.sources, t.span),
                    format!("missing field `{key}` in {what}"),
                );
                None
            }
        }
    }

    /// An optional string field; `Err` after a type error.
    fn opt(&mut self, t: &Table, key: &str) -> Result<Option<SStr>, ()> {
        match get(t, key) {
            Some((k, v)) => as_str(self.cx, k, v).map(Some).ok_or(()),
            None => Ok(None),
        }
    }

    fn check_keys(&mut self, t: &Table, allowed: &[&str], place: &str) {
        for (k, _) in &t.entries {
            if !allowed.contains(&k.name.as_str()) {
                unknown_key(self.cx, k, allowed, place);
            }
        }
    }

    /// The entry's name (checked) and how messages call the entry.
    fn name(&mut self, t: &Table, section: Section) -> (Option<SStr>, String) {
        let kind = section.key();
        let name = match get(t, "name") {
            Some((k, v)) => as_str(self.cx, k, v),
            None => {
                self.cx.error(
                    header_span(self.sources, t.span),
                    format!("missing field `name` in this [[{kind}]] entry"),
                );
                None
            }
        };
        if let Some(n) = &name {
            check_name(self.cx, &n.text, n.span);
        }
        let what = match &name {
            Some(n) => format!("{kind} `{}`", written(self.sources, n)),
            None => format!("this [[{kind}]] entry"),
        };
        (name, what)
    }
}

/// Reads the merged spec into raw items. `None` after any error.
pub(crate) fn read(
    cx: &mut Ctxt,
    sources: &SourceMap,
    model: &ModelHeader,
    params: &[(Key, Node)],
    entries: &[(Section, Table)],
) -> Option<RawSpec> {
    let errors = cx.count();
    let mut r = Reader { cx, sources };
    let name = model.name.clone();
    if let Some(n) = &name {
        check_model_name(r.cx, n);
    }
    let mut spec = RawSpec {
        name: name.unwrap_or_else(|| SStr {
            text: String::new(),
            span: Span {
                file: crate::ast::FileId(0),
                start: 0,
                end: 0,
            },
            base: None,
        }),
        doc: model
            .doc
            .as_ref()
            .map(|d| d.text.trim().to_string())
            .unwrap_or_default(),
        gravity: model.gravity.clone().unwrap_or_else(|| SStr {
            text: String::new(),
            span: Span {
                file: crate::ast::FileId(0),
                start: 0,
                end: 0,
            },
            base: None,
        }),
        params: Vec::new(),
        bodies: Vec::new(),
        points: Vec::new(),
        joints: Vec::new(),
        roads: Vec::new(),
        elements: Vec::new(),
        outputs: Vec::new(),
    };
    if let Some((key, _)) = params.get(MAX_PARAMS) {
        r.cx.error(key.span, exceeded("parameters", MAX_PARAMS));
    }
    for (key, node) in params.iter().take(MAX_PARAMS) {
        if let Some(p) = read_param(&mut r, key, node) {
            spec.params.push(p);
        }
    }
    for (section, t) in entries {
        match section {
            Section::Body => read_body(&mut r, t).map(|b| spec.bodies.push(b)),
            Section::Point => read_point(&mut r, t).map(|p| spec.points.push(p)),
            Section::Joint => read_joint(&mut r, t).map(|j| spec.joints.push(j)),
            Section::Road => read_road(&mut r, t).map(|x| spec.roads.push(x)),
            Section::Element => read_element(&mut r, t).map(|e| spec.elements.push(e)),
            Section::Output => read_output(&mut r, t).map(|o| spec.outputs.push(o)),
        };
    }
    (r.cx.count() == errors).then_some(spec)
}

fn check_model_name(cx: &mut Ctxt, n: &SStr) {
    let snake = n
        .text
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_lowercase() || c == '_')
        && n.text
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && n.text != "_";
    if !snake {
        cx.error_help(
            n.span,
            format!(
                "model name `{}` is not a snake_case Rust identifier",
                n.text
            ),
            Some("use lowercase letters, digits and `_`, e.g. \"quarter_car\"".into()),
        );
    } else if KEYWORDS.contains(&n.text.as_str()) {
        cx.error(n.span, format!("model name `{}` is a Rust keyword", n.text));
    }
}

const PARAM_KEYS: &[&str] = &["value", "expr", "unit", "source", "note", "range", "solve"];

fn read_param(r: &mut Reader, key: &Key, node: &Node) -> Option<RawParam> {
    let name = &key.name;
    check_name(r.cx, name, key.span);
    let Val::Table(t) = &node.val else {
        r.cx.error_help(
            node.span,
            format!("parameter `{name}` must be a table"),
            Some(
                "write `name = { value = ..., unit = \"..\", source = \"..\", note = \"..\" }`"
                    .into(),
            ),
        );
        return None;
    };
    let errors = r.cx.count();
    let place = format!("parameter `{name}`");
    r.check_keys(t, PARAM_KEYS, &place);
    let value = match (get(t, "value"), get(t, "expr")) {
        (Some((vk, _)), Some(_)) => {
            r.cx.error(
                vk.span,
                format!("parameter `{name}` has both `value` and `expr`; give one"),
            );
            None
        }
        (None, None) => {
            r.cx.error_help(
                key.span,
                format!("parameter `{name}` has neither `value` nor `expr`"),
                Some("give `value = <number>` or `expr = \"<expression>\"`".into()),
            );
            None
        }
        (Some((_, v)), None) => match &v.val {
            Val::Int(i, _) => Some(RawParamValue::Value(*i as f64)),
            Val::Float(f, _) if f.is_finite() => Some(RawParamValue::Value(*f)),
            Val::Float(f, _) => {
                r.cx.error(
                    v.span,
                    format!("parameter `{name}` has a non-finite value {f}"),
                );
                None
            }
            other => {
                r.cx.error_help(
                    v.span,
                    format!(
                        "`value` of parameter `{name}` must be a number, found {}",
                        other.kind_name()
                    ),
                    Some("use `expr = \"...\"` for an expression".into()),
                );
                None
            }
        },
        (None, Some((ek, ev))) => as_str(r.cx, ek, ev).map(RawParamValue::Expr),
    };
    let unit = text_field(r, t, "unit", key, name, true);
    let note = text_field(r, t, "note", key, name, false).map(|n| n.text);
    let provenance = match (get(t, "source"), &value) {
        (None, Some(RawParamValue::Expr(_))) => Some(Provenance::Derived),
        (None, _) => {
            r.cx.error_help(
                key.span,
                format!("parameter `{name}` has no `source`"),
                Some("add `source = \"paper\"`, \"typical\" or \"assumed\"".into()),
            );
            None
        }
        (Some((sk, sv)), _) => {
            let s = as_str(r.cx, sk, sv)?;
            let p = match s.text.as_str() {
                "paper" => Some(Provenance::Paper),
                "typical" => Some(Provenance::Typical),
                "assumed" => Some(Provenance::Assumed),
                "derived" => Some(Provenance::Derived),
                other => {
                    r.cx.error_help(
                        s.span,
                        format!("unknown source `{other}` for parameter `{name}`"),
                        Some("the sources are paper, typical, assumed and derived".into()),
                    );
                    None
                }
            };
            if matches!(value, Some(RawParamValue::Expr(_)))
                && p.is_some_and(|p| p != Provenance::Derived)
            {
                r.cx.error_help(
                    s.span,
                    format!("parameter `{name}` is an expression, so its source must be `derived`, not `{}`", s.text),
                    Some("remove `source`: an `expr` parameter is always derived".into()),
                );
            }
            p
        }
    };
    let range = match (get(t, "range"), &value, &unit) {
        (Some((_, rn)), Some(v), Some(u)) => {
            let literal = match v {
                RawParamValue::Value(x) => Some(*x),
                RawParamValue::Expr(_) => None,
            };
            read_range(r.cx, name, &u.text, rn, literal)
        }
        _ => None,
    };
    let solve = match (get(t, "solve"), &value) {
        (Some((sk, sv)), Some(RawParamValue::Value(_))) => as_str(r.cx, sk, sv),
        (Some((sk, _)), Some(RawParamValue::Expr(_))) => {
            r.cx.error_help(
                sk.span,
                format!("parameter `{name}` is an expression, so the statics cannot solve for it"),
                Some("`solve` needs a `value`, the starting value of the static solve".into()),
            );
            None
        }
        _ => None,
    };
    // A solved parameter's `range` is where the statics must put it (checked when the
    // model is generated, `vdyn_codegen::check`), not an interval to perturb.
    if r.cx.count() != errors {
        return None;
    }
    let span = Span {
        file: key.span.file,
        start: key.span.start,
        end: node.span.end.max(key.span.end),
    };
    Some(RawParam {
        solve,
        range,
        name: key.clone(),
        value: value?,
        unit_span: unit.as_ref()?.span,
        unit: unit?.text,
        provenance: provenance?,
        note: note?,
        span,
    })
}

/// `unit` (may be empty) or `note` (must not be) of a parameter, trimmed.
fn text_field(
    r: &mut Reader,
    t: &Table,
    field: &str,
    key: &Key,
    name: &str,
    empty_ok: bool,
) -> Option<SStr> {
    match get(t, field) {
        None => {
            r.cx.error(key.span, format!("parameter `{name}` has no `{field}`"));
            None
        }
        Some((k, v)) => {
            let s = as_str(r.cx, k, v)?;
            if !empty_ok && s.text.trim().is_empty() {
                r.cx.error(s.span, format!("parameter `{name}` has an empty `{field}`"));
                return None;
            }
            Some(SStr {
                text: s.text.trim().to_string(),
                ..s
            })
        }
    }
}

const BODY_KEYS: &[&str] = &["name", "mass", "pitch_inertia", "roll_inertia", "dofs"];

fn read_body(r: &mut Reader, t: &Table) -> Option<RawBody> {
    let errors = r.cx.count();
    let (name, what) = r.name(t, Section::Body);
    r.check_keys(t, BODY_KEYS, &what);
    let mass = r.req(t, "mass", &what);
    let pitch_inertia = r.opt(t, "pitch_inertia").ok()?;
    let roll_inertia = r.opt(t, "roll_inertia").ok()?;
    let mut dofs = Vec::new();
    match get(t, "dofs") {
        None => r.cx.error_help(
            header_span(r.sources, t.span),
            format!("missing field `dofs` in {what}"),
            Some("list its coordinates, e.g. dofs = [\"z\", \"pitch\"], or dofs = [] for a body a joint positions".into()),
        ),
        Some((k, v)) => {
            for s in str_list(r.cx, k, v).unwrap_or_default() {
                let pose = match s.text.as_str() {
                    "z" => Pose::Z,
                    "pitch" => Pose::Pitch,
                    "roll" => Pose::Roll,
                    other => {
                        r.cx.error_help(s.span, format!("unknown coordinate `{other}`"), Some("a body's dofs are chosen from \"z\", \"pitch\" and \"roll\"".into()));
                        continue;
                    }
                };
                if dofs.iter().any(|(p, _)| *p == pose) {
                    r.cx.error(s.span, format!("coordinate `{}` is listed twice", s.text));
                }
                dofs.push((pose, s.span));
            }
        }
    }
    if r.cx.count() != errors {
        return None;
    }
    Some(RawBody {
        name: name?,
        mass: mass?,
        pitch_inertia,
        roll_inertia,
        dofs,
        span: t.span,
    })
}

const POINT_KEYS: &[&str] = &["name", "body", "x", "y", "plus", "z"];

fn read_point(r: &mut Reader, t: &Table) -> Option<RawPoint> {
    let errors = r.cx.count();
    let (name, what) = r.name(t, Section::Point);
    r.check_keys(t, POINT_KEYS, &what);
    let body = r.opt(t, "body").ok()?;
    let z = r.opt(t, "z").ok()?;
    let x = r.opt(t, "x").ok()?;
    let y = r.opt(t, "y").ok()?;
    let plus = r.opt(t, "plus").ok()?;
    let def = match (body, z) {
        (Some(body), None) => Some(RawPointDef::OnBody { body, x, y, plus }),
        (None, Some(z)) => {
            for key in ["x", "y", "plus"] {
                if let Some((k, _)) = get(t, key) {
                    r.cx.error_help(
                        k.span,
                        format!("`{key}` is only for points on a body"),
                        Some("a point given by `z` is just that expression".into()),
                    );
                }
            }
            Some(RawPointDef::Expr(z))
        }
        (Some(_), Some(z)) => {
            r.cx.error_help(
                z.span,
                format!("{what} has both `body` and `z`"),
                Some(
                    "a point is either on a body (`body`, `x`, `y`, `plus`) or an expression (`z`)"
                        .into(),
                ),
            );
            None
        }
        (None, None) => {
            r.cx.error_help(
                header_span(r.sources, t.span),
                format!("{what} needs `body` or `z`"),
                Some(
                    "a point is either on a body (`body`, `x`, `y`, `plus`) or an expression (`z`)"
                        .into(),
                ),
            );
            None
        }
    };
    if r.cx.count() != errors {
        return None;
    }
    Some(RawPoint {
        name: name?,
        def: def?,
        span: t.span,
    })
}

fn read_joint(r: &mut Reader, t: &Table) -> Option<RawJoint> {
    let errors = r.cx.count();
    let (name, what) = r.name(t, Section::Joint);
    let kind = r.req(t, "kind", &what)?;
    let Some(ty) = JointType::from_name(&kind.text) else {
        let names: Vec<&str> = JointType::ALL.iter().map(|k| k.name()).collect();
        let help = crate::diag::did_you_mean(&kind.text, names.iter().copied())
            .unwrap_or_else(|| format!("the joint kinds are {}", names.join(", ")));
        r.cx.error_help(
            kind.span,
            format!("unknown joint kind `{}`", kind.text),
            Some(help),
        );
        return None;
    };
    let schema = ty.schema();
    let keys: Vec<&str> = ["name", "kind"]
        .into_iter()
        .chain(schema.fields.iter().map(|f| f.key))
        .collect();
    r.check_keys(t, &keys, &format!("a {} joint", schema.name));
    let mut fields = Vec::new();
    for f in schema.fields {
        let value = if f.required {
            r.req(t, f.key, &what)
        } else {
            r.opt(t, f.key).ok()?
        };
        if let Some(v) = value {
            fields.push((f, v));
        }
    }
    if r.cx.count() != errors {
        return None;
    }
    Some(RawJoint {
        name: name?,
        ty,
        fields,
        span: t.span,
    })
}

const ROAD_KEYS: &[&str] = &["name", "track", "offset"];

fn read_road(r: &mut Reader, t: &Table) -> Option<RawRoad> {
    let errors = r.cx.count();
    let (name, what) = r.name(t, Section::Road);
    r.check_keys(t, ROAD_KEYS, &what);
    let track = r
        .req(t, "track", &what)
        .and_then(|s| match s.text.as_str() {
            "left" => Some(Track::Left),
            "right" => Some(Track::Right),
            other => {
                r.cx.error_help(
                    s.span,
                    format!("unknown track `{other}`"),
                    Some("a road's track is \"left\" or \"right\"".into()),
                );
                None
            }
        });
    let offset = r.req(t, "offset", &what);
    if r.cx.count() != errors {
        return None;
    }
    Some(RawRoad {
        name: name?,
        track: track?,
        offset: offset?,
        span: t.span,
    })
}

const ELEMENT_KEYS: &[&str] = &["name", "law", "between", "wheel", "road", "axle"];
const TIRE_KEYS: &[&str] = &["wheel", "road", "axle"];

fn read_element(r: &mut Reader, t: &Table) -> Option<RawElement> {
    let errors = r.cx.count();
    let (name, what) = r.name(t, Section::Element);
    let law_s = r.req(t, "law", &what)?;
    let Some(law) = Law::from_name(&law_s.text) else {
        let names: Vec<&str> = Law::ALL.iter().map(|l| l.name()).collect();
        let help = crate::diag::did_you_mean(&law_s.text, names.iter().copied())
            .unwrap_or_else(|| format!("the laws are: {}", names.join(", ")));
        r.cx.error_help(
            law_s.span,
            format!("unknown law `{}`", law_s.text),
            Some(help),
        );
        return None;
    };
    let schema = law.schema();
    let ends = match schema.ends {
        EndsSyntax::Between => {
            for key in TIRE_KEYS {
                if let Some((k, _)) = get(t, key) {
                    r.cx.error_help(
                        k.span,
                        format!("`{key}` is only for tires"),
                        Some(format!(
                            "a `{}` element takes `between = [\"<end>\", \"<end>\"]`",
                            schema.name
                        )),
                    );
                }
            }
            match get(t, "between") {
                None => {
                    r.cx.error(
                        header_span(r.sources, t.span),
                        format!("missing field `between` in {what}"),
                    );
                    None
                }
                Some((k, v)) => match str_list(r.cx, k, v) {
                    Some(list) if list.len() == 2 => {
                        Some(RawEnds::Between([list[0].clone(), list[1].clone()]))
                    }
                    Some(list) => {
                        r.cx.error(
                            v.span,
                            format!("`between` must list exactly two ends, found {}", list.len()),
                        );
                        None
                    }
                    None => None,
                },
            }
        }
        EndsSyntax::Tire => {
            if let Some((k, _)) = get(t, "between") {
                r.cx.error_help(
                    k.span,
                    "a tire does not take `between`",
                    Some(
                        "give `wheel = \"<point>\"`, `road = \"<road>\"` and `axle = \"<name>\"`"
                            .into(),
                    ),
                );
            }
            let wheel = r.req(t, "wheel", &what);
            let road = r.req(t, "road", &what);
            let axle = r.req(t, "axle", &what);
            match (wheel, road, axle) {
                (Some(wheel), Some(road), Some(axle)) => Some(RawEnds::Tire { wheel, road, axle }),
                _ => None,
            }
        }
    };
    let mut args = Vec::new();
    let all: Vec<&str> = schema.args.iter().map(|a| a.key).collect();
    for (k, v) in &t.entries {
        if ELEMENT_KEYS.contains(&k.name.as_str()) {
            continue;
        }
        let Some(arg) = law.arg(&k.name) else {
            let known: Vec<&str> = all.iter().chain(ELEMENT_KEYS).copied().collect();
            let help = crate::diag::did_you_mean(&k.name, known.iter().copied())
                .unwrap_or_else(|| format!("law `{}` takes: {}", schema.name, all.join(", ")));
            r.cx.error_help(
                k.span,
                format!("unknown argument `{}` for law `{}`", k.name, schema.name),
                Some(help),
            );
            continue;
        };
        if let Some(s) = as_str(r.cx, k, v) {
            args.push((arg, s));
        }
    }
    for a in schema.args.iter().filter(|a| a.required) {
        if get(t, a.key).is_none() {
            r.cx.error(
                law_s.span,
                format!(
                    "law `{}` needs argument `{}`, missing in {what}",
                    schema.name, a.key
                ),
            );
        }
    }
    if let Some(group) = schema.together() {
        let keys = group.map(Arg::key);
        let given: Vec<&&str> = keys.iter().filter(|g| get(t, g).is_some()).collect();
        if !given.is_empty() && given.len() != keys.len() {
            let missing: Vec<String> = keys
                .iter()
                .filter(|g| get(t, g).is_none())
                .map(|g| format!("`{g}`"))
                .collect();
            let first = get(t, given[0]).map_or(law_s.span, |(k, _)| k.span);
            r.cx.error_help(
                first,
                format!(
                    "arguments {} of law `{}` go together: missing {}",
                    keys.iter()
                        .map(|g| format!("`{g}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    schema.name,
                    missing.join(", ")
                ),
                Some("give all of them or none".into()),
            );
        }
    }
    if r.cx.count() != errors {
        return None;
    }
    Some(RawElement {
        name: name?,
        law,
        law_span: law_s.span,
        ends: ends?,
        args,
        span: t.span,
    })
}

const OUTPUT_KEYS: &[&str] = &["name", "expr", "unit"];

fn read_output(r: &mut Reader, t: &Table) -> Option<RawOutput> {
    let errors = r.cx.count();
    let (name, what) = r.name(t, Section::Output);
    r.check_keys(t, OUTPUT_KEYS, &what);
    let expr = r.req(t, "expr", &what);
    let unit = r.req(t, "unit", &what);
    if r.cx.count() != errors {
        return None;
    }
    Some(RawOutput {
        name: name?,
        expr: expr?,
        unit: unit?,
        span: t.span,
    })
}
