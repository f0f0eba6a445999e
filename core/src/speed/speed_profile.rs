//! Speed profiles along a fixed path: speed and time at nodes of arc length.
//!
//! The profile type is shared by the planner, the simulator and the exporters; the Clarabel
//! formulation that computes smooth on-time profiles lives beside it.

use serde::{Deserialize, Serialize};

/// A speed profile sampled at nodes of arc length. Between two nodes the acceleration is
/// constant (the squared speed is linear in arc length, Lipp and Boyd 2014), so the speed at
/// arc length `s` is `sqrt(b_k + (b_{k+1} - b_k) (s - s_k) / (s_{k+1} - s_k))` with `b = v^2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfile {
    /// Arc length at each node, metres, increasing from 0 to the path length.
    pub s_m: Vec<f64>,
    /// Speed at each node, m/s.
    pub speed_mps: Vec<f64>,
    /// Time at each node, seconds from the start, increasing from 0 to the arrival time.
    pub time_s: Vec<f64>,
}

impl SpeedProfile {
    /// A constant-speed profile over a path of length `length_m`.
    pub fn constant(length_m: f64, speed_mps: f64) -> Self {
        SpeedProfile {
            s_m: vec![0.0, length_m],
            speed_mps: vec![speed_mps, speed_mps],
            time_s: vec![
                0.0,
                if speed_mps > 0.0 {
                    length_m / speed_mps
                } else {
                    0.0
                },
            ],
        }
    }

    /// Arrival time, seconds.
    pub fn arrival_time_s(&self) -> f64 {
        self.time_s.last().copied().unwrap_or(0.0)
    }

    /// Index `k` of the interval `[t_k, t_{k+1}]` containing `t` (clamped).
    fn interval_of(nodes: &[f64], x: f64) -> usize {
        match nodes.partition_point(|&v| v <= x) {
            0 => 0,
            k if k >= nodes.len() => nodes.len().saturating_sub(2),
            k => k - 1,
        }
    }

    /// Arc length reached at time `t` (clamped to the profile), metres. Exact for constant
    /// acceleration between nodes: `s = s_k + v_k tau + a tau^2 / 2`.
    pub fn arc_length_at_time(&self, t: f64) -> f64 {
        let n = self.time_s.len();
        if n == 0 {
            return 0.0;
        }
        if t <= self.time_s[0] {
            return self.s_m[0];
        }
        if t >= self.time_s[n - 1] {
            return self.s_m[n - 1];
        }
        let k = Self::interval_of(&self.time_s, t);
        let (s0, s1) = (self.s_m[k], self.s_m[k + 1]);
        let (v0, v1) = (self.speed_mps[k], self.speed_mps[k + 1]);
        let dt = self.time_s[k + 1] - self.time_s[k];
        if dt <= 0.0 {
            return s0;
        }
        let a = (v1 - v0) / dt;
        let tau = t - self.time_s[k];
        // `max`/`min`, not `clamp`: no panic for a hand-made profile whose arc lengths decrease.
        (s0 + v0 * tau + 0.5 * a * tau * tau).max(s0).min(s1)
    }

    /// Speed at time `t` (clamped), m/s.
    pub fn speed_at_time(&self, t: f64) -> f64 {
        let n = self.time_s.len();
        if n == 0 {
            return 0.0;
        }
        if t <= self.time_s[0] {
            return self.speed_mps[0];
        }
        if t >= self.time_s[n - 1] {
            return self.speed_mps[n - 1];
        }
        let k = Self::interval_of(&self.time_s, t);
        let dt = self.time_s[k + 1] - self.time_s[k];
        if dt <= 0.0 {
            return self.speed_mps[k];
        }
        let w = (t - self.time_s[k]) / dt;
        self.speed_mps[k] + w * (self.speed_mps[k + 1] - self.speed_mps[k])
    }

    /// Speed at arc length `s` (clamped), m/s, with `v^2` linear in `s` between nodes.
    pub fn speed_at_arc_length(&self, s: f64) -> f64 {
        let n = self.s_m.len();
        if n == 0 {
            return 0.0;
        }
        if s <= self.s_m[0] {
            return self.speed_mps[0];
        }
        if s >= self.s_m[n - 1] {
            return self.speed_mps[n - 1];
        }
        let k = Self::interval_of(&self.s_m, s);
        let ds = self.s_m[k + 1] - self.s_m[k];
        if ds <= 0.0 {
            return self.speed_mps[k];
        }
        let w = (s - self.s_m[k]) / ds;
        let (b0, b1) = (self.speed_mps[k].powi(2), self.speed_mps[k + 1].powi(2));
        (b0 + w * (b1 - b0)).max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_profile_moves_at_constant_speed() {
        let p = SpeedProfile::constant(100.0, 20.0);
        assert_eq!(p.arrival_time_s(), 5.0);
        assert!((p.arc_length_at_time(2.5) - 50.0).abs() < 1e-12);
        assert_eq!(p.speed_at_arc_length(30.0), 20.0);
    }

    #[test]
    fn constant_acceleration_interval_is_exact() {
        // From 10 to 20 m/s over 150 m: a = (400 - 100) / 300 = 1 m/s^2, t = 10 s.
        let p = SpeedProfile {
            s_m: vec![0.0, 150.0],
            speed_mps: vec![10.0, 20.0],
            time_s: vec![0.0, 10.0],
        };
        // s(4) = 10*4 + 0.5*1*16 = 48.
        assert!((p.arc_length_at_time(4.0) - 48.0).abs() < 1e-12);
        assert!((p.speed_at_arc_length(48.0) - 14.0).abs() < 1e-12);
    }
}
