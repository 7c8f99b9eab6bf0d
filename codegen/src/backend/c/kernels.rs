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
                "void",
                format!("double t, {x}, {u}, {params_t}, {dx}"),
                "State derivative dx = f(t, x, u): straight-line code, no heap, no branches.",
                dynamic,
            ),
            FnKind::Outputs => (
                "void",
                format!("double t, {x}, {u}, {params_t}, {y}"),
                "The named outputs (the *_Y_* indices) at a state.",
                dynamic,
            ),
            FnKind::DerivativesOutputs => (
                "void",
                format!("double t, {x}, {u}, {params_t}, {dx}, {y}"),
                "derivatives and outputs in one call, every common subexpression computed once.",
                dynamic,
            ),
            FnKind::StaticResidual => (
                "void",
                format!("{qs}, {params_t}, {}", array("", "r", &nss, lay.n_static())),
                "Static generalized forces at coordinates q (rates and road zero; unilateral\n   contacts bilateral, travel stops off). Zero at the static equilibrium. With\n   parameters the statics solve for, q and r go on past the coordinates: their values\n   and their conditions.",
                vec!["q", "p"],
            ),
            FnKind::StaticJacobian => (
                "void",
                format!("{qs}, {params_t}, double j[{nss}][{nss}]"),
                "Jacobian dr/dq of the static residual, row-major.",
                vec!["q", "p"],
            ),
            FnKind::MassMatrix => (
                "void",
                format!("{q}, {params_t}, {}", matrix("mass")),
                "The mass matrix M(q) of the equations M q'' = Q(q, q', u).",
                vec!["q", "p"],
            ),
            FnKind::Energy => (
                "double",
                format!("{x}, {u}, {params_t}"),
                "Total mechanical energy (J): kinetic, gravitational and elastic.",
                vec!["x", "u", "p"],
            ),
            FnKind::RideDeflections => (
                "void",
                format!(
                    "{q}, {params_t}, {}",
                    array("", "out", &c.constant("N_RIDE"), lay.ride.len())
                ),
                "Deflections at q of the elements measured from the static ride position.",
                vec!["q", "p", "out"],
            ),
            FnKind::RoadOffsets => (
                "void",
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
    if f.kind == FnKind::Contact {
        tail = "    return 0;\n".into();
    }
    debug_assert!(reads != Reads::Params || f.block.leaf_vars.is_empty());
    s.push_str(&tail);
    s.push_str("}\n");
    s
}
