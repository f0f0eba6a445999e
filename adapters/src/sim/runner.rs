//! The simulation loop: every vehicle of a plan flown together on one clock at a fixed step,
//! each with its aircraft model, L1 guidance and time keeping, in a shared wind field.
//!
//! Per step (time `t`, step `dt`): the wind `w(t)` is read once for all vehicles; each vehicle
//! computes its bank command (guidance on its reference path) and airspeed command (time
//! keeping against the plan), integrates one RK4 step with the commands and the wind held, and
//! projects its new position onto its path; then the gusts advance and the sample is recorded
//! (positions, errors, closest pair). A plan made for a wind (`Plan::wind`, docs/model.md
//! (23)) is flown in the frame that moves with that wind, where its paths are: guidance, time
//! keeping and the cross-track error work on the air-frame paths, the aircraft feel the rest of
//! the wind (gusts, or any difference from the planned wind), and positions are recorded over
//! the ground (separation is the same in both frames, (25)). The vehicles do not interact within a step, so the
//! vehicle updates run in parallel (rayon) from [`PARALLEL_MIN_VEHICLES`] vehicles on, with
//! results identical to the sequential loop
//! ([`SimConfig::parallel_min_vehicles`], default [`PARALLEL_MIN_VEHICLES`]).

use super::aircraft::{AircraftParams, AircraftState, Command};
use super::config::SimConfig;
use super::dynamics::FleetDynamics;
use super::hold::HoldPattern;
use super::reference::{Projection, ReferencePath};
use super::report::{build_report, SimReport, VehicleFacts};
use super::trace::{Trace, VehicleTrace};
use super::wind::WindField;
use crate::error::AdapterError;
use rayon::prelude::*;
use reform_core::math::Vector2;
use reform_core::plan::{Plan, VehiclePlan};
use reform_core::Pose;

/// Most samples of a trace, vehicles times time steps: 10 million. A sample holds nine numbers
/// of 8 bytes, so the trace stays below 720 MB; that is 1,000 vehicles flown for 200 s at the
/// default 50 Hz, or 10 vehicles for 5.5 hours, while `formation_time_s = 1e6` is refused
/// instead of allocated.
pub const MAX_TRACE_SAMPLES: usize = 10_000_000;

/// Fleet size from which vehicle updates run in parallel. One vehicle step costs well under a
/// microsecond and a rayon fork-join per step costs more than that many steps: on an idle
/// 2-core machine (150 s at 50 Hz) 12 vehicles take 32 ms sequential against 168 ms parallel,
/// and 48 vehicles 168 ms against 362 ms, so only fleets of several hundred can gain.
pub const PARALLEL_MIN_VEHICLES: usize = 256;

/// One vehicle in flight.
#[derive(Debug, Clone)]
struct Flyer {
    params: AircraftParams,
    state: AircraftState,
    reference: ReferencePath,
    plan: VehiclePlan,
    planned_arrival_s: f64,
    proj: Projection,
}

impl Flyer {
    /// Planned arc length and speed at time `t` (the plan, then the hold at `hold_speed`).
    fn reference_at(&self, t: f64, hold_speed: f64) -> (f64, f64) {
        if t < self.planned_arrival_s {
            (self.plan.arc_length_at_time(t), self.plan.speed_at_time(t))
        } else {
            (
                self.reference.planned_length_m() + hold_speed * (t - self.planned_arrival_s),
                hold_speed,
            )
        }
    }
}

/// What a run returns: the figures and the time series.
#[derive(Debug, Clone)]
pub struct SimOutcome {
    /// The figures.
    pub report: SimReport,
    /// The time series.
    pub trace: Trace,
}

/// A simulation in progress.
#[derive(Debug, Clone)]
pub struct Simulation {
    config: SimConfig,
    flyers: Vec<Flyer>,
    wind: WindField,
    steps_done: usize,
    total_steps: usize,
    hold: HoldPattern,
    hold_speed_mps: f64,
    formation_time_s: f64,
    planned_min_separation_m: f64,
    /// The wind the plan was made for (docs/model.md (23)): the vehicles follow their paths in
    /// the frame that moves with it, and are recorded over the ground. Zero for calm-air plans.
    plan_wind: Vector2,
    trace: Trace,
}

/// Planned arrival of a vehicle: the end of its profile, else `length / speed`, else the
/// formation time.
fn planned_arrival_s(v: &VehiclePlan, formation_time_s: f64) -> f64 {
    match &v.profile {
        Some(p) => p.arrival_time_s(),
        None if v.speed_mps > 0.0 => v.length_m() / v.speed_mps,
        None => formation_time_s,
    }
}

impl Simulation {
    /// Sets up the run of `plan` with one [`AircraftParams`] per vehicle (in the plan's
    /// order): each vehicle starts at its path's start pose, wings level, at its planned
    /// initial speed (clamped to its envelope), crabbed into the mean wind so that its ground
    /// track starts along the path (as an aircraft already established on course).
    ///
    /// # Errors
    /// [`AdapterError`] for a bad setting, a plan without vehicles, a count of aircraft that
    /// does not match, or a path the simulator cannot follow.
    pub fn new(plan: &Plan, aircraft: &[AircraftParams], config: &SimConfig) -> Result<Self, AdapterError> {
        config.validate()?;
        if plan.vehicles.is_empty() {
            return Err(AdapterError::invalid(
                "plan.vehicles",
                "[]",
                "has no vehicle to fly",
            ));
        }
        if aircraft.len() != plan.vehicles.len() {
            return Err(AdapterError::Core(reform_core::CoreError::Dimension {
                field: "sim.aircraft".into(),
                expected: plan.vehicles.len(),
                got: aircraft.len(),
            }));
        }
        for (k, a) in aircraft.iter().enumerate() {
            a.validate(&format!("sim.aircraft[{k}]"))?;
        }
        AdapterError::check_non_negative("plan.formation_time_s", plan.formation_time_s)?;
        let hold = config.hold.unwrap_or_else(|| {
            let slots: Vec<Pose> = plan.vehicles.iter().map(|v| v.slot_pose).collect();
            HoldPattern::infer(&slots)
        });
        let (lo, hi) = aircraft.iter().fold((0.0_f64, f64::INFINITY), |(lo, hi), a| {
            (lo.max(a.v_min_mps), hi.min(a.v_max_mps))
        });
        let hold_speed_mps = match config.hold_speed_mps {
            Some(v) => v,
            None => {
                let finals: f64 = plan.vehicles.iter().map(|v| v.speed_at_time(f64::INFINITY)).sum();
                let mean = finals / plan.vehicles.len() as f64;
                if lo <= hi {
                    mean.clamp(lo, hi)
                } else {
                    mean
                }
            }
        };
        let duration_s = config.duration_s.unwrap_or(plan.formation_time_s + config.hold_s);
        let steps = (duration_s / config.step_s).round();
        let samples = (steps + 1.0) * plan.vehicles.len() as f64;
        if samples.is_nan() || samples > MAX_TRACE_SAMPLES as f64 {
            return Err(AdapterError::invalid(
                "plan.formation_time_s",
                plan.formation_time_s,
                format!(
                    "with {} vehicles, a {duration_s:e} s flight at a {} s step needs {samples:e} \
                     trace samples, more than the limit of {MAX_TRACE_SAMPLES:e}",
                    plan.vehicles.len(),
                    config.step_s
                ),
            ));
        }
        let total_steps = steps as usize;
        let wind = plan.wind();
        let plan_wind = Vector2::new(wind.east_mps, wind.north_mps);
        if !(plan_wind.x.is_finite() && plan_wind.y.is_finite()) {
            return Err(AdapterError::invalid(
                "plan.problem.wind",
                format!("{wind:?}"),
                "is not a finite wind",
            ));
        }
        let mut flyers = Vec::with_capacity(plan.vehicles.len());
        for (k, (vp, params)) in plan.vehicles.iter().zip(aircraft).enumerate() {
            vp.path
                .start()
                .validated(&format!("plan.vehicles[{k}].path.start"))?;
            AdapterError::check_positive(
                format!("plan.vehicles[{k}].path.radius_m"),
                vp.path.min_radius_m(),
            )?;
            let arrival = planned_arrival_s(vp, plan.formation_time_s);
            AdapterError::check_non_negative(format!("plan.vehicles[{k}].arrival_s"), arrival)?;
            let hold_length = params.v_max_mps.max(hold_speed_mps) * (duration_s - arrival).max(0.0)
                + 2.0 * config.guidance.l1_m;
            let reference = ReferencePath::new(&vp.path, &hold, hold_length)?;
            let start = vp.path.start();
            let airspeed_mps = vp.speed_at_time(0.0).clamp(params.v_min_mps, params.v_max_mps);
            // Established on course before t = 0: crabbed into the mean wind so that the
            // ground track starts along the path, `v sin(psi - chi) = -w . n` (n the left
            // normal of the course chi).
            let w = config.wind.mean_mps() - plan_wind;
            let w_left = -w.x * start.heading.sin() + w.y * start.heading.cos();
            let crab = (-w_left / airspeed_mps).clamp(-1.0, 1.0).asin();
            let state = AircraftState {
                x_m: start.x,
                y_m: start.y,
                heading_rad: reform_core::angle::normalize(start.heading + crab),
                bank_rad: 0.0,
                airspeed_mps,
            };
            let proj = reference.project(start.x, start.y, 0.0);
            flyers.push(Flyer {
                params: *params,
                state,
                reference,
                plan: vp.clone(),
                planned_arrival_s: arrival,
                proj,
            });
        }
        let wind = WindField::new(&config.wind, config.seed, config.step_s)?;
        let mut trace = Trace {
            vehicles: plan
                .vehicles
                .iter()
                .map(|v| VehicleTrace {
                    id: v.id.clone(),
                    ..VehicleTrace::default()
                })
                .collect(),
            ..Trace::default()
        };
        trace.time_s.reserve(total_steps + 1);
        let mut sim = Simulation {
            config: config.clone(),
            flyers,
            wind,
            steps_done: 0,
            total_steps,
            hold,
            hold_speed_mps,
            formation_time_s: plan.formation_time_s,
            planned_min_separation_m: plan.min_separation_m(),
            plan_wind,
            trace,
        };
        sim.record();
        Ok(sim)
    }

    /// Simulated time, seconds.
    pub fn time_s(&self) -> f64 {
        self.steps_done as f64 * self.config.step_s
    }

    /// Whether the run has reached its duration.
    pub fn is_finished(&self) -> bool {
        self.steps_done >= self.total_steps
    }

    /// The current state of every vehicle, over the ground.
    pub fn states(&self) -> Vec<AircraftState> {
        let drift = self.plan_wind * self.time_s();
        self.flyers
            .iter()
            .map(|f| AircraftState {
                x_m: f.state.x_m + drift.x,
                y_m: f.state.y_m + drift.y,
                ..f.state
            })
            .collect()
    }

    /// The pattern flown after arrival.
    pub fn hold(&self) -> HoldPattern {
        self.hold
    }

    /// The formation speed of the hold, m/s.
    pub fn hold_speed_mps(&self) -> f64 {
        self.hold_speed_mps
    }

    /// The guidance's command for flyer `f` at time `t`: the L1 bank and the time keeping's
    /// airspeed.
    fn command_of(&self, f: &Flyer, t: f64) -> Command {
        // In the frame of the plan's wind the air moves at the rest of the wind.
        let wind = self.wind.current() - self.plan_wind;
        let bank_rad =
            self.config
                .guidance
                .bank_command(&f.reference, &f.proj, &f.state, wind, f.params.bank_max_rad);
        let (s_ref, v_ref) = f.reference_at(t, self.hold_speed_mps);
        let airspeed_mps = self.config.time_keeping.airspeed_command(
            v_ref,
            s_ref - f.proj.s_m,
            f.proj.foot.heading,
            self.wind.mean() - self.plan_wind,
            f.params.v_min_mps,
            f.params.v_max_mps,
        );
        Command {
            bank_rad,
            airspeed_mps,
        }
    }

    /// Advances every vehicle by one step of the kinematic model (also past the set duration,
    /// for live use).
    pub fn step(&mut self) {
        let t = self.time_s();
        let dt = self.config.step_s;
        // In the frame of the plan's wind (docs/model.md (23)) the air moves at the rest.
        let wind = self.wind.current() - self.plan_wind;
        let this = &*self;
        let advance = |f: &Flyer| -> (AircraftState, Projection) {
            let command = this.command_of(f, t);
            let state = f.state.step(&f.params, &command, wind, dt);
            (state, f.reference.project(state.x_m, state.y_m, f.proj.s_m))
        };
        let next: Vec<(AircraftState, Projection)> = if self.flyers.len() >= self.config.parallel_min_vehicles
        {
            self.flyers.par_iter().map(advance).collect()
        } else {
            self.flyers.iter().map(advance).collect()
        };
        for (f, (state, proj)) in self.flyers.iter_mut().zip(next) {
            f.state = state;
            f.proj = proj;
        }
        self.steps_done += 1;
        self.wind.advance();
        self.record();
    }

    /// Advances every vehicle by one step of `dynamics` instead of the kinematic model: the
    /// same guidance commands, flown by the engine.
    ///
    /// # Errors
    /// The engine's error, after which the simulation stays where it was.
    pub fn step_with(&mut self, dynamics: &mut dyn FleetDynamics) -> Result<(), AdapterError> {
        let t = self.time_s();
        let commands: Vec<Command> = self.flyers.iter().map(|f| self.command_of(f, t)).collect();
        // The engine flies over the ground in the whole wind; the flyers are kept in the
        // frame of the plan's wind.
        let mut states = self.states();
        dynamics.step(&mut states, &commands, self.wind.current(), self.config.step_s)?;
        let drift = self.plan_wind * ((self.steps_done + 1) as f64 * self.config.step_s);
        for (f, state) in self.flyers.iter_mut().zip(states) {
            f.state = AircraftState {
                x_m: state.x_m - drift.x,
                y_m: state.y_m - drift.y,
                ..state
            };
            f.proj = f.reference.project(f.state.x_m, f.state.y_m, f.proj.s_m);
        }
        self.steps_done += 1;
        self.wind.advance();
        self.record();
        Ok(())
    }

    /// Appends the current sample to the trace.
    fn record(&mut self) {
        let t = self.time_s();
        let wind = self.wind.current();
        let drift = self.plan_wind * t;
        self.trace.time_s.push(t);
        for (f, tr) in self.flyers.iter().zip(self.trace.vehicles.iter_mut()) {
            let s = &f.state;
            tr.x_m.push(s.x_m + drift.x);
            tr.y_m.push(s.y_m + drift.y);
            tr.heading_rad.push(s.heading_rad);
            tr.bank_rad.push(s.bank_rad);
            tr.airspeed_mps.push(s.airspeed_mps);
            tr.ground_speed_mps.push(s.ground_velocity(wind).norm());
            tr.cross_track_m.push(f.proj.cross_track_m);
            tr.along_track_m.push(f.proj.s_m);
            tr.lag_m
                .push(f.reference_at(t, self.hold_speed_mps).0 - f.proj.s_m);
        }
        let n = self.flyers.len();
        if n >= 2 {
            let mut best = (f64::INFINITY, [0, 1]);
            for i in 0..n {
                for j in i + 1..n {
                    let (a, b) = (&self.flyers[i].state, &self.flyers[j].state);
                    let d = (a.x_m - b.x_m).hypot(a.y_m - b.y_m);
                    if d < best.0 {
                        best = (d, [i, j]);
                    }
                }
            }
            self.trace.min_separation_m.push(best.0);
            self.trace.min_pair.push(best.1);
        }
    }

    /// Ends the run: the report measured from the trace, and the trace.
    pub fn finish(self) -> SimOutcome {
        let t_end = self.time_s();
        let facts: Vec<VehicleFacts> = self
            .flyers
            .iter()
            .map(|f| {
                let s_ref = f.reference_at(t_end, self.hold_speed_mps).0;
                let end = f.reference.pose_at(s_ref);
                let drift = self.plan_wind * t_end;
                VehicleFacts {
                    planned_arrival_s: f.planned_arrival_s,
                    planned_length_m: f.reference.planned_length_m(),
                    slot_pose: f.plan.slot_pose,
                    final_reference: Pose {
                        x: end.x + drift.x,
                        y: end.y + drift.y,
                        ..end
                    },
                }
            })
            .collect();
        let report = build_report(
            &self.trace,
            &facts,
            &self.config,
            self.formation_time_s,
            self.planned_min_separation_m,
            self.hold_speed_mps,
        );
        SimOutcome {
            report,
            trace: self.trace,
        }
    }

    /// Runs to the set duration and finishes.
    pub fn run(mut self) -> SimOutcome {
        while !self.is_finished() {
            self.step();
        }
        self.finish()
    }
}

/// Flies `plan` with `aircraft` (one per vehicle) under `config` on the engine `dynamics`,
/// which holds the altitude `altitude_m`: the same guidance and report as [`simulate`].
///
/// # Errors
/// As [`Simulation::new`], and the engine's error.
pub fn simulate_with(
    plan: &Plan,
    aircraft: &[AircraftParams],
    config: &SimConfig,
    dynamics: &mut dyn FleetDynamics,
    altitude_m: f64,
) -> Result<SimOutcome, AdapterError> {
    let mut sim = Simulation::new(plan, aircraft, config)?;
    dynamics.start(&sim.states(), config.wind.mean_mps(), altitude_m)?;
    while !sim.is_finished() {
        sim.step_with(dynamics)?;
    }
    Ok(sim.finish())
}

/// Flies `plan` with `aircraft` (one per vehicle) under `config`.
///
/// # Errors
/// As [`Simulation::new`].
pub fn simulate(
    plan: &Plan,
    aircraft: &[AircraftParams],
    config: &SimConfig,
) -> Result<SimOutcome, AdapterError> {
    Ok(Simulation::new(plan, aircraft, config)?.run())
}

/// The wind vector now, m/s (for live display).
impl Simulation {
    /// Current wind (mean plus gust), m/s.
    pub fn wind_mps(&self) -> Vector2 {
        self.wind.current()
    }
}
