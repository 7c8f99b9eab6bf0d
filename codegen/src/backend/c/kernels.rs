//! The kernel functions in C: one per [`FnKind`] (the contact check is file-local, used by
//! the statics), each reading the values struct through `const NAME_params *p`.

use super::expr::{Access, Printer};
use super::names::Names;
use super::text::array;
use crate::backend::infix::{copies_rates, dest, Dest};
use crate::kernel::{FnKind, Function, KernelDesc, Reads};

/// A function prototype with its documentation.
pub struct Proto {
    /// Return type.
    pub ret: &'static str,
    /// Function name.
    pub name: String,
    /// Parameter list.
    pub params: String,
    /// What it does (one comment paragraph).
    pub doc: &'static str,
    /// Whether it is part of the public interface (declared in the header).
    pub public: bool,
    /// The parameters the body may leave unread (cast to `void`).
    pub args: Vec<&'static str>,
}

impl Proto {
    /// `ret name(params)`.
    pub fn signature(&self) -> String {
        let storage = if self.public { "" } else { "static " };
        format!("{storage}{} {}({})", self.ret, self.name, self.params)
    }
}

/// The prototype of the kernel function of `kind`.
pub fn proto(d: &KernelDesc, c: &Names, kind: FnKind) -> Proto {
    let lay = &d.layout;
    let (ns, ni, no, nc) = (
        lay.n_state(),
        lay.n_input(),
        lay.outputs.len(),
        lay.n_coord(),
    );
    let params_t = format!("const {} *p", c.func("params"));
    let x = array("const ", "x", &c.constant("N_STATE"), ns);
    let u = array("const ", "u", &c.constant("N_INPUT"), ni);
    let dx = array("", "dx", &c.constant("N_STATE"), ns);
    let y = array("", "y", &c.constant("N_OUTPUT"), no);
    let q = array("const ", "q", &c.constant("N_COORD"), nc);
    let ncs = c.constant("N_COORD");
    let matrix = |name: &str| format!("double {name}[{ncs}][{ncs}]");
    let nss = c.constant("N_STATIC");
    let qs = array("const ", "q", &nss, lay.n_static());
    let dynamic = vec!["t", "x", "u", "p"];
    let (ret, params, doc, args): (&'static str, String, &'static str, Vec<&'static str>) =
        match kind {
            FnKind::Derivatives => (
                "int",
                format!("double t, {x}, {u}, {params_t}, {dx}"),
                "State derivative dx = f(t, x, u): straight-line code, no heap, no branches in the\n   arithmetic. Returns the OK code, E_BAD_ARGUMENT for a null pointer, or\n   E_INPUT_NOT_FINITE (dx untouched) when a road input is NaN or infinite.",
                dynamic,
            ),
            FnKind::Outputs => (
                "int",
                format!("double t, {x}, {u}, {params_t}, {y}"),
                "The named outputs (the *_Y_* indices) at a state; return codes as derivatives.",
                dynamic,
            ),
            FnKind::DerivativesOutputs => (
                "int",
                format!("double t, {x}, {u}, {params_t}, {dx}, {y}"),
                "derivatives and outputs in one call, every common subexpression computed once;\n   return codes as derivatives.",
                dynamic,
            ),
            FnKind::StaticResidual => (
                "int",
                format!("{qs}, {params_t}, {}", array("", "r", &nss, lay.n_static())),
                "Static generalized forces at coordinates q (rates and road zero; unilateral\n   contacts bilateral, travel stops off). Zero at the static equilibrium. With\n   parameters the statics solve for, q and r go on past the coordinates: their values\n   and their conditions.",
                vec!["q", "p"],
            ),
            FnKind::StaticJacobian => (
                "int",
                format!("{qs}, {params_t}, double j[{nss}][{nss}]"),
                "Jacobian dr/dq of the static residual, row-major.",
                vec!["q", "p"],
            ),
            FnKind::MassMatrix => (
                "int",
                format!("{q}, {params_t}, {}", matrix("mass")),
                "The mass matrix M(q) of the equations M q'' = Q(q, q', u).",
                vec!["q", "p"],
            ),
            FnKind::Energy => (
                "double",
                format!("{x}, {u}, {params_t}"),
                "Total mechanical energy (J): kinetic, gravitational and elastic; NaN for a null\n   pointer or a non-finite road input.",
                vec!["x", "u", "p"],
            ),
            FnKind::RideDeflections => (
                "int",
                format!(
                    "{q}, {params_t}, {}",
                    array("", "out", &c.constant("N_RIDE"), lay.ride.len())
                ),
                "Deflections at q of the elements measured from the static ride position.",
                vec!["q", "p", "out"],
            ),
            FnKind::StopGaps => (
                "int",
                format!(
                    "{q}, {params_t}, {}",
                    array(
                        "",
                        "out",
                        &format!("2 * {}", c.constant("N_RIDE")),
                        lay.ride.len()
                    )
                ),
                "Gaps at q of each element measured from the static ride position to its bump\n   stop (compression travel less the excursion) and its rebound stop (rebound travel\n   plus the excursion), two per element; negative in contact.",
                vec!["q", "p", "out"],
            ),
            FnKind::RoadOffsets => (
                "int",
                format!(
                    "{params_t}, {}",
                    array("", "out", &c.constant("N_ROAD"), lay.n_road())
                ),
                "Distance (m) of each road channel's contact behind the front axle's.",
                vec!["p", "out"],
            ),
            FnKind::Contact => (
                "int",
                format!("{q}, {params_t}"),
                "0 when every tire presses on the road at q, else the error code of the first\n   wheel that does not.",
                vec!["q", "p"],
            ),
        };
    Proto {
        ret,
        name: c.func(kind.name()),
        params,
        doc,
        public: kind != FnKind::Contact,
        args,
    }
}

/// The pointer arguments of the kernel function of `kind` (those of zero-length arrays left
/// out: a caller may pass null for them), and whether it reads the road inputs `u`.
fn pointers(d: &KernelDesc, kind: FnKind) -> (Vec<&'static str>, bool) {
    let lay = &d.layout;
    let mut v = match kind {
        FnKind::Derivatives => vec!["x", "u", "p", "dx"],
        FnKind::Outputs => vec!["x", "u", "p", "y"],
        FnKind::DerivativesOutputs => vec!["x", "u", "p", "dx", "y"],
        FnKind::StaticResidual => vec!["q", "p", "r"],
        FnKind::StaticJacobian => vec!["q", "p", "j"],
        FnKind::MassMatrix => vec!["q", "p", "mass"],
        FnKind::Energy => vec!["x", "u", "p"],
        FnKind::RideDeflections | FnKind::StopGaps => vec!["q", "p", "out"],
        FnKind::RoadOffsets => vec!["p", "out"],
        FnKind::Contact => vec!["q", "p"],
    };
    let empty = |a: &str| match a {
        "u" => lay.n_input() == 0,
        "y" => lay.outputs.is_empty(),
        "out" if matches!(kind, FnKind::RideDeflections | FnKind::StopGaps) => lay.ride.is_empty(),
        "out" => lay.n_road() == 0,
        _ => false,
    };
    v.retain(|a| !empty(a));
    let reads_u = v.contains(&"u");
    (v, reads_u)
}

/// The definition of a kernel function; `first_contact_code`: the error code of wheel 0.
pub fn definition(d: &KernelDesc, c: &Names, f: &Function, first_contact_code: usize) -> String {
    let lay = &d.layout;
    let n = lay.n_coord();
    let pr = Printer::new(lay, &f.block, c, Access::Params);
    let p = proto(d, c, f.kind);
    let mut s = format!("{}\n{{\n", p.signature());
    for a in &p.args {
        s.push_str(&format!("    (void){a};\n"));
    }
    // Arguments are checked before anything is read; the arithmetic stays branch-free.
    let (ptrs, reads_u) = pointers(d, f.kind);
    let (fail_null, fail_input) = match p.ret {
        "double" => ("NAN".to_string(), "NAN".to_string()),
        _ => (
            c.constant("E_BAD_ARGUMENT"),
            c.constant("E_INPUT_NOT_FINITE"),
        ),
    };
    if p.public && !ptrs.is_empty() {
        let cond: Vec<String> = ptrs.iter().map(|a| format!("!{a}")).collect();
        s.push_str(&format!(
            "    if ({}) return {fail_null};\n",
            cond.join(" || ")
        ));
        if reads_u {
            s.push_str(&format!(
                "    {{\n        int i;\n        for (i = 0; i < {}; i++)\n            if (!isfinite(u[i])) return {fail_input};\n    }}\n",
                c.constant("N_INPUT")
            ));
        }
    }
    let reads = f.kind.reads();
    s.push_str(&pr.body(reads, "    "));
    if copies_rates(f.kind) {
        for k in 0..n {
            s.push_str(&format!("    dx[{k}] = x[{}];\n", n + k));
        }
    }
    let mut tail = String::new();
    for (k, e) in pr.results().into_iter().enumerate() {
        match dest(f.kind, n, lay.n_static(), k) {
            Dest::Vector(a, i) => s.push_str(&format!("    {a}[{i}] = {e};\n")),
            Dest::Matrix(a, i, j) => s.push_str(&format!("    {a}[{i}][{j}] = {e};\n")),
            Dest::Return => tail = format!("    return {e};\n"),
            Dest::Check(w) => s.push_str(&format!(
                "    if (!({e} > 0.0)) return {};\n",
                first_contact_code + w
            )),
        }
    }
    if f.kind == FnKind::Contact || (p.ret == "int" && tail.is_empty()) {
        tail = format!("    return {};\n", c.constant("OK"));
    }
    debug_assert!(reads != Reads::Params || f.block.leaf_vars.is_empty());
    s.push_str(&tail);
    s.push_str("}\n");
    s
}
