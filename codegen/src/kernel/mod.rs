//! The kernel layer: below the IR, above the languages.
//!
//! [`describe`] turns a lowered [`Program`] into a [`KernelDesc`]: the data [`Layout`]
//! (state, input, output, parameter, cache and ride slots), a table of kernel
//! [`Function`]s (derivatives, outputs, the fused call, statics, mass matrix, energy, ...)
//! each with a scheduled [`Block`], and the parameter programs (derived values, bounds,
//! the cache fill). Which nodes are hoisted into the cache is decided here, from the IR's
//! dependency classes, once for every function; backends only print.

pub mod dump;
pub mod identity;
pub mod layout;
pub mod names;
pub mod schedule;
pub mod stats;
pub mod summary;
pub mod text;

use crate::ir::Id;
use crate::program::Program;

pub use layout::Layout;
pub use schedule::{Block, CacheSlots, Expr, Hoist, Scheduler, Stmt};
pub use stats::Stats;

/// What a kernel function reads besides the parameter values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reads {
    /// Time `t`, the state `x = [q, q̇]` and the input `u = [h, ḣ]`.
    Dynamic,
    /// The coordinates `q` only (rates and road zero).
    Static,
    /// Parameters only.
    Params,
}

/// The kernel functions every backend emits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FnKind {
    /// `dx = f(t, x, u)`: rates copied, accelerations solved.
    Derivatives,
    /// The named outputs.
    Outputs,
    /// Derivatives and outputs in one body: results are the accelerations, then the outputs.
    DerivativesOutputs,
    /// Static generalized forces at `q` (zero at the equilibrium).
    StaticResidual,
    /// `∂r/∂q` of the static residual, row-major.
    StaticJacobian,
    /// The mass matrix `M(q)`, row-major.
    MassMatrix,
    /// Total mechanical energy.
    Energy,
    /// Deflections of the ride elements at `q`.
    RideDeflections,
    /// Each ride element's gaps to its bump and rebound stops at `q`.
    StopGaps,
    /// Road channel offsets behind the front axle.
    RoadOffsets,
    /// Tire compressions at `q` (each must be positive at the equilibrium).
    Contact,
}

impl FnKind {
    /// Every function, in emission order.
    pub const ALL: [FnKind; 11] = [
        FnKind::Derivatives,
        FnKind::Outputs,
        FnKind::DerivativesOutputs,
        FnKind::StaticResidual,
        FnKind::StaticJacobian,
        FnKind::MassMatrix,
        FnKind::Energy,
        FnKind::RideDeflections,
        FnKind::StopGaps,
        FnKind::RoadOffsets,
        FnKind::Contact,
    ];

    /// What the function reads from the cache: the functions the statics run before the
    /// ride deflections are set read only parameter-only slots.
    pub fn hoist(self) -> Hoist {
        match self {
            FnKind::StaticResidual
            | FnKind::StaticJacobian
            | FnKind::RideDeflections
            | FnKind::Contact => Hoist::Parameters,
            _ => Hoist::Cache,
        }
    }

    /// The function's name in generated code.
    pub fn name(self) -> &'static str {
        match self {
            FnKind::Derivatives => "derivatives",
            FnKind::Outputs => "outputs",
            FnKind::DerivativesOutputs => "derivatives_outputs",
            FnKind::StaticResidual => "static_residual",
            FnKind::StaticJacobian => "static_jacobian",
            FnKind::MassMatrix => "mass_matrix",
            FnKind::Energy => "energy",
            FnKind::RideDeflections => "ride_deflections",
            FnKind::StopGaps => "stop_gaps",
            FnKind::RoadOffsets => "road_offsets",
            FnKind::Contact => "check_contact",
        }
    }

    /// What the function reads.
    pub fn reads(self) -> Reads {
        match self {
            FnKind::Derivatives | FnKind::Outputs | FnKind::DerivativesOutputs | FnKind::Energy => {
                Reads::Dynamic
            }
            FnKind::StaticResidual
            | FnKind::StaticJacobian
            | FnKind::MassMatrix
            | FnKind::RideDeflections
            | FnKind::StopGaps
            | FnKind::Contact => Reads::Static,
            FnKind::RoadOffsets => Reads::Params,
        }
    }

    /// The roots the function computes.
    fn roots(self, prog: &Program) -> Vec<Id> {
        let sys = &prog.sys;
        match self {
            FnKind::Derivatives => prog.accel.clone(),
            FnKind::Outputs => prog.outputs.clone(),
            FnKind::DerivativesOutputs => {
                let mut r = prog.accel.clone();
                r.extend(&prog.outputs);
                r
            }
            FnKind::StaticResidual => sys.static_residual.clone(),
            FnKind::StaticJacobian => prog.static_jacobian.clone(),
            FnKind::MassMatrix => sys.mass.clone(),
            FnKind::Energy => vec![sys.energy],
            FnKind::RideDeflections => sys.ride.iter().map(|(_, d)| *d).collect(),
            FnKind::StopGaps => sys.stop_gaps.iter().flatten().copied().collect(),
            FnKind::RoadOffsets => sys.road_offsets.clone(),
            FnKind::Contact => sys.wheels.iter().map(|w| w.deflection).collect(),
        }
    }
}

/// A kernel function: what it is and its scheduled body.
#[derive(Clone, Debug)]
pub struct Function {
    /// Which function.
    pub kind: FnKind,
    /// Its body; `results` follow the kind's destination order.
    pub block: Block,
}

/// The parameter programs, run whenever parameters change (nothing hoisted).
#[derive(Clone, Debug)]
pub struct ParamPrograms {
    /// Each derived parameter: `(parameter index, its block with one result)`, in spec order.
    pub derived: Vec<(usize, Block)>,
    /// The bound checks: one result per [`Layout::bounds`] entry.
    pub bounds: Block,
    /// The cache fill: one result per cache slot.
    pub cache: Block,
}

/// Everything a backend needs to print one model.
#[derive(Clone, Debug)]
pub struct KernelDesc {
    /// The data layout.
    pub layout: Layout,
    /// Kernel functions, in [`FnKind::ALL`] order.
    pub functions: Vec<Function>,
    /// Derived values, bounds and the cache fill.
    pub params: ParamPrograms,
    /// Mass-matrix sparsity: `(row, column)` of every entry that is not structurally zero.
    pub mass_pattern: Vec<(usize, usize)>,
    /// Operation counts.
    pub stats: Stats,
}

impl KernelDesc {
    /// The function of a kind.
    pub fn function(&self, kind: FnKind) -> &Function {
        self.functions
            .iter()
            .find(|f| f.kind == kind)
            .unwrap_or_else(|| unreachable!("every kind is described"))
    }
}

/// Describe a lowered program.
pub fn describe(spec: &vdyn_spec::Spec, prog: &Program) -> KernelDesc {
    let sys = &prog.sys;
    let g = &sys.graph;
    let mut layout = Layout::new(spec, prog);
    let (functions, params, cache) = {
        let mut sch = Scheduler::new(g, &sys.hints, &layout);
        let functions: Vec<Function> = FnKind::ALL
            .iter()
            .map(|&kind| Function {
                kind,
                block: sch.block(&kind.roots(prog), kind.hoist()),
            })
            .collect();
        let bound_roots: Vec<Id> = sys.bounds.iter().map(|b| b.value).collect();
        let bounds = sch.block(&bound_roots, Hoist::Nothing);
        let cache_nodes = sch.cache.nodes.clone();
        let cache = sch.block(&cache_nodes, Hoist::Nothing);
        let derived = sys
            .derived
            .iter()
            .map(|&(i, id)| (i, sch.block(&[id], Hoist::Nothing)))
            .collect();
        (
            functions,
            ParamPrograms {
                derived,
                bounds,
                cache,
            },
            cache_nodes,
        )
    };
    let param_name = |i: u32| layout.params[i as usize].ident.clone();
    let leaf_text = |l: crate::ir::Leaf| match l {
        crate::ir::Leaf::Param(i) => layout.params[i as usize].name.clone(),
        other => format!("{other:?}"),
    };
    let slots: Vec<(Id, String, Option<String>)> = cache
        .iter()
        .map(|&id| {
            (
                id,
                text::formula(g, id, &leaf_text),
                text::short_name(g, id, &param_name),
            )
        })
        .collect();
    layout.name_cache(&slots);
    let n = layout.n_coord();
    let mass_pattern = (0..n * n)
        .filter(|&i| g.as_const(sys.mass[i]) != Some(0.0))
        .map(|i| (i / n, i % n))
        .collect();
    let find = |k: FnKind| &functions[FnKind::ALL.iter().position(|&x| x == k).unwrap_or(0)];
    let stats = Stats {
        coordinates: layout.n_coord(),
        states: layout.n_state(),
        derivatives_tree_ops: stats::tree_ops(g, &prog.accel),
        derivatives_dag_ops: stats::dag_ops(g, &prog.accel),
        derivatives_kernel_ops: find(FnKind::Derivatives).block.ops,
        outputs_kernel_ops: find(FnKind::Outputs).block.ops,
        fused_kernel_ops: find(FnKind::DerivativesOutputs).block.ops,
        hoisted_ops: params.cache.ops,
        graph_nodes: g.len(),
    };
    KernelDesc {
        layout,
        functions,
        params,
        mass_pattern,
        stats,
    }
}
