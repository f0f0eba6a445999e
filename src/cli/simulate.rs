//! `reform simulate`: fly a plan with the fixed-wing simulator (reform-adapters `sim`) and
//! report how well it is flown; a scenario (or, with no input, the paper's triangle-to-circle
//! case) is planned first with the planner (`reform plan`).

use anyhow::{bail, Context};
use clap::Args;
use reform_adapters::sim::jsbsim::JsbsimFleet;
use reform_adapters::sim::{
    plot, simulate, simulate_with, AircraftParams, SimConfig, SimOutcome, SimReport, WindConfig,
};
use reform_core::plan::Plan;
use reform_core::wind::Wind;
use reform_scenario::paper_cases;
use reform_scenario::{InputFile, Scenario};
use std::process::ExitCode;

/// Sets the airspeed reserve a plan for the gusty `wind` keeps
/// ([`WindConfig::planning_reserve_mps`]) on a constant-speed `problem` whose own reserve is
/// smaller (docs/paths.md, gusts).
fn keep_gust_reserve(problem: &mut reform_core::problem::Problem, wind: &WindConfig) {
    use reform_core::problem::SpeedModel;
    if problem.options.speed_model != SpeedModel::Constant {
        return;
    }
    let envelope_mps = problem
        .vehicles
        .iter()
        .map(|v| v.v_max_mps - v.v_min_mps)
        .fold(f64::INFINITY, f64::min);
    let reserve = wind.planning_reserve_mps(envelope_mps);
    if reserve > problem.options.speed_reserve_mps {
        problem.options.speed_reserve_mps = reserve;
    }
}

/// Arguments of `reform simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A plan (`PLAN.json`, as `reform plan --json` writes it, or an object with the plan under
    /// `plan`) or a scenario file (TOML, or JSON with a `formation`), planned first; none: the
    /// paper's triangle-to-circle case, planned first.
    pub input: Option<String>,
    /// Wind `SPEED_MPS,FROM_DEG[,GUST_SIGMA_MPS]`: mean speed and the direction it comes from
    /// (degrees counter-clockwise from east), plus seeded gusts of standard deviation
    /// GUST_SIGMA_MPS (default 20 % of the speed; 0 for a steady wind). A scenario (or the
    /// default case) is planned for this mean wind (docs/model.md (23)-(25)), with an airspeed
    /// reserve against the gusts (one standard deviation, at most 1 m/s), unless `--calm-plan`; a
    /// plan file is flown as it is, in this wind.
    #[arg(long, allow_hyphen_values = true)]
    pub wind: Option<String>,
    /// Plan a scenario (or the default case) for calm air, whatever the wind it is flown in:
    /// the comparison of a calm-air plan with a wind-aware one.
    #[arg(long)]
    pub calm_plan: bool,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the time series of every vehicle to this CSV file.
    #[arg(long)]
    pub csv: Option<String>,
    /// Write planned against flown paths, cross-track and separation over time to this SVG.
    #[arg(long)]
    pub svg: Option<String>,
    /// Flight dynamics: `kinematic` (reform's own point-mass model) or `jsbsim` (6-DOF JSBSim
    /// on the `reform_aerosonde` airframe, through `python3` with `jsbsim` installed).
    #[arg(long, value_enum, default_value_t = Engine::Kinematic)]
    pub engine: Engine,
    /// Fly the plan on both engines and print their figures side by side (with `--json`: an
    /// object with both reports); the exit code is that of the `--engine` run.
    #[arg(long)]
    pub compare: bool,
    /// Flight altitude of the JSBSim engine, metres above the ground (the kinematic model is
    /// planar).
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub alt_m: f64,
}

/// The flight dynamics of `reform simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Engine {
    /// reform's kinematic model: coordinated turns, first-order bank lag, bounded acceleration.
    Kinematic,
    /// JSBSim 6-DOF on the `reform_aerosonde` airframe (Aerosonde data, Beard and McLain 2012).
    Jsbsim,
}

/// `SPEED_MPS,FROM_DEG[,GUST_SIGMA_MPS]` as the simulator's wind, checked (speed finite and
/// >= 0, direction finite, sigma finite and >= 0); errors name `--wind`.
pub fn parse_wind(s: &str) -> anyhow::Result<WindConfig> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if !(2..=3).contains(&parts.len()) {
        bail!("--wind: expected SPEED_MPS,FROM_DEG[,GUST_SIGMA_MPS], got {s:?}");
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
    let mut wind = WindConfig::gusty(speed, from.to_radians());
    if let Some(g) = parts.get(2) {
        let sigma: f64 = g
            .parse()
            .with_context(|| format!("--wind: gust sigma {g:?} is not a number"))?;
        if !(sigma.is_finite() && sigma >= 0.0) {
            bail!("--wind: gust sigma {sigma} must be a finite number >= 0");
        }
        wind.gust_sigma_mps = sigma;
    }
    Ok(wind)
}

/// The planner's wind for a simulator wind: its mean.
pub(crate) fn planned_wind(config: &WindConfig) -> anyhow::Result<Wind> {
    Ok(Wind::from_speed_and_direction(config.speed_mps, config.from_rad)?)
}

/// Plans a scenario (with the defaults of [`Scenario::into_run`]); returns the plan, the
/// aircraft of its vehicles and `d_min_m`.
fn plan_scenario(scenario: Scenario) -> anyhow::Result<(Plan, Vec<AircraftParams>, f64)> {
    let run = scenario.into_run()?;
    let plan = run.plan()?;
    let problem = run.planner.problem();
    let aircraft = problem
        .vehicles
        .iter()
        .map(AircraftParams::from_vehicle)
        .collect();
    Ok((plan, aircraft, problem.options.d_min_m))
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

fn print_text(out: &SimOutcome, engine: &str) -> std::io::Result<()> {
    let r = &out.report;
    outln!(
        "simulated {:.1} s at {:.0} Hz, formation time {:.2} s, hold speed {:.2} m/s, wind {:.1} m/s from {:.0} deg, engine {engine}",
        r.duration_s,
        1.0 / r.step_s,
        r.formation_time_s,
        r.hold_speed_mps,
        r.wind.speed_mps,
        r.wind.from_rad.to_degrees()
    )?;
    outln!(
        "id      max_xt_m  rms_xt_m  arrival_s  planned_s  error_s  slot_err_m  final_err_m  max_bank_deg  max_bank_rate_deg_s"
    )?;
    for v in &r.vehicles {
        outln!(
            "{:<7} {:>8.3}  {:>8.3}  {:>9}  {:>9.3}  {:>7}  {:>10.3}  {:>11.3}  {:>12.1}  {:>19.2}",
            v.id,
            v.max_cross_track_m,
            v.rms_cross_track_m,
            opt(v.arrival_time_s, 3),
            v.planned_arrival_s,
            opt(v.arrival_error_s, 3),
            v.slot_error_at_arrival_m,
            v.final_slot_error_m,
            v.max_bank_deg,
            v.max_bank_rate_deg_s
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

/// What one engine's run gave.
struct EngineRun {
    name: &'static str,
    outcome: SimOutcome,
    /// Largest altitude error (JSBSim only; the kinematic model is planar), metres.
    max_altitude_error_m: Option<f64>,
    wall_s: f64,
}

fn fly(
    engine: Engine,
    plan: &Plan,
    aircraft: &[AircraftParams],
    config: &SimConfig,
    alt_m: f64,
) -> anyhow::Result<EngineRun> {
    let started = std::time::Instant::now();
    Ok(match engine {
        Engine::Kinematic => EngineRun {
            name: "kinematic",
            outcome: simulate(plan, aircraft, config)?,
            max_altitude_error_m: None,
            wall_s: started.elapsed().as_secs_f64(),
        },
        Engine::Jsbsim => {
            let mut fleet = JsbsimFleet::new();
            let outcome = simulate_with(plan, aircraft, config, &mut fleet, alt_m)?;
            EngineRun {
                name: "jsbsim",
                outcome,
                max_altitude_error_m: Some(fleet.max_altitude_error_m()),
                wall_s: started.elapsed().as_secs_f64(),
            }
        }
    })
}

/// Prints two engines' group figures side by side.
fn print_comparison(a: &EngineRun, b: &EngineRun) -> std::io::Result<()> {
    let (ra, rb): (&SimReport, &SimReport) = (&a.outcome.report, &b.outcome.report);
    outln!("{:<34} {:>12} {:>12}", "figure", a.name, b.name)?;
    let row = |name: &str, x: String, y: String| outln!("{name:<34} {x:>12} {y:>12}");
    row(
        "max cross-track m",
        format!("{:.3}", ra.max_cross_track_m),
        format!("{:.3}", rb.max_cross_track_m),
    )?;
    row(
        "arrival spread s",
        opt(ra.arrival_spread_s, 3),
        opt(rb.arrival_spread_s, 3),
    )?;
    row(
        "min separation flown m",
        opt(ra.min_separation.as_ref().map(|m| m.distance_m), 2),
        opt(rb.min_separation.as_ref().map(|m| m.distance_m), 2),
    )?;
    for (k, (va, vb)) in ra.vehicles.iter().zip(&rb.vehicles).enumerate() {
        row(
            &format!("{} max cross-track m", va.id),
            format!("{:.3}", va.max_cross_track_m),
            format!("{:.3}", vb.max_cross_track_m),
        )?;
        row(
            &format!("{} arrival error s", va.id),
            opt(va.arrival_error_s, 3),
            opt(vb.arrival_error_s, 3),
        )?;
        row(
            &format!("{} max bank deg", ra.vehicles[k].id),
            format!("{:.1}", va.max_bank_deg),
            format!("{:.1}", vb.max_bank_deg),
        )?;
    }
    row(
        "max altitude error m",
        opt(a.max_altitude_error_m, 3),
        opt(b.max_altitude_error_m, 3),
    )?;
    row(
        "faster than real time x",
        format!("{:.0}", ra.duration_s / a.wall_s.max(1e-9)),
        format!("{:.0}", rb.duration_s / b.wall_s.max(1e-9)),
    )?;
    row(
        "success",
        (if ra.success { "yes" } else { "no" }).to_string(),
        (if rb.success { "yes" } else { "no" }).to_string(),
    )?;
    Ok(())
}

/// Runs `reform simulate`: exit code 0 when the run meets every threshold, 1 when not.
pub fn run(a: SimulateArgs) -> anyhow::Result<ExitCode> {
    if !(a.alt_m.is_finite() && a.alt_m > 0.0) {
        bail!("--alt-m must be a finite height above 0, got {}", a.alt_m);
    }
    let mut config = SimConfig::default();
    if let Some(w) = &a.wind {
        config.wind = parse_wind(w)?;
    }
    // The wind a scenario is planned for: that of --wind, unless --calm-plan.
    let plan_wind = match (&a.wind, a.calm_plan) {
        (Some(_), false) => Some(planned_wind(&config.wind)?),
        _ => None,
    };
    let scenario = match &a.input {
        None => None,
        Some(path) => Some(
            InputFile::from_path(path)
                .map_err(|e| anyhow::anyhow!("{path}: {}: {e}", super::export::input_kind(path.as_ref())))?,
        ),
    };
    let (plan, aircraft) = match scenario {
        None => {
            let mut scenario = Scenario::from_problem(paper_cases::triangle_to_circle());
            if let Some(w) = plan_wind {
                scenario.problem.options.wind = w;
                keep_gust_reserve(&mut scenario.problem, &config.wind);
            }
            let (plan, aircraft, d_min_m) = plan_scenario(scenario)?;
            config.thresholds.d_min_m = d_min_m;
            (plan, aircraft)
        }
        Some(InputFile::Plan(plan)) => {
            // The plan's problem echo gives each vehicle's envelope and the safety distance.
            let aircraft = plan
                .problem
                .vehicles
                .iter()
                .map(AircraftParams::from_vehicle)
                .collect();
            config.thresholds.d_min_m = plan.problem.d_min_m;
            let planned = plan.wind();
            if a.wind.is_none() && !planned.is_calm() {
                // No --wind: a wind-aware plan is flown in the steady wind it is made for.
                config.wind = WindConfig::constant(planned.speed_mps(), planned.from_rad());
            }
            (*plan, aircraft)
        }
        Some(InputFile::Scenario(mut s)) => {
            let scenario_wind = s.problem.options.wind;
            match plan_wind {
                Some(w) => {
                    s.problem.options.wind = w;
                    keep_gust_reserve(&mut s.problem, &config.wind);
                }
                None if a.wind.is_none() && !scenario_wind.is_calm() => {
                    // No --wind: flown in the steady wind of the scenario's [wind] table (the
                    // plan is made for it unless --calm-plan).
                    config.wind = WindConfig::constant(scenario_wind.speed_mps(), scenario_wind.from_rad());
                }
                None => {}
            }
            if a.calm_plan {
                s.problem.options.wind = Wind::CALM;
            }
            if let Some(v) = s.simulation.cross_track_max_m {
                config.thresholds.cross_track_max_m = v;
            }
            if let Some(v) = s.simulation.arrival_spread_max_s {
                config.thresholds.arrival_spread_max_s = v;
            }
            let (plan, aircraft, d_min_m) = plan_scenario(*s)?;
            config.thresholds.d_min_m = d_min_m;
            (plan, aircraft)
        }
    };
    if !plan.success() {
        errln!("warning: the plan does not meet its constraints; flying it anyway:");
        for v in plan.violations() {
            errln!("  {v}");
        }
    }
    config.seed = plan.seed;
    let main = fly(a.engine, &plan, &aircraft, &config, a.alt_m)?;
    let other = if a.compare {
        let e = match a.engine {
            Engine::Kinematic => Engine::Jsbsim,
            Engine::Jsbsim => Engine::Kinematic,
        };
        Some(fly(e, &plan, &aircraft, &config, a.alt_m)?)
    } else {
        None
    };
    let out = &main.outcome;
    if let Some(path) = &a.csv {
        write_csv(path, out)?;
    }
    if let Some(path) = &a.svg {
        let svg = plot::svg(&plan, &out.trace, &out.report)?;
        std::fs::write(path, svg).with_context(|| format!("cannot write {path}"))?;
    }
    match (&other, a.json) {
        (None, true) => outln!("{}", serde_json::to_string_pretty(&out.report)?)?,
        (None, false) => {
            print_text(out, main.name)?;
            if let Some(e) = main.max_altitude_error_m {
                outln!("max altitude error {e:.3} m (commanded {} m)", a.alt_m)?;
            }
        }
        (Some(o), true) => {
            let both = serde_json::json!({
                main.name: &out.report,
                o.name: &o.outcome.report,
                "max_altitude_error_m": { main.name: main.max_altitude_error_m, o.name: o.max_altitude_error_m },
            });
            outln!("{}", serde_json::to_string_pretty(&both)?)?;
        }
        (Some(o), false) => {
            let (k, j) = if main.name == "kinematic" {
                (&main, o)
            } else {
                (o, &main)
            };
            print_comparison(k, j)?;
        }
    }
    Ok(if out.report.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
