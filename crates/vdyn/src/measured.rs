//! Measured validation data: reading, resampling onto the simulation times, and the
//! paper's comparison metrics (Eqs. 25–26).
//!
//! File format: CSV with a header line naming at least the columns
//! `speed_kmh,t,xi4,xi4_minus_z4,z4_acc` (any order; other columns are ignored). `t` is in
//! seconds with `t = 0` when the 4th axle reaches the start of the bump (the same time
//! origin as `vdyn bump`'s output); the channels are deviations from the static values
//! (m, m, m/s²). Rows of one speed need not be sorted. Empty lines and lines starting with
//! `#` are skipped.

use std::path::Path;

use crate::error::CliError;

/// Channel names, in the order of the paper's Tables 2–3.
pub const CHANNELS: [&str; 3] = ["xi4_minus_z4", "xi4", "z4_acc"];

/// Time series of the three channels at one speed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Times, s (increasing).
    pub t: Vec<f64>,
    /// Values per channel, in [`CHANNELS`] order.
    pub ch: [Vec<f64>; 3],
}

/// Read a measured-data file, one series per speed, in order of first appearance.
pub fn read(path: &Path) -> Result<Vec<Series>, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::io(path, e))?;
    parse(&text).map_err(|(line, message)| CliError::Measured {
        path: path.to_path_buf(),
        line,
        message,
    })
}

/// Parse measured data (see the module documentation); errors carry the line number.
pub fn parse(text: &str) -> Result<Vec<Series>, (usize, String)> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines.next().ok_or((0, "the file is empty".to_string()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| {
        names.iter().position(|h| *h == n).ok_or((
            hline,
            format!(
                "the header has no column `{n}` (need speed_kmh,t,{})",
                CHANNELS.join(",")
            ),
        ))
    };
    let (cs, ct) = (col("speed_kmh")?, col("t")?);
    let cc = [col(CHANNELS[0])?, col(CHANNELS[1])?, col(CHANNELS[2])?];
    let mut rows: Vec<(f64, f64, [f64; 3])> = Vec::new();
    for (n, l) in lines {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        let num = |i: usize| -> Result<f64, (usize, String)> {
            let s = f.get(i).ok_or((
                n,
                format!("expected {} fields, got {}", names.len(), f.len()),
            ))?;
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err((n, format!("`{s}` is not a finite number"))),
            }
        };
        rows.push((num(cs)?, num(ct)?, [num(cc[0])?, num(cc[1])?, num(cc[2])?]));
    }
    let mut out: Vec<Series> = Vec::new();
    for (v, t, c) in rows {
        let s = match out.iter_mut().position(|s| s.speed_kmh == v) {
            Some(i) => &mut out[i],
            None => {
                out.push(Series {
                    speed_kmh: v,
                    ..Series::default()
                });
                out.last_mut().ok_or((0, "internal".to_string()))?
            }
        };
        s.t.push(t);
        for (ch, v) in s.ch.iter_mut().zip(c) {
            ch.push(v);
        }
    }
    for s in &mut out {
        let mut idx: Vec<usize> = (0..s.t.len()).collect();
        idx.sort_by(|&a, &b| s.t[a].total_cmp(&s.t[b]));
        s.t = idx.iter().map(|&i| s.t[i]).collect();
        for k in 0..3 {
            s.ch[k] = idx.iter().map(|&i| s.ch[k][i]).collect();
        }
        if s.t.len() < 2 {
            return Err((
                0,
                format!("speed {} km/h has fewer than 2 rows", s.speed_kmh),
            ));
        }
    }
    Ok(out)
}

/// Linear interpolation of `(t, v)` (t increasing) at `x`; `None` outside `[t₀, t_end]`.
pub fn interp(t: &[f64], v: &[f64], x: f64) -> Option<f64> {
    let (&first, &last) = (t.first()?, t.last()?);
    if x < first || x > last {
        return None;
    }
    let j = t.partition_point(|&ti| ti <= x);
    if j == 0 {
        return Some(v[0]);
    }
    if j >= t.len() {
        return v.last().copied();
    }
    let (t0, t1) = (t[j - 1], t[j]);
    let w = if t1 > t0 { (x - t0) / (t1 - t0) } else { 0.0 };
    Some(v[j - 1] + w * (v[j] - v[j - 1]))
}

/// Pearson correlation coefficient (Eq. 25) of measured `x` and simulated `y`.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len()) as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    sxy / (sxx * syy).sqrt()
}

/// Error of the highest value (Eq. 26), %: `(max y − max x)/max x·100`.
pub fn peak_error_pct(x: &[f64], y: &[f64]) -> f64 {
    let xm = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ym = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (ym - xm) / xm * 100.0
}

/// Metrics of one speed: per channel, `(r, error of the highest value %, points compared)`.
pub fn compare(measured: &Series, sim: &Series) -> [(f64, f64, usize); 3] {
    let mut out = [(f64::NAN, f64::NAN, 0); 3];
    for (k, o) in out.iter_mut().enumerate() {
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for (&t, &v) in sim.t.iter().zip(&sim.ch[k]) {
            if let Some(m) = interp(&measured.t, &measured.ch[k], t) {
                x.push(m);
                y.push(v);
            }
        }
        if x.len() >= 2 {
            *o = (pearson(&x, &y), peak_error_pct(&x, &y), x.len());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_interp_and_metrics() {
        let text = "# comment\nt,speed_kmh,xi4,xi4_minus_z4,z4_acc,extra\n0.1,10,2,20,200,x\n0,10,1,10,100,x\n0.2,10,3,30,300,x\n";
        let s = parse(text).unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].t, vec![0.0, 0.1, 0.2]);
        assert_eq!(s[0].ch[1], vec![1.0, 2.0, 3.0]);
        assert_eq!(s[0].ch[0], vec![10.0, 20.0, 30.0]);
        assert_eq!(interp(&s[0].t, &s[0].ch[1], 0.05), Some(1.5));
        assert_eq!(interp(&s[0].t, &s[0].ch[1], 0.3), None);
        assert!((pearson(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.5]) - 0.9986).abs() < 1e-3);
        assert!((peak_error_pct(&[1.0, 2.0], &[1.0, 2.1]) - 5.0).abs() < 1e-9);
        let m = compare(&s[0], &s[0]);
        assert!((m[1].0 - 1.0).abs() < 1e-12 && m[1].1 == 0.0 && m[1].2 == 3);
    }

    #[test]
    fn bad_files_name_the_line() {
        assert_eq!(parse("speed_kmh,t,xi4\n").unwrap_err().0, 1);
        let e =
            parse("speed_kmh,t,xi4,xi4_minus_z4,z4_acc\n10,0,1,1,1\n10,zz,1,1,1\n").unwrap_err();
        assert_eq!(e.0, 3);
        assert!(e.1.contains("zz"));
    }
}
