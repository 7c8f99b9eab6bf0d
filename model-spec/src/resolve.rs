//! Stage 6: name resolution. Builds the one namespace of params, bodies, points, joints, roads
//! and elements (outputs have their own), orders the parameters topologically, parses every
//! expression with names resolved to [`Ref`]s, and rejects cyclic point definitions.

use std::cell::Cell;
use std::collections::{HashMap, HashSet};

use crate::ast::*;
use crate::diag::{did_you_mean, Ctxt};
use crate::expr::{self, Name, NameError};
use crate::items::*;
use crate::joints::{self, FieldRole, Fields, JointType, Resolved};
use crate::laws::Law;
use crate::limits::{exceeded, MAX_KINEMATIC_DEPTH};
use crate::tree::SStr;

/// "did you mean" suggestions are searched for this many unknown names at most, so that a
/// spec with thousands of unknown names stays linear.
const MAX_SUGGESTIONS: usize = 100;

/// Where an expression is, which decides the names it may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ctx {
    /// Parameters only (parameter expressions, masses, offsets, law arguments, ...).
    Params,
    /// Point heights and element ends: parameters, points, poses, hinge angles, roads, `t`.
    Kinematic,
    /// Outputs: anything, and `rate()`/`accel()`.
    Output,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Param,
    Body,
    Point,
    Joint,
    Road,
    Element,
}

impl Kind {
    fn article(self) -> &'static str {
        match self {
            Kind::Param => "a parameter",
            Kind::Body => "a body",
            Kind::Point => "a point",
            Kind::Joint => "a joint",
            Kind::Road => "a road channel",
            Kind::Element => "an element",
        }
    }

    fn noun(self) -> &'static str {
        &self.article()[self.article().find(' ').map_or(0, |i| i + 1)..]
    }

    fn allowed(self, ctx: Ctx) -> bool {
        match ctx {
            Ctx::Params => self == Kind::Param,
            Ctx::Kinematic => self != Kind::Element,
            Ctx::Output => true,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Entity {
    kind: Kind,
    index: usize,
    span: Span,
}

/// The namespace, and what lookups need to know about joints and elements.
struct Names {
    map: HashMap<String, Entity>,
    /// Joint kinds by joint index.
    joint_kinds: Vec<JointType>,
    /// Laws by element index.
    element_laws: Vec<Law>,
    /// Suggestions searched so far (see [`MAX_SUGGESTIONS`]).
    suggestions: Cell<usize>,
}

/// Resolves everything; `None` after any error.
pub(crate) fn resolve(cx: &mut Ctxt, sources: &SourceMap, raw: &RawSpec) -> Option<Spec> {
    let errors = cx.count();
    let mut names = Names {
        map: HashMap::new(),
        joint_kinds: Vec::new(),
        element_laws: Vec::new(),
        suggestions: Cell::new(0),
    };

    for (i, p) in raw.params.iter().enumerate() {
        names.define(cx, sources, &p.name.name, p.name.span, Kind::Param, i);
    }
    for (i, b) in raw.bodies.iter().enumerate() {
        names.define(cx, sources, &b.name.text, b.name.span, Kind::Body, i);
    }
    for (i, p) in raw.points.iter().enumerate() {
        names.define(cx, sources, &p.name.text, p.name.span, Kind::Point, i);
    }
    for (i, j) in raw.joints.iter().enumerate() {
        names.define(cx, sources, &j.name.text, j.name.span, Kind::Joint, i);
        names.joint_kinds.push(j.ty);
    }
    for (i, r) in raw.roads.iter().enumerate() {
        names.define(cx, sources, &r.name.text, r.name.span, Kind::Road, i);
    }
    for (i, e) in raw.elements.iter().enumerate() {
        names.define(cx, sources, &e.name.text, e.name.span, Kind::Element, i);
        names.element_laws.push(e.law);
    }

    // Parameter indices are positions in the topological order.
    let (params, order) = order_params(cx, &names, raw);
    for (final_idx, &spec_idx) in order.iter().enumerate() {
        if let Some(e) = names.map.get_mut(&raw.params[spec_idx].name.name) {
            if e.kind == Kind::Param && e.index == spec_idx {
                e.index = final_idx;
            }
        }
    }
    let mut params = params;
    for (final_idx, &spec_idx) in order.iter().enumerate() {
        if let Some(s) = &raw.params[spec_idx].solve {
            params[final_idx].solve = Some(names.expr(cx, s, Ctx::Kinematic));
        }
    }
    let gravity = names
        .item(cx, &raw.gravity, Kind::Param, "the gravity parameter")
        .unwrap_or(0);
    let bodies = raw.bodies.iter().map(|b| names.body(cx, b)).collect();
    let points: Vec<Point> = raw.points.iter().map(|p| names.point(cx, p)).collect();
    let joints: Vec<Joint> = raw.joints.iter().map(|j| names.joint(cx, j)).collect();
    let roads = raw
        .roads
        .iter()
        .map(|r| Road {
            name: r.name.text.clone(),
            track: r.track,
            offset: names.expr(cx, &r.offset, Ctx::Params),
            span: r.span,
        })
        .collect();
    let elements = raw.elements.iter().map(|e| names.element(cx, e)).collect();

    let mut outputs: Vec<Output> = Vec::new();
    let mut output_names: HashMap<&str, Span> = HashMap::new();
    for o in &raw.outputs {
        match output_names.get(o.name.text.as_str()) {
            Some(first) => cx.error(
                o.name.span,
                format!(
                    "duplicate output name `{}`: first defined at {}",
                    o.name.text,
                    sources.location(*first)
                ),
            ),
            None => {
                output_names.insert(&o.name.text, o.name.span);
            }
        }
        outputs.push(Output {
            name: o.name.text.clone(),
            expr: names.expr(cx, &o.expr, Ctx::Output),
            unit: o.unit.text.clone(),
            unit_span: o.unit.span,
            span: o.span,
        });
    }

    // On names that did not resolve (index 0 stands in) the structure is not the spec's: a
    // cycle found there would be a follow-on error.
    if cx.count() == errors {
        check_kinematics(cx, raw, &points, &joints);
    }
    if cx.count() != errors {
        return None;
    }
    Some(Spec {
        name: raw.name.text.clone(),
        doc: raw.doc.clone(),
        params,
        bodies,
        points,
        joints,
        roads,
        elements,
        outputs,
        gravity,
        sources: sources.clone(),
        warnings: Vec::new(),
    })
}

/// Parses the parameter expressions and orders the parameters so that each derived one follows
/// the ones it uses (depth-first, otherwise spec order). Returns them, with references
/// renumbered to the new order, and the order (spec indices).
fn order_params(cx: &mut Ctxt, names: &Names, raw: &RawSpec) -> (Vec<Param>, Vec<usize>) {
    let mut parsed: Vec<Param> = raw
        .params
        .iter()
        .map(|p| Param {
            name: p.name.name.clone(),
            value: match &p.value {
                RawParamValue::Value(v) => ParamValue::Value(*v),
                RawParamValue::Expr(s) => ParamValue::Derived(names.expr(cx, s, Ctx::Params)),
            },
            unit: p.unit.clone(),
            unit_span: p.unit_span,
            provenance: p.provenance,
            note: p.note.clone(),
            range: p.range,
            solve: None,
            span: p.span,
        })
        .collect();
    let deps: Vec<Vec<usize>> = parsed
        .iter()
        .map(|p| match &p.value {
            ParamValue::Derived(e) => e
                .node
                .refs()
                .into_iter()
                .filter_map(|r| if let Ref::Param(i) = r { Some(i) } else { None })
                .collect(),
            ParamValue::Value(_) => Vec::new(),
        })
        .collect();

    let n = parsed.len();
    let mut reported: HashSet<Vec<usize>> = HashSet::new();
    let order = topological_order(&deps, &mut |cycle: &[usize]| {
        let mut key = cycle.to_vec();
        key.sort_unstable();
        if !reported.insert(key) {
            return;
        }
        let first = cycle[0];
        let path: Vec<&str> = cycle
            .iter()
            .chain([&first])
            .map(|&i| parsed[i].name.as_str())
            .collect();
        let span = match &parsed[first].value {
            ParamValue::Derived(e) => e.span,
            ParamValue::Value(_) => parsed[first].span,
        };
        cx.error(
            span,
            format!("parameters form a cycle: {}", path.join(" -> ")),
        );
    });
    let mut pos = vec![0; n];
    for (final_idx, &spec_idx) in order.iter().enumerate() {
        pos[spec_idx] = final_idx;
    }
    for p in &mut parsed {
        if let ParamValue::Derived(e) = &mut p.value {
            e.node.map_refs(&mut |r| match r {
                Ref::Param(i) => Ref::Param(pos[i]),
                r => r,
            });
        }
    }
    let mut slots: Vec<Option<Param>> = parsed.into_iter().map(Some).collect();
    let params = order
        .iter()
        .map(|&i| slots[i].take().expect("each param once"))
        .collect();
    (params, order)
}

/// Depth-first post-order of every node (roots in index order, each node after its
/// dependencies); calls `on_cycle` with the members of each cycle met. Iterative: a chain of
/// dependencies may be as long as the spec.
fn topological_order(deps: &[Vec<usize>], on_cycle: &mut dyn FnMut(&[usize])) -> Vec<usize> {
    const NEW: usize = usize::MAX;
    const DONE: usize = usize::MAX - 1;
    let n = deps.len();
    // NEW, DONE, or the node's position on the stack.
    let mut state = vec![NEW; n];
    let mut order = Vec::with_capacity(n);
    // (node, index of its next dependency)
    let mut stack: Vec<(usize, usize)> = Vec::new();
    let mut path: Vec<usize> = Vec::new();
    for root in 0..n {
        if state[root] != NEW {
            continue;
        }
        state[root] = 0;
        stack.push((root, 0));
        path.push(root);
        while let Some((v, next)) = stack.last_mut() {
            let v = *v;
            match deps[v].get(*next) {
                Some(&d) => {
                    *next += 1;
                    match state.get(d).copied() {
                        Some(NEW) => {
                            state[d] = stack.len();
                            stack.push((d, 0));
                            path.push(d);
                        }
                        Some(DONE) | None => {}
                        Some(at) => on_cycle(&path[at..]),
                    }
                }
                None => {
                    state[v] = DONE;
                    order.push(v);
                    stack.pop();
                    path.pop();
                }
            }
        }
    }
    order
}

impl Names {
    fn define(
        &mut self,
        cx: &mut Ctxt,
        sources: &SourceMap,
        name: &str,
        span: Span,
        kind: Kind,
        index: usize,
    ) {
        if let Some(first) = self.map.get(name) {
            let help = (first.kind != kind).then(|| {
                format!("names are shared by parameters, bodies, points, joints, roads and elements; the first `{name}` is {}", first.kind.article())
            });
            cx.error_help(
                span,
                format!(
                    "duplicate name `{name}`: first defined at {}",
                    sources.location(first.span)
                ),
                help,
            );
            return;
        }
        self.map
            .insert(name.to_string(), Entity { kind, index, span });
    }

    /// "did you mean" among `candidates`, while the budget lasts.
    fn suggest<'a>(&self, name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
        let used = self.suggestions.get();
        if used >= MAX_SUGGESTIONS {
            return None;
        }
        self.suggestions.set(used + 1);
        did_you_mean(name, sorted(candidates))
    }

    /// A name that must denote an item of `kind` (a body, a point, ...).
    fn item(&self, cx: &mut Ctxt, s: &SStr, kind: Kind, role: &str) -> Option<usize> {
        match self.map.get(&s.text) {
            Some(e) if e.kind == kind => Some(e.index),
            Some(e) => {
                cx.error(
                    s.span,
                    format!(
                        "{role} must be {}, but `{}` is {}",
                        kind.article(),
                        s.text,
                        e.kind.article()
                    ),
                );
                None
            }
            None => {
                let cands = self
                    .map
                    .iter()
                    .filter(|(_, e)| e.kind == kind)
                    .map(|(n, _)| n.as_str());
                let help = self.suggest(&s.text, cands);
                cx.error_help(
                    s.span,
                    format!("unknown {} `{}`", kind.noun(), s.text),
                    help,
                );
                None
            }
        }
    }

    fn expr(&self, cx: &mut Ctxt, s: &SStr, ctx: Ctx) -> Expr {
        let rules = expr::Rules {
            derivatives: ctx == Ctx::Output,
            differentiated: ctx == Ctx::Kinematic,
        };
        let res = expr::parse(&s.text, rules, &mut |n: &Name| self.lookup(n, ctx));
        let node = match res {
            Ok(node) => node,
            Err(errs) => {
                for e in errs {
                    cx.error_help(s.sub_span(e.start, e.end), e.message, e.help);
                }
                ExprNode::Num(f64::NAN)
            }
        };
        Expr {
            text: s.text.clone(),
            node,
            span: s.span,
        }
    }

    fn lookup(&self, n: &Name, ctx: Ctx) -> Result<Ref, NameError> {
        let fail = |message: String, help: Option<String>| Err(NameError { message, help });
        let only_params = "this value must be a constant: use parameters only".to_string();
        if n.base == "t" {
            return match (n.field, ctx) {
                (Some(f), _) => fail(format!("time `t` has no field `{f}`"), None),
                (None, Ctx::Params) => {
                    fail("time `t` cannot be used here".into(), Some(only_params))
                }
                (None, _) => Ok(Ref::Time),
            };
        }
        let Some(e) = self.map.get(n.base) else {
            let cands = self
                .map
                .iter()
                .filter(|(_, e)| e.kind.allowed(ctx))
                .map(|(k, _)| k.as_str());
            let what = if ctx == Ctx::Params {
                "parameter"
            } else {
                "name"
            };
            return fail(
                format!("unknown {what} `{}`", n.base),
                self.suggest(n.base, cands),
            );
        };
        if !e.kind.allowed(ctx) {
            let help = match ctx {
                Ctx::Params => Some(only_params),
                _ => Some("element quantities may only be used in outputs".into()),
            };
            return fail(
                format!(
                    "`{}` is {}, which cannot be used here",
                    n.base,
                    e.kind.article()
                ),
                help,
            );
        }
        let i = e.index;
        match (e.kind, n.field) {
            (Kind::Param, None) => Ok(Ref::Param(i)),
            (Kind::Point, None) => Ok(Ref::Point(i)),
            (Kind::Road, None) => Ok(Ref::Road(i)),
            (Kind::Param | Kind::Point | Kind::Road, Some(f)) => fail(
                format!(
                    "`{}` is {} and has no field `{f}`",
                    n.base,
                    e.kind.article()
                ),
                None,
            ),
            (Kind::Body, f) => match f {
                Some("z") => Ok(Ref::Pose(i, Pose::Z)),
                Some("pitch") => Ok(Ref::Pose(i, Pose::Pitch)),
                Some("roll") => Ok(Ref::Pose(i, Pose::Roll)),
                Some(f) => fail(
                    format!("body `{}` has no field `{f}`", n.base),
                    did_you_mean(f, ["z", "pitch", "roll"])
                        .or(Some("a body's fields are z, pitch and roll".into())),
                ),
                None => fail(
                    format!("`{}` is a body, not a value", n.base),
                    Some(format!("use `{0}.z`, `{0}.pitch` or `{0}.roll`", n.base)),
                ),
            },
            (Kind::Joint, f) => {
                let kind = self.joint_kinds[i];
                match (kind.schema().coordinate, f) {
                    (Some((field, _)), Some(f)) if f == field => Ok(Ref::JointCoord(i)),
                    (None, _) => fail(
                        format!(
                            "`{}` is a {} joint, which has no value",
                            n.base,
                            kind.name()
                        ),
                        Some(format!(
                            "only {} joints have a coordinate",
                            joint_kinds_with_coordinates()
                        )),
                    ),
                    (Some((field, _)), Some(f)) => fail(
                        format!("{} joint `{}` has no field `{f}`", kind.name(), n.base),
                        Some(format!("use `{}.{field}`", n.base)),
                    ),
                    (Some((field, _)), None) => fail(
                        format!("`{}` is a {} joint, not a value", n.base, kind.name()),
                        Some(format!("use `{}.{field}`", n.base)),
                    ),
                }
            }
            (Kind::Element, f) => {
                let law = self.element_laws[i];
                let internal = law.schema().internal;
                let law = law.name();
                let fields = if internal {
                    "force, deflection or internal"
                } else {
                    "force or deflection"
                };
                match f {
                    Some("force") => Ok(Ref::Element(i, ElementQty::Force)),
                    Some("deflection") => Ok(Ref::Element(i, ElementQty::Deflection)),
                    Some("internal") if internal => Ok(Ref::Element(i, ElementQty::Internal)),
                    Some("internal") => fail(
                        format!(
                            "element `{}` (law `{law}`) has no internal coordinate",
                            n.base
                        ),
                        Some(format!("use `{}.force` or `{}.deflection`", n.base, n.base)),
                    ),
                    Some(f) => fail(
                        format!("element `{}` has no field `{f}`", n.base),
                        Some(format!("an element's fields are {fields}")),
                    ),
                    None => fail(
                        format!("`{}` is an element, not a value", n.base),
                        Some(format!("use `{}.{}`", n.base, "force")),
                    ),
                }
            }
        }
    }

    fn body(&self, cx: &mut Ctxt, b: &RawBody) -> Body {
        Body {
            name: b.name.text.clone(),
            mass: self.expr(cx, &b.mass, Ctx::Params),
            pitch_inertia: b
                .pitch_inertia
                .as_ref()
                .map(|s| self.expr(cx, s, Ctx::Params)),
            roll_inertia: b
                .roll_inertia
                .as_ref()
                .map(|s| self.expr(cx, s, Ctx::Params)),
            dofs: b.dofs.iter().map(|(p, _)| *p).collect(),
            span: b.span,
        }
    }

    fn point(&self, cx: &mut Ctxt, p: &RawPoint) -> Point {
        let def = match &p.def {
            RawPointDef::OnBody { body, x, y, plus } => PointDef::OnBody {
                body: self
                    .item(cx, body, Kind::Body, "a point's `body`")
                    .unwrap_or(0),
                x: self.offset(cx, x.as_ref(), p.span),
                y: self.offset(cx, y.as_ref(), p.span),
                plus: plus.as_ref().map(|s| self.expr(cx, s, Ctx::Kinematic)),
            },
            RawPointDef::Expr(z) => PointDef::Expr(self.expr(cx, z, Ctx::Kinematic)),
        };
        Point {
            name: p.name.text.clone(),
            def,
            span: p.span,
        }
    }

    /// A parameter-only offset that defaults to 0 (at the entry's span).
    fn offset(&self, cx: &mut Ctxt, s: Option<&SStr>, entry: Span) -> Expr {
        match s {
            Some(s) => self.expr(cx, s, Ctx::Params),
            None => Expr {
                text: "0".into(),
                node: ExprNode::Num(0.0),
                span: entry,
            },
        }
    }

    fn joint(&self, cx: &mut Ctxt, j: &RawJoint) -> Joint {
        let kind = j.ty.name();
        let mut map = HashMap::new();
        for (f, value) in &j.fields {
            let role = format!("a {kind}'s `{}`", f.key);
            let resolved = match f.role {
                FieldRole::Target | FieldRole::Body => {
                    self.item(cx, value, Kind::Body, &role).map(Resolved::Body)
                }
                FieldRole::Point { .. } => self
                    .item(cx, value, Kind::Point, &role)
                    .map(Resolved::Point),
                FieldRole::Length | FieldRole::Offset => {
                    Some(Resolved::Expr(self.expr(cx, value, Ctx::Params)))
                }
            };
            if let Some(r) = resolved {
                map.insert(f.key, r);
            }
        }
        Joint {
            name: j.name.text.clone(),
            kind: joints::build(j.ty, Fields { map, span: j.span }),
            span: j.span,
        }
    }

    fn element(&self, cx: &mut Ctxt, e: &RawElement) -> Element {
        let (ends, road, axle) = match &e.ends {
            RawEnds::Between([a, b]) => (
                [
                    self.expr(cx, a, Ctx::Kinematic),
                    self.expr(cx, b, Ctx::Kinematic),
                ],
                None,
                None,
            ),
            RawEnds::Tire { wheel, road, axle } => {
                let r = self.item(cx, road, Kind::Road, "a tire's `road`");
                let road_end = Expr {
                    text: road.text.clone(),
                    node: ExprNode::Ref(Ref::Road(r.unwrap_or(0))),
                    span: road.span,
                };
                (
                    [road_end, self.expr(cx, wheel, Ctx::Kinematic)],
                    r,
                    Some(axle.text.clone()),
                )
            }
        };
        Element {
            name: e.name.text.clone(),
            law: e.law,
            law_span: e.law_span,
            ends,
            args: e
                .args
                .iter()
                .map(|(a, s)| (*a, self.expr(cx, s, Ctx::Params)))
                .collect(),
            road,
            axle,
            span: e.span,
        }
    }
}

/// The joint kinds that create a coordinate, for messages.
fn joint_kinds_with_coordinates() -> String {
    let kinds: Vec<String> = JointType::ALL
        .iter()
        .filter_map(|k| {
            k.schema()
                .coordinate
                .map(|(f, _)| format!("{} joints (`.{f}`)", k.name()))
        })
        .collect();
    kinds.join(", ")
}

fn sorted<'a>(it: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = it.collect();
    v.sort_unstable();
    v
}

/// Rejects points whose height depends on itself, directly or through the joints that position
/// the bodies they are on, and kinematics nested deeper than [`MAX_KINEMATIC_DEPTH`].
///
/// The graph has a node per point and one per body: a point depends on the points its height
/// uses and on the body it is on (or whose pose it uses); a body on the points of the joint that
/// positions it and on a hinge's parent body. So it has as many edges as references.
fn check_kinematics(cx: &mut Ctxt, raw: &RawSpec, points: &[Point], joints: &[Joint]) {
    let np = points.len();
    let body_node = |b: usize| np + b;
    let mut deps: Vec<Vec<usize>> = vec![Vec::new(); np + raw.bodies.len()];
    // A joint point on the very body the joint positions is reported by validation instead.
    let on = |p: usize| match &points[p].def {
        PointDef::OnBody { body, .. } => Some(*body),
        PointDef::Expr(_) => None,
    };
    let body_dep = |deps: &mut Vec<Vec<usize>>, b: usize, p: usize| {
        if on(p) != Some(b) && b < raw.bodies.len() {
            deps[body_node(b)].push(p);
        }
    };
    for j in joints {
        let body = j.kind.target();
        for p in j.kind.points() {
            body_dep(&mut deps, body, p);
        }
        for parent in j.kind.bodies() {
            if body < raw.bodies.len() && parent < raw.bodies.len() && body != parent {
                deps[body_node(body)].push(body_node(parent));
            }
        }
    }
    // Own nesting of each node: its expressions' depth.
    let mut own = vec![1; deps.len()];
    for (i, p) in points.iter().enumerate() {
        let mut add_refs = |e: &Expr, d: &mut Vec<usize>| {
            own[i] += e.node.depth();
            e.node.for_each_ref(&mut |r| match r {
                Ref::Point(q) => d.push(q),
                Ref::Pose(b, _) if b < raw.bodies.len() => d.push(body_node(b)),
                _ => {}
            });
        };
        let mut d = Vec::new();
        match &p.def {
            PointDef::OnBody { body, plus, .. } => {
                if *body < raw.bodies.len() {
                    d.push(body_node(*body));
                }
                if let Some(e) = plus {
                    add_refs(e, &mut d);
                }
            }
            PointDef::Expr(e) => add_refs(e, &mut d),
        }
        deps[i] = d;
    }
    let name = |i: usize| {
        if i < np {
            points[i].name.as_str()
        } else {
            raw.bodies[i - np].name.text.as_str()
        }
    };
    let mut reported: HashSet<Vec<usize>> = HashSet::new();
    let mut cycles = false;
    let order = topological_order(&deps, &mut |cycle: &[usize]| {
        cycles = true;
        let mut key = cycle.to_vec();
        key.sort_unstable();
        if !reported.insert(key) {
            return;
        }
        // Name the cycle from its first point (a cycle of hinges has none: name the body).
        let start = cycle.iter().position(|&i| i < np).unwrap_or(0);
        let path: Vec<String> = cycle[start..]
            .iter()
            .chain(&cycle[..start])
            .chain([&cycle[start]])
            .map(|&i| {
                if i < np {
                    name(i).to_string()
                } else {
                    format!("body {}", name(i))
                }
            })
            .collect();
        let first = cycle[start];
        if first < np {
            cx.error_help(
                raw.points[first].name.span,
                format!("point `{}` depends on itself: {}", name(first), path.join(" -> ")),
                Some("a point's height may use other points (and the joints that position its body) only without cycles".into()),
            );
        } else {
            cx.error_help(
                raw.bodies[first - np].name.span,
                format!("body `{}` is positioned through itself: {}", name(first), path.join(" -> ")),
                Some("a hinge's parent may not be positioned, directly or not, by the body it carries".into()),
            );
        }
    });
    if cycles {
        return;
    }
    // Nesting depth through the dependencies (each node after its dependencies); only the
    // first node past the limit on each chain is reported.
    let mut depth = vec![0usize; deps.len()];
    for &v in &order {
        let below = deps[v].iter().map(|&d| depth[d]).max().unwrap_or(0);
        if below > MAX_KINEMATIC_DEPTH {
            depth[v] = below;
            continue;
        }
        depth[v] = below + own[v];
        if depth[v] > MAX_KINEMATIC_DEPTH {
            let (span, what) = if v < np {
                (
                    raw.points[v].name.span,
                    format!("the height of point `{}`", name(v)),
                )
            } else {
                (
                    raw.bodies[v - np].name.span,
                    format!("the pose of body `{}`", name(v)),
                )
            };
            cx.error_help(
                span,
                format!(
                    "{what} nests too deeply through the points and joints it uses: {}",
                    exceeded("levels", MAX_KINEMATIC_DEPTH)
                ),
                Some("shorten the chain of points defined through other points".into()),
            );
        }
    }
}
