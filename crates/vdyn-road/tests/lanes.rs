//! The lane reader gives every lane the bits of the one-run look-up with its fade-in.

use vdyn_model::{Lanes, Real, Track};
use vdyn_road::{fade_in, FadedRoad, LaneRoads, RoadClass, RoadInput, RoadSpec, TrackModel};

const N: usize = 4;

fn input(
    class: RoadClass,
    seed: u64,
    speed: f64,
    offsets: &[f64],
    tracks: TrackModel,
) -> RoadInput {
    let mut spec = RoadSpec::new(class, seed);
    spec.tracks = tracks;
    let road = match spec.generate() {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let sides = [Track::Left, Track::Right];
    let tracks = (0..offsets.len()).map(|i| sides[i % 2]).collect();
    match RoadInput::new(road, speed, offsets.to_vec(), tracks) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

/// Four lanes of different roads, speeds, offsets and fade-ins, read like RK4 reads them
/// (start, midpoint twice, end) and then at jumps, against the scalar fill with cursors.
#[test]
fn every_lane_reads_the_bits_of_the_scalar_look_up() {
    // Axles 0, 3.2 and 4.5 m behind the front, left and right wheels; lane 2's rear axles
    // sit elsewhere, lane 3 has independent tracks.
    let axles = |rear: f64| [0.0, 0.0, 3.2, 3.2, rear, rear];
    let identical = TrackModel::Identical;
    let roads = [
        input(RoadClass::C, 1, 16.7, &axles(4.5), identical),
        input(RoadClass::A, 2, 5.6, &axles(4.5), identical),
        input(RoadClass::E, 3, 27.8, &axles(5.1), identical),
        input(RoadClass::C, 4, 11.1, &axles(4.5), TrackModel::Independent),
    ];
    let ramps = [0.5, 0.0, 1.25, 0.5];
    let dt = [1e-3, 1e-3, 2.5e-4, 5e-4];
    let channels = roads[0].channels();
    let mut lanes = LaneRoads::<Lanes<N>>::new(channels);
    lanes.load(|i| FadedRoad {
        input: &roads[i],
        ramp_s: ramps[i],
    });
    let mut cursors: Vec<_> = roads.iter().map(RoadInput::cursors).collect();
    let mut want = vec![0.0; 2 * channels];
    let mut got = vec![Lanes::<N>::from(0.0); 2 * channels];
    let mut check = |t: [f64; N], lanes: &mut LaneRoads<Lanes<N>>| {
        lanes.fill(Lanes::from_fn(|i| t[i]), &mut got, |i| Some(&roads[i]));
        for i in 0..N {
            roads[i].fill_with(t[i], &mut want, &mut cursors[i]);
            fade_in(channels, ramps[i], t[i], &mut want);
            for (c, (g, w)) in got.iter().zip(&want).enumerate() {
                assert_eq!(
                    g.lane(i).to_bits(),
                    w.to_bits(),
                    "lane {i} entry {c} at {}",
                    t[i]
                );
            }
        }
    };
    for k in 0..3000u64 {
        check(core::array::from_fn(|i| k as f64 * dt[i]), &mut lanes);
        check(
            core::array::from_fn(|i| k as f64 * dt[i] + 0.5 * dt[i]),
            &mut lanes,
        );
        check(core::array::from_fn(|i| (k + 1) as f64 * dt[i]), &mut lanes);
    }
    // Jumps back and forth, before the start and far beyond one period.
    for t in [
        [0.2, 90.0, -3.0, 1e4],
        [0.2, 0.1, 0.0, 7.5],
        [-1e3, 3.3, 1e6, 0.25],
    ] {
        check(t, &mut lanes);
    }
}

#[test]
fn a_lane_of_another_channel_count_or_a_short_buffer_reads_nan() {
    let two = input(RoadClass::B, 5, 10.0, &[0.0, 0.0], TrackModel::Identical);
    let four = input(
        RoadClass::B,
        6,
        10.0,
        &[0.0, 0.0, 3.0, 3.0],
        TrackModel::Identical,
    );
    let mut lanes = LaneRoads::<Lanes<2>>::new(2);
    let roads = [&two, &four];
    lanes.load(|i| FadedRoad {
        input: roads[i],
        ramp_s: 0.0,
    });
    let mut u = vec![Lanes::<2>::from(0.0); 4];
    lanes.fill(Lanes::from(1.0), &mut u, |i| Some(roads[i]));
    let mut want = [0.0; 4];
    two.fill(1.0, &mut want);
    for (c, v) in u.iter().enumerate() {
        assert_eq!(v.lane(0).to_bits(), want[c].to_bits());
        assert!(v.lane(1).is_nan(), "entry {c}");
    }
    let mut short = vec![Lanes::<2>::from(0.0); 3];
    lanes.fill(Lanes::from(1.0), &mut short, |i| Some(roads[i]));
    assert!(short
        .iter()
        .all(|v| v.lane(0).is_nan() && v.lane(1).is_nan()));
}
