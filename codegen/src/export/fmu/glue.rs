//! The FMI 2.0 glue (`NAME_fmi2.c`): every `fmi2*` function of Model Exchange and
//! Co-Simulation over the C backend's interface. A fixed template (`glue.c.in`) filled with
//! the model's prefix, sizes, GUID and the value-reference offsets of [`Variables`].

use super::variables::{Variables, STEP_DEFAULT};
use crate::backend::c::expr::float;
use crate::backend::c::Names;
use crate::kernel::KernelDesc;

const TEMPLATE: &str = include_str!("glue.c.in");

/// The glue source of a model.
pub fn source(d: &KernelDesc, v: &Variables, guid: &str) -> String {
    let c = Names::new(&d.layout);
    TEMPLATE
        .replace("{GUID}", guid)
        .replace("{NP}", &d.layout.params.len().to_string())
        .replace("{VR_STEP}", &v.step.to_string())
        .replace("{VR_INPUTS}", &v.inputs.to_string())
        .replace("{VR_OUTPUTS}", &v.outputs.to_string())
        .replace("{VR_STATES}", &v.states.to_string())
        .replace("{VR_ACC}", &v.accelerations.to_string())
        .replace("{VR_OFFSETS}", &v.offsets.to_string())
        .replace("{VR_END}", &v.vars.len().to_string())
        .replace("{STEP_DEFAULT}", &float(STEP_DEFAULT))
        .replace("{p}", &c.lower)
        .replace("{P}", &c.upper)
}
