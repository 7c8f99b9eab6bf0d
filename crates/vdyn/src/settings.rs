//! From command-line flags to a [`StudyConfig`], so every command validates its settings
//! in one place.

use vdyn_sim::{Integrator, Override};
use vdyn_study::{StudyConfig, Tracks};

use crate::cli::{IntegratorArg, RoadOpts, SimOpts, TracksArg};
use crate::error::CliError;

/// The integrator of the flags.
pub fn integrator(s: &SimOpts) -> Integrator {
    match s.integrator {
        IntegratorArg::Rk4 => Integrator::Rk4,
        IntegratorArg::Dp45 => Integrator::Dp45 {
            rtol: s.rtol,
            atol: s.atol,
        },
    }
}

/// The parameter overrides of the flags.
pub fn overrides(s: &SimOpts) -> Result<Vec<Override>, CliError> {
    let all = s
        .set
        .iter()
        .map(|o| o.parse())
        .collect::<Result<Vec<Override>, _>>()?;
    vdyn_sim::no_duplicate_overrides(&all)?;
    Ok(all)
}

/// The wall-time limit of the flags, s.
pub fn max_wall_s(s: &SimOpts) -> Result<f64, CliError> {
    max_hours_s(s.max_hours)
}

/// `--max-hours` in seconds.
pub fn max_hours_s(hours: f64) -> Result<f64, CliError> {
    if hours.is_finite() && hours > 0.0 {
        Ok(hours * 3600.0)
    } else {
        Err(CliError::Usage(format!(
            "--max-hours must be a positive number of hours, got {hours}"
        )))
    }
}

/// Apply the integration flags to `c`.
pub fn apply_sim(c: &mut StudyConfig, s: &SimOpts) -> Result<(), CliError> {
    c.dt_s = s.dt;
    c.integrator = integrator(s);
    c.runaway_limit = vdyn_sim::RunawayLimit {
        length_m: s.runaway,
        angle_rad: s.runaway_angle,
    };
    c.overrides = overrides(s)?;
    Ok(())
}

/// Apply the road flags to `c`.
pub fn apply_road(c: &mut StudyConfig, r: &RoadOpts) -> Result<(), CliError> {
    c.length_m = r.length;
    c.n_min = r.band_min;
    c.n_max = r.band_max;
    c.transient_s = r.transient;
    c.ramp_s = r.ramp;
    c.tracks = match (r.tracks, r.track_width) {
        (TracksArg::Identical, None) => Tracks::Identical,
        (TracksArg::Independent, None) => Tracks::Independent,
        (TracksArg::Isotropic, Some(w)) => Tracks::Isotropic { track_width_m: w },
        (TracksArg::Isotropic, None) => {
            return Err(CliError::Usage(
                "--tracks isotropic needs --track-width (distance of the wheel paths, m)".into(),
            ))
        }
        (_, Some(_)) => {
            return Err(CliError::Usage(
                "--track-width only applies to --tracks isotropic".into(),
            ))
        }
    };
    Ok(())
}
