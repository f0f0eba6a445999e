//! `reform plan [SCENARIO]`: plans a reconfiguration and prints a table like Table 1 of
//! Chen et al. 2018, or the plan as JSON; with no scenario, the paper's triangle-to-circle case.

use anyhow::Context;
use clap::Args;
use reform_core::observer::{Observer, Progress, StopFlag};
use reform_core::path::Path as _;
use reform_core::path_family::PathFamily;
use reform_core::plan::Plan;
use reform_core::problem::{Elongation, Problem, SpeedModel};
use reform_scenario::paper_cases;
use reform_scenario::Scenario;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `reform plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Scenario file (TOML, or JSON when it ends in `.json`); without one, the paper's
    /// triangle-to-circle case.
    pub scenario: Option<String>,
    /// Write the plan as JSON to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Draw the paths, start and slot poses, the target formation and the point of minimum
    /// separation into this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<String>,
    /// Seed of every random choice (overrides the scenario's), a whole number in
    /// [0, 18446744073709551615].
    #[arg(long, allow_negative_numbers = true, value_parser = super::seed_value)]
    pub seed: Option<u64>,
    /// Speed model (overrides the scenario's `planner.speed_model`): `constant`, one speed
    /// `l / T` per vehicle (the paper), or `profile`, a smooth speed profile per vehicle from
    /// its current speed to the formation speed within its acceleration and bank limits.
    #[arg(long, value_name = "MODEL", value_parser = ["constant", "profile"])]
    pub speed_model: Option<String>,
    /// Plan for a steady wind `SPEED_MPS,FROM_DEG` (overrides the scenario's `[wind]`): mean
    /// speed and the direction it comes from, degrees counter-clockwise from east, as
    /// `reform simulate --wind`. The paths are planned in the air frame and reach the slots over
    /// the ground at T (docs/model.md (23)-(25)).
    #[arg(long, value_name = "SPEED_MPS,FROM_DEG", allow_hyphen_values = true)]
    pub wind: Option<String>,
    /// Airspeed kept in reserve at both ends of every vehicle's envelope, m/s (overrides the
    /// scenario's `speed_reserve_mps`; constant speed model): the planned speeds lie in
    /// `[v_min + R, v_max - R]`, leaving the flight's time keeping room against gusts.
    #[arg(long, value_name = "R_MPS", allow_hyphen_values = true)]
    pub speed_reserve_mps: Option<f64>,
    /// Path family (overrides the scenario's `planner.path`): `dubins`, arcs and straights (the
    /// paper), or `clothoid`, continuous-curvature paths whose bank angle changes within the
    /// roll-rate limit (docs/paths.md).
    #[arg(long, value_name = "FAMILY", value_parser = ["dubins", "clothoid"])]
    pub path: Option<String>,
    /// Roll-rate limit of the clothoid family, deg/s (overrides the scenario's
    /// `planner.roll_rate_deg_s`; default 10 deg/s); only with the clothoid family.
    #[arg(long, value_name = "DEG_S", allow_hyphen_values = true)]
    pub roll_rate_deg_s: Option<f64>,
    /// Which vehicles may fly an elongated path (overrides the scenario's
    /// `planner.elongation`): `fallback`, any vehicle whose radius cannot bring it to T
    /// (the default, docs/model.md (13b)), or `fixed_speed`, only vehicles with v_min = v_max
    /// (the paper's radii-only model otherwise).
    #[arg(long, value_name = "RULE", value_parser = ["fallback", "fixed_speed"])]
    pub elongation: Option<String>,
}

/// What to plan: a scenario and a title.
struct Job {
    title: String,
    scenario: Scenario,
}

fn default_job() -> Job {
    Job {
        title: "the paper's triangle -> circle case (built-in default)".into(),
        scenario: Scenario::from_problem(paper_cases::triangle_to_circle()),
    }
}

fn job_of(path: &str) -> anyhow::Result<Job> {
    let scenario = Scenario::from_path(path).with_context(|| format!("scenario {path}"))?;
    Ok(Job {
        title: path.to_string(),
        scenario,
    })
}

/// Runs `reform plan`. Exit code 0 when the plan succeeds, 1 when the problem is infeasible
/// (the plan is still printed, with its violations).
pub fn run(a: PlanArgs) -> anyhow::Result<ExitCode> {
    let mut job = match &a.scenario {
        Some(path) => job_of(path)?,
        None => default_job(),
    };
    if let Some(seed) = a.seed {
        job.scenario.seed = seed;
    }
    if let Some(w) = &a.wind {
        if w.split(',').count() != 2 {
            anyhow::bail!("--wind: expected SPEED_MPS,FROM_DEG (gusts are not planned for), got {w:?}");
        }
        job.scenario.problem.options.wind = super::simulate::planned_wind(&super::simulate::parse_wind(w)?)?;
    }
    if let Some(r) = a.speed_reserve_mps {
        job.scenario.problem.options.speed_reserve_mps = r;
    }
    match a.speed_model.as_deref() {
        Some("profile") => job.scenario.problem.options.speed_model = SpeedModel::Profile,
        Some("constant") => job.scenario.problem.options.speed_model = SpeedModel::Constant,
        _ => {}
    }
    let options = &mut job.scenario.problem.options;
    match a.elongation.as_deref() {
        Some("fallback") => options.elongation = Elongation::Fallback,
        Some("fixed_speed") => options.elongation = Elongation::FixedSpeed,
        _ => {}
    }
    match a.path.as_deref() {
        Some("dubins") => options.path_family = PathFamily::Dubins,
        Some("clothoid") if options.path_family.is_dubins() => options.path_family = PathFamily::CLOTHOID,
        _ => {}
    }
    if let Some(rate) = a.roll_rate_deg_s {
        if options.path_family.is_dubins() {
            anyhow::bail!("--roll-rate-deg-s {rate}: applies to the clothoid family only (--path clothoid)");
        }
        options.path_family = PathFamily::Clothoid {
            roll_rate_deg_s: rate,
        };
    }
    let started = Instant::now();
    let run = job.scenario.into_run()?;
    let planner = &run.planner;
    let mut observer =
        BarObserver::new(!a.json && std::io::stdout().is_terminal() && std::io::stderr().is_terminal());
    {
        let stop = observer.stop.clone();
        if let Err(e) = ctrlc::set_handler(move || stop.stop()) {
            eprintln!("warning: Ctrl-C will not return the best plan so far: {e}");
        }
    }
    let plan = planner.plan_observed(run.optimizer.as_ref(), run.budget, run.seed, &mut observer)?;
    observer.bar.finish_and_clear();
    let planning_s = started.elapsed().as_secs_f64();
    if let Some(file) = &a.svg {
        let svg = reform_adapters::plot_plan::plan_svg(&plan, planner.problem())?;
        std::fs::write(file, svg).with_context(|| format!("cannot write {file}"))?;
    }
    if a.json {
        let mut out = std::io::stdout().lock();
        let written = serde_json::to_writer_pretty(&mut out, &plan)
            .map_err(std::io::Error::from)
            .and_then(|()| writeln!(out));
        match written {
            // A closed pipe (`reform plan --json | head`) is the reader's choice, not an error.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
            other => other.context("writing the plan to stdout")?,
        }
    } else {
        print_table(&job.title, &plan, planner.problem(), planning_s)?;
    }
    Ok(if plan.optimizer.interrupted {
        ExitCode::from(INTERRUPTED_EXIT_CODE)
    } else if plan.success() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Exit code of a plan stopped by Ctrl-C (128 + SIGINT, the shell's convention).
pub const INTERRUPTED_EXIT_CODE: u8 = 130;

/// The progress of `reform plan`: a bar on stderr (iterations, best T so far, whether a
/// feasible plan exists yet) when shown, and the Ctrl-C flag that stops the search.
struct BarObserver {
    bar: indicatif::ProgressBar,
    stop: StopFlag,
}

impl BarObserver {
    fn new(visible: bool) -> Self {
        let bar = if visible {
            indicatif::ProgressBar::new(0)
        } else {
            indicatif::ProgressBar::hidden()
        };
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} iterations, {elapsed} | {msg}")
        {
            bar.set_style(style);
        }
        BarObserver {
            bar,
            stop: StopFlag::new(),
        }
    }
}

impl Observer for BarObserver {
    fn observe(&mut self, p: &Progress<'_>) -> ControlFlow<()> {
        if let reform_core::optimizer::Budget::Iterations(total) = p.budget {
            self.bar.set_length(total as u64);
            self.bar.set_position(p.iteration as u64);
        } else if let reform_core::optimizer::Budget::Evaluations(total) = p.budget {
            self.bar.set_length(total as u64);
            self.bar.set_position(p.evaluations as u64);
        }
        self.bar.set_message(match p.best {
            Some(b) if b.is_feasible() && b.value.is_finite() => {
                format!("best T {:.2} s, feasible plan found (Ctrl-C keeps it)", b.value)
            }
            Some(b) if b.violation.is_finite() => {
                format!("no feasible plan yet (violation {:.2})", b.violation)
            }
            _ => "no feasible plan yet".to_string(),
        });
        self.stop.observe(p)
    }
}

/// Runs the built-in default (what `reform` with no arguments does).
pub fn run_default() -> anyhow::Result<ExitCode> {
    run(PlanArgs {
        scenario: None,
        json: false,
        svg: None,
        seed: None,
        speed_model: None,
        wind: None,
        speed_reserve_mps: None,
        path: None,
        roll_rate_deg_s: None,
        elongation: None,
    })
}

fn print_table(title: &str, plan: &Plan, problem: &Problem, planning_s: f64) -> std::io::Result<()> {
    outln!("reform plan: {title}")?;
    if !plan.wind().is_calm() {
        outln!(
            "wind {:.1} m/s from {:.0} deg: paths in the air frame, speeds are airspeeds, slots reached over the ground at T",
            plan.wind().speed_mps(),
            plan.wind().from_rad().to_degrees()
        )?;
    }
    if let Some(rate) = plan.problem.path_family.roll_rate_deg_s() {
        outln!(
            "path family clothoid: continuous curvature, roll rate within {rate} deg/s at each vehicle's v_max"
        )?;
    }
    outln!()?;
    outln!(
        "{:<10} {:>4} {:>4} {:>10} {:>30} {:>10} {:>9} {:>17}",
        "vehicle",
        "slot",
        "path",
        "radius_m",
        "segments_m",
        "length_m",
        "speed_m/s",
        "window_s"
    )?;
    for v in &plan.vehicles {
        let segments: Vec<String> = v
            .path
            .segments()
            .iter()
            .map(|s| format!("{:.1}", s.length_m))
            .collect();
        outln!(
            "{:<10} {:>4} {:>4} {:>10.1} {:>30} {:>10.1} {:>9.2} {:>17}",
            v.id,
            v.slot + 1,
            v.path.shape(),
            v.path.min_radius_m(),
            segments.join(" + "),
            v.length_m(),
            v.speed_mps,
            format!("{:.2}..{:.2}", v.arrival_window_s[0], v.arrival_window_s[1]),
        )?;
    }
    outln!()?;
    outln!(
        "formation time T   {:.2} s (all arrive together)",
        plan.formation_time_s
    )?;
    if let Some(s) = plan.min_separation {
        outln!(
            "min separation     {:.1} m between {} and {} at t = {:.2} s, proven >= {:.3} m \
             (d_min {} m)",
            s.distance_m,
            plan.vehicles[s.pair[0]].id,
            plan.vehicles[s.pair[1]].id,
            s.time_s,
            s.lower_bound_m,
            problem.options.d_min_m
        )?;
    }
    let o = &plan.optimizer;
    outln!(
        "planning time      {:.1} ms ({} with {} evaluations over {} iterations, seed {})",
        planning_s * 1e3,
        o.optimizer,
        o.evaluations,
        o.iterations,
        plan.seed
    )?;
    if plan.vehicles.iter().any(|v| v.profile.is_some()) {
        outln!(
            "speed model        profile: each vehicle from its current speed to the formation \
             speed (speed_m/s above is the mean l / T)"
        )?;
    }
    if plan.optimizer.interrupted {
        outln!(
            "interrupted        yes: the best plan after {} of the budget's iterations (Ctrl-C)",
            o.iterations
        )?;
    }
    if plan.success() {
        outln!("success            yes")?;
    } else {
        outln!("success            no")?;
        for v in plan.violations() {
            outln!("  violation        {v}")?;
        }
    }
    Ok(())
}
