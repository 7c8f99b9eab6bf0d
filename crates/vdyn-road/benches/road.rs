//! Road benchmarks: generating a default 2 km profile pair, and one `fill` call.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use vdyn_model::Track;
use vdyn_road::{RoadClass, RoadInput, RoadSpec, TrackModel};

fn generation(c: &mut Criterion) {
    let mut g = c.benchmark_group("generate_2km");
    for (name, tracks) in [
        ("identical", TrackModel::Identical),
        ("independent", TrackModel::Independent),
        ("isotropic", TrackModel::Isotropic { track_width_m: 1.8 }),
    ] {
        let spec = RoadSpec {
            tracks,
            ..RoadSpec::new(RoadClass::C, 1)
        };
        g.bench_function(name, |b| b.iter(|| black_box(&spec).generate()));
    }
    g.finish();
}

fn fill(c: &mut Criterion) {
    let spec = RoadSpec {
        tracks: TrackModel::Independent,
        ..RoadSpec::new(RoadClass::C, 1)
    };
    let road = spec.generate().expect("valid spec");
    // Twelve channels: six axles, two tracks, like a tractor semi-trailer.
    let offsets: Vec<f64> = (0..12).map(|i| (i / 2) as f64 * 1.7).collect();
    let tracks: Vec<Track> = (0..12)
        .map(|i| {
            if i % 2 == 0 {
                Track::Left
            } else {
                Track::Right
            }
        })
        .collect();
    let input = RoadInput::new(road, 22.0, offsets, tracks).expect("valid input");
    let mut u = [0.0; 24];
    let mut t = 0.0;
    c.bench_function("fill_12_channels", |b| {
        b.iter(|| {
            t += 1.3e-3;
            input.fill(black_box(t), &mut u);
            black_box(&u);
        })
    });
}

criterion_group!(benches, generation, fill);
criterion_main!(benches);
