//! `reform export`: a plan's missions as QGC WPL 110, QGroundControl `.plan`, GeoJSON or CSV
//! files, in WGS84 about a home point.

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use reform_adapters::geodesy::{GeoPoint, LocalFrame};
use reform_adapters::mission::{
    csv_table, file_stem, geojson, plan_missions, qgc_plan, wpl, LoiterCircle, MissionOptions,
};
use reform_core::plan::Plan;
use reform_core::vehicle::Vehicle;
use reform_scenario::paper_cases;
use reform_scenario::{InputFile, Scenario};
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
    /// Flight altitude above home, metres, in (0, 20000].
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub alt_m: f64,
    /// Largest spacing of waypoints along an arc, metres, in [1, 100000].
    #[arg(long, default_value_t = 50.0, allow_negative_numbers = true)]
    pub arc_spacing_m: f64,
    /// Waypoint acceptance radius, metres, in (0, 100000].
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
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

/// Reads a plan from `path`: a JSON [`Plan`] (`reform plan --json` output), re-checked by
/// [`reform_core::plan_check::check_plan`], or a scenario (`.toml`, or a `.json` with a
/// `formation`), which is planned here with its optimiser, budget and seed (the default hybrid and the
/// planner's defaults when it names none).
///
/// # Errors
/// When the file cannot be read, is not valid JSON or TOML, is a plan that fails its checks
/// (naming the vehicle, the check and the field), is not a valid scenario, or planning fails.
pub fn load_plan(path: &Path) -> anyhow::Result<Plan> {
    Ok(load_plan_with_vehicles(path)?.0)
}

/// As [`load_plan`], with the vehicles (their limits): the plan's problem echo, or the
/// scenario's.
///
/// # Errors
/// As [`load_plan`].
pub fn load_plan_with_vehicles(path: &Path) -> anyhow::Result<(Plan, Option<Vec<Vehicle>>)> {
    let s = match InputFile::from_path(path) {
        Ok(InputFile::Plan(plan)) => {
            // Re-checked on reading (reform_core::plan_check); its vehicles are in its echo.
            warn_violations(&path.display().to_string(), &plan);
            let vehicles = plan.problem.vehicles.clone();
            return Ok((*plan, Some(vehicles)));
        }
        Ok(InputFile::Scenario(s)) => s,
        Err(e) => bail!("{}: {}: {e}", path.display(), input_kind(path)),
    };
    let run = s.into_run()?;
    let plan = run.plan()?;
    warn_violations(&path.display().to_string(), &plan);
    Ok((plan, Some(run.planner.problem().vehicles.clone())))
}

/// Warns on stderr, one line per violation, when `plan` does not meet its constraints.
pub fn warn_violations(name: &str, plan: &Plan) {
    if !plan.success() {
        errln!("warning: {name}: the plan does not meet every constraint:");
        for v in plan.violations() {
            errln!("  {v}");
        }
    }
}

/// What [`InputFile::from_path`] reads `path` as, for error messages.
pub fn input_kind(path: &Path) -> &'static str {
    let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let text = if is_json {
        std::fs::read_to_string(path).unwrap_or_default()
    } else {
        String::new()
    };
    let scenario = !is_json
        || serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .is_some_and(|v| v.get(reform_scenario::input_file::SCENARIO_KEY).is_some());
    if scenario {
        "not a valid scenario"
    } else {
        "not a valid plan (a JSON file without a `formation` key is read as a plan)"
    }
}

/// As [`load_plan_with_vehicles`] for `Some(path)`; with `None`, the paper's triangle-to-circle
/// case planned as `reform plan` plans it with no scenario (the default hybrid, the default budget and seed).
///
/// # Errors
/// As [`load_plan`].
pub fn load_plan_or_paper_case(path: Option<&Path>) -> anyhow::Result<(Plan, Option<Vec<Vehicle>>)> {
    match path {
        Some(p) => load_plan_with_vehicles(p),
        None => {
            let run = Scenario::from_problem(paper_cases::triangle_to_circle()).into_run()?;
            let plan = run.plan()?;
            Ok((plan, Some(run.planner.problem().vehicles.clone())))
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
    o.validate()
        .context("mission options (--home, --alt-m, --arc-spacing-m, --acceptance-radius-m, --loiter)")?;
    Ok(o)
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    outln!("wrote {}", path.display())?;
    Ok(())
}

/// The file stem of every vehicle ([`file_stem`]), refusing two vehicles whose ids are the
/// same or map to the same file name (`a/b` and `a_b`, or `UAV1` and `uav1` on a
/// case-insensitive file system): one would overwrite the other.
///
/// # Errors
/// Naming both vehicles, their ids and the shared stem.
pub fn distinct_file_stems(plan: &Plan) -> anyhow::Result<Vec<String>> {
    let mut seen: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut stems = Vec::with_capacity(plan.vehicles.len());
    for (i, v) in plan.vehicles.iter().enumerate() {
        let stem = file_stem(&v.id);
        // Case folded: `UAV1` and `uav1` are one file on a case-insensitive file system.
        let key = stem.to_ascii_lowercase();
        if let Some(&j) = seen.get(&key) {
            bail!(
                "vehicles[{i}].id {:?}: same file name {stem:?} as vehicles[{j}].id {:?}; \
                 every vehicle needs an id of its own, distinct (ignoring case) after \
                 replacing characters other than letters, digits, '-' and '_' by '_'",
                v.id,
                plan.vehicles[j].id
            );
        }
        seen.insert(key, i);
        stems.push(stem);
    }
    Ok(stems)
}

/// Runs `reform export`.
pub fn run(a: ExportArgs) -> anyhow::Result<ExitCode> {
    let plan = load_plan(&a.input)?;
    let stems = distinct_file_stems(&plan)?;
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
            for ((m, v), stem) in missions.iter().zip(&plan.vehicles).zip(&stems) {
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
        errln!("note: the slots are not on one circle; the missions end without a loiter");
    }
    Ok(ExitCode::SUCCESS)
}
