//! The parameter set in C: defaults, derived values, bound checks, the cache fill, the
//! statics, and the `params_*` functions that keep it consistent.

use super::expr::{float, Access, Printer};
use super::names::Names;
use super::text::{array, string};
use crate::kernel::{KernelDesc, Reads};

/// Error codes below this are general; `INVALID + k` is check `k` (bounds, then contacts).
pub const FIRST_CHECK_CODE: usize = 16;

/// The general error codes: `(constant suffix, value, message)`.
pub const GENERAL_ERRORS: [(&str, usize, &str); 9] = [
    ("OK", 0, "no error"),
    ("E_UNKNOWN_PARAM", 1, "unknown parameter"),
    ("E_DERIVED_PARAM", 2, "parameter is derived from others and cannot be set"),
    ("E_NOT_FINITE", 3, "value is not finite"),
    ("E_STATICS_SINGULAR", 4, "no static equilibrium: stiffness matrix singular (a coordinate has no stiffness path to the ground)"),
    ("E_STATICS_NO_CONVERGENCE", 5, "no static equilibrium: Newton iteration did not converge"),
    ("E_STATICS_NOT_FINITE", 6, "no static equilibrium: residual became non-finite"),
    ("E_BAD_ARGUMENT", 7, "null pointer or negative count"),
    ("E_INPUT_NOT_FINITE", 8, "a road input is not finite (a broken signal, not a wheel in the air)"),
];

/// The message of every check, in code order: each bound, each wheel's contact, then each
/// solved parameter's range.
pub fn check_messages(d: &KernelDesc) -> Vec<String> {
    let lay = &d.layout;
    lay.bounds
        .iter()
        .map(|b| b.message.clone())
        .chain(lay.wheels.iter().map(|w| {
            format!(
                "wheel `{}` does not press on the road at static equilibrium",
                w.name
            )
        }))
        .chain(
            lay.levels
                .iter()
                .filter_map(|l| l.range.as_ref().map(|(_, m)| m.clone())),
        )
        .collect()
}

/// The file-local parameter programs and the public `params_*` functions.
pub fn source(d: &KernelDesc, c: &Names) -> String {
    let mut s = String::new();
    s.push_str(&derive(d, c));
    s.push_str(&validate(d, c));
    s.push_str(&fill_cache(d, c));
    s.push_str(&refresh(d, c));
    s.push_str(&public(d, c));
    s
}

fn derive(d: &KernelDesc, c: &Names) -> String {
    let lay = &d.layout;
    let mut s = format!(
        "/* Derived parameters, in spec order (each may read the ones before). */\nstatic void {}({} *v)\n{{\n    (void)v;\n",
        c.helper("derive"),
        c.func("values")
    );
    for (i, b) in &d.params.derived {
        let pr = Printer::new(lay, b, c, Access::Values);
        s.push_str("    {\n");
        s.push_str(&pr.body(Reads::Params, "        "));
        let e = &pr.results()[0];
        s.push_str(&format!(
            "        v->{} = {e};\n    }}\n",
            lay.params[*i].ident
        ));
    }
    s.push_str("}\n\n");
    s
}

/// A file-local parameter program over the values struct: its comment, return type and
/// `const`ness, the block's body, then `tail` over the block's results.
fn program(
    c: &Names,
    doc: &str,
    signature: (&str, &str, &str),
    pr: &Printer,
    tail: impl FnOnce(Vec<String>) -> String,
) -> String {
    let (ret, name, constness) = signature;
    let mut s = format!(
        "/* {doc} */\nstatic {ret} {}({constness}{} *v)\n{{\n    (void)v;\n",
        c.helper(name),
        c.func("values")
    );
    s.push_str(&pr.body(Reads::Params, "    "));
    s.push_str(&tail(pr.results()));
    s.push_str("}\n\n");
    s
}

fn validate(d: &KernelDesc, c: &Names) -> String {
    let lay = &d.layout;
    let pr = Printer::new(lay, &d.params.bounds, c, Access::Values);
    let doc = "Masses, inertias and law arguments within their bounds: 0, or the code of the first\n   broken bound.";
    program(c, doc, ("int", "validate", "const "), &pr, |results| {
        let mut s = String::new();
        for (k, (e, b)) in results.iter().zip(&lay.bounds).enumerate() {
            let (comparison, limit) = b.rule.comparison();
            s.push_str(&format!(
                "    if (!({e} {} {})) return {}; /* {} */\n",
                comparison.operator(),
                super::expr::float(limit),
                FIRST_CHECK_CODE + k,
                super::text::comment(&b.message)
            ));
        }
        s + "    return 0;\n"
    })
}

fn fill_cache(d: &KernelDesc, c: &Names) -> String {
    let lay = &d.layout;
    let pr = Printer::new(lay, &d.params.cache, c, Access::Values);
    let doc = "The cache of fixed work the kernels read (it reads parameters and the static\n   ride deflections).";
    program(c, doc, ("void", "fill_cache", ""), &pr, |results| {
        results
            .iter()
            .zip(&lay.cache)
            .map(|(e, slot)| format!("    v->{} = {e};\n", slot.ident))
            .collect()
    })
}

fn refresh(d: &KernelDesc, c: &Names) -> String {
    let lay = &d.layout;
    let (n, p) = (lay.n_coord(), &c.lower);
    let mut s = format!(
        "/* Derived values, bounds, the cache, then the statics and the ride deflections, in\n   place (the caller keeps a copy to restore). */\nstatic int {p}_refresh({p}_params *p)\n{{\n    double q[{}];\n",
        c.constant("N_STATIC")
    );
    if !lay.ride.is_empty() {
        s.push_str(&format!("    double ride[{}];\n", c.constant("N_RIDE")));
    }
    let derive = format!(
        "    {p}_derive(&p->v);\n    code = {p}_validate(&p->v);\n    if (code != 0) return code;\n    {p}_fill_cache(&p->v);\n"
    );
    s.push_str(&format!(
        "    int k, code, iterations = 0;\n{derive}    for (k = 0; k < {}; k++) q[k] = 0.0;\n",
        lay.n_static()
    ));
    for (k, l) in lay.levels.iter().enumerate() {
        s.push_str(&format!(
            "    q[{}] = {};\n",
            n + k,
            float(l.unknown_start())
        ));
    }
    s.push_str(&format!(
        "    code = {p}_{newton}(p, q, {held}&iterations);\n    if (code != 0) return code;\n",
        newton = if lay.levels.is_empty() {
            "newton"
        } else {
            "newton_levelled"
        },
        held = if lay.levels.is_empty() {
            format!("{}, ", c.constant("N_STATIC"))
        } else {
            String::new()
        }
    ));
    for (k, l) in lay.levels.iter().enumerate() {
        s.push_str(&format!(
            "    p->v.{} = q[{}] * {};\n",
            l.ident,
            n + k,
            float(l.scale)
        ));
    }
    let mut code = FIRST_CHECK_CODE + lay.bounds.len() + lay.wheels.len();
    for l in &lay.levels {
        if let Some(([lo, hi], msg)) = &l.range {
            s.push_str(&format!(
                "    if (!(p->v.{f} >= {lo} && p->v.{f} <= {hi})) return {code}; /* {} */\n",
                super::text::comment(msg),
                f = l.ident,
                lo = float(*lo),
                hi = float(*hi),
            ));
            code += 1;
        }
    }
    if !lay.levels.is_empty() {
        s.push_str(&derive);
    }
    s.push_str(&format!(
        "    code = {p}_check_contact(q, p);\n    if (code != 0) return code;\n"
    ));
    if !lay.ride.is_empty() {
        s.push_str(&format!("    {p}_ride_deflections(q, p, ride);\n"));
        for (k, r) in lay.ride.iter().enumerate() {
            s.push_str(&format!("    p->v.{} = ride[{k}];\n", r.ident));
        }
        // The cache slots of ride deflections, now that they are set.
        s.push_str(&format!("    {p}_fill_cache(&p->v);\n"));
    }
    s.push_str(&format!(
        "    p->statics_iterations = iterations;\n    for (k = 0; k < {n}; k++) {{\n        p->equilibrium[k] = q[k];\n        p->equilibrium[{n} + k] = 0.0;\n    }}\n    return 0;\n}}\n\n"
    ));
    s
}

fn public(d: &KernelDesc, c: &Names) -> String {
    let lay = &d.layout;
    let p = &c.lower;
    let ok = c.constant("OK");
    let mut s = format!(
        "int {p}_params_init({p}_params *p)\n{{\n    int k;\n    if (!p) return {};\n",
        c.constant("E_BAD_ARGUMENT")
    );
    for pa in &lay.params {
        let v = pa.default.map_or_else(|| "NAN".to_string(), float);
        s.push_str(&format!("    p->v.{} = {v};\n", pa.ident));
    }
    for r in &lay.ride {
        s.push_str(&format!("    p->v.{} = 0.0;\n", r.ident));
    }
    for slot in &lay.cache {
        s.push_str(&format!("    p->v.{} = 0.0;\n", slot.ident));
    }
    s.push_str(&format!(
        "    for (k = 0; k < {}; k++) p->equilibrium[k] = NAN;\n    p->statics_iterations = 0;\n    return {p}_refresh(p);\n}}\n\n",
        c.constant("N_STATE")
    ));

    // The settable slot of a parameter index: null for derived and unknown indices.
    s.push_str(&format!(
        "static double *{p}_slot({p}_values *v, int i)\n{{\n    switch (i) {{\n"
    ));
    for (i, pa) in lay.params.iter().enumerate() {
        if pa.settable() {
            s.push_str(&format!("    case {i}: return &v->{};\n", pa.ident));
        }
    }
    s.push_str("    default: return 0;\n    }\n}\n\n");

    s.push_str(&format!(
        "int {p}_params_set_many({p}_params *p, int n, const int index[], const double value[])\n{{\n    {p}_params next;\n    int k, code;\n    if (!p || n < 0 || (n > 0 && (!index || !value))) return {bad};\n    for (k = 0; k < n; k++) {{\n        if (!isfinite(value[k])) return {nf};\n        if (index[k] < 0 || index[k] >= {np}) return {unknown};\n        if (!{p}_slot(&p->v, index[k])) return {derived};\n    }}\n    next = *p;\n    for (k = 0; k < n; k++) *{p}_slot(&next.v, index[k]) = value[k];\n    code = {p}_refresh(&next);\n    if (code == {ok}) *p = next;\n    return code;\n}}\n\n",
        bad = c.constant("E_BAD_ARGUMENT"),
        nf = c.constant("E_NOT_FINITE"),
        np = c.constant("N_PARAM"),
        unknown = c.constant("E_UNKNOWN_PARAM"),
        derived = c.constant("E_DERIVED_PARAM"),
    ));
    s.push_str(&format!(
        "int {p}_params_set({p}_params *p, int index, double value)\n{{\n    return {p}_params_set_many(p, 1, &index, &value);\n}}\n\n"
    ));
    s.push_str(&format!(
        "int {p}_params_get(const {p}_params *p, int index, double *value)\n{{\n    if (!p || !value) return {};\n    switch (index) {{\n",
        c.constant("E_BAD_ARGUMENT")
    ));
    for (i, pa) in lay.params.iter().enumerate() {
        s.push_str(&format!(
            "    case {i}: *value = p->v.{}; return {ok};\n",
            pa.ident
        ));
    }
    s.push_str(&format!(
        "    default: return {};\n    }}\n}}\n\n",
        c.constant("E_UNKNOWN_PARAM")
    ));
    s.push_str(&format!(
        "int {p}_param_index(const char *name)\n{{\n    int i;\n    for (i = 0; name && i < {}; i++) {{\n        const char *a = name;\n        const char *b = {p}_param_name(i);\n        while (*a && *a == *b) {{\n            a++;\n            b++;\n        }}\n        if (*a == *b) return i;\n    }}\n    return -1;\n}}\n\n",
        c.constant("N_PARAM")
    ));
    s.push_str(&format!(
        "int {p}_equilibrium(const {p}_params *p, {})\n{{\n    int k;\n    if (!p || !x) return {bad};\n    for (k = 0; k < {}; k++) x[k] = p->equilibrium[k];\n    return {ok};\n}}\n\n",
        array("", "x", &c.constant("N_STATE"), lay.n_state()),
        c.constant("N_STATE"),
        bad = c.constant("E_BAD_ARGUMENT"),
    ));
    // Error messages.
    s.push_str(&format!(
        "const char *{p}_error_message(int code)\n{{\n    switch (code) {{\n"
    ));
    for (name, v, msg) in GENERAL_ERRORS {
        let _ = name;
        s.push_str(&format!("    case {v}: return {};\n", string(msg)));
    }
    for (k, msg) in check_messages(d).iter().enumerate() {
        s.push_str(&format!(
            "    case {}: return {};\n",
            FIRST_CHECK_CODE + k,
            string(msg)
        ));
    }
    s.push_str("    default: return \"unknown error code\";\n    }\n}\n\n");
    s
}
