//! The figures of a run, measured from its trace: per vehicle the cross-track error after
//! capture (maximum and RMS), arrival against the plan and slot errors; for the group the
//! arrival spread, the closest approach flown and success against the thresholds.

use super::config::{SimConfig, Thresholds};
use super::trace::{Trace, VehicleTrace};
use super::wind::WindConfig;
use reform_core::plan::MinSeparation;
use reform_core::Pose;
use serde::{Deserialize, Serialize};

/// The figures of one vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleReport {
    /// Vehicle id.
    pub id: String,
    /// First time within the capture band, seconds (`None`: never captured).
    pub capture_time_s: Option<f64>,
    /// Largest |cross-track error| after capture, metres.
    pub max_cross_track_m: f64,
    /// RMS cross-track error after capture, metres.
    pub rms_cross_track_m: f64,
    /// Planned arrival at the slot, seconds.
    pub planned_arrival_s: f64,
    /// Flown arrival (the foot point passes the end of the planned path), seconds.
    pub arrival_time_s: Option<f64>,
    /// Flown minus planned arrival, seconds (positive: late).
    pub arrival_error_s: Option<f64>,
    /// Distance from the slot pose at the planned arrival time, metres.
    pub slot_error_at_arrival_m: f64,
    /// Distance from the slot's place in the held formation at the end of the run, metres.
    pub final_slot_error_m: f64,
    /// Largest |bank angle| flown, degrees.
    pub max_bank_deg: f64,
    /// Largest |bank rate| flown along the planned path (up to the planned arrival less the
    /// guidance's feed-forward lead, [`super::guidance::L1Guidance::lead_s`]: from then on the
    /// aircraft rolls into the hold pattern, which is not part of the plan), degrees per second: the largest change
    /// of the bank angle between two samples over the time between them (the mean rate over one
    /// step, which the aircraft's roll-rate limit bounds,
    /// [`super::aircraft::AircraftParams::roll_rate_max_rad_s`]).
    #[serde(default)]
    pub max_bank_rate_deg_s: f64,
    /// Slowest and fastest airspeed flown, m/s.
    pub airspeed_range_mps: [f64; 2],
}

/// The figures of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimReport {
    /// Whether every threshold is met and every vehicle arrived.
    pub success: bool,
    /// The thresholds missed, in words (empty on success).
    pub failures: Vec<String>,
    /// Largest cross-track error after capture over all vehicles, metres.
    pub max_cross_track_m: f64,
    /// Latest minus earliest flown arrival, seconds (`None` when a vehicle did not arrive).
    pub arrival_spread_s: Option<f64>,
    /// Closest approach flown over the whole run (`None` for a single vehicle).
    pub min_separation: Option<MinSeparation>,
    /// Its distance, metres (repeated at top level).
    pub min_separation_m: Option<f64>,
    /// The plan's own minimum separation, metres.
    pub planned_min_separation_m: f64,
    /// The plan's formation time, seconds.
    pub formation_time_s: f64,
    /// Simulated time, seconds.
    pub duration_s: f64,
    /// Step, seconds.
    pub step_s: f64,
    /// Formation speed of the hold, m/s.
    pub hold_speed_mps: f64,
    /// The wind flown in.
    pub wind: WindConfig,
    /// Seed of the gusts.
    pub seed: u64,
    /// The thresholds judged against.
    pub thresholds: Thresholds,
    /// Per vehicle, in the plan's order.
    pub vehicles: Vec<VehicleReport>,
}

/// What the report needs to know of a vehicle beyond its trace.
#[derive(Debug, Clone, Copy)]
pub(crate) struct VehicleFacts {
    pub planned_arrival_s: f64,
    pub planned_length_m: f64,
    pub slot_pose: Pose,
    pub final_reference: Pose,
}

/// Position at time `t` by linear interpolation between samples (clamped to the trace).
fn position_at(time_s: &[f64], v: &VehicleTrace, t: f64) -> (f64, f64) {
    let n = time_s.len();
    let k = time_s.partition_point(|&x| x <= t);
    if k == 0 {
        return (v.x_m[0], v.y_m[0]);
    }
    if k >= n {
        return (v.x_m[n - 1], v.y_m[n - 1]);
    }
    let w = (t - time_s[k - 1]) / (time_s[k] - time_s[k - 1]);
    (
        v.x_m[k - 1] + w * (v.x_m[k] - v.x_m[k - 1]),
        v.y_m[k - 1] + w * (v.y_m[k] - v.y_m[k - 1]),
    )
}

fn vehicle_report(trace: &Trace, v: &VehicleTrace, f: &VehicleFacts, config: &SimConfig) -> VehicleReport {
    let capture_m = config.capture_cross_track_m;
    let planned_until_s = f.planned_arrival_s - config.guidance.lead_s;
    let t = &trace.time_s;
    let n = t.len();
    let capture = v.cross_track_m.iter().position(|e| e.abs() <= capture_m);
    let (max_ct, rms_ct) = match capture {
        Some(c) => {
            let errs = &v.cross_track_m[c..];
            let max = errs.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
            let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
            (max, rms)
        }
        None => (f64::NAN, f64::NAN),
    };
    let arrival = (1..n)
        .find(|&k| v.along_track_m[k] >= f.planned_length_m)
        .map(|k| {
            let (s0, s1) = (v.along_track_m[k - 1], v.along_track_m[k]);
            let w = if s1 > s0 {
                ((f.planned_length_m - s0) / (s1 - s0)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            t[k - 1] + w * (t[k] - t[k - 1])
        });
    let arrival = if v.along_track_m.first().is_some_and(|&s| s >= f.planned_length_m) {
        Some(t[0])
    } else {
        arrival
    };
    let (xa, ya) = position_at(t, v, f.planned_arrival_s);
    let (xe, ye) = (v.x_m[n - 1], v.y_m[n - 1]);
    let (vmin, vmax) = v
        .airspeed_mps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| {
            (a.min(s), b.max(s))
        });
    VehicleReport {
        id: v.id.clone(),
        capture_time_s: capture.map(|c| t[c]),
        max_cross_track_m: max_ct,
        rms_cross_track_m: rms_ct,
        planned_arrival_s: f.planned_arrival_s,
        arrival_time_s: arrival,
        arrival_error_s: arrival.map(|a| a - f.planned_arrival_s),
        slot_error_at_arrival_m: (xa - f.slot_pose.x).hypot(ya - f.slot_pose.y),
        final_slot_error_m: (xe - f.final_reference.x).hypot(ye - f.final_reference.y),
        max_bank_deg: v
            .bank_rad
            .iter()
            .fold(0.0_f64, |m, b| m.max(b.abs()))
            .to_degrees(),
        max_bank_rate_deg_s: (1..n)
            .take_while(|&k| t[k] <= planned_until_s)
            .map(|k| {
                let dt = t[k] - t[k - 1];
                if dt > 0.0 {
                    (v.bank_rad[k] - v.bank_rad[k - 1]).abs() / dt
                } else {
                    0.0
                }
            })
            .fold(0.0_f64, f64::max)
            .to_degrees(),
        airspeed_range_mps: [vmin, vmax],
    }
}

/// Measures the report of a finished run.
pub(crate) fn build_report(
    trace: &Trace,
    facts: &[VehicleFacts],
    config: &SimConfig,
    formation_time_s: f64,
    planned_min_separation_m: f64,
    hold_speed_mps: f64,
) -> SimReport {
    let vehicles: Vec<VehicleReport> = trace
        .vehicles
        .iter()
        .zip(facts)
        .map(|(v, f)| vehicle_report(trace, v, f, config))
        .collect();
    let th = config.thresholds;
    let mut failures = Vec::new();
    let max_cross_track_m = vehicles.iter().fold(0.0_f64, |m, v| {
        if v.max_cross_track_m.is_nan() {
            f64::INFINITY
        } else {
            m.max(v.max_cross_track_m)
        }
    });
    for v in &vehicles {
        if v.capture_time_s.is_none() {
            failures.push(format!(
                "{}: never came within {} m of its path",
                v.id, config.capture_cross_track_m
            ));
        }
    }
    if max_cross_track_m > th.cross_track_max_m {
        failures.push(format!(
            "cross-track error {max_cross_track_m:.3} m exceeds {} m",
            th.cross_track_max_m
        ));
    }
    let arrivals: Option<Vec<f64>> = vehicles.iter().map(|v| v.arrival_time_s).collect();
    let arrival_spread_s = arrivals.map(|a| {
        let lo = a.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = a.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        hi - lo
    });
    match arrival_spread_s {
        None => {
            for v in vehicles.iter().filter(|v| v.arrival_time_s.is_none()) {
                failures.push(format!("{}: did not reach its slot", v.id));
            }
        }
        Some(s) if s > th.arrival_spread_max_s => failures.push(format!(
            "arrival spread {s:.3} s exceeds {} s",
            th.arrival_spread_max_s
        )),
        Some(_) => {}
    }
    let min_separation = trace
        .min_separation_m
        .iter()
        .enumerate()
        .fold(None::<(usize, f64)>, |best, (k, &d)| match best {
            Some((_, b)) if b <= d => best,
            _ => Some((k, d)),
        })
        .map(|(k, d)| MinSeparation {
            distance_m: d,
            // Sampled at the simulation step: nothing proven between samples.
            lower_bound_m: 0.0,
            pair: trace.min_pair[k],
            time_s: trace.time_s[k],
        });
    if let Some(m) = &min_separation {
        if m.distance_m < th.d_min_m {
            failures.push(format!(
                "separation {:.3} m between {} and {} at {:.2} s is below d_min {} m",
                m.distance_m,
                trace.vehicles[m.pair[0]].id,
                trace.vehicles[m.pair[1]].id,
                m.time_s,
                th.d_min_m
            ));
        }
    }
    SimReport {
        success: failures.is_empty(),
        failures,
        max_cross_track_m,
        arrival_spread_s,
        min_separation_m: min_separation.map(|m| m.distance_m),
        min_separation,
        planned_min_separation_m,
        formation_time_s,
        duration_s: trace.time_s.last().copied().unwrap_or(0.0),
        step_s: config.step_s,
        hold_speed_mps,
        wind: config.wind,
        seed: config.seed,
        thresholds: th,
        vehicles,
    }
}
