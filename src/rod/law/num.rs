//! The project's own exponential, logarithm and power, so that the nonlinear laws give the same
//! bits on every machine and in every compiled variant (the host's maths library may differ
//! between systems and versions; `sqrt` and the four operations are correctly rounded by IEEE
//! 754 and need no replacement).
//!
//! - `exp`: `x = k ln 2 + r` with `ln 2` split in two parts so that `r` is exact to about
//!   `2^-60` (`|r| <= ln 2 / 2`), then the Taylor series of `e^r` to the degree 13 (its
//!   remainder below `4e-18` relative), evaluated by Estrin's scheme, and the exact scaling by
//!   `2^k` through the exponent bits (in two factors near the ends of the range).
//! - `ln`: `x = 2^k m` with `sqrt(1/2) <= m < sqrt(2)`, and `ln m = 2 atanh(s)`,
//!   `s = (m - 1) / (m + 1)`, `|s| <= 0.1716`: the odd series to `s^25` (remainder below
//!   `1e-20` relative); `m - 1` is exact (Sterbenz), so values near 1 keep their digits.
//! - `pow`: `x^y = exp(y ln x)` for `x > 0`; its relative error is that of `exp` plus
//!   `|y ln x|` times that of `ln`, a few ulps for the arguments of the laws. `y = 1/2` is the
//!   square root, exact.
//! - [`pow_unit`]: what the laws use, `x^y` for `0 < y < 1`: the same reductions and series
//!   as `ln` and `exp`, with their range checks replaced by the ranges of its arguments, and no
//!   branch or call, so that the kernel's loops vectorize.
//!
//! `exp`, `ln` and `pow` with their full ranges are compiled for the tests only: they check the
//! range reductions and the series that `pow_unit` shares against the standard library's
//! functions (`exp` and `ln` to 2 ulps); `pow_unit` is checked the same way over the whole range
//! of `f64`.

/// `ln 2` in two parts: the high one has 32 significant bits, so `k * LN2_HI` is exact for every
/// `|k| < 2^20`.
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
const LOG2_E: f64 = std::f64::consts::LOG2_E;

/// `1 / j!` for `j = 0 ..= 13`.
const INV_FACT: [f64; 14] = [
    1.0,
    1.0,
    0.5,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// `1 / (2 j + 3)` for `j = 0 ..= 11`, and two zeros.
const INV_ODD: [f64; 14] = [
    1.0 / 3.0,
    1.0 / 5.0,
    1.0 / 7.0,
    1.0 / 9.0,
    1.0 / 11.0,
    1.0 / 13.0,
    1.0 / 15.0,
    1.0 / 17.0,
    1.0 / 19.0,
    1.0 / 21.0,
    1.0 / 23.0,
    1.0 / 25.0,
    0.0,
    0.0,
];

/// `sum c[j] x^j` by Estrin's scheme: pairs `c[2k] + c[2k+1] x`, then pairs of those with
/// `x^2`, `x^4` and `x^8`, so that the chain of dependent operations is four multiply-adds long
/// instead of Horner's thirteen.
#[inline(always)]
fn estrin(c: &[f64; 14], x: f64) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let a = |k: usize| c[2 * k] + c[2 * k + 1] * x;
    let b0 = a(0) + a(1) * x2;
    let b1 = a(2) + a(3) * x2;
    let b2 = a(4) + a(5) * x2;
    let b3 = a(6);
    let d0 = b0 + b1 * x4;
    let d1 = b2 + b3 * x4;
    d0 + d1 * x8
}

/// `2^k` for `-1022 <= k <= 1023`, from its exponent bits.
#[cfg(test)]
#[inline(always)]
fn two_to(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// `e^x`, to about one ulp; `+inf` above 709.78, 0 below -745.2, NaN for NaN.
#[cfg(test)]
#[inline]
pub(crate) fn exp(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x > 709.782_712_893_384 {
        return f64::INFINITY;
    }
    if x < -745.2 {
        return 0.0;
    }
    // Round to nearest through i64 (|x log2 e| < 1076).
    let t = x * LOG2_E;
    let k = (if t < 0.0 { t - 0.5 } else { t + 0.5 }) as i64;
    let kf = k as f64;
    let r = (x - kf * LN2_HI) - kf * LN2_LO;
    let p = estrin(&INV_FACT, r);
    // 2^k in two factors when k is near the ends of the range of normal numbers.
    if k > 1000 {
        p * two_to(1000) * two_to(k - 1000)
    } else if k < -1000 {
        p * two_to(-1000) * two_to(k + 1000)
    } else {
        p * two_to(k)
    }
}

/// The natural logarithm of `x > 0` (subnormals included), to about one ulp; `-inf` at 0, NaN
/// below 0 and for NaN, `+inf` at `+inf`.
#[cfg(test)]
#[inline]
pub(crate) fn ln(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        return f64::NEG_INFINITY;
    }
    if x == f64::INFINITY {
        return x;
    }
    // Normalize subnormals by 2^54.
    let (x, k0) = if x < f64::MIN_POSITIVE {
        (x * two_to(54), -54)
    } else {
        (x, 0)
    };
    let bits = x.to_bits();
    let mut k = ((bits >> 52) & 0x7ff) as i64 - 1023 + k0;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        k += 1;
    }
    // f exact (Sterbenz); s = f / (2 + f) = (m - 1) / (m + 1), and 2 s = f - s f, whose
    // rounding error is that of s times |f| <= 0.42 instead of 2.
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    // 2 (s + s^3/3 + ... + s^25/25) = 2 s + 2 s z (1/3 + z/5 + ... + z^11/25).
    let t = estrin(&INV_ODD, z);
    let kf = k as f64;
    kf * LN2_HI + ((f - s * f) + (kf * LN2_LO + 2.0 * s * z * t))
}

/// `x^y` for `x >= 0` (`0^y = 0` for `y > 0`); `y = 1/2` is the square root.
#[cfg(test)]
#[inline]
pub(crate) fn pow(x: f64, y: f64) -> f64 {
    if y == 0.5 {
        return x.sqrt();
    }
    if x == 0.0 {
        return if y > 0.0 { 0.0 } else { f64::INFINITY };
    }
    exp(y * ln(x))
}

/// `x^y` for `0 <= x <= f64::MAX` and `0 < y < 1`, without branches or calls (so that a loop
/// of it vectorizes): `ln` and `exp` with their range checks replaced by the ranges these
/// arguments have. `x` is taken at least `f64::MIN_POSITIVE` (a subnormal `x` is raised as the
/// smallest normal number: `x^y` then differs by at most `2^-1022 y`-th powers, below `1e-15`
/// relative for `y >= 0.05`, and only for rates below `1e-300` of the half rate), 0 gives 0, and
/// `|y ln x| < 709`, so `exp` needs neither overflow nor underflow handling. `k` is rounded by
/// adding and subtracting `1.5 2^52` (to nearest, ties to even), and `2^k` read from the bits of
/// the sum.
#[inline(always)]
pub(crate) fn pow_unit(x: f64, y: f64) -> f64 {
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let z = x.max(f64::MIN_POSITIVE);
    // ln z.
    // The biased exponent `b` as the float `2^52 + b` (its bits below those of 2^52), less
    // `2^52 + 1023`: the exponent as a float, exactly, without an integer conversion (which
    // AVX2 does not have for 64-bit integers).
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let bits = z.to_bits();
    let biased = f64::from_bits(TWO_52.to_bits() | ((bits >> 52) & 0x7ff));
    let e = biased - (TWO_52 + 1023.0);
    let m0 = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let big = m0 > std::f64::consts::SQRT_2;
    let m = if big { m0 * 0.5 } else { m0 };
    let kf = e + if big { 1.0 } else { 0.0 };
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let w = s * s;
    let t = estrin(&INV_ODD, w);
    let l = kf * LN2_HI + ((f - s * f) + (kf * LN2_LO + 2.0 * s * w * t));
    // exp(y l).
    let v = y * l;
    let shifted = v * LOG2_E + MAGIC;
    let k = shifted - MAGIC;
    // The sum's mantissa holds 2^51 + k, so its low 11 bits plus 1023 are those of k + 1023,
    // the biased exponent of 2^k (|k| <= 1023 here).
    let scale = f64::from_bits((shifted.to_bits().wrapping_add(1023) & 0x7ff) << 52);
    let r = (v - k * LN2_HI) - k * LN2_LO;
    let p = estrin(&INV_FACT, r) * scale;
    if x > 0.0 {
        p
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The distance in ulps between two finite values of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// A deterministic sequence in `[0, 1)`.
    fn uniform(n: usize) -> impl Iterator<Item = f64> {
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        (0..n).map(move |_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        })
    }

    #[test]
    fn exp_is_within_two_ulps_of_std() {
        let mut worst = 0;
        for u in uniform(200_000) {
            let x = -745.0 + u * (709.7 + 745.0);
            let (a, b) = (exp(x), x.exp());
            if b > 1e-300 {
                worst = worst.max(ulps(a, b));
            }
        }
        for x in [
            0.0,
            1e-300,
            -1e-18,
            1.0,
            -1.0,
            0.5 * std::f64::consts::LN_2,
            700.0,
        ] {
            worst = worst.max(ulps(exp(x), x.exp()));
        }
        assert!(worst <= 2, "{worst} ulps");
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(710.0), f64::INFINITY);
        assert_eq!(exp(-746.0), 0.0);
        assert!(exp(f64::NAN).is_nan());
    }

    #[test]
    fn ln_is_within_two_ulps_of_std() {
        let mut worst = 0;
        for u in uniform(200_000) {
            // Over the whole range of magnitudes, and densely near 1.
            for x in [
                (u * 1400.0 - 700.0).exp(),
                1.0 + (u - 0.5) * 1e-3,
                0.5 + u * 1.5,
            ] {
                worst = worst.max(ulps(ln(x), x.ln()));
            }
        }
        for x in [1e-310, f64::MIN_POSITIVE, 2.0, 0.5, 10.0, f64::MAX] {
            worst = worst.max(ulps(ln(x), x.ln()));
        }
        assert!(worst <= 2, "{worst} ulps");
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(ln(0.0), f64::NEG_INFINITY);
        assert!(ln(-1.0).is_nan());
    }

    #[test]
    fn pow_unit_is_within_a_few_ulps_of_std_over_the_whole_range() {
        let mut worst = 0;
        for (u, v) in uniform(100_000).zip(uniform(100_001).skip(1)) {
            let x = (u * 1400.0 - 700.0).exp();
            let y = 0.05 + 0.85 * v;
            let (a, b) = (pow_unit(x, y), x.powf(y));
            let allowed = 2 + (y * x.ln()).abs().ceil() as u64;
            assert!(ulps(a, b) <= allowed, "{x}^{y}: {a} vs {b}");
            worst = worst.max(ulps(a, b));
        }
        assert!(worst >= 1);
        assert_eq!(pow_unit(0.0, 0.8), 0.0);
        assert_eq!(pow_unit(1.0, 0.8), 1.0);
        let big = pow_unit(f64::MAX, 0.9);
        assert!(ulps(big, f64::MAX.powf(0.9)) <= 700, "{big}");
        // A subnormal is raised as the smallest normal number.
        assert_eq!(pow_unit(1e-310, 0.5), pow_unit(f64::MIN_POSITIVE, 0.5));
    }

    #[test]
    fn pow_is_within_a_few_ulps_of_std_for_the_laws_arguments() {
        let mut worst = 0;
        for (u, v) in uniform(100_000).zip(uniform(100_001).skip(1)) {
            let x = (u * 60.0 - 30.0).exp();
            let y = 0.05 + 0.85 * v;
            let (a, b) = (pow(x, y), x.powf(y));
            // The error of ln is amplified by |y ln x| <= 27 here.
            let allowed = 2 + (y * x.ln()).abs().ceil() as u64;
            assert!(ulps(a, b) <= allowed, "{x}^{y}: {a} vs {b}");
            worst = worst.max(ulps(a, b));
        }
        assert!(worst >= 1, "the comparison must see rounding somewhere");
        assert_eq!(pow(2.0, 0.5), 2f64.sqrt());
        assert_eq!(pow(0.0, 0.8), 0.0);
        assert_eq!(pow(1.0, 0.8), 1.0);
    }
}
