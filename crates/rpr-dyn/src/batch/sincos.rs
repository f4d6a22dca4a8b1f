//! A sine–cosine pair that the compiler can vectorise: branch-free Cody–Waite range
//! reduction and two Taylor polynomials, no table, no call.
//!
//! `std`'s `sin_cos` is a call into libm, which stops the auto-vectoriser at every loop
//! that uses it. [`sin_cos`] is written in plain arithmetic, bit operations and selects,
//! so a loop over slices becomes SIMD code (SSE2 on any x86-64, AVX2 + FMA under the
//! run-time dispatch of [`crate::batch`]).
//!
//! # Method
//!
//! ```text
//! k = round(x · 2/π)                  (by adding and subtracting 1.5·2^52)
//! r = ((x − k p1) − k p2) − k p3      p1 + p2 + p3 = π/2 to ~119 bits; p1, p2 have 33
//!                                     significant bits, so k p1 and k p2 are exact for
//!                                     |k| < 2^20 and the first subtraction is exact
//! sin r = r + r z (−1/3! + z (1/5! − … + z/17!))            z = r², |r| ≤ π/4 (+ε)
//! cos r = 1 + z (−1/2! + z (1/4! − … + z/16!))
//! (sin x, cos x) = (s, c), (c, −s), (−s, −c), (−c, s)   for k mod 4 = 0, 1, 2, 3
//! ```
//!
//! The truncation error of the Taylor series is below 1e-19 on |r| ≤ π/4, so the result is
//! within a few units in the last place of the true values: the tests hold it to std's
//! `sin_cos` within 1e-15 relative (4e-16 absolute) over |x| ≤ 1e5. Beyond
//! [`SINCOS_LIMIT`] the reduction loses accuracy; callers check the argument and fall
//! back to `std` (the batch kernels do, after the vector loop).

use std::f64::consts::FRAC_2_PI;

/// Largest |x| (rad) for which [`sin_cos`] keeps its accuracy (|k| < 2^17).
pub const SINCOS_LIMIT: f64 = 1.0e5;

/// 1.5 · 2^52: adding it rounds a double of magnitude < 2^51 to an integer, which then
/// sits in the low mantissa bits (two's complement modulo 2^52).
const ROUND: f64 = 6_755_399_441_055_744.0;
/// π/2 in three parts: 33 bits, 33 bits, 53 bits.
const P1: f64 = 1.570_796_326_734_125_6;
const P2: f64 = 6.077_100_506_303_966e-11;
const P3: f64 = 2.022_266_248_795_950_6e-21;

// Taylor coefficients ±1/n! (correctly rounded).
const S3: f64 = -0.166_666_666_666_666_66;
const S5: f64 = 0.008_333_333_333_333_333;
const S7: f64 = -0.000_198_412_698_412_698_4;
const S9: f64 = 2.755_731_922_398_589_3e-6;
const S11: f64 = -2.505_210_838_544_172e-8;
const S13: f64 = 1.605_904_383_682_161_3e-10;
const S15: f64 = -7.647_163_731_819_816e-13;
const S17: f64 = 2.811_457_254_345_520_6e-15;
const C2: f64 = -0.5;
const C4: f64 = 0.041_666_666_666_666_664;
const C6: f64 = -0.001_388_888_888_888_889;
const C8: f64 = 2.480_158_730_158_73e-5;
const C10: f64 = -2.755_731_922_398_589e-7;
const C12: f64 = 2.087_675_698_786_81e-9;
const C14: f64 = -1.147_074_559_772_972_5e-11;
const C16: f64 = 4.779_477_332_387_385e-14;

/// `a · b + c`, fused (one rounding, one instruction) when `FMA` is true. Only set `FMA`
/// where the fused multiply–add instruction is enabled: elsewhere `mul_add` is a slow
/// library call.
#[inline(always)]
pub(crate) fn mad<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// `(sin x, cos x)` for |x| ≤ [`SINCOS_LIMIT`], without branches or calls (see the module
/// docs). Outside that range the result is inaccurate (NaN for non-finite x).
#[inline(always)]
pub(crate) fn sin_cos_with<const FMA: bool>(x: f64) -> (f64, f64) {
    let kr = mad::<FMA>(x, FRAC_2_PI, ROUND);
    let quadrant = kr.to_bits();
    let k = kr - ROUND;
    let r = mad::<FMA>(-k, P1, x);
    let r = mad::<FMA>(-k, P2, r);
    let r = mad::<FMA>(-k, P3, r);
    let z = r * r;
    let ps = mad::<FMA>(z, S17, S15);
    let ps = mad::<FMA>(z, ps, S13);
    let ps = mad::<FMA>(z, ps, S11);
    let ps = mad::<FMA>(z, ps, S9);
    let ps = mad::<FMA>(z, ps, S7);
    let ps = mad::<FMA>(z, ps, S5);
    let ps = mad::<FMA>(z, ps, S3);
    let s = mad::<FMA>(r * z, ps, r);
    let pc = mad::<FMA>(z, C16, C14);
    let pc = mad::<FMA>(z, pc, C12);
    let pc = mad::<FMA>(z, pc, C10);
    let pc = mad::<FMA>(z, pc, C8);
    let pc = mad::<FMA>(z, pc, C6);
    let pc = mad::<FMA>(z, pc, C4);
    let pc = mad::<FMA>(z, pc, C2);
    let c = mad::<FMA>(z, pc, 1.0);
    let odd = quadrant & 1 != 0;
    let (sv, cv) = if odd { (c, s) } else { (s, c) };
    let sin = f64::from_bits(sv.to_bits() ^ ((quadrant & 2) << 62));
    let cos = f64::from_bits(cv.to_bits() ^ ((quadrant.wrapping_add(1) & 2) << 62));
    (sin, cos)
}

/// `(sin x, cos x)` by the vectorisable method of this module (unfused arithmetic, the
/// variant used where FMA is not available), for |x| ≤ [`SINCOS_LIMIT`]; `std`'s
/// `sin_cos` beyond, so that every input gets an accurate answer.
///
/// ```
/// let (s, c) = rpr_dyn::batch::sin_cos(1.0);
/// assert!((s - 1f64.sin()).abs() < 1e-16 && (c - 1f64.cos()).abs() < 1e-16);
/// ```
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= SINCOS_LIMIT { sin_cos_with::<false>(x) } else { x.sin_cos() }
}

/// `sin_cos` with fused multiply–adds, computed in software where the instruction is
/// missing (slow, but the same bits): for tests that compare the two variants.
#[doc(hidden)]
pub fn sin_cos_fused(x: f64) -> (f64, f64) {
    if x.abs() <= SINCOS_LIMIT { sin_cos_with::<true>(x) } else { x.sin_cos() }
}
