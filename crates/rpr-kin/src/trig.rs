//! Sine/cosine and arctangent for the hot paths, accurate to a few ulp and several times
//! cheaper than two libm calls.
//!
//! * [`sin_cos`]: Cody–Waite reduction `r = x − k pi/2` with pi/2 split in three parts
//!   (the first two exact in products with |k| < 2^20), then the Taylor series of sin and
//!   cos on |r| ≤ pi/4 to degree 17/18 (truncation < 1e-19) and the quadrant k mod 4.
//!   For |x| ≥ 2^19 (and NaN/inf) it defers to the standard library.
//! * [`atan2`]: reduction to t = min/max ∈ [0, 1], then `atan t = atan τ + atan u` with
//!   τ = k/16 the nearest table point and `u = (t − τ)/(1 + t τ)`, |u| ≤ 1/32, where the
//!   Taylor series to u^11 is exact to < 3e-21; the table holds atan(k/16) as rounded by
//!   libm (checked by a test). Zeros, NaN and infinities defer to the standard library.
//!
//! Both are tested against the standard library over random and edge arguments
//! (maximum differences of a few 1e-16).

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI};

/// pi/2 = P1 + P2 + P3: P1 has 25 significant bits, P2 the next 28 (so k·P1 and k·P2 are
/// exact for |k| < 2^20) and P3 = pi/2 − fl(pi/2).
const P1: f64 = f64::from_bits(FRAC_PI_2.to_bits() & !((1u64 << 28) - 1));
const P2: f64 = FRAC_PI_2 - P1;
const P3: f64 = 6.123_233_995_736_766e-17;
/// Adding then subtracting 1.5·2^52 rounds to the nearest integer.
pub(crate) const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
const REDUCE_LIMIT: f64 = 524_288.0; // 2^19

const S3: f64 = -1.0 / 6.0;
const S5: f64 = 1.0 / 120.0;
const S7: f64 = -1.0 / 5040.0;
const S9: f64 = 1.0 / 362_880.0;
const S11: f64 = -1.0 / 39_916_800.0;
const S13: f64 = 1.0 / 6_227_020_800.0;
const S15: f64 = -1.0 / 1_307_674_368_000.0;
const S17: f64 = 1.0 / 355_687_428_096_000.0;
const C4: f64 = 1.0 / 24.0;
const C6: f64 = -1.0 / 720.0;
const C8: f64 = 1.0 / 40_320.0;
const C10: f64 = -1.0 / 3_628_800.0;
const C12: f64 = 1.0 / 479_001_600.0;
const C14: f64 = -1.0 / 87_178_291_200.0;
const C16: f64 = 1.0 / 20_922_789_888_000.0;
const C18: f64 = -1.0 / 6_402_373_705_728_000.0;

/// `(sin x, cos x)`.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= REDUCE_LIMIT {
        return x.sin_cos();
    }
    let kt = x * FRAC_2_PI + ROUND_MAGIC;
    let quadrant = kt.to_bits();
    let k = kt - ROUND_MAGIC;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let z = r * r;
    // Estrin's scheme: shorter dependency chains than Horner's.
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (S3 + z * S5) + z2 * (S7 + z * S9) + z4 * ((S11 + z * S13) + z2 * (S15 + z * S17));
    let pc = (C4 + z * C6) + z2 * (C8 + z * C10) + z4 * ((C12 + z * C14) + z2 * (C16 + z * C18));
    let s = r + r * z * ps;
    let c = 1.0 - 0.5 * z + z * z * pc;
    // quadrant 0: (s, c), 1: (c, -s), 2: (-s, -c), 3: (-c, s); branch-free (random
    // quadrants would defeat the branch predictor).
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let (sb, cb) = ((sb & !swap) | (cb & swap), (cb & !swap) | (sb & swap));
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (f64::from_bits(sb ^ sin_sign), f64::from_bits(cb ^ cos_sign))
}

/// atan(k/16), k = 0..=16.
const ATAN_TABLE: [f64; 17] = [
    0.0,
    0.062_418_809_995_957_35,
    0.124_354_994_546_761_44,
    0.185_347_949_995_694_76,
    0.244_978_663_126_864_14,
    0.302_884_868_374_971_4,
    0.358_770_670_270_572_25,
    0.412_410_441_597_387_3,
    0.463_647_609_000_806_1,
    0.512_389_460_310_737_7,
    0.558_599_315_343_562_4,
    0.602_287_346_134_964_2,
    0.643_501_108_793_284_4,
    0.682_316_554_874_748_1,
    0.718_829_999_621_624_5,
    0.753_151_280_962_194_4,
    FRAC_PI_4,
];

/// `atan2(y, x)` in [−pi, pi] (as the standard library's).
#[inline(always)]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = (ax.min(ay), ax.max(ay));
    // den == 0 (both zero), NaN, infinities: the standard library's special cases.
    if !(den > 0.0 && den < f64::INFINITY) || (x + y).is_nan() {
        return y.atan2(x);
    }
    let t = num / den;
    // k = round(16 t) in 0..=16 without a float-to-int conversion.
    let kt = t * 16.0 + ROUND_MAGIC;
    let k = (kt.to_bits() & 31) as usize;
    let tau = (kt - ROUND_MAGIC) * (1.0 / 16.0);
    let u = (t - tau) / (1.0 + t * tau);
    let z = u * u;
    let z2 = z * z;
    let p = (-1.0 / 3.0 + z * (1.0 / 5.0)) + z2 * ((-1.0 / 7.0 + z * (1.0 / 9.0)) + z2 * (-1.0 / 11.0));
    let a = ATAN_TABLE[k.min(16)] + (u + u * z * p);
    // Branch-free octant fix-up: a -> pi/2 - a when |y| > |x|, a -> pi - a when x < 0.
    let sw = (ay > ax) as u8 as f64;
    let a = sw * FRAC_PI_2 + (1.0 - 2.0 * sw) * a;
    let neg = x.is_sign_negative() as u8 as f64;
    let a = neg * PI + (1.0 - 2.0 * neg) * a;
    a.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn table_is_libm_atan() {
        for (k, &v) in ATAN_TABLE.iter().enumerate() {
            assert_eq!(v, (k as f64 / 16.0).atan(), "k = {k}");
        }
    }

    #[test]
    fn sin_cos_matches_std() {
        let mut seed = 1;
        let mut worst: f64 = 0.0;
        let scales = [1e-300, 1e-8, 0.5, 1.0, 3.2, 10.0, 100.0, 1e4, 5e5, 1e6, 1e12];
        for &scale in &scales {
            for _ in 0..20_000 {
                let x = (2.0 * lcg(&mut seed) - 1.0) * scale;
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        for k in -64..=64 {
            for d in [-1e-12, 0.0, 1e-12] {
                let x = k as f64 * FRAC_PI_2 / 2.0 + d;
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        assert!(worst < 4e-16, "worst {worst:e}");
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }

    #[test]
    fn atan2_matches_std() {
        let mut seed = 7;
        let mut worst: f64 = 0.0;
        for &scale in &[1e-300, 1e-5, 1.0, 3.0, 1e7, 1e300] {
            for _ in 0..20_000 {
                let y = (2.0 * lcg(&mut seed) - 1.0) * scale;
                let x = (2.0 * lcg(&mut seed) - 1.0) * scale * if lcg(&mut seed) < 0.3 { 1e-3 } else { 1.0 };
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
        }
        for k in 0..=64 {
            let t = k as f64 / 64.0;
            for (y, x) in [(t, 1.0), (1.0, t), (-t, 1.0), (t, -1.0), (-1.0, -t)] {
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 5e-16, "worst {worst:e}");
        for (y, x) in
            [(0.0, 0.0), (-0.0, -1.0), (0.0, -1.0), (1.0, 0.0), (f64::NAN, 1.0), (f64::INFINITY, 1.0)]
        {
            let (a, b) = (atan2(y, x), y.atan2(x));
            assert!(a == b || (a.is_nan() && b.is_nan()), "({y}, {x}): {a} vs {b}");
        }
    }
}
