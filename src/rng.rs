//! A small seeded generator (xoshiro256++ seeded through SplitMix64) with
//! uniform and normal draws (Marsaglia and Tsang's ziggurat). Integer
//! arithmetic and `libm` keep every draw the same bits natively and in
//! WebAssembly.

use std::sync::OnceLock;

#[derive(Clone, Debug, PartialEq)]
pub struct Rng {
    s: [u64; 4],
}

/// The 128-layer ziggurat of the standard normal (Marsaglia and Tsang 2000).
struct Ziggurat {
    k: [u32; 128],
    w: [f64; 128],
    f: [f64; 128],
}

/// Where the ziggurat's base strip ends and the tail begins.
const ZIGGURAT_R: f64 = 3.442619855899;

fn ziggurat() -> &'static Ziggurat {
    static TABLES: OnceLock<Ziggurat> = OnceLock::new();
    TABLES.get_or_init(|| {
        let m = 2_147_483_648.0;
        let v = 9.912_563_035_262_17e-3;
        let mut d = ZIGGURAT_R;
        let mut t = d;
        let q = v / libm::exp(-0.5 * d * d);
        let mut z = Ziggurat { k: [0; 128], w: [0.0; 128], f: [0.0; 128] };
        z.k[0] = ((d / q) * m) as u32;
        z.k[1] = 0;
        z.w[0] = q / m;
        z.w[127] = d / m;
        z.f[0] = 1.0;
        z.f[127] = libm::exp(-0.5 * d * d);
        for i in (1..=126).rev() {
            d = libm::sqrt(-2.0 * libm::log(v / d + libm::exp(-0.5 * d * d)));
            z.k[i + 1] = ((d / t) * m) as u32;
            t = d;
            z.f[i] = libm::exp(-0.5 * d * d);
            z.w[i] = d / m;
        }
        z
    })
}

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// A generator for `seed`; `stream` separates independent uses of one seed
    /// (sensor noise, the strategy's choices, random truths).
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut sm = seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03);
        Rng { s: std::array::from_fn(|_| splitmix64(&mut sm)) }
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [low, high).
    pub fn uniform_in(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    /// Uniform integer in `0..n` (n > 0), without modulo bias.
    pub fn below(&mut self, n: usize) -> usize {
        let n = n as u64;
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let v = self.next_u64();
            if v < zone {
                return (v % n) as usize;
            }
        }
    }

    /// Standard normal draw (ziggurat).
    pub fn normal(&mut self) -> f64 {
        let z = ziggurat();
        loop {
            let hz = (self.next_u64() >> 32) as u32 as i32;
            let i = (hz & 127) as usize;
            let x = hz as f64 * z.w[i];
            if hz.unsigned_abs() < z.k[i] {
                return x;
            }
            if i == 0 {
                // The tail beyond R.
                loop {
                    let x = -libm::log(1.0 - self.uniform()) / ZIGGURAT_R;
                    let y = -libm::log(1.0 - self.uniform());
                    if y + y >= x * x {
                        return if hz > 0 { ZIGGURAT_R + x } else { -ZIGGURAT_R - x };
                    }
                }
            }
            if z.f[i] + self.uniform() * (z.f[i - 1] - z.f[i]) < libm::exp(-0.5 * x * x) {
                return x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
