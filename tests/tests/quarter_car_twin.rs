//! The generated quarter car against a hand-written right-hand side at 1000 random states,
//! including states where the wheel has left the road.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_kernels::quarter_car::{self, Params};

/// The quarter car written by hand: coordinates from the free-length configuration, gravity
/// acting, tire `max(0, kt·(h - zu) + ct·(ḣ - vu))`.
fn hand_rhs(x: &[f64; 4], u: &[f64; 2], p: &Params) -> ([f64; 4], f64) {
    let v = |n: &str| p.get(n).unwrap();
    let (g, ms, mu, ks, cs, kt, ct) =
        (v("g"), v("ms"), v("mu"), v("ks"), v("cs"), v("kt"), v("ct"));
    let [zs, zu, vs, vu] = *x;
    let [h, hd] = *u;
    let spring = ks * (zu - zs);
    let damper = cs * (vu - vs);
    let tire = (kt * (h - zu) + ct * (hd - vu)).max(0.0);
    let a_s = (-ms * g + spring + damper) / ms;
    let a_u = (-mu * g - spring - damper + tire) / mu;
    // Scale of the terms, for a relative tolerance that survives cancellation.
    let scale =
        (ms * g + spring.abs() + damper.abs() + kt * (h - zu).abs() + ct * (hd - vu).abs()) / mu;
    ([vs, vu, a_s, a_u], scale)
}

#[test]
fn generated_quarter_car_equals_hand_written() {
    let p = Params::new();
    let mut rng = ChaCha8Rng::seed_from_u64(8608);
    let mut lifted = 0;
    for _ in 0..1000 {
        let x = [
            rng.gen_range(-0.3..0.1),
            rng.gen_range(-0.06..0.03),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        ];
        let u = [rng.gen_range(-0.05..0.05), rng.gen_range(-0.5..0.5)];
        let mut dx = [0.0; 4];
        quarter_car::derivatives(0.0, &x, &u, p.values(), &mut dx);
        let (hand, scale) = hand_rhs(&x, &u, &p);
        for k in 0..4 {
            assert!(
                (dx[k] - hand[k]).abs() <= 1e-12 * scale.max(1.0),
                "component {k} at {x:?}, {u:?}: generated {} vs hand {}",
                dx[k],
                hand[k]
            );
        }
        let mut y = [0.0; quarter_car::N_OUTPUT];
        quarter_car::outputs(0.0, &x, &u, p.values(), &mut y);
        if y[0] == 0.0 {
            lifted += 1;
        }
    }
    // The sample must exercise the lift-off branch too.
    assert!(
        lifted > 50,
        "only {lifted} of 1000 states had the wheel off the road"
    );
}
