//! A small deterministic PRNG: splitmix64 (Steele, Lea & Flood 2014) with
//! Box–Muller normals, and the first-order (Ornstein–Uhlenbeck) processes the
//! generator uses for slow random variations. No dependency, same numbers on
//! every platform.

/// splitmix64 generator with a cached second Box–Muller normal.
#[derive(Debug, Clone)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator for one purpose (`stream`) of one seed: streams of the same
    /// seed are independent, so sensors never disturb the physics' numbers.
    pub fn new(seed: u64, stream: u64) -> Rng {
        let mut r = Rng { state: seed ^ stream.wrapping_mul(0xA076_1D64_78BD_642F), spare: None };
        r.next_u64();
        r
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1): never exactly 0, so `ln` is safe.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller, both values used).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let th = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * th.sin());
        r * th.cos()
    }
}

/// A stationary first-order Gauss–Markov (Ornstein–Uhlenbeck) process with
/// standard deviation `sigma` and correlation time `tau_s`, sampled exactly.
#[derive(Debug, Clone)]
pub struct Ou {
    pub value: f64,
    sigma: f64,
    phi: f64,
}

impl Ou {
    pub fn new(rng: &mut Rng, sigma: f64, tau_s: f64, dt_s: f64) -> Ou {
        Ou { value: sigma * rng.normal(), sigma, phi: (-dt_s / tau_s).exp() }
    }
    pub fn step(&mut self, rng: &mut Rng) -> f64 {
        self.value = self.phi * self.value + self.sigma * (1.0 - self.phi * self.phi).sqrt() * rng.normal();
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_have_unit_variance_and_streams_differ() {
        let mut r = Rng::new(42, 1);
        let n = 200_000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = r.normal();
            s += z;
            s2 += z * z;
        }
        let mean = s / n as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((s2 / n as f64 - 1.0).abs() < 0.01);
        assert_ne!(Rng::new(42, 1).next_u64(), Rng::new(42, 2).next_u64());
        assert_eq!(Rng::new(7, 3).next_u64(), Rng::new(7, 3).next_u64());
    }
}
