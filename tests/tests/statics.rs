//! Static equilibrium of every shipped model: accelerations vanish, and the static axle
//! loads equal a hand statics calculation (the leaf vehicle is statically determinate: the
//! walking beams and equalizers share load equally).

use vdyn_analysis::{static_axle_loads, static_wheel_loads};
use vdyn_kernels::{
    quarter_car, rigid_truck, tractor_semitrailer_air, tractor_semitrailer_air_4axle,
    tractor_semitrailer_leaf, tractor_semitrailer_leaf_4axle,
};
use vdyn_model::{LaneModel, Model, ParamSet, Vector};

fn accelerations_vanish<M: Model>() {
    let p = M::default_params();
    let x = M::equilibrium(&p);
    assert!(
        x.as_ref().iter().all(|v| v.is_finite()),
        "{}: no equilibrium",
        M::NAME
    );
    let mut dx = M::State::zeros();
    M::derivatives(0.0, &x, &M::Input::zeros(), &p, &mut dx);
    let g = M::get_param(&p, "g").unwrap();
    let worst = dx.as_ref()[M::N_COORD..]
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    println!("{}: max |acceleration| at equilibrium {worst:e}", M::NAME);
    assert!(
        worst < 1e-9 * g,
        "{}: residual acceleration {worst:e}",
        M::NAME
    );
    assert!(dx.as_ref()[..M::N_COORD].iter().all(|v| *v == 0.0));
}

#[test]
fn every_model_rests_at_its_equilibrium() {
    accelerations_vanish::<quarter_car::Kernel>();
    accelerations_vanish::<tractor_semitrailer_leaf::Kernel>();
    accelerations_vanish::<tractor_semitrailer_air::Kernel>();
    accelerations_vanish::<tractor_semitrailer_air_4axle::Kernel>();
    accelerations_vanish::<tractor_semitrailer_leaf_4axle::Kernel>();
    accelerations_vanish::<rigid_truck::Kernel>();
}

fn get<M: Model>(p: &M::Params, name: &str) -> f64 {
    M::get_param(p, name).unwrap_or_else(|| panic!("{} has parameter {name}", M::NAME))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1.0)
}

/// Total weight of the tractor and the parts the two share (everything but the semi-trailer).
struct Tractor {
    axle1: f64,
    axle2: f64,
    axle3: f64,
}

/// Hand statics of the tractor given the kingpin load.
fn tractor_hand<M: Model>(p: &M::Params, kingpin: f64) -> Tractor {
    let g = get::<M>(p, "g");
    let (l1, l2, l3, lk1) = (
        get::<M>(p, "l1"),
        get::<M>(p, "l2"),
        get::<M>(p, "l3"),
        get::<M>(p, "lk1"),
    );
    let (m1, ma1, ma2, ma3) = (
        get::<M>(p, "m1"),
        get::<M>(p, "mA1"),
        get::<M>(p, "mA2"),
        get::<M>(p, "mA3"),
    );
    let x23 = (l2 + l3) / 2.0;
    // Tractor body: 2F1 + 2F23 = m1 g + Fk; -l1*2F1 + x23*2F23 - lk1*Fk = 0.
    let front_springs = ((m1 * g + kingpin) * x23 - lk1 * kingpin) / (l1 + x23);
    let tandem_springs = m1 * g + kingpin - front_springs;
    // The walking beams split the tandem spring load (and their own weight) equally.
    Tractor {
        axle1: front_springs + ma1 * g,
        axle2: tandem_springs / 2.0 + ma2 * g,
        axle3: tandem_springs / 2.0 + ma3 * g,
    }
}

/// Hand statics of a leaf semi-trailer with `n` equalized axles (`l4`, `l5`, ...): frame
/// (m2 less the 2(n-1) equalizers) at its CG, the equalizers at their pivots; the equalizers
/// make every spring load equal, so the group acts at the axles' centroid. Returns the
/// axle loads, tractor first, and the spring group's load.
fn leaf_hand<M: Model>(p: &M::Params, n: usize) -> (Vec<f64>, f64) {
    let g = get::<M>(p, "g");
    let (m2, lk2) = (get::<M>(p, "m2"), get::<M>(p, "lk2"));
    let l: Vec<f64> = (4..4 + n).map(|i| get::<M>(p, &format!("l{i}"))).collect();
    let (m_eq, ma) = (get::<M>(p, "m_eq"), get::<M>(p, "mA_t"));
    let equalizers = 2.0 * (n - 1) as f64;
    let frame = (m2 - equalizers * m_eq) * g;
    let moment_about_kingpin = frame * lk2
        + l.windows(2)
            .map(|w| 2.0 * m_eq * g * (lk2 + (w[0] + w[1]) / 2.0))
            .sum::<f64>();
    let centroid = l.iter().sum::<f64>() / n as f64;
    let group = moment_about_kingpin / (lk2 + centroid);
    let kingpin = m2 * g - group;
    let t = tractor_hand::<M>(p, kingpin);
    let mut loads = vec![t.axle1, t.axle2, t.axle3];
    loads.extend(std::iter::repeat_n(group / n as f64 + ma * g, n));
    (loads, group)
}

fn leaf_loads_match<M: LaneModel>(n: usize) -> f64 {
    let p = M::default_params();
    let (hand, group) = leaf_hand::<M>(&p, n);
    let model = static_axle_loads(&ParamSet::of::<M>(&p));
    println!(
        "{} static axle loads [N]: model {model:.1?}\n{:w$}hand  {hand:.1?}",
        M::NAME,
        "",
        w = M::NAME.len() + 24
    );
    assert_eq!(model.len(), hand.len());
    for (a, (m, h)) in M::axles().iter().zip(model.iter().zip(&hand)) {
        assert!(
            close(*m, *h, 1e-9),
            "{}: axle {a}: model {m} N, hand {h} N",
            M::NAME
        );
    }
    group
}

#[test]
fn leaf_axle_loads_match_hand_statics() {
    type M = tractor_semitrailer_leaf::Kernel;
    let group = leaf_loads_match::<M>(3);
    // The paper's derived value for the semi-trailer spring group (model notes: 208,063 N).
    let p = M::default_params();
    let (m2, g, lk2, l5) = (
        get::<M>(&p, "m2"),
        get::<M>(&p, "g"),
        get::<M>(&p, "lk2"),
        get::<M>(&p, "l5"),
    );
    let paper_group = m2 * g * lk2 / (lk2 + l5);
    assert!(
        close(group, paper_group, 2e-3),
        "group {group} vs {paper_group}"
    );
}

/// The same leaf part for four axles: three equalizers per side share the load equally.
#[test]
fn four_equalized_leaf_axles_share_the_load_equally() {
    leaf_loads_match::<tractor_semitrailer_leaf_4axle::Kernel>(4);
}

#[test]
fn total_weight_is_carried_by_the_tires() {
    fn check<M: LaneModel>(masses: &[&str]) {
        let p = M::default_params();
        let g = get::<M>(&p, "g");
        let weight: f64 = masses.iter().map(|n| get::<M>(&p, n)).sum::<f64>() * g;
        let tires: f64 = static_wheel_loads(&ParamSet::of::<M>(&p)).iter().sum();
        assert!(
            close(tires, weight, 1e-10),
            "{}: tires {tires} N, weight {weight} N",
            M::NAME
        );
    }
    let tractor = ["m1", "mA1", "mA2", "mA3", "m2"];
    let mut leaf = tractor.to_vec();
    leaf.extend(["mA_t"; 3]);
    check::<tractor_semitrailer_leaf::Kernel>(&leaf);
    check::<tractor_semitrailer_air::Kernel>(&leaf);
    let mut four = tractor.to_vec();
    four.extend(["mA_t"; 4]);
    check::<tractor_semitrailer_air_4axle::Kernel>(&four);
    check::<tractor_semitrailer_leaf_4axle::Kernel>(&four);
    check::<quarter_car::Kernel>(&["ms", "mu"]);
    check::<rigid_truck::Kernel>(&["m_body", "mA_front", "mA_rear", "mA_rear"]);
}

/// The static air-spring forces of a model, in output order.
fn air_spring_forces<M: Model>(p: &M::Params) -> Vec<f64> {
    let x = M::equilibrium(p);
    let mut y = M::Output::zeros();
    M::outputs(0.0, &x, &M::Input::zeros(), p, &mut y);
    M::output_names()
        .iter()
        .zip(y.as_ref())
        .filter(|(n, _)| n.starts_with("air_force_"))
        .map(|(_, v)| *v)
        .collect()
}

/// The levelled air semi-trailer against a hand calculation: the statics solve the levelling
/// valve's setting `air_level` so that the frame sits level (Eq. 13, a levelling valve);
/// then the semi-trailer's sprung load on its axle group, m2·g·lk2/(lk2 + x̄) with x̄ the
/// mean axle position, splits equally over the `n` springs, every semi-trailer axle carries
/// that share of two springs plus its own weight, and the paper's p0 balances a share with
/// (p0 - pa)·Ae to within its rounding. Checked at the defaults and after a load change (the
/// valve relevels), with `air_level` itself not settable.
fn air_loads_are_levelled<M: LaneModel>(axles: &[&str]) -> f64 {
    let check = |p: &M::Params| {
        let x = M::equilibrium(p);
        let pitch = M::coordinate_names()
            .iter()
            .position(|c| *c == "trailer.pitch")
            .unwrap();
        assert!(
            x.as_ref()[pitch].abs() < 1e-12,
            "frame pitch {:e}",
            x.as_ref()[pitch]
        );
        let (m2, g, lk2) = (get::<M>(p, "m2"), get::<M>(p, "g"), get::<M>(p, "lk2"));
        let positions: Vec<f64> = axles
            .iter()
            .map(|a| get::<M>(p, &format!("l{a}")))
            .collect();
        let mean = positions.iter().sum::<f64>() / positions.len() as f64;
        let springs = 2.0 * axles.len() as f64;
        let share = m2 * g * lk2 / (lk2 + mean) / springs;
        let axle_hand = 2.0 * share + get::<M>(p, "mA_t") * g;
        let loads = static_axle_loads(&ParamSet::of::<M>(p));
        let trailer = &loads[3..];
        assert_eq!(trailer.len(), axles.len());
        for (a, f) in axles.iter().zip(trailer) {
            assert!(
                close(*f, axle_hand, 1e-9),
                "axle {a}: {f} N vs hand {axle_hand} N"
            );
        }
        let forces = air_spring_forces::<M>(p);
        assert_eq!(forces.len() as f64, springs);
        for f in &forces {
            assert!(close(*f, share, 1e-9), "spring {f} N vs share {share} N");
        }
        (trailer.to_vec(), share)
    };
    let p = M::default_params();
    let (loads, share) = check(&p);
    let eq13 = (get::<M>(&p, "p0") - get::<M>(&p, "pa")) * get::<M>(&p, "Ae");
    println!(
        "{}: static axle loads {loads:.1?} N, spring share {share:.1} N, (p0 - pa)*Ae = {eq13:.1} N, valve setting {:.4} m",
        M::NAME,
        get::<M>(&p, "air_level")
    );
    let mut heavier = p.clone();
    M::set_param(&mut heavier, "m2", 1.1 * get::<M>(&p, "m2")).unwrap();
    let (more, _) = check(&heavier);
    assert!(
        more[0] > loads[0],
        "the valve relevels a heavier load: {more:?}"
    );
    assert_eq!(
        M::set_param(&mut heavier.clone(), "air_level", 0.0),
        Err(vdyn_model::ParamError::Derived)
    );
    (eq13 - share).abs() / share
}

#[test]
fn air_semitrailers_are_levelled_with_equal_loads() {
    // Eq. 13 with the paper's p0: 34,679 N against the 34,677 N share.
    let off = air_loads_are_levelled::<tractor_semitrailer_air::Kernel>(&["4", "5", "6"]);
    assert!(off < 1e-4, "{off}");
    // The 4-axle variant's p0 is the share of eight springs (its spec), so it balances exactly.
    let off =
        air_loads_are_levelled::<tractor_semitrailer_air_4axle::Kernel>(&["4", "5", "6", "7"]);
    assert!(off < 1e-12, "{off}");
}
