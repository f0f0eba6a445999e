//! `reform export`: a plan's missions as QGC WPL 110, QGroundControl `.plan`, GeoJSON or CSV
//! files, in WGS84 about a home point.

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use reform_adapters::geodesy::{GeoPoint, LocalFrame};
use reform_adapters::mission::{
    csv_table, file_stem, geojson, plan_missions, qgc_plan, wpl, LoiterCircle, MissionOptions,
};
use reform_core::plan::Plan;
use reform_core::planner::{Planner, DEFAULT_BUDGET, DEFAULT_SEED};
use reform_core::scenario::Scenario;
use reform_core::vehicle::Vehicle;
use reform_formations::paper_cases;
use reform_optimizers::Pso;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// File format of `reform export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExportFormat {
    /// QGC WPL 110 text, one `.waypoints` file per vehicle.
    Wpl,
    /// QGroundControl `.plan` JSON, one file per vehicle.
    Plan,
    /// GeoJSON, one `plan.geojson` for all vehicles.
    Geojson,
    /// CSV, one file per vehicle.
    Csv,
}

/// The home point `serve-sim` uses when none is given: the default home of PX4's and
/// ArduPilot's software-in-the-loop simulators (Zurich, 488 m above mean sea level), so that
/// simulated vehicles appear where ground stations expect SITL vehicles.
pub const SITL_HOME: &str = "47.397742,8.545594,488";

/// How a plan becomes missions: the options shared by `export`, `mavlink upload` and
/// `mavlink serve-sim` (each command adds its own `--home`).
#[derive(Debug, Args)]
pub struct MissionArgs {
    /// Flight altitude above home, metres.
    #[arg(long, default_value_t = 100.0)]
    pub alt_m: f64,
    /// Largest spacing of waypoints along an arc, metres.
    #[arg(long, default_value_t = 50.0)]
    pub arc_spacing_m: f64,
    /// Waypoint acceptance radius, metres.
    #[arg(long, default_value_t = 10.0)]
    pub acceptance_radius_m: f64,
    /// Loiter circle at the end, `EAST_M,NORTH_M,RADIUS_M,cw|ccw` in the local frame; by
    /// default the target circle recovered from the plan's slots, when they lie on one.
    #[arg(long, allow_hyphen_values = true)]
    pub loiter: Option<String>,
    /// End with the last waypoint, without a loiter item.
    #[arg(long, conflicts_with = "loiter")]
    pub no_loiter: bool,
}

/// Arguments of `reform export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// A plan (`reform plan --json` output) or a scenario (planned first).
    pub input: PathBuf,
    /// Home point `LAT,LON,ALT` (degrees, degrees, metres above mean sea level): the origin of
    /// the plan's local frame.
    #[arg(long, allow_hyphen_values = true)]
    pub home: String,
    /// Mission options.
    #[command(flatten)]
    pub mission: MissionArgs,
    /// Output format.
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// Output directory (created when missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Reads a plan from `path`: a JSON [`Plan`] (`reform plan --json` output), or a scenario
/// (`.toml`, or a `.json` that is not a plan), which is planned here with its optimiser, budget
/// and seed (PSO and the planner's defaults when it names none).
///
/// # Errors
/// When the file cannot be read, is neither a plan nor a valid scenario, or planning fails.
pub fn load_plan(path: &Path) -> anyhow::Result<Plan> {
    Ok(load_plan_with_vehicles(path)?.0)
}

/// As [`load_plan`], with the scenario's vehicles (their limits) when the input is a scenario.
///
/// # Errors
/// As [`load_plan`].
pub fn load_plan_with_vehicles(path: &Path) -> anyhow::Result<(Plan, Option<Vec<Vehicle>>)> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let is_toml = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        if let Ok(plan) = serde_json::from_str::<Plan>(&text) {
            return Ok((plan, None));
        }
    }
    let s = Scenario::from_path(path)
        .with_context(|| format!("{}: neither a plan (JSON) nor a scenario", path.display()))?;
    let planner = Planner::new(s.problem)?;
    let optimizer = s.optimizer.unwrap_or_else(|| Box::new(Pso::default()));
    let plan = planner.plan(optimizer.as_ref(), s.budget.unwrap_or(DEFAULT_BUDGET), s.seed)?;
    if !plan.success {
        eprintln!(
            "warning: {}: the plan does not meet every constraint: {}",
            path.display(),
            plan.reason.as_deref().unwrap_or("no reason given")
        );
    }
    Ok((plan, Some(planner.problem().vehicles.clone())))
}

/// As [`load_plan_with_vehicles`] for `Some(path)`; with `None`, the paper's triangle-to-circle
/// case planned as `reform plan` plans it with no scenario (PSO, the default budget and seed).
///
/// # Errors
/// As [`load_plan`].
pub fn load_plan_or_paper_case(path: Option<&Path>) -> anyhow::Result<(Plan, Option<Vec<Vehicle>>)> {
    match path {
        Some(p) => load_plan_with_vehicles(p),
        None => {
            let planner = Planner::new(paper_cases::triangle_to_circle())?;
            let plan = planner.plan(&Pso::default(), DEFAULT_BUDGET, DEFAULT_SEED)?;
            Ok((plan, Some(planner.problem().vehicles.clone())))
        }
    }
}

fn parse_loiter(s: &str) -> anyhow::Result<LoiterCircle> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 4 {
        bail!("--loiter: expected EAST_M,NORTH_M,RADIUS_M,cw|ccw, got {s:?}");
    }
    let num = |p: &str| -> anyhow::Result<f64> {
        p.parse()
            .with_context(|| format!("--loiter: {p:?} is not a number"))
    };
    let clockwise = match parts[3].to_ascii_lowercase().as_str() {
        "cw" | "clockwise" => true,
        "ccw" | "anticlockwise" | "counterclockwise" => false,
        other => bail!("--loiter: direction {other:?}, expected cw or ccw"),
    };
    let c = LoiterCircle {
        centre_east_m: num(parts[0])?,
        centre_north_m: num(parts[1])?,
        radius_m: num(parts[2])?,
        clockwise,
    };
    c.validate()?;
    Ok(c)
}

/// The mission options the arguments describe, for `plan`, about the home point `home`
/// (`LAT,LON,ALT`, as `--home` gives it).
///
/// # Errors
/// When `--home` or `--loiter` does not parse.
pub fn mission_options(a: &MissionArgs, home: &str, plan: &Plan) -> anyhow::Result<MissionOptions> {
    let home = GeoPoint::parse(home, "--home")?;
    let loiter = match (&a.loiter, a.no_loiter) {
        (_, true) => None,
        (Some(s), false) => Some(parse_loiter(s)?),
        (None, false) => LoiterCircle::from_plan(plan),
    };
    let o = MissionOptions {
        home,
        altitude_m: a.alt_m,
        arc_spacing_m: a.arc_spacing_m,
        acceptance_radius_m: a.acceptance_radius_m,
        loiter,
    };
    o.validate()?;
    Ok(o)
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    outln!("wrote {}", path.display())?;
    Ok(())
}

/// Runs `reform export`.
pub fn run(a: ExportArgs) -> anyhow::Result<ExitCode> {
    let plan = load_plan(&a.input)?;
    let options = mission_options(&a.mission, &a.home, &plan)?;
    let missions = plan_missions(&plan, &options)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    match a.format {
        ExportFormat::Geojson => {
            let g = geojson::plan_geojson(
                &plan,
                &missions,
                &LocalFrame::new(options.home),
                options.arc_spacing_m / 5.0,
            );
            write(&a.out.join("plan.geojson"), &serde_json::to_string_pretty(&g)?)?;
        }
        f => {
            for (m, v) in missions.iter().zip(&plan.vehicles) {
                let stem = file_stem(&m.vehicle_id);
                let (name, text) = match f {
                    ExportFormat::Wpl => (format!("{stem}.waypoints"), wpl::to_wpl(m)),
                    ExportFormat::Plan => (
                        format!("{stem}.plan"),
                        serde_json::to_string_pretty(&qgc_plan::to_qgc_plan(m, v.speed_mps))?,
                    ),
                    _ => (format!("{stem}.csv"), csv_table::to_csv(m)?),
                };
                write(&a.out.join(name), &text)?;
            }
        }
    }
    if options.loiter.is_none() && !a.mission.no_loiter {
        eprintln!("note: the slots are not on one circle; the missions end without a loiter");
    }
    Ok(ExitCode::SUCCESS)
}
