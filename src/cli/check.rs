//! `reform check SCENARIO | PLAN.json`: reads and validates a scenario file (TOML, or JSON by
//! its `.json` extension) and prints what it understood: the vehicles and their limits, the
//! formation and its free variables with their bounds, the planner options, the optimiser, the
//! budget and the seed. A plan file (JSON without a `formation`) is re-checked instead
//! (`reform_core::plan_check`: paths from the starts to the slots, radii, speeds, profiles,
//! arrival at T, the separation recomputed). Exit 0 when the file is valid; otherwise the error
//! (field path, value, and line and column for syntax and type errors; for a plan the vehicle
//! and the check) and exit 2.

use anyhow::Context;
use clap::Args;
use reform_core::optimizer::Budget;
use reform_scenario::Scenario;
use std::process::ExitCode;

/// Arguments of `reform check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scenario file (`.toml`, or `.json`), or a plan file (`.json`, as `reform plan
    /// --json` writes it).
    pub scenario: std::path::PathBuf,
}

/// Runs `reform check`: a plan file (`.json` without a `formation`) is re-checked by
/// [`reform_core::plan_check`]; anything else is read as a scenario.
pub fn run(a: CheckArgs) -> anyhow::Result<ExitCode> {
    if a.scenario
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        let text = std::fs::read_to_string(&a.scenario)
            .with_context(|| format!("cannot read {}", a.scenario.display()))?;
        if let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) {
            if value.get(reform_scenario::input_file::SCENARIO_KEY).is_none() {
                return check_plan(&a.scenario.display().to_string(), &text);
            }
        }
    }
    let s = Scenario::from_path(&a.scenario)
        .with_context(|| format!("{} is not a valid scenario", a.scenario.display()))?;
    out!("{}", describe(&a.scenario.display().to_string(), &s)?)?;
    Ok(ExitCode::SUCCESS)
}

/// Re-checks a plan file and prints what was recomputed: exit 0 when the plan passes every
/// check (its violations, when it declares some, are listed), an error naming the vehicle, the
/// check and the field otherwise.
fn check_plan(name: &str, text: &str) -> anyhow::Result<ExitCode> {
    let plan = reform_scenario::input_file::plan_from_json_str(text)
        .map_err(|e| anyhow::anyhow!("{name} is not a valid plan: {e}"))?;
    let report = reform_core::plan_check::check_plan(&plan)?;
    outln!("plan {name}: valid (schema version {})", plan.schema_version)?;
    outln!(
        "vehicles {}, forming time T {:.3} s, d_min {} m",
        plan.vehicles.len(),
        plan.formation_time_s,
        plan.problem.d_min_m
    )?;
    if let Some(s) = report.min_separation {
        outln!(
            "separation recomputed {:.3} m between {} and {} at t = {:.3} s, proven >= {:.3} m",
            s.distance_m,
            plan.vehicles[s.pair[0]].id,
            plan.vehicles[s.pair[1]].id,
            s.time_s,
            s.lower_bound_m
        )?;
    }
    if plan.success() {
        outln!("success yes")?;
    } else {
        outln!("success no")?;
        for v in plan.violations() {
            outln!("  violation {v}")?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The human-readable summary of a valid scenario.
fn describe(name: &str, s: &Scenario) -> anyhow::Result<String> {
    use std::fmt::Write;
    let p = &s.problem;
    let mut out = String::new();
    writeln!(out, "scenario {name}: valid")?;
    writeln!(out, "seed {}", s.seed)?;
    writeln!(out, "vehicles {}", p.vehicles.len())?;
    writeln!(
        out,
        "  {:<10} {:>10} {:>10} {:>8} {:>6} {:>6} {:>8} {:>8} {:>7} {:>7}",
        "id", "x_m", "y_m", "hdg_deg", "v_min", "v_max", "r_min_m", "bank_deg", "speed", "accel"
    )?;
    for v in &p.vehicles {
        let opt = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{x:.1}"));
        writeln!(
            out,
            "  {:<10} {:>10.2} {:>10.2} {:>8.2} {:>6.2} {:>6.2} {:>8.2} {:>8} {:>7} {:>7.2}",
            v.id,
            v.start.x,
            v.start.y,
            v.start.heading.to_degrees(),
            v.v_min_mps,
            v.v_max_mps,
            v.r_min_m,
            opt(v.bank_max_rad.map(f64::to_degrees)),
            opt(v.speed_mps),
            v.accel_max_mps2
        )?;
    }
    let target = &p.target;
    writeln!(
        out,
        "formation {}: {}",
        target.typetag_name(),
        serde_json::to_string(target)?
    )?;
    let vars = target.variables();
    writeln!(
        out,
        "placement variables {} ({} free)",
        vars.len(),
        vars.iter().filter(|v| v.is_free()).count()
    )?;
    for v in &vars {
        // Angles are radians in code; show degrees beside them, as in the files.
        let deg = |x: f64| {
            if v.unit == "rad" {
                format!(" ({:.4} deg)", x.to_degrees())
            } else {
                String::new()
            }
        };
        match v.pinned {
            Some(x) => writeln!(out, "  {:<10} pinned at {x:.6} {}{}", v.name, v.unit, deg(x))?,
            None => writeln!(
                out,
                "  {:<10} free in [{:.6}, {:.6}] {}{}{}",
                v.name,
                v.lower,
                v.upper,
                v.unit,
                if v.unit == "rad" {
                    format!(
                        " ([{:.4}, {:.4}] deg)",
                        v.lower.to_degrees(),
                        v.upper.to_degrees()
                    )
                } else {
                    String::new()
                },
                if v.periodic { ", periodic" } else { "" }
            )?,
        }
    }
    let radii: Vec<String> = p
        .vehicles
        .iter()
        .enumerate()
        .map(|(i, v)| {
            format!(
                "{} [{}, {}]",
                v.id,
                v.r_min_m,
                reform_core::objective::rho_max_m(p, i)
            )
        })
        .collect();
    writeln!(
        out,
        "  plus one turning radius per vehicle, m: {}",
        radii.join(", ")
    )?;
    let o = &p.options;
    writeln!(
        out,
        "planner d_min_m {} words {} assignment {} speed_model {}",
        o.d_min_m,
        serde_json::to_string(&o.words)?,
        serde_json::to_string(&o.assignment)?,
        serde_json::to_string(&o.speed_model)?
    )?;
    match &s.optimizer {
        Some(opt) => writeln!(out, "optimizer {}: {}", opt.name(), serde_json::to_string(opt)?)?,
        None => writeln!(
            out,
            "optimizer none given: `reform plan` uses the default hybrid (placement search, PSO multi-start, seeded PSO)"
        )?,
    }
    match s.budget {
        Some(Budget::Iterations(n)) => writeln!(out, "budget {n} iterations")?,
        Some(Budget::Evaluations(n)) => writeln!(out, "budget {n} evaluations")?,
        None => writeln!(
            out,
            "budget none given: the planner's default {:?}",
            reform_core::planner::DEFAULT_BUDGET
        )?,
    }
    Ok(out)
}
