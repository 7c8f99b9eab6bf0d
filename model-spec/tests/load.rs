//! Valid specs: what the loader hands the generator.

use std::path::Path;

use vdyn_spec::*;

fn semitrailer() -> Spec {
    load(Path::new("tests/data/semitrailer.toml")).unwrap_or_else(|r| panic!("{r}"))
}

#[test]
fn multi_body_round_trip() {
    let s = semitrailer();
    assert_eq!(s.name, "semitrailer_test");
    assert!(s.doc.starts_with("Tractor with a pinned"));
    assert_eq!(s.bodies.len(), 9);
    assert_eq!(s.points.len(), 16);
    assert_eq!(s.joints.len(), 5);
    assert_eq!(s.roads.len(), 6);
    assert_eq!(s.elements.len(), 15);
    assert_eq!(s.outputs.len(), 6);
    assert_eq!(s.params.len(), 39);
    assert_eq!(s.params[s.gravity].name, "g");
    assert_eq!(s.sources.files.len(), 1);
    assert_eq!(s.sources.files[0].display, "tests/data/semitrailer.toml");
}

#[test]
fn template_expansion_order_and_text() {
    let s = semitrailer();
    let frames: Vec<&str> = s
        .points
        .iter()
        .map(|p| p.name.as_str())
        .filter(|n| n.starts_with("frame_") && !n.starts_with("frame_1"))
        .collect();
    assert_eq!(frames, ["frame_4L", "frame_4R", "frame_5L", "frame_5R"]);
    let bodies: Vec<&str> = s.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(
        bodies,
        [
            "tractor", "trailer", "axle_4", "axle_5", "axle_1", "eqb_L", "eqb_R", "tandem_L",
            "tandem_R"
        ]
    );
    let p = &s.points[s.point_index("frame_5R").unwrap()];
    let PointDef::OnBody { body, x, y, plus } = &p.def else {
        panic!("on a body")
    };
    assert_eq!(*body, s.body_index("trailer").unwrap());
    assert_eq!(x.text, "l5");
    assert_eq!(y.text, "-1*w5");
    let plus = plus.as_ref().unwrap();
    assert_eq!(plus.text, "-(c/4)*sin(eq45_R.angle)");
    assert!(plus
        .node
        .refs()
        .contains(&Ref::JointCoord(s.joint_index("eq45_R").unwrap())));
    // Every instance keeps the span of the template's string.
    let q = &s.points[s.point_index("frame_4L").unwrap()];
    let PointDef::OnBody { y: y4, .. } = &q.def else {
        panic!()
    };
    assert_eq!(y4.span, y.span);
    assert_eq!(
        s.sources.location(y.span),
        "tests/data/semitrailer.toml:116:5"
    );
}

#[test]
fn references_resolve_to_indices() {
    let s = semitrailer();
    let spring = &s.elements[s.element_index("spring_4L").unwrap()];
    assert_eq!(spring.law, vdyn_spec::Law::Spring);
    assert!(
        matches!(spring.ends[0].node, ExprNode::Ref(Ref::Point(i)) if i == s.point_index("axle_4L").unwrap())
    );
    assert!(
        matches!(spring.ends[1].node, ExprNode::Ref(Ref::Point(i)) if i == s.point_index("frame_4L").unwrap())
    );
    let keys: Vec<&str> = spring.args.iter().map(|(k, _)| k.key()).collect();
    assert_eq!(keys, ["k", "stop_compression", "stop_rebound", "k_stop"]);
    assert!(
        matches!(spring.args[0].1.node, ExprNode::Ref(Ref::Param(i)) if i == s.param_index("C4").unwrap())
    );
    assert_eq!((spring.road, spring.axle.as_deref()), (None, None));

    let tire = &s.elements[s.element_index("tire_5R").unwrap()];
    let road = s.road_index("road_5R").unwrap();
    assert_eq!(tire.road, Some(road));
    assert_eq!(tire.axle.as_deref(), Some("5"));
    assert!(matches!(tire.ends[0].node, ExprNode::Ref(Ref::Road(r)) if r == road));
    assert_eq!(tire.ends[0].text, "road_5R");
    assert!(
        matches!(tire.ends[1].node, ExprNode::Ref(Ref::Point(i)) if i == s.point_index("axle_5R").unwrap())
    );
    assert_eq!(s.roads[road].track, Track::Right);

    let pin = &s.joints[s.joint_index("fifth_wheel").unwrap()];
    let JointKind::Pin {
        parent,
        child,
        x,
        y,
    } = &pin.kind
    else {
        panic!("pin")
    };
    assert_eq!(
        (*parent, *child),
        (
            s.point_index("fw").unwrap(),
            s.body_index("trailer").unwrap()
        )
    );
    assert_eq!((x.text.as_str(), y.text.as_str()), ("-lk2", "0"));

    let out = &s.outputs[s.output_index("air_w").unwrap()];
    let air = s.element_index("air_1L").unwrap();
    assert!(out.expr.node.uses_derivatives());
    let refs: Vec<Ref> = out
        .expr
        .node
        .refs()
        .into_iter()
        .filter(|r| !matches!(r, Ref::Param(_)))
        .collect();
    assert_eq!(
        refs,
        [
            Ref::Element(air, ElementQty::Internal),
            Ref::Pose(s.body_index("tractor").unwrap(), Pose::Pitch),
            Ref::Element(
                s.element_index("spring_4L").unwrap(),
                ElementQty::Deflection
            ),
        ]
    );
    let seat = &s.points[s.point_index("seat").unwrap()];
    let PointDef::Expr(e) = &seat.def else {
        panic!("expr point")
    };
    assert!(e.node.refs().contains(&Ref::Time));
    assert_eq!(s.bodies[s.body_index("tandem_L").unwrap()].mass.text, "750");
    assert_eq!(
        s.bodies[s.body_index("trailer").unwrap()].dofs,
        [Pose::Pitch, Pose::Roll]
    );
}

#[test]
fn parameters_are_ordered_and_evaluated() {
    let s = semitrailer();
    let names: Vec<&str> = s.params.iter().map(|p| p.name.as_str()).collect();
    // Jy2 uses L2, written after it: L2 moves before Jy2, everything else keeps spec order.
    assert_eq!(
        &names[..8],
        ["g", "m1", "Jy1", "Jx1", "m2", "L2", "Jy2", "Jx2"]
    );
    for (i, p) in s.params.iter().enumerate() {
        if let ParamValue::Derived(e) = &p.value {
            for r in e.node.refs() {
                let Ref::Param(j) = r else {
                    panic!("param exprs use params only")
                };
                assert!(j < i, "{} uses a later parameter", p.name);
            }
            assert_eq!(p.provenance, Provenance::Derived);
        }
    }
    let v = s.param_values();
    assert_eq!(v.len(), s.params.len());
    let at = |n: &str| v[s.param_index(n).unwrap()];
    assert_eq!(at("Jy2"), 36210.0 * 144.0 / 12.0);
    assert!((at("C_ez") - 1.4 * 5.0e5 * 0.06 * 0.06 / 0.05).abs() < 1e-6);
    assert_eq!(at("C_stop"), 1.0e7);
    assert_eq!(
        s.params[s.param_index("m1").unwrap()].provenance,
        Provenance::Paper
    );
    assert_eq!(s.params[s.param_index("m1").unwrap()].note, "Table A1 #16");
    assert_eq!(s.params[s.param_index("Jx1").unwrap()].unit, "kg m^2");
    // Evaluating a body mass with these values.
    assert_eq!(eval::eval(&s.bodies[1].mass.node, &v), 36210.0);
}

#[test]
fn spans_locate_items() {
    let s = semitrailer();
    let b = &s.bodies[s.body_index("trailer").unwrap()];
    assert_eq!(
        s.sources.location(b.span),
        "tests/data/semitrailer.toml:59:1"
    );
    assert_eq!(
        s.sources.location(b.mass.span),
        "tests/data/semitrailer.toml:61:8"
    );
    let e = &s.elements[s.element_index("air_1L").unwrap()];
    assert_eq!(
        s.sources.location(e.law_span),
        "tests/data/semitrailer.toml:197:7"
    );
    // The generator reports through the same machinery.
    let d = Diagnostic::error(b.mass.span, "mass too large").with_help("check units");
    let r = Report::from_diagnostic(s.sources.clone(), d);
    assert_eq!(
        r.to_string(),
        "error: mass too large\n  --> tests/data/semitrailer.toml:61:8\n   |\n61 | mass = \"m2\"\n   |        ^^^^\n   = help: check units\n"
    );
}
