//! `modelDescription.xml` (FMI 2.0): both interfaces, units, every variable with its value
//! reference, and the model structure (outputs, derivatives, initial unknowns).

use std::collections::BTreeSet;
use std::fmt::Write as _;

use super::variables::{Kind, Variables};
use super::zip::crc32;
use crate::kernel::KernelDesc;

/// Text safe in an XML attribute.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' | '\r' | '\t' => out.push(' '),
            c if (c as u32) < 0x20 => {}
            c => out.push(c),
        }
    }
    out
}

/// A number as XML text that reads back exactly.
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// The `<BaseUnit>` attributes of a unit (its SI base exponents and factor), e.g.
/// ` kg="1" s="-2"` for `N/m`; `None` when the unit has an exponent FMI cannot write (a
/// fraction, or one that depends on a parameter). `rad` is dimensionless (SI), so `rad/s`
/// has the base unit of `1/s`.
pub fn base_unit(unit: &str) -> Option<String> {
    let parsed = vdyn_spec::units::parse_unit(unit, &vdyn_spec::units::no_names()).ok()?;
    let mut attrs = String::new();
    for (symbol, e) in vdyn_spec::units::BASE.iter().zip(&parsed.dim.0) {
        let e = e.as_constant()?;
        if !e.is_integer() {
            return None;
        }
        if !e.is_zero() {
            let _ = write!(attrs, " {symbol}=\"{}\"", e.value() as i64);
        }
    }
    if parsed.scale != 1.0 {
        let _ = write!(attrs, " factor=\"{}\"", num(parsed.scale));
    }
    Some(attrs)
}

/// A GUID derived from the description itself, so the same model gives the same GUID and a
/// changed model a new one.
pub fn guid(body: &str) -> String {
    let a = crc32(body.as_bytes());
    let b = crc32(format!("vdyn:{body}").as_bytes());
    let c = crc32(format!("{body}:fmu").as_bytes());
    let d = crc32(format!("fmi2:{body}:guid").as_bytes());
    format!(
        "{{{a:08x}-{:04x}-{:04x}-{:04x}-{:04x}{d:08x}}}",
        b >> 16,
        b & 0xffff,
        c >> 16,
        c & 0xffff
    )
}

/// The description and its GUID; `sources`: the files under `sources/`.
pub fn description(d: &KernelDesc, v: &Variables, sources: &[String]) -> (String, String) {
    let lay = &d.layout;
    let id = escape(&super::model_identifier(d));
    let files: String = sources
        .iter()
        .map(|f| format!("      <File name=\"{}\"/>\n", escape(f)))
        .collect();
    let mut body = String::new();
    let _ = write!(
        body,
        "  <ModelExchange modelIdentifier=\"{id}\">\n    <SourceFiles>\n{files}    </SourceFiles>\n  </ModelExchange>\n  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"true\">\n    <SourceFiles>\n{files}    </SourceFiles>\n  </CoSimulation>\n"
    );
    let units: BTreeSet<&str> = v
        .vars
        .iter()
        .map(|x| x.unit.as_str())
        .filter(|u| !u.is_empty())
        .collect();
    body.push_str("  <UnitDefinitions>\n");
    for u in units {
        match base_unit(u) {
            Some(base) => {
                let _ = writeln!(
                    body,
                    "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>",
                    escape(u)
                );
            }
            None => {
                let _ = writeln!(body, "    <Unit name=\"{}\"/>", escape(u));
            }
        }
    }
    body.push_str("  </UnitDefinitions>\n");
    let _ = writeln!(
        body,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"10.0\" stepSize=\"{}\"/>",
        num(super::variables::STEP_DEFAULT)
    );
    body.push_str("  <ModelVariables>\n");
    for (vr, x) in v.vars.iter().enumerate() {
        let (causality, variability, initial) = match x.kind {
            Kind::Param | Kind::Step => ("parameter", "fixed", Some("exact")),
            Kind::Calculated | Kind::RoadOffset => {
                ("calculatedParameter", "fixed", Some("calculated"))
            }
            Kind::Input => ("input", "continuous", None),
            Kind::Output => ("output", "continuous", None),
            Kind::State | Kind::Acceleration => ("local", "continuous", None),
        };
        let _ = write!(
            body,
            "    <!-- {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" description=\"{}\" causality=\"{causality}\" variability=\"{variability}\"",
            vr + 1,
            escape(&x.name),
            escape(&x.description)
        );
        if let Some(i) = initial {
            let _ = write!(body, " initial=\"{i}\"");
        }
        body.push_str(">\n      <Real");
        if !x.unit.is_empty() {
            let _ = write!(body, " unit=\"{}\"", escape(&x.unit));
        }
        if let Some(s) = x.start {
            let _ = write!(body, " start=\"{}\"", num(s));
        }
        if let Some(of) = x.derivative_of {
            let _ = write!(body, " derivative=\"{}\"", of + 1);
        }
        body.push_str("/>\n    </ScalarVariable>\n");
    }
    body.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for k in 0..lay.outputs.len() {
        let _ = writeln!(body, "      <Unknown index=\"{}\"/>", v.outputs + k + 1);
    }
    body.push_str("    </Outputs>\n    <Derivatives>\n");
    let derivatives: Vec<usize> = v
        .vars
        .iter()
        .enumerate()
        .filter(|(_, x)| x.derivative_of.is_some())
        .map(|(vr, _)| vr)
        .collect();
    for vr in &derivatives {
        let _ = writeln!(body, "      <Unknown index=\"{}\"/>", vr + 1);
    }
    body.push_str("    </Derivatives>\n    <InitialUnknowns>\n");
    // Outputs, calculated parameters, states and derivatives: everything computed at
    // initialization, by index.
    let initial: BTreeSet<usize> = v
        .vars
        .iter()
        .enumerate()
        .filter(|(_, x)| {
            matches!(
                x.kind,
                Kind::Calculated
                    | Kind::RoadOffset
                    | Kind::Output
                    | Kind::State
                    | Kind::Acceleration
            )
        })
        .map(|(vr, _)| vr)
        .collect();
    for vr in initial {
        let _ = writeln!(body, "      <Unknown index=\"{}\"/>", vr + 1);
    }
    body.push_str("    </InitialUnknowns>\n  </ModelStructure>\n");
    let guid = guid(&body);
    let xml = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{guid}\" description=\"{}\" generationTool=\"vdyn-codegen {}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n{body}</fmiModelDescription>\n",
        escape(&lay.name),
        escape(&lay.doc),
        env!("CARGO_PKG_VERSION"),
    );
    (xml, guid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_and_guids() {
        assert_eq!(escape("a<b & \"c\"\n"), "a&lt;b &amp; &quot;c&quot; ");
        let g = guid("x");
        assert_eq!(g.len(), 38);
        assert_eq!(g, guid("x"));
        assert_ne!(g, guid("y"));
    }

    #[test]
    fn base_units_are_the_si_exponents_and_factor() {
        assert_eq!(base_unit("N/m").as_deref(), Some(" kg=\"1\" s=\"-2\""));
        assert_eq!(base_unit("N*s/m").as_deref(), Some(" kg=\"1\" s=\"-1\""));
        assert_eq!(base_unit("kg*m^2").as_deref(), Some(" kg=\"1\" m=\"2\""));
        assert_eq!(
            base_unit("Pa").as_deref(),
            Some(" kg=\"1\" m=\"-1\" s=\"-2\"")
        );
        assert_eq!(base_unit("m/s^2").as_deref(), Some(" m=\"1\" s=\"-2\""));
        assert_eq!(
            base_unit("N*m/rad").as_deref(),
            Some(" kg=\"1\" m=\"2\" s=\"-2\"")
        );
        assert_eq!(
            base_unit("mm").as_deref(),
            Some(" m=\"1\" factor=\"0.001\"")
        );
        assert_eq!(
            base_unit("kN").as_deref(),
            Some(" kg=\"1\" m=\"1\" s=\"-2\" factor=\"1000.0\"")
        );
        assert_eq!(base_unit("1").as_deref(), Some(""));
        // A fractional and a parameter's exponent have no FMI base unit.
        assert_eq!(base_unit("m^0.5"), None);
        assert_eq!(base_unit("N*(s/m)^beta"), None);
        assert_eq!(base_unit("not a unit"), None);
    }
}
