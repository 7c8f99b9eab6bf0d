//! The road as a model input: each channel reads its track delayed by its axle position.

use vdyn_model::{ParamSet, Track};

use crate::error::finite;
use crate::{Cursor, Profile, Road, RoadError};

/// Road excitation of a vehicle driving at constant speed: fills a model input vector
/// `[heights..., rates...]` at any time.
///
/// Channel `i` runs in track `tracks[i]` at distance `offsets[i]` behind the front axle, so
/// at time `t` it is at `x_i = v·t − offsets[i]` and reads `h(x_i)` and `ḣ = v·dh/dx(x_i)`.
/// At `t = 0` the front axle is at `x = 0`; rear channels read the periodic continuation of
/// the profile (see [`crate::Profile`]), so nothing is clamped.
#[derive(Clone, Debug)]
pub struct RoadInput {
    road: Road,
    speed: f64,
    offsets: Vec<f64>,
    tracks: Vec<Track>,
    /// Per channel, the first channel that reads the same profile at the same offset (its
    /// own index if none): identical tracks are evaluated once per axle.
    same_as: Vec<usize>,
}

impl RoadInput {
    /// A road input for channels at `offsets` (m) in `tracks`, at `speed` (m/s).
    pub fn new(
        road: Road,
        speed: f64,
        offsets: Vec<f64>,
        tracks: Vec<Track>,
    ) -> Result<Self, RoadError> {
        finite("speed", speed)?;
        if offsets.len() != tracks.len() {
            return Err(RoadError::LengthMismatch {
                what: "road input offsets and tracks",
                left: offsets.len(),
                right: tracks.len(),
            });
        }
        for &o in &offsets {
            finite("offsets", o)?;
        }
        let identical = road.left == road.right;
        let same_as = (0..offsets.len())
            .map(|i| {
                (0..i)
                    .find(|&j| {
                        offsets[j].to_bits() == offsets[i].to_bits()
                            && (tracks[j] == tracks[i] || identical)
                    })
                    .unwrap_or(i)
            })
            .collect();
        Ok(RoadInput {
            road,
            speed,
            offsets,
            tracks,
            same_as,
        })
    }

    /// A road input for the model of parameter set `p`: offsets from its kernel
    /// ([`vdyn_model::ModelAbi::road_offsets`]), tracks from its road channels.
    pub fn for_model(road: Road, speed: f64, p: &ParamSet) -> Result<Self, RoadError> {
        let model = p.model();
        let mut offsets = vec![0.0; model.n_road];
        // A parameter set's values have its model's size, and `offsets` is sized here.
        let sized = model.road_offsets(p.values(), &mut offsets).is_ok();
        debug_assert!(sized, "a ParamSet's values have its model's size");
        let tracks = model.roads.iter().map(|c| c.track).collect();
        Self::new(road, speed, offsets, tracks)
    }

    /// Number of road channels.
    pub fn channels(&self) -> usize {
        self.offsets.len()
    }

    /// Speed, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Change the speed (m/s); the road stays the same.
    pub fn set_speed(&mut self, speed: f64) -> Result<(), RoadError> {
        self.speed = finite("speed", speed)?;
        Ok(())
    }

    /// The road.
    pub fn road(&self) -> &Road {
        &self.road
    }

    /// Channel offsets behind the front axle, m.
    pub fn offsets(&self) -> &[f64] {
        &self.offsets
    }

    /// Channel `i`: its offset, the profile of its track, and the first channel that reads
    /// the same (its own index if none). `i < channels()`.
    pub(crate) fn channel(&self, i: usize) -> (f64, &Profile, usize) {
        let profile = match self.tracks[i] {
            Track::Left => &self.road.left,
            Track::Right => &self.road.right,
        };
        (self.offsets[i], profile, self.same_as[i])
    }

    /// One [`Cursor`] per channel, for [`RoadInput::fill_with`].
    pub fn cursors(&self) -> Vec<Cursor> {
        vec![Cursor::default(); self.offsets.len()]
    }

    /// [`RoadInput::fill`] through one cursor per channel (from [`RoadInput::cursors`]): the
    /// same values, cheaper for a run that advances in small time steps.
    #[inline]
    pub fn fill_with(&self, t: f64, u: &mut [f64], cursors: &mut [Cursor]) {
        self.fill_by(t, u, |i, p, x| match cursors.get_mut(i) {
            Some(c) => p.eval_with(c, x),
            None => p.eval(x),
        })
    }

    /// Write `[h_0..h_{N-1}, ḣ_0..ḣ_{N-1}]` at time `t` into `u`. Allocation-free.
    ///
    /// `u` must have length `2·channels()`; otherwise every entry is set to NaN, which the
    /// integrators report as a non-finite state at the first step.
    #[inline]
    pub fn fill(&self, t: f64, u: &mut [f64]) {
        self.fill_by(t, u, |_, p, x| p.eval(x))
    }

    /// The fill with `eval(channel, profile, x)` reading a profile.
    #[inline(always)]
    fn fill_by(
        &self,
        t: f64,
        u: &mut [f64],
        mut eval: impl FnMut(usize, &Profile, f64) -> (f64, f64),
    ) {
        let n = self.offsets.len();
        if u.len() != 2 * n {
            u.fill(f64::NAN);
            return;
        }
        let (heights, rates) = u.split_at_mut(n);
        let x_front = self.speed * t;
        for (i, (&off, &track)) in self.offsets.iter().zip(&self.tracks).enumerate() {
            let j = self.same_as[i];
            if j < i {
                heights[i] = heights[j];
                rates[i] = rates[j];
                continue;
            }
            let profile = match track {
                Track::Left => &self.road.left,
                Track::Right => &self.road.right,
            };
            let (hx, sx) = eval(i, profile, x_front - off);
            heights[i] = hx;
            rates[i] = self.speed * sx;
        }
    }
}
