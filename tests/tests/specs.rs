//! Every shipped spec parses, validates and generates, with the coordinate counts stated in
//! the README. The paper counts 26 (leaf) and 28 (air) degrees of freedom; vdyn has 5 fewer in
//! each, for these reasons:
//! - x1, x2 (2): the forward speed is constant, so the longitudinal coordinates are prescribed;
//! - z2 (1): the fifth wheel is a vertical pin, so the semi-trailer's heave follows the tractor;
//! - θ11, θ12 (2): the walking beams are dependent bodies, their angle fixed by axles 2 and 3
//!   (sin θ = (ξ3 - ξ2)/a; model notes).

use std::path::Path;

use vdyn_kernels::{
    quarter_car, rigid_truck, tractor_semitrailer_air, tractor_semitrailer_air_4axle,
    tractor_semitrailer_leaf, tractor_semitrailer_leaf_4axle,
    tractor_semitrailer_leaf_frame_dampers,
};

/// The 4-axle leaf variant adds axle 7 (heave, roll) and a third equalizer per side; the
/// rigid truck is a frame (heave, pitch, roll), three axles (heave, roll) and four air masses;
/// the frame-damper variant only moves the leaf vehicle's dampers.
const EXPECTED: [(&str, usize); 7] = [
    ("quarter_car", 2),
    ("tractor_semitrailer_leaf", 21),
    ("tractor_semitrailer_leaf_frame_dampers", 21),
    ("tractor_semitrailer_air", 23),
    ("tractor_semitrailer_air_4axle", 27),
    ("tractor_semitrailer_leaf_4axle", 25),
    ("rigid_truck", 13),
];

#[test]
fn every_shipped_spec_generates_with_the_stated_coordinates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs");
    let mut seen = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let g = vdyn_codegen::generate_file(&path)
            .unwrap_or_else(|r| panic!("{}:\n{r}", path.display()));
        let (_, n) = EXPECTED
            .iter()
            .find(|(name, _)| *name == g.name)
            .unwrap_or_else(|| panic!("unexpected model {}", g.name));
        assert_eq!(g.stats.coordinates, *n, "{}", g.name);
        assert_eq!(g.stats.states, 2 * n);
        println!(
            "{:32} {:2} coordinates; derivatives: {:.0} ops as trees, {} after CSE, {} per call",
            g.name,
            n,
            g.stats.derivatives_tree_ops,
            g.stats.derivatives_dag_ops,
            g.stats.derivatives_kernel_ops
        );
        seen.push(g.name);
    }
    seen.sort();
    let mut want: Vec<&str> = EXPECTED.iter().map(|(n, _)| *n).collect();
    want.sort();
    assert_eq!(seen, want);
}

#[test]
fn compiled_kernels_have_the_stated_coordinates() {
    assert_eq!(quarter_car::N_COORD, 2);
    assert_eq!(tractor_semitrailer_leaf::N_COORD, 21);
    assert_eq!(tractor_semitrailer_air::N_COORD, 23);
    assert_eq!(tractor_semitrailer_air_4axle::N_COORD, 27);
    assert_eq!(tractor_semitrailer_leaf_4axle::N_COORD, 25);
    assert_eq!(tractor_semitrailer_leaf_frame_dampers::N_COORD, 21);
    assert_eq!(rigid_truck::N_COORD, 13);
    assert_eq!(vdyn_kernels::MODEL_NAMES.len(), EXPECTED.len());
    // Six air-mass coordinates replace the leaf's four equalizer angles.
    assert_eq!(
        tractor_semitrailer_air::COORDINATES
            .iter()
            .filter(|c| c.ends_with(".internal"))
            .count(),
        6
    );
    assert_eq!(
        tractor_semitrailer_leaf::COORDINATES
            .iter()
            .filter(|c| c.starts_with("rocker_"))
            .count(),
        4
    );
    // Twelve wheels on six axles; the variant has fourteen on seven.
    assert_eq!(tractor_semitrailer_leaf::N_WHEEL, 12);
    assert_eq!(
        tractor_semitrailer_leaf::AXLES,
        ["1", "2", "3", "4", "5", "6"]
    );
    assert_eq!(tractor_semitrailer_air_4axle::N_WHEEL, 14);
    assert_eq!(tractor_semitrailer_leaf_4axle::N_WHEEL, 14);
    assert_eq!(
        tractor_semitrailer_leaf_4axle::COORDINATES
            .iter()
            .filter(|c| c.starts_with("rocker_"))
            .count(),
        6
    );
    // The truck's parts, used with prefixes: front axle on leaf springs, tandem on air.
    assert_eq!(rigid_truck::AXLES, ["1", "2", "3"]);
    assert!(rigid_truck::COORDINATES.contains(&"front_axle_1.z"));
    assert!(rigid_truck::COORDINATES.contains(&"rear_air_3R.internal"));
    assert!(rigid_truck::OUTPUTS.contains(&"front_spring_force_1L"));
}

#[test]
fn road_channels_are_delayed_by_axle_position() {
    let p = tractor_semitrailer_leaf::Params::new();
    let mut offsets = [0.0; tractor_semitrailer_leaf::N_ROAD];
    tractor_semitrailer_leaf::road_offsets(p.values(), &mut offsets);
    // Left and right channels of an axle share its offset; axles are in order.
    for w in tractor_semitrailer_leaf::WHEELS.chunks(2) {
        assert_eq!(offsets[w[0].road], offsets[w[1].road]);
    }
    let axle_offsets: Vec<f64> = tractor_semitrailer_leaf::WHEELS
        .iter()
        .step_by(2)
        .map(|w| offsets[w.road])
        .collect();
    assert_eq!(axle_offsets[0], 0.0);
    assert!(
        axle_offsets.windows(2).all(|a| a[1] > a[0]),
        "{axle_offsets:?}"
    );
    // The model notes' positions behind axle 1: 3.050, 4.350 (tractor), 11.310, 12.620, 13.930 m.
    let get = |n: &str| p.get(n).unwrap();
    assert!((axle_offsets[1] - (get("l1") + get("l2"))).abs() < 1e-12);
    assert!((axle_offsets[3] - (get("l1") + get("lk1") + get("lk2") + get("l4"))).abs() < 1e-12);
}

/// The default leaf vehicle puts the semi-trailer's dampers where Eq. A7 with A10 puts them
/// (between the axle and the spring's upper point, which the equalizers move); the named
/// variant puts them between axle and frame, and is otherwise the same model in the same order.
#[test]
fn leaf_dampers_sit_at_the_spring_seats_and_the_variant_at_the_frame() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/specs");
    let load = |name: &str| {
        vdyn_spec::load(&dir.join(format!("{name}.toml"))).unwrap_or_else(|r| panic!("{r}"))
    };
    let (printed, frame) = (
        load("tractor_semitrailer_leaf"),
        load("tractor_semitrailer_leaf_frame_dampers"),
    );
    for (spec, upper) in [(&printed, "seat"), (&frame, "frame")] {
        for i in ["4", "5", "6"] {
            for s in ["L", "R"] {
                let d = spec
                    .elements
                    .iter()
                    .find(|e| e.name == format!("damper_{i}{s}"))
                    .unwrap_or_else(|| panic!("{}: damper_{i}{s}", spec.name));
                assert_eq!(d.ends[0].text, format!("axle_seat_{i}{s}"));
                assert_eq!(d.ends[1].text, format!("{upper}_{i}{s}"), "{}", spec.name);
                let spring = format!("spring_{i}{s}");
                let sp = spec.elements.iter().find(|e| e.name == spring).unwrap();
                if upper == "seat" {
                    assert_eq!(
                        d.ends[1].text, sp.ends[1].text,
                        "damper and spring share z_ij"
                    );
                }
            }
        }
    }
    let names = |s: &vdyn_spec::Spec| {
        s.elements
            .iter()
            .map(|e| e.name.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&printed), names(&frame));
    assert_eq!(printed.params.len(), frame.params.len());
}
