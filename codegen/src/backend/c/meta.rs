//! Names, units and documentation as functions over an index (no tables, so no globals):
//! each returns a string, or null for an index out of range.

use super::expr::float;
use super::names::Names;
use super::text::string_switch;
use crate::kernel::KernelDesc;

/// One accessor: its name suffix, what it returns, and the strings by index.
pub struct Accessor {
    /// Function name after the model prefix.
    pub what: &'static str,
    /// Its documentation.
    pub doc: &'static str,
    /// The value of each index.
    pub values: Vec<String>,
}

/// Every string accessor of a model.
pub fn accessors(d: &KernelDesc) -> Vec<Accessor> {
    let lay = &d.layout;
    let a = |what, doc, values: Vec<String>| Accessor { what, doc, values };
    vec![
        a(
            "coordinate_name",
            "Name of coordinate i (x[i], its rate x[N_COORD + i]).",
            lay.coords.iter().map(|c| c.name.clone()).collect(),
        ),
        a(
            "coordinate_unit",
            "Unit of coordinate i: m or rad.",
            lay.coords.iter().map(|c| c.unit.to_string()).collect(),
        ),
        a(
            "road_name",
            "Name of road channel i (height u[i], rate u[N_ROAD + i]).",
            lay.roads.iter().map(|r| r.name.clone()).collect(),
        ),
        a(
            "output_name",
            "Name of output i.",
            lay.outputs.iter().map(|o| o.name.clone()).collect(),
        ),
        a(
            "output_unit",
            "Unit of output i, as written in the spec.",
            lay.outputs.iter().map(|o| o.unit.clone()).collect(),
        ),
        a(
            "param_name",
            "Name of parameter i, as in the spec.",
            lay.params.iter().map(|p| p.name.clone()).collect(),
        ),
        a(
            "param_unit",
            "Unit of parameter i, as written in the spec.",
            lay.params.iter().map(|p| p.unit.clone()).collect(),
        ),
        a(
            "param_provenance",
            "Where the value of parameter i comes from: paper, derived, typical or assumed.",
            lay.params
                .iter()
                .map(|p| p.provenance.as_str().to_string())
                .collect(),
        ),
        a(
            "param_note",
            "The spec's note on parameter i.",
            lay.params.iter().map(|p| p.note.clone()).collect(),
        ),
        a(
            "wheel_name",
            "Tire element of wheel i (its force is output NAME_wheel_output(i)).",
            lay.wheels.iter().map(|w| w.name.clone()).collect(),
        ),
        a(
            "wheel_axle",
            "Axle of wheel i.",
            lay.wheels.iter().map(|w| w.axle.clone()).collect(),
        ),
    ]
}

/// The accessor's signature.
pub fn signature(c: &Names, a: &Accessor) -> String {
    format!("const char *{}(int i)", c.func(a.what))
}

/// Integer facts by index: `(name suffix, doc, values)`.
pub fn int_accessors(d: &KernelDesc) -> Vec<(&'static str, &'static str, Vec<i64>)> {
    let lay = &d.layout;
    vec![
        (
            "param_is_derived",
            "1 when parameter i is computed from others (it cannot be set), 0 when it can be\n   set, -1 out of range.",
            lay.params.iter().map(|p| i64::from(!p.settable())).collect(),
        ),
        (
            "wheel_output",
            "Output index of the tire force of wheel i, -1 out of range.",
            lay.wheels.iter().map(|w| w.force_output as i64).collect(),
        ),
        (
            "wheel_road",
            "Road channel of wheel i, -1 out of range.",
            lay.wheels.iter().map(|w| w.road as i64).collect(),
        ),
    ]
}

/// Number facts by index: `(name suffix, doc, values)`; `None` is returned as NAN.
pub fn real_accessors(d: &KernelDesc) -> Vec<(&'static str, &'static str, Vec<Option<f64>>)> {
    let ends = |k: usize| {
        d.layout
            .params
            .iter()
            .map(|p| p.range.map(|r| r[k]))
            .collect()
    };
    vec![
        (
            "param_range_low",
            "Low end of the spec's plausible range of parameter i (its `range`), in its unit;\n   NAN when it has none or out of range.",
            ends(0),
        ),
        (
            "param_range_high",
            "High end of the spec's plausible range of parameter i; NAN when it has none or\n   out of range.",
            ends(1),
        ),
    ]
}

/// The definitions of every accessor.
pub fn source(d: &KernelDesc, c: &Names) -> String {
    let mut s = String::new();
    for a in accessors(d) {
        let v: Vec<&str> = a.values.iter().map(String::as_str).collect();
        s.push_str(&string_switch(&signature(c, &a), &v));
        s.push('\n');
    }
    for (what, _, values) in int_accessors(d) {
        s.push_str(&format!(
            "int {}(int i)\n{{\n    switch (i) {{\n",
            c.func(what)
        ));
        for (k, v) in values.iter().enumerate() {
            s.push_str(&format!("    case {k}: return {v};\n"));
        }
        s.push_str("    default: return -1;\n    }\n}\n\n");
    }
    for (what, _, values) in real_accessors(d) {
        s.push_str(&format!(
            "double {}(int i)\n{{\n    switch (i) {{\n",
            c.func(what)
        ));
        for (k, v) in values.iter().enumerate() {
            if let Some(v) = v {
                s.push_str(&format!("    case {k}: return {};\n", float(*v)));
            }
        }
        s.push_str("    default: return NAN;\n    }\n}\n\n");
    }
    s
}
