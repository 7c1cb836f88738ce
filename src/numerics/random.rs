//! Reproducible random numbers for Monte Carlo runs.
//!
//! Sample `k` of a run with seed `s` draws from its own stream, seeded by
//! hashing `(s, k)`, so a sample's values depend only on the seed and its
//! index: the same run gives the same bytes on any number of threads, and
//! a shard of the samples is a slice of the whole run. The generator is
//! SplitMix64 (Steele, Lea & Flood 2014, the seeding generator of
//! `java.util.SplittableRandom` and of xoshiro), which passes BigCrush;
//! normal deviates come from the Box-Muller transform. Both are a few lines
//! whose output is fixed by this file, not by a dependency's version.

/// A SplitMix64 stream.
#[derive(Debug, Clone)]
pub struct Stream {
    state: u64,
    /// The second Box-Muller deviate, if one is waiting.
    spare: Option<f64>,
}

const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Stream {
    /// The stream of sample `index` of a run seeded with `seed`.
    pub fn new(seed: u64, index: u64) -> Stream {
        Stream {
            state: mix(seed ^ mix(index.wrapping_add(GOLDEN))),
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix(self.state)
    }

    /// Uniform on the open interval (0, 1), with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal deviate (Box-Muller).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let t = std::f64::consts::TAU * v;
        self.spare = Some(r * t.sin());
        r * t.cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_the_deviates_are_right() {
        let n = 200_000;
        let mut s = Stream::new(7, 0);
        let (mut m1, mut m2, mut m4) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let z = s.normal();
            m1 += z;
            m2 += z * z;
            m4 += z * z * z * z;
        }
        let n = n as f64;
        // Standard errors: 1/sqrt(n) = 2.2e-3, sqrt(2/n) = 3.2e-3, sqrt(96/n) = 2.2e-2.
        assert!((m1 / n).abs() < 1e-2, "{}", m1 / n);
        assert!((m2 / n - 1.0).abs() < 1.5e-2, "{}", m2 / n);
        assert!((m4 / n - 3.0).abs() < 0.1, "{}", m4 / n);
        let mut u = Stream::new(7, 1);
        let mean: f64 = (0..100_000).map(|_| u.uniform()).sum::<f64>() / 1e5;
        assert!((mean - 0.5).abs() < 4e-3, "{mean}");
    }

    #[test]
    fn streams_depend_on_seed_and_index_only() {
        let a: Vec<u64> = (0..4).map(|k| Stream::new(1, k).next_u64()).collect();
        let b: Vec<u64> = (0..4).rev().map(|k| Stream::new(1, k).next_u64()).collect();
        assert_eq!(a, b.into_iter().rev().collect::<Vec<_>>());
        assert_ne!(Stream::new(1, 0).next_u64(), Stream::new(2, 0).next_u64());
        assert_ne!(a[0], a[1]);
    }
}
