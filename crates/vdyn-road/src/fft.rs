//! A small in-place radix-2 complex FFT (iterative Cooley–Tukey), enough for road synthesis
//! and spectral checks. Twiddles come from `libm`, so results are bit-identical on every
//! IEEE-754 platform.

use core::f64::consts::TAU;

/// Direction of the transform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Direction {
    /// `X_j = Σ_k x_k e^{-2πi jk/N}`.
    Forward,
    /// `x_k = Σ_j X_j e^{+2πi jk/N}` (no 1/N factor).
    Inverse,
}

/// Transform `data` (pairs `[re, im]`) in place. Returns false, leaving `data` untouched,
/// when its length is not a power of two.
pub(crate) fn fft(data: &mut [[f64; 2]], dir: Direction) -> bool {
    let n = data.len();
    if !n.is_power_of_two() {
        return false;
    }
    if n == 1 {
        return true;
    }
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            data.swap(i, j);
        }
    }
    let sign = match dir {
        Direction::Forward => -1.0,
        Direction::Inverse => 1.0,
    };
    let twiddles: Vec<[f64; 2]> = (0..n / 2)
        .map(|k| {
            let (s, c) = libm::sincos(TAU * (k as f64 / n as f64));
            [c, sign * s]
        })
        .collect();
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let stride = n / len;
        for block in data.chunks_exact_mut(len) {
            let (lo, hi) = block.split_at_mut(half);
            for (j, (a, b)) in lo.iter_mut().zip(hi.iter_mut()).enumerate() {
                let w = twiddles[j * stride];
                let v = [b[0] * w[0] - b[1] * w[1], b[0] * w[1] + b[1] * w[0]];
                *b = [a[0] - v[0], a[1] - v[1]];
                *a = [a[0] + v[0], a[1] + v[1]];
            }
        }
        len *= 2;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(x: &[[f64; 2]], sign: f64) -> Vec<[f64; 2]> {
        let n = x.len();
        (0..n)
            .map(|j| {
                x.iter().enumerate().fold([0.0, 0.0], |acc, (k, v)| {
                    let a = sign * TAU * ((j * k) % n) as f64 / n as f64;
                    let (s, c) = a.sin_cos();
                    [acc[0] + v[0] * c - v[1] * s, acc[1] + v[0] * s + v[1] * c]
                })
            })
            .collect()
    }

    #[test]
    fn matches_naive_dft() {
        for n in [1usize, 2, 4, 8, 64, 256] {
            let x: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let k = k as f64;
                    [(0.37 * k).sin() + 0.1 * k, (1.3 * k).cos()]
                })
                .collect();
            for (dir, sign) in [(Direction::Forward, -1.0), (Direction::Inverse, 1.0)] {
                let mut y = x.clone();
                assert!(fft(&mut y, dir));
                let z = naive(&x, sign);
                for (a, b) in y.iter().zip(&z) {
                    assert!((a[0] - b[0]).abs() < 1e-9 * (n as f64), "{n} {a:?} {b:?}");
                    assert!((a[1] - b[1]).abs() < 1e-9 * (n as f64));
                }
            }
        }
    }

    #[test]
    fn rejects_non_power_of_two() {
        let mut y = vec![[1.0, 0.0]; 6];
        assert!(!fft(&mut y, Direction::Forward));
        assert_eq!(y, vec![[1.0, 0.0]; 6]);
    }
}
