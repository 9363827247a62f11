//! The seeded generator: xoshiro256++ (`rand_xoshiro`) seeded through
//! SplitMix64, with uniform draws from `rand` and standard normal draws from
//! `rand_distr`'s ziggurat. Integer arithmetic, portable ranges (`u32`, never
//! `usize`) and `libm` keep every draw the same bits natively and in
//! WebAssembly.

use rand::{Rng as _, RngCore, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;

#[derive(Clone, Debug, PartialEq)]
/// The seeded generator (xoshiro256++): the same seed gives the same numbers on every platform.
pub struct Rng(Xoshiro256PlusPlus);

impl Rng {
    /// A generator for `seed`; `stream` separates independent uses of one seed
    /// (sensor noise, the strategy's choices, random truths).
    pub fn new(seed: u64, stream: u64) -> Self {
        Rng(Xoshiro256PlusPlus::seed_from_u64(seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03)))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in [0, 1): the top 53 bits of a draw.
    pub fn uniform(&mut self) -> f64 {
        self.0.random()
    }

    /// Uniform in [low, high).
    pub fn uniform_in(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    /// Uniform integer in `0..n` (0 < n ≤ 2³²), without bias.
    pub fn below(&mut self, n: usize) -> usize {
        let n = u32::try_from(n).unwrap_or(u32::MAX).max(1);
        self.0.random_range(0..n) as usize
    }

    /// Standard normal draw.
    pub fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn same_seed_same_draws_and_streams_differ() {
        let mut a = Rng::new(42, 1);
        let mut b = Rng::new(42, 1);
        let mut c = Rng::new(42, 2);
        let xa: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let xb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        let xc: Vec<u64> = (0..8).map(|_| c.next_u64()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }

    #[test]
    fn the_stream_is_xoshiro256_plus_plus_seeded_by_splitmix64() {
        // xoshiro256++ from the state SplitMix64 gives for the seed, written out.
        let mut sm = 42u64 ^ 1u64.wrapping_mul(0xD1B5_4A32_D192_ED03);
        let mut splitmix = || {
            sm = sm.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = sm;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        let mut s: [u64; 4] = std::array::from_fn(|_| splitmix());
        let mut r = Rng::new(42, 1);
        for _ in 0..16 {
            let want = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
            let t = s[1] << 17;
            s[2] ^= s[0];
            s[3] ^= s[1];
            s[1] ^= s[2];
            s[0] ^= s[3];
            s[2] ^= t;
            s[3] = s[3].rotate_left(45);
            assert_eq!(r.next_u64(), want);
        }
    }

    #[test]
    fn normal_draws_follow_the_standard_normal() {
        let mut r = Rng::new(7, 0);
        let n = 1_000_000;
        let draws: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0);
        let kurtosis = draws.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / n as f64 / (var * var);
        assert!(mean.abs() < 0.005, "mean {mean}");
        assert!((var - 1.0).abs() < 0.005, "variance {var}");
        assert!((kurtosis - 3.0).abs() < 0.03, "kurtosis {kurtosis}");
        // Tail shares: P(|x| > 1) = 0.3173, P(|x| > 2) = 0.0455, P(|x| > 3.5) = 4.65e-4.
        for (bound, share) in [(1.0, 0.3173), (2.0, 0.0455), (3.5, 4.65e-4)] {
            let got = draws.iter().filter(|v| v.abs() > bound).count() as f64 / n as f64;
            assert!((got / share - 1.0).abs() < 0.06, "P(|x| > {bound}) = {got}, expected {share}");
        }
    }

    #[test]
    fn below_covers_its_range_evenly() {
        let mut r = Rng::new(3, 0);
        let mut counts = [0usize; 3];
        for _ in 0..30_000 {
            counts[r.below(3)] += 1;
        }
        assert!(counts.iter().all(|&c| (9_000..11_000).contains(&c)), "{counts:?}");
    }
}
