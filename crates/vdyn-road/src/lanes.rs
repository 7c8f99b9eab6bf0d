//! Road inputs read in SIMD lanes: one [`RoadInput`] per lane (its own road, speed, offsets
//! and fade-in), every channel's height and rate computed for all lanes at once, with the
//! very operations [`RoadInput::fill_with`] and [`crate::fade_in`] perform on one lane, so
//! every lane gets the bits of the scalar look-up.
//!
//! Per lane and channel the reader keeps the cubic of the interval it read last (as a
//! [`crate::Cursor`] does). A wheel at constant speed stays in one interval for several
//! steps, so a look-up is, for all lanes together, the position in the interval
//! `s = (x − x0)/dx − k`, one test that every lane's `s` is in `[0, 1)`, and the cubic's
//! Horner steps; a lane that left its interval looks up its new one alone. Where `s` is in
//! `[0, 1)`, `k = ⌊(x − x0)/dx⌋` (a difference of two doubles is negative when the first is
//! smaller and at least 1 when it exceeds the second by 1), so the fast path reads the
//! interval the scalar look-up reads, at the same `s`.

use vdyn_model::Real;

use crate::fade::ramp;
use crate::RoadInput;

/// A lane's road: its input and the fade-in time (s; 0 for none) of [`crate::fade_in`].
#[derive(Clone, Copy, Debug)]
pub struct FadedRoad<'a> {
    /// The road input.
    pub input: &'a RoadInput,
    /// The fade-in time, s.
    pub ramp_s: f64,
}

/// The road inputs of the lanes of `R` (see the module documentation). Allocation-free
/// after [`LaneRoads::new`]. Every method that computes in lanes is inlined into its caller
/// (the lane types' operations compile to vector instructions only inside the caller's
/// instruction-set context); the look-up of a new interval is scalar.
#[derive(Clone, Debug)]
pub struct LaneRoads<R> {
    channels: usize,
    speed: R,
    ramp_s: Vec<f64>,
    /// The longest fade-in of the lanes.
    ramp_until: f64,
    /// Per channel: the offset, the track's first sample and `1/dx`, in lanes.
    offset: Vec<R>,
    x0: Vec<R>,
    inv_dx: Vec<R>,
    /// Per channel and lane (`c·LANES + i`): the unwrapped index of the interval read last
    /// (NaN: none).
    interval: Vec<f64>,
    /// Per channel, coefficient and lane (`(c·COEFFICIENTS + j)·LANES + i`): the cubic of that
    /// interval, heights `h₀..h₃` then slopes `d₀..d₂`.
    cubic: Vec<f64>,
    /// Per channel: the earlier channel every lane reads the same values from (its own
    /// index when it is computed).
    copy_of: Vec<usize>,
    /// Per lane: the position in the interval.
    s: Vec<f64>,
}

/// The coefficients of one interval's cubic: 4 of the height, 3 of the slope.
const COEFFICIENTS: usize = 7;

impl<R: Real> LaneRoads<R> {
    /// A reader for inputs of `channels` road channels (models with `n_road = channels`).
    pub fn new(channels: usize) -> Self {
        let zero = R::from(0.0);
        let lanes = R::LANES;
        LaneRoads {
            channels,
            speed: zero,
            ramp_s: vec![0.0; lanes],
            ramp_until: 0.0,
            offset: vec![zero; channels],
            x0: vec![zero; channels],
            inv_dx: vec![zero; channels],
            interval: vec![f64::NAN; channels * lanes],
            cubic: vec![0.0; channels * COEFFICIENTS * lanes],
            copy_of: (0..channels).collect(),
            s: vec![0.0; lanes],
        }
    }

    /// Number of road channels.
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// Take the road of every lane `i` from `road_of(i)` (each with [`LaneRoads::channels`]
    /// channels; a lane with another count reads NaN). Forgets the intervals read so far.
    #[inline(always)]
    pub fn load<'a>(&mut self, road_of: impl Fn(usize) -> FadedRoad<'a>) {
        let n = self.channels;
        let ok = |i: usize| road_of(i).input.channels() == n;
        self.speed = R::from_fn(|i| {
            if ok(i) {
                road_of(i).input.speed()
            } else {
                f64::NAN
            }
        });
        self.ramp_until = 0.0;
        for (i, ramp_s) in self.ramp_s.iter_mut().enumerate() {
            *ramp_s = road_of(i).ramp_s;
            self.ramp_until = self.ramp_until.max(*ramp_s);
        }
        self.interval.fill(f64::NAN);
        for c in 0..n {
            let lane = |i: usize| ok(i).then(|| road_of(i).input.channel(c));
            self.offset[c] = R::from_fn(|i| lane(i).map_or(f64::NAN, |(o, _, _)| o));
            self.x0[c] = R::from_fn(|i| lane(i).map_or(f64::NAN, |(_, p, _)| p.scale().0));
            self.inv_dx[c] = R::from_fn(|i| lane(i).map_or(f64::NAN, |(_, p, _)| p.scale().1));
            // A copy only where every lane copies the same channel; the values are the
            // same bits either way (the same profile at the same offset).
            let first = lane(0).map_or(c, |(_, _, j)| j);
            let shared = (0..R::LANES).all(|i| lane(i).is_some_and(|(_, _, j)| j == first));
            self.copy_of[c] = if shared && first < c { first } else { c };
        }
    }

    /// Write `[h_0.., ḣ_0..]` of every lane at its time `t` into `u` (length
    /// `2·channels()`, else every entry is NaN), faded in; `road_of(i)` is lane `i`'s input
    /// as given to [`LaneRoads::load`] (a lane without one reads NaN).
    #[inline(always)]
    pub fn fill<'a>(
        &mut self,
        t: R,
        u: &mut [R],
        road_of: impl Fn(usize) -> Option<&'a RoadInput>,
    ) {
        let n = self.channels;
        let lanes = R::LANES;
        if u.len() != 2 * n {
            u.fill(R::from(f64::NAN));
            return;
        }
        let (heights, rates) = u.split_at_mut(n);
        let x_front = self.speed * t;
        let (zero, one) = (R::from(0.0), R::from(1.0));
        // Every lane's bit.
        let every = u32::MAX >> (32 - lanes);
        for c in 0..n {
            let j = self.copy_of[c];
            if j < c {
                heights[c] = heights[j];
                rates[c] = rates[j];
                continue;
            }
            // `(x − x0)/dx` at `x = x_front − offset`, in the scalar look-up's order.
            let scaled = (x_front - self.offset[c] - self.x0[c]) * self.inv_dx[c];
            let first = c * lanes;
            let mut s = scaled - R::load(&self.interval[first..first + lanes]);
            // The lanes with `s` in [0, 1) (not NaN), tested in lanes.
            let inside = R::gt_mask(one, s) & !R::gt_mask(zero, s);
            if inside != every {
                s.store(&mut self.s);
                for i in (0..lanes).filter(|i| inside & (1 << i) == 0) {
                    self.enter(c, i, scaled.lane(i), road_of(i));
                }
                s = R::load(&self.s);
            }
            let (h0, h1, h2, h3) = (
                self.coefficient(c, 0),
                self.coefficient(c, 1),
                self.coefficient(c, 2),
                self.coefficient(c, 3),
            );
            let (d0, d1, d2) = (
                self.coefficient(c, 4),
                self.coefficient(c, 5),
                self.coefficient(c, 6),
            );
            heights[c] = h0 + s * (h1 + s * (h2 + s * h3));
            rates[c] = self.speed * (d0 + s * (d1 + s * d2));
        }
        self.fade(t, heights, rates);
    }

    /// Coefficient `j` of channel `c`'s cubics, in lanes.
    #[inline(always)]
    fn coefficient(&self, c: usize, j: usize) -> R {
        let from = (c * COEFFICIENTS + j) * R::LANES;
        R::load(self.cubic.get(from..from + R::LANES).unwrap_or(&[]))
    }

    /// Lane `i` of channel `c` at scaled position `scaled` left its interval: look up the
    /// new one in its profile, keep its cubic, and set the lane's `s` (scalar).
    #[cold]
    #[inline(never)]
    fn enter(&mut self, c: usize, i: usize, scaled: f64, road: Option<&RoadInput>) {
        let lanes = R::LANES;
        let Some(road) = road.filter(|r| c < r.channels()) else {
            self.s[i] = f64::NAN;
            return;
        };
        let (_, profile, _) = road.channel(c);
        let (kf, k, si) = profile.locate_scaled(scaled);
        let cubic = profile.cubic(k);
        self.interval[c * lanes + i] = kf as f64;
        for (j, &v) in cubic.h.iter().chain(&cubic.slope).enumerate() {
            self.cubic[(c * COEFFICIENTS + j) * lanes + i] = v;
        }
        self.s[i] = si;
    }

    /// [`crate::fade_in`] in every lane: lanes still fading get `r·h` and `r·ḣ + ṙ·h`,
    /// the others keep their values.
    #[inline(always)]
    fn fade(&self, t: R, heights: &mut [R], rates: &mut [R]) {
        // Every lane past the longest fade-in (`t ≥ ramp_until`, a NaN `t` included).
        if R::gt_mask(R::from(self.ramp_until), t) == 0 {
            return;
        }
        let mut times = [0.0; 16];
        t.store(&mut times);
        let at = |i: usize| ramp(times.get(i).copied().unwrap_or(0.0), self.ramp_s[i]);
        let r = R::from_fn(|i| at(i).0);
        let rdot = R::from_fn(|i| at(i).1);
        let one = R::from(1.0);
        for (h, hd) in heights.iter_mut().zip(rates.iter_mut()) {
            let (h0, hd0) = (*h, *hd);
            *hd = R::select_gt(one, r, r * hd0 + rdot * h0, hd0);
            *h = R::select_gt(one, r, h0 * r, h0);
        }
    }
}
