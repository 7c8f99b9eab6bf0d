//! The summary of a kernel description a reviewer reads in a minute (the whole-vehicle
//! snapshots): sizes, the mass matrix's sparsity, operations per function and the content
//! hash, which changes with any change of the full [`super::dump::dump`].

use std::fmt::Write as _;

use super::dump::mass_sparsity;
use super::identity::content_hash;
use super::KernelDesc;

/// A summary of the description a reviewer reads in a minute: sizes, the mass matrix's
/// sparsity, operations per function and the content hash (which changes with any change
/// of the full [`super::dump::dump`]).
pub fn summary(d: &KernelDesc) -> String {
    let mut s = String::new();
    let lay = &d.layout;
    let st = &d.stats;
    let _ = writeln!(s, "model {}", lay.name);
    let _ = writeln!(s, "content hash {}", content_hash(d));
    let _ = writeln!(
        s,
        "coordinates {}, states {}, road channels {}, outputs {}, parameters {}, levels {}, ride slots {}, cache slots {}",
        lay.n_coord(),
        lay.n_state(),
        lay.n_road(),
        lay.outputs.len(),
        lay.params.len(),
        lay.levels.len(),
        lay.ride.len(),
        lay.cache.len()
    );
    let _ = writeln!(
        s,
        "derivatives: {:.4e} ops as trees, {} after CSE, {} per call after hoisting; fused {}, outputs {}; hoisted {}; IR nodes {}",
        st.derivatives_tree_ops,
        st.derivatives_dag_ops,
        st.derivatives_kernel_ops,
        st.fused_kernel_ops,
        st.outputs_kernel_ops,
        st.hoisted_ops,
        st.graph_nodes
    );
    mass_sparsity(&mut s, d);
    let _ = writeln!(s, "\nfunctions:");
    for f in &d.functions {
        let _ = writeln!(
            s,
            "  {}: {} ops, {} statements",
            f.kind.name(),
            f.block.ops,
            f.block.stmts.len()
        );
    }
    let _ = writeln!(s, "  cache fill: {} ops", d.params.cache.ops);
    s
}
