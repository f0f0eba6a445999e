//! `reform check SCENARIO`: reads and validates a scenario file (TOML, or JSON by its `.json`
//! extension) and prints what it understood: the vehicles and their limits, the formation and
//! its free variables with their bounds, the planner options, the optimiser, the budget and
//! the seed. Exit 0 when the file is valid; otherwise the error (field path, value, and line
//! and column for syntax and type errors) and a non-zero exit.

use anyhow::Context;
use clap::Args;
use reform_core::optimizer::Budget;
use reform_scenario::Scenario;
use std::process::ExitCode;

/// Arguments of `reform check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scenario file (`.toml`, or `.json`).
    pub scenario: std::path::PathBuf,
}

/// Runs `reform check`.
pub fn run(a: CheckArgs) -> anyhow::Result<ExitCode> {
    let s = Scenario::from_path(&a.scenario)
        .with_context(|| format!("{} is not a valid scenario", a.scenario.display()))?;
    out!("{}", describe(&a.scenario.display().to_string(), &s)?)?;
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
        None => writeln!(out, "optimizer none given: `reform plan` uses the PSO")?,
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
