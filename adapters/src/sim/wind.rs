//! Wind: a constant mean wind plus seeded gusts.
//!
//! Each horizontal gust component is a first-order Gauss-Markov process (the first-order
//! form of the Dryden turbulence model, MIL-F-8785C, for a vehicle flying through frozen
//! turbulence of length scale `L` at speed `V`: time constant `tau = L / V`):
//! ```text
//! g' = -g / tau + sigma sqrt(2 / tau) n(t)        (n: unit white noise)
//! ```
//! sampled exactly at the fixed step `dt`: `g_{k+1} = a g_k + sigma sqrt(1 - a^2) n_k` with
//! `a = exp(-dt / tau)` and `n_k ~ N(0, 1)` from a ChaCha8 generator seeded by the run's seed,
//! started from the stationary distribution `N(0, sigma^2)`. The gust is uniform in space (one
//! value for all vehicles at a time step): the vehicles fly within a few hundred metres of each
//! other, about one turbulence length scale.
//!
//! Direction convention: `from_rad` is where the wind comes FROM, in the project's frame
//! (radians counter-clockwise from east, docs/model.md conventions), so wind from 180 degrees (the
//! west) blows towards +x.

use crate::error::AdapterError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::math::Vector2;
use serde::{Deserialize, Serialize};

/// Default gust intensity as a fraction of the mean wind speed: 0.2, the "light to moderate"
/// turbulence intensity near the ground (MIL-F-8785C gives sigma about 0.1 W20 for light and
/// 0.2 W20 for moderate turbulence at low altitude, W20 the wind at 20 ft).
pub const DEFAULT_GUST_INTENSITY: f64 = 0.2;

/// Default gust time constant, seconds: Dryden length scale about 200 m at the 100-300 m
/// altitudes of the paper's flights, flown through at 20 m/s: 10 s.
pub const DEFAULT_GUST_TIME_CONSTANT_S: f64 = 10.0;

/// Most airspeed a plan for a gusty wind keeps in reserve at each end of the envelope, m/s
/// ([`WindConfig::planning_reserve_mps`]). Measured on the paper's case
/// (`tests/tests/wind_flight.rs`): with 1 m/s the arrival spread stays below 2 s in 5 and
/// 10 m/s winds with the default gusts (standard deviation 1 and 2 m/s), while a 2 m/s reserve
/// leaves the 10 m/s wind from 300 degrees without a feasible plan (a short path cannot be
/// stretched to the later T within the narrower speeds).
pub const GUST_RESERVE_MAX_MPS: f64 = 1.0;

/// Most of a vehicle's speed envelope `v_max - v_min` that the reserve may take at each end: a
/// quarter keeps half of the envelope to plan with.
pub const GUST_RESERVE_MAX_ENVELOPE_FRACTION: f64 = 0.25;

/// The wind settings of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindConfig {
    /// Mean wind speed, m/s.
    pub speed_mps: f64,
    /// Direction the wind comes from, radians CCW from east.
    pub from_rad: f64,
    /// Standard deviation of each gust component, m/s (0: no gusts).
    pub gust_sigma_mps: f64,
    /// Correlation time of the gusts, seconds.
    pub gust_time_constant_s: f64,
}

impl Default for WindConfig {
    fn default() -> Self {
        Self::calm()
    }
}

impl WindConfig {
    /// No wind.
    pub fn calm() -> Self {
        WindConfig {
            speed_mps: 0.0,
            from_rad: 0.0,
            gust_sigma_mps: 0.0,
            gust_time_constant_s: DEFAULT_GUST_TIME_CONSTANT_S,
        }
    }

    /// A constant wind of `speed_mps` from `from_rad`, no gusts.
    pub fn constant(speed_mps: f64, from_rad: f64) -> Self {
        WindConfig {
            speed_mps,
            from_rad,
            ..Self::calm()
        }
    }

    /// A wind of `speed_mps` from `from_rad` with the default gusts
    /// ([`DEFAULT_GUST_INTENSITY`] of the mean speed, [`DEFAULT_GUST_TIME_CONSTANT_S`]).
    pub fn gusty(speed_mps: f64, from_rad: f64) -> Self {
        WindConfig {
            gust_sigma_mps: DEFAULT_GUST_INTENSITY * speed_mps,
            ..Self::constant(speed_mps, from_rad)
        }
    }

    /// The airspeed reserve (`reform_core::problem::PlannerOptions::speed_reserve_mps`) a
    /// plan for this wind keeps for the time keeping against the gusts, m/s: one gust standard
    /// deviation, at most [`GUST_RESERVE_MAX_MPS`] and [`GUST_RESERVE_MAX_ENVELOPE_FRACTION`] of
    /// the narrowest envelope `envelope_mps` (0 without gusts). A vehicle planned at its speed
    /// limit cannot make up a gust.
    pub fn planning_reserve_mps(&self, envelope_mps: f64) -> f64 {
        let r = self
            .gust_sigma_mps
            .min(GUST_RESERVE_MAX_MPS)
            .min(GUST_RESERVE_MAX_ENVELOPE_FRACTION * envelope_mps);
        if r.is_finite() && r > 0.0 {
            r
        } else {
            0.0
        }
    }

    /// The mean wind vector (where the air moves to), m/s.
    pub fn mean_mps(&self) -> Vector2 {
        -self.speed_mps * Vector2::new(self.from_rad.cos(), self.from_rad.sin())
    }

    /// Checks every number.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming the field and value.
    pub fn validate(&self, field: &str) -> Result<(), AdapterError> {
        AdapterError::check_non_negative(format!("{field}.speed_mps"), self.speed_mps)?;
        if !self.from_rad.is_finite() {
            return Err(AdapterError::invalid(
                format!("{field}.from_rad"),
                self.from_rad,
                "is not a finite number",
            ));
        }
        AdapterError::check_non_negative(format!("{field}.gust_sigma_mps"), self.gust_sigma_mps)?;
        AdapterError::check_positive(format!("{field}.gust_time_constant_s"), self.gust_time_constant_s)?;
        Ok(())
    }
}

/// One standard normal sample by the Box-Muller transform (rand 0.9 itself has no normal
/// distribution; two uniforms in, one normal out).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    // 1 - u lies in (0, 1], so the logarithm is finite.
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The wind as it evolves over a run at a fixed step.
#[derive(Debug, Clone)]
pub struct WindField {
    mean: Vector2,
    gust: Vector2,
    decay: f64,
    drive: f64,
    rng: ChaCha8Rng,
}

impl WindField {
    /// The wind of `config` sampled every `step_s` seconds, gusts seeded by `seed`.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] for a bad setting or step.
    pub fn new(config: &WindConfig, seed: u64, step_s: f64) -> Result<Self, AdapterError> {
        config.validate("wind")?;
        AdapterError::check_positive("sim.step_s", step_s)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let sigma = config.gust_sigma_mps;
        let decay = (-step_s / config.gust_time_constant_s).exp();
        let gust = if sigma > 0.0 {
            Vector2::new(
                sigma * standard_normal(&mut rng),
                sigma * standard_normal(&mut rng),
            )
        } else {
            Vector2::zeros()
        };
        Ok(WindField {
            mean: config.mean_mps(),
            gust,
            decay,
            drive: sigma * (1.0 - decay * decay).sqrt(),
            rng,
        })
    }

    /// The wind now (mean plus gust), m/s.
    pub fn current(&self) -> Vector2 {
        self.mean + self.gust
    }

    /// The mean wind, m/s (what an autopilot's wind estimate converges to).
    pub fn mean(&self) -> Vector2 {
        self.mean
    }

    /// Moves the gusts one step on.
    pub fn advance(&mut self) {
        if self.drive > 0.0 {
            let n = Vector2::new(standard_normal(&mut self.rng), standard_normal(&mut self.rng));
            self.gust = self.decay * self.gust + self.drive * n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wind_from_the_west_blows_east() {
        let w = WindConfig::constant(5.0, std::f64::consts::PI).mean_mps();
        assert!((w.x - 5.0).abs() < 1e-12 && w.y.abs() < 1e-12);
    }

    #[test]
    fn calm_air_is_zero_forever() {
        let mut f = WindField::new(&WindConfig::calm(), 1, 0.02).unwrap();
        for _ in 0..100 {
            f.advance();
            assert_eq!(f.current(), Vector2::zeros());
        }
    }

    #[test]
    fn gusts_have_the_set_variance_and_correlation() {
        // Stationary Gauss-Markov: variance sigma^2, lag-k autocorrelation a^k.
        let cfg = WindConfig {
            speed_mps: 0.0,
            from_rad: 0.0,
            gust_sigma_mps: 2.0,
            gust_time_constant_s: 1.0,
        };
        let dt = 0.1;
        let mut f = WindField::new(&cfg, 42, dt).unwrap();
        let n = 200_000;
        let mut xs = Vec::with_capacity(n);
        for _ in 0..n {
            xs.push(f.current().x);
            f.advance();
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let lag = 10; // one time constant: correlation exp(-1)
        let cov = xs
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / (n - lag) as f64;
        // 200 000 samples with correlation time 10 samples: about 10 000 independent ones, so
        // the relative standard error of the variance is about sqrt(2 / 10 000) = 1.4 %; 6 %
        // is four standard errors.
        assert!((var / 4.0 - 1.0).abs() < 0.06, "variance {var}");
        assert!((cov / var - (-1.0_f64).exp()).abs() < 0.03, "rho {}", cov / var);
        assert!(mean.abs() < 0.15, "mean {mean}");
    }

    #[test]
    fn same_seed_same_gusts() {
        let cfg = WindConfig::gusty(5.0, 1.0);
        let mut a = WindField::new(&cfg, 9, 0.02).unwrap();
        let mut b = WindField::new(&cfg, 9, 0.02).unwrap();
        for _ in 0..50 {
            a.advance();
            b.advance();
        }
        assert_eq!(a.current(), b.current());
        assert_ne!(a.current(), a.mean());
    }

    #[test]
    fn negative_wind_speed_is_rejected() {
        let e = WindField::new(&WindConfig::constant(-1.0, 0.0), 0, 0.02)
            .unwrap_err()
            .to_string();
        assert!(e.contains("wind.speed_mps") && e.contains("-1"), "{e}");
    }
}
