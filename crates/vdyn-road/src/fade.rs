//! The road faded in: a run starts at rest on a flat road and the profile grows to its full
//! height over `ramp_s`, so the start is smooth (heights times `r(t) = ½(1 − cos(πt/ramp_s))`,
//! rates `r·ḣ + ṙ·h`).

use core::f64::consts::PI;

/// The fade-in factor `r(t)` and its rate `ṙ(t)` over `ramp_s` (no fade-in for `ramp_s ≤ 0`).
#[inline]
pub fn ramp(t: f64, ramp_s: f64) -> (f64, f64) {
    if ramp_s <= 0.0 || t >= ramp_s {
        (1.0, 0.0)
    } else if t <= 0.0 {
        (0.0, 0.0)
    } else {
        let w = PI / ramp_s;
        (0.5 * (1.0 - (w * t).cos()), 0.5 * w * (w * t).sin())
    }
}

/// Fade in the heights and rates `u = [h.., ḣ..]` of `n_road` channels at `t` over `ramp_s`:
/// heights times `r(t)`, rates `r·ḣ + ṙ·h` (unchanged once `r = 1`).
#[inline]
pub fn fade_in(n_road: usize, ramp_s: f64, t: f64, u: &mut [f64]) {
    let (r, rdot) = ramp(t, ramp_s);
    if r != 1.0 && n_road <= u.len() {
        let (h, hd) = u.split_at_mut(n_road);
        for (h, hd) in h.iter_mut().zip(hd.iter_mut()) {
            *hd = r * *hd + rdot * *h;
            *h *= r;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_rises_smoothly_from_zero_to_one_with_its_rate() {
        assert_eq!(ramp(-1.0, 2.0), (0.0, 0.0));
        assert_eq!(ramp(2.0, 2.0), (1.0, 0.0));
        assert_eq!(ramp(0.3, 0.0), (1.0, 0.0));
        let (r, rdot) = ramp(1.0, 2.0);
        assert!((r - 0.5).abs() < 1e-15 && (rdot - PI / 4.0).abs() < 1e-15);
        // The rate is the derivative of the factor.
        let (a, _) = ramp(0.7 - 1e-6, 2.0);
        let (b, _) = ramp(0.7 + 1e-6, 2.0);
        let (_, d) = ramp(0.7, 2.0);
        assert!(((b - a) / 2e-6 - d).abs() < 1e-8);
    }

    #[test]
    fn fading_scales_heights_and_gives_rates_the_product_rule() {
        let mut u = [2.0, -1.0, 0.5, 3.0];
        fade_in(2, 2.0, 1.0, &mut u);
        let (r, rdot) = ramp(1.0, 2.0);
        assert_eq!(u, [2.0 * r, -r, r * 0.5 + rdot * 2.0, r * 3.0 - rdot]);
        let mut full = [2.0, -1.0, 0.5, 3.0];
        fade_in(2, 2.0, 5.0, &mut full);
        assert_eq!(full, [2.0, -1.0, 0.5, 3.0]);
    }
}
