//! `reform simulate`: fly a plan with the fixed-wing simulator (reform-adapters `sim`) and
//! report how well it is flown; a scenario (or, with no input, the paper's triangle-to-circle
//! case) is planned first with the planner (`reform plan`).

use anyhow::{bail, Context};
use clap::Args;
use reform_adapters::sim::{plot, simulate, AircraftParams, SimConfig, SimOutcome, WindConfig};
use reform_core::optimizer::{Budget, Optimizer};
use reform_core::plan::Plan;
use reform_core::planner::{Planner, DEFAULT_BUDGET, DEFAULT_SEED};
use reform_core::problem::Problem;
use reform_core::scenario::Scenario;
use reform_formations::paper_cases;
use reform_optimizers::Pso;
use std::process::ExitCode;

/// Arguments of `reform simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A plan (`PLAN.json`, as `reform plan --json` writes it, or an object with the plan under
    /// `plan`) or a scenario file (TOML, or JSON with a `formation`), planned first; none: the
    /// paper's triangle-to-circle case, planned first.
    pub input: Option<String>,
    /// Wind `SPEED_MPS,FROM_DEG`: mean speed and the direction it comes from (degrees
    /// counter-clockwise from east), plus seeded gusts of 20 % of the speed.
    #[arg(long, allow_hyphen_values = true)]
    pub wind: Option<String>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the time series of every vehicle to this CSV file.
    #[arg(long)]
    pub csv: Option<String>,
    /// Write planned against flown paths, cross-track and separation over time to this SVG.
    #[arg(long)]
    pub svg: Option<String>,
}

/// What the input file holds.
enum Input {
    /// A plan, flown as it is.
    Plan(Plan),
    /// A scenario, planned first.
    Scenario(Scenario),
}

fn parse_wind(s: &str) -> anyhow::Result<WindConfig> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        bail!("--wind: expected SPEED_MPS,FROM_DEG, got {s:?}");
    }
    let speed: f64 = parts[0]
        .parse()
        .with_context(|| format!("--wind: speed {:?} is not a number", parts[0]))?;
    let from: f64 = parts[1]
        .parse()
        .with_context(|| format!("--wind: direction {:?} is not a number", parts[1]))?;
    if !(speed.is_finite() && speed >= 0.0) {
        bail!("--wind: speed {speed} must be a finite number >= 0");
    }
    if !from.is_finite() {
        bail!("--wind: direction {from} is not a finite number");
    }
    Ok(WindConfig::gusty(speed, from.to_radians()))
}

/// Plans `problem` with the scenario's optimiser and budget (PSO and the planner's default
/// budget when it names none); returns the plan, the aircraft of its vehicles and `d_min_m`.
fn plan_problem(
    problem: Problem,
    optimizer: Option<Box<dyn Optimizer>>,
    budget: Option<Budget>,
    seed: u64,
) -> anyhow::Result<(Plan, Vec<AircraftParams>, f64)> {
    let planner = Planner::new(problem)?;
    let optimizer = optimizer.unwrap_or_else(|| Box::new(Pso::default()));
    let plan = planner.plan(optimizer.as_ref(), budget.unwrap_or(DEFAULT_BUDGET), seed)?;
    let problem = planner.problem();
    let aircraft = problem
        .vehicles
        .iter()
        .map(AircraftParams::from_vehicle)
        .collect();
    Ok((plan, aircraft, problem.options.d_min_m))
}

/// Reads a plan from JSON: a `Plan` itself or an object holding one under `plan`.
fn read_plan(path: &str, value: serde_json::Value) -> anyhow::Result<Plan> {
    let inner = value.get("plan").cloned().unwrap_or(value);
    serde_json::from_value(inner).with_context(|| format!("{path}: not a plan"))
}

fn write_csv(path: &str, out: &SimOutcome) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("cannot create {path}"))?;
    w.write_record([
        "time_s",
        "id",
        "x_m",
        "y_m",
        "heading_deg",
        "bank_deg",
        "airspeed_mps",
        "ground_speed_mps",
        "cross_track_m",
        "lag_m",
    ])?;
    let t = &out.trace.time_s;
    for (k, &time) in t.iter().enumerate() {
        for v in &out.trace.vehicles {
            w.write_record([
                format!("{time:.3}"),
                v.id.clone(),
                format!("{:.4}", v.x_m[k]),
                format!("{:.4}", v.y_m[k]),
                format!("{:.4}", v.heading_rad[k].to_degrees()),
                format!("{:.4}", v.bank_rad[k].to_degrees()),
                format!("{:.4}", v.airspeed_mps[k]),
                format!("{:.4}", v.ground_speed_mps[k]),
                format!("{:.5}", v.cross_track_m[k]),
                format!("{:.4}", v.lag_m[k]),
            ])?;
        }
    }
    w.flush().with_context(|| format!("writing {path}"))?;
    Ok(())
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.digits$}"))
}

fn print_text(out: &SimOutcome) -> std::io::Result<()> {
    let r = &out.report;
    outln!(
        "simulated {:.1} s at {:.0} Hz, formation time {:.2} s, hold speed {:.2} m/s, wind {:.1} m/s from {:.0} deg",
        r.duration_s,
        1.0 / r.step_s,
        r.formation_time_s,
        r.hold_speed_mps,
        r.wind.speed_mps,
        r.wind.from_rad.to_degrees()
    )?;
    outln!(
        "id      max_xt_m  rms_xt_m  arrival_s  planned_s  error_s  slot_err_m  final_err_m  max_bank_deg"
    )?;
    for v in &r.vehicles {
        outln!(
            "{:<7} {:>8.3}  {:>8.3}  {:>9}  {:>9.3}  {:>7}  {:>10.3}  {:>11.3}  {:>12.1}",
            v.id,
            v.max_cross_track_m,
            v.rms_cross_track_m,
            opt(v.arrival_time_s, 3),
            v.planned_arrival_s,
            opt(v.arrival_error_s, 3),
            v.slot_error_at_arrival_m,
            v.final_slot_error_m,
            v.max_bank_deg
        )?;
    }
    outln!(
        "max cross-track {:.3} m (threshold {} m), arrival spread {} s (threshold {} s)",
        r.max_cross_track_m,
        r.thresholds.cross_track_max_m,
        opt(r.arrival_spread_s, 3),
        r.thresholds.arrival_spread_max_s
    )?;
    match &r.min_separation {
        Some(m) => outln!(
            "min separation flown {:.2} m between {} and {} at {:.2} s (planned {:.2} m, d_min {} m)",
            m.distance_m,
            r.vehicles[m.pair[0]].id,
            r.vehicles[m.pair[1]].id,
            m.time_s,
            r.planned_min_separation_m,
            r.thresholds.d_min_m
        )?,
        None => outln!("min separation: single vehicle")?,
    }
    if r.success {
        outln!("success")?;
    } else {
        outln!("FAILED: {}", r.failures.join("; "))?;
    }
    Ok(())
}

/// Runs `reform simulate`: exit code 0 when the run meets every threshold, 1 when not.
pub fn run(a: SimulateArgs) -> anyhow::Result<ExitCode> {
    let mut config = SimConfig::default();
    if let Some(w) = &a.wind {
        config.wind = parse_wind(w)?;
    }
    let scenario = match &a.input {
        None => None,
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {path}"))?;
            let json: Option<serde_json::Value> = if path.ends_with(".json") {
                Some(serde_json::from_str(&text).with_context(|| format!("{path}: not JSON"))?)
            } else {
                None
            };
            match json {
                Some(v) if v.get("formation").is_none() => Some(Input::Plan(read_plan(path, v)?)),
                _ => Some(Input::Scenario(
                    if json.is_some() {
                        Scenario::from_json_str(&text)
                    } else {
                        Scenario::from_toml_str(&text)
                    }
                    .map_err(|e| anyhow::anyhow!("{path}: {e}"))?,
                )),
            }
        }
    };
    let (plan, aircraft) = match scenario {
        None => {
            let (plan, aircraft, d_min_m) =
                plan_problem(paper_cases::triangle_to_circle(), None, None, DEFAULT_SEED)?;
            config.thresholds.d_min_m = d_min_m;
            (plan, aircraft)
        }
        Some(Input::Plan(plan)) => {
            // A plan carries no envelope: the paper's aircraft fly it.
            let aircraft = vec![AircraftParams::paper(); plan.vehicles.len()];
            (plan, aircraft)
        }
        Some(Input::Scenario(s)) => {
            if let Some(v) = s.simulation.cross_track_max_m {
                config.thresholds.cross_track_max_m = v;
            }
            if let Some(v) = s.simulation.arrival_spread_max_s {
                config.thresholds.arrival_spread_max_s = v;
            }
            let (plan, aircraft, d_min_m) = plan_problem(s.problem, s.optimizer, s.budget, s.seed)?;
            config.thresholds.d_min_m = d_min_m;
            (plan, aircraft)
        }
    };
    if !plan.success {
        eprintln!(
            "warning: the plan does not meet its constraints ({}); flying it anyway",
            plan.reason.as_deref().unwrap_or("no reason given")
        );
    }
    config.seed = plan.seed;
    let out = simulate(&plan, &aircraft, &config)?;
    if let Some(path) = &a.csv {
        write_csv(path, &out)?;
    }
    if let Some(path) = &a.svg {
        let svg = plot::svg(&plan, &out.trace, &out.report)?;
        std::fs::write(path, svg).with_context(|| format!("cannot write {path}"))?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&out.report)?)?;
    } else {
        print_text(&out)?;
    }
    Ok(if out.report.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
