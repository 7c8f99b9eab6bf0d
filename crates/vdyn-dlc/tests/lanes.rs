//! Load statistics in lanes are, lane by lane, the bits of the scalar statistics: with lanes
//! that skip samples, lift-offs, and batches taken out and pushed into a [`BatchStats`].

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vdyn_dlc::{BatchStats, LaneLoad, LoadStats};
use vdyn_model::{Lanes, Real};

type L = Lanes<4>;

#[test]
fn every_lane_has_the_bits_of_its_own_scalar_statistics() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let f_static = 4.0e4;
    let mut lanes = LaneLoad::<L>::new();
    let mut scalar: Vec<LoadStats> = (0..4).map(|_| LoadStats::new(f_static).unwrap()).collect();
    for k in 0..5000 {
        // Lane 2 takes every third sample only; lane 3 none of the first 1000.
        let live = [true, true, k % 3 == 0, k >= 1000];
        let f = L::from_fn(|i| {
            let x: f64 = rng.gen_range(-0.5..1.5);
            // Some samples at or below zero (lift-off), one exactly zero.
            if k == 77 && i == 1 {
                0.0
            } else {
                f_static * x
            }
        });
        lanes.push(f, L::from_fn(|i| if live[i] { 1.0 } else { 0.0 }));
        for (i, s) in scalar.iter_mut().enumerate() {
            if live[i] {
                s.push(f.lane(i));
            }
        }
    }
    for (i, s) in scalar.iter().enumerate() {
        assert_eq!(lanes.count(i), s.count(), "lane {i}");
        let got = lanes.take(i, f_static);
        assert_eq!(got, *s, "lane {i}");
        assert!(s.liftoff_fraction() > 0.1, "lane {i} has lift-offs");
        assert_eq!(lanes.count(i), 0, "taking empties lane {i}");
    }
}

#[test]
fn batches_taken_from_lanes_give_the_batch_statistics_of_pushing_one_by_one() {
    let (f_static, n) = (1.0e4, 1003);
    let mut one_by_one = BatchStats::for_record(f_static, n, 4).unwrap();
    let mut pushed = BatchStats::for_record(f_static, n, 4).unwrap();
    let mut lanes = LaneLoad::<Lanes<1>>::new();
    for k in 0..n {
        let f = f_static * (1.0 + 0.1 * (k as f64 * 0.37).sin());
        one_by_one.push(f);
        lanes.push(Lanes::splat(f), Lanes::splat(1.0));
        if lanes.count(0) == pushed.batch_len() {
            pushed.push_batch(lanes.take(0, f_static)).unwrap();
        }
    }
    pushed.push_batch(lanes.take(0, f_static)).unwrap();
    assert_eq!(pushed, one_by_one);
    // A stretch onto a running batch, or longer than a batch, is refused.
    assert!(pushed
        .push_batch(LoadStats::new(f_static).unwrap())
        .is_err());
}
