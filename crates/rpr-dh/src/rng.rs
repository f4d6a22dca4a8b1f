//! SplitMix64 (Steele, Lea & Flood, *Fast splittable pseudorandom number generators*,
//! OOPSLA 2014): the one small, seeded generator of the rpr crates, for library code that
//! draws at run time (the random restarts of numeric IK and of the excitation design, the
//! random states of the base-parameter analysis) and for the tests, benches and examples
//! that want the same stream.
//!
//! Each step adds the golden-ratio increment `0x9E3779B97F4A7C15` to the state and mixes
//! it (`z ^= z >> 30; z *= 0xBF58476D1CE4E5B9; z ^= z >> 27; z *= 0x94D049BB133111EB;
//! z ^= z >> 31`); a double in [0, 1) is the top 53 bits as a fraction. A fixed seed gives
//! the same numbers on every machine, and there is no global state. Not for cryptography.
//! (The tests' other generator, `test_rng::Lcg` behind the `test-rng` feature, is an LCG
//! kept for the inputs pinned by existing tests.)

/// The generator; `SplitMix64::new(seed)` draws from `seed` on.
///
/// ```
/// use rpr_dh::rng::SplitMix64;
/// let mut g = SplitMix64::new(0);
/// // The reference output of splitmix64.c for seed 0.
/// assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
/// let x = g.unit();
/// assert!((0.0..1.0).contains(&x));
/// assert_eq!(SplitMix64::new(7).range(2.0, 4.0), SplitMix64::new(7).range(2.0, 4.0));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started at `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number uniform in [0, 1) (a multiple of 2^-53).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A number uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}
