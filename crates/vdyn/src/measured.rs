//! Measured validation data: reading, resampling onto the simulation times, and the
//! paper's comparison metrics (Eqs. 25–26).
//!
//! File format: CSV with a header line naming at least the columns
//! `speed_kmh,t,xi4,xi4_minus_z4,z4_acc` (any order; other columns are ignored). `t` is in
//! seconds with `t = 0` when the 4th axle reaches the start of the bump (the same time
//! origin as `vdyn bump`'s output); the channels are deviations from the static values
//! (m, m, m/s²). Rows of one speed need not be sorted. Empty lines and lines starting with
//! `#` are skipped. UTF-8 (with or without a byte-order mark) or ASCII; `\r\n` line ends
//! are fine.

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
    let bytes = std::fs::read(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |line, message| CliError::Measured {
        path: path.to_path_buf(),
        line,
        message,
    };
    let text = decode(&bytes).map_err(|(line, m)| bad(line, m))?;
    parse(text).map_err(|(line, m)| bad(line, m))
}

/// The text of a measured file: UTF-8 without its byte-order mark; UTF-16 and other bytes
/// are refused with the line where they start.
fn decode(bytes: &[u8]) -> Result<&str, (usize, String)> {
    if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
        return Err((
            1,
            "the file is UTF-16 encoded: save it as UTF-8 (or plain ASCII) CSV".into(),
        ));
    }
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        (
            line,
            format!("byte {at} is not UTF-8 text: save the file as UTF-8 (or plain ASCII) CSV"),
        )
    })
}

/// Parse measured data (see the module documentation); errors carry the line number.
pub fn parse(text: &str) -> Result<Vec<Series>, (usize, String)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines.next().ok_or((0, "the file is empty".to_string()))?;
    if !header.contains(',') {
        if let Some(sep) = [';', '\t'].into_iter().find(|&c| header.contains(c)) {
            return Err((
                hline,
                format!(
                    "the header is separated by {}, not by commas: vdyn reads comma-separated values (export as \"CSV, comma delimited\", with `.` as decimal point)",
                    if sep == ';' { "`;`" } else { "tabs" }
                ),
            ));
        }
    }
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| {
        names.iter().position(|h| *h == n).ok_or_else(|| {
            (
                hline,
                format!(
                    "the header has no column `{n}`: it has {}; the file needs speed_kmh,t,{}",
                    names
                        .iter()
                        .map(|h| format!("`{h}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    CHANNELS.join(",")
                ),
            )
        })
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

/// Why a comparison metric has no value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Undefined {
    /// Fewer than 2 simulated times fall inside the measured time range.
    NoOverlap,
    /// The measured values are constant: r has no meaning.
    MeasuredConstant,
    /// The simulated values are constant: r has no meaning.
    SimulatedConstant,
    /// The highest measured value is zero: the relative error has no meaning.
    ZeroPeak,
}

impl std::fmt::Display for Undefined {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Undefined::NoOverlap => {
                "fewer than 2 simulated times fall inside the measured time range (compare the files' `t`: t = 0 when axle 4 reaches the bump)"
            }
            Undefined::MeasuredConstant => "the measured values are constant, so r is undefined",
            Undefined::SimulatedConstant => "the simulated values are constant, so r is undefined",
            Undefined::ZeroPeak => {
                "the highest measured value is 0, so the relative error is undefined"
            }
        })
    }
}

/// A metric's value, or why it has none.
pub type Metric = Result<f64, Undefined>;

/// True when `v` is constant up to rounding (its range is at most 1e-12 of its magnitude).
fn constant(v: &[f64]) -> bool {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    hi - lo <= 1e-12 * lo.abs().max(hi.abs())
}

/// Pearson correlation coefficient (Eq. 25) of measured `x` and simulated `y`; undefined
/// when either is constant (the formula would divide rounding noise by rounding noise).
pub fn pearson(x: &[f64], y: &[f64]) -> Metric {
    if constant(x) {
        return Err(Undefined::MeasuredConstant);
    }
    if constant(y) {
        return Err(Undefined::SimulatedConstant);
    }
    let n = x.len().min(y.len()) as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    Ok(sxy / (sxx * syy).sqrt())
}

/// Error of the highest value (Eq. 26), %: `(max y − max x)/max x·100`; undefined when the
/// highest measured value is 0.
pub fn peak_error_pct(x: &[f64], y: &[f64]) -> Metric {
    let xm = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ym = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if xm == 0.0 {
        return Err(Undefined::ZeroPeak);
    }
    Ok((ym - xm) / xm * 100.0)
}

/// Metrics of one speed: per channel, `(r, error of the highest value %, points compared)`.
pub fn compare(measured: &Series, sim: &Series) -> [(Metric, Metric, usize); 3] {
    let none = (Err(Undefined::NoOverlap), Err(Undefined::NoOverlap), 0);
    let mut out = [none; 3];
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
        assert!((pearson(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.5]).unwrap() - 0.9986).abs() < 1e-3);
        assert!((peak_error_pct(&[1.0, 2.0], &[1.0, 2.1]).unwrap() - 5.0).abs() < 1e-9);
        let m = compare(&s[0], &s[0]);
        assert!((m[1].0.unwrap() - 1.0).abs() < 1e-12 && m[1].1 == Ok(0.0) && m[1].2 == 3);
    }

    #[test]
    fn a_constant_channel_has_no_correlation() {
        // 0.1 three times: the mean is off by rounding, and the plain formula gives a
        // number made of rounding noise.
        let x = [0.1, 0.1, 0.1];
        assert_eq!(
            pearson(&x, &[1.0, 2.0, 3.0]),
            Err(Undefined::MeasuredConstant)
        );
        assert_eq!(
            pearson(&[1.0, 2.0, 3.0], &x),
            Err(Undefined::SimulatedConstant)
        );
        assert_eq!(
            peak_error_pct(&[0.0, -1.0], &[1.0, 2.0]),
            Err(Undefined::ZeroPeak)
        );
    }

    #[test]
    fn a_byte_order_mark_and_crlf_are_read_and_other_encodings_named() {
        let text = "\u{feff}speed_kmh,t,xi4,xi4_minus_z4,z4_acc\r\n10,0,1,1,1\r\n10,0.1,2,2,2\r\n";
        assert_eq!(parse(text).unwrap()[0].t, vec![0.0, 0.1]);
        assert_eq!(decode(b"\xef\xbb\xbfa,b").unwrap(), "a,b");
        assert!(decode(b"\xff\xfes\x00").unwrap_err().1.contains("UTF-16"));
        assert_eq!(decode(b"a,b\nc,\xe9").unwrap_err().0, 2);
        let e = parse("speed_kmh;t;xi4;xi4_minus_z4;z4_acc\n").unwrap_err();
        assert!(e.1.contains("separated by `;`"), "{}", e.1);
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
