//! `reform bench`: every optimiser on N seeded random problems plus the paper's cases, with
//! the same evaluation budget; a markdown table on stdout, and with `--out DIR` the files of
//! `reform_bench::output`. `reform bench merge DIR... --out DIR` joins shards.

use anyhow::Context;
use clap::{Args, Subcommand};
use reform_bench::generator::{random_problem, ProblemSpec, Spread, TargetKind};
use reform_bench::method::{Method, OptimizerMethod, ReferenceMethod, StructuredMethod};
use reform_bench::output::{merge, summary_markdown, write_sweep};
use reform_bench::paper_cases::paper_cases;
use reform_bench::runner::{run_sweep, Case};
use reform_bench::shard::Shard;
use reform_optimizers::structured::StructuredSearch;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The methods compared by default, by name.
pub const DEFAULT_METHODS: &str =
    "hybrid,placement,pso,structured,argmin_pso,nelder_mead,simulated_annealing,random_search,grid_search,reference";

/// Default evaluation budget per run: the planner's default PSO run (30 particles, 100
/// iterations) spends about this many.
pub const DEFAULT_BUDGET: usize = 3000;

/// Arguments of `reform bench`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    /// `merge` joins the output directories of several shards.
    #[command(subcommand)]
    pub action: Option<BenchAction>,
    /// The sweep's settings.
    #[command(flatten)]
    pub sweep: SweepArgs,
}

/// Sub-actions of `reform bench`.
#[derive(Debug, Subcommand)]
pub enum BenchAction {
    /// Joins the `runs.csv` and `history.csv` of several sweep directories into one.
    Merge {
        /// The sweep directories (e.g. one per shard).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the merged sweep.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Settings of a sweep.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Number of random problems (the paper's cases come on top unless `--no-paper`).
    #[arg(long, default_value_t = 20)]
    pub problems: usize,
    /// Base seed: random problem i is drawn with seed + i and solved with that seed.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = super::seed_value)]
    pub seed: u64,
    /// Objective evaluations per run, the same for every method.
    #[arg(long, default_value_t = DEFAULT_BUDGET)]
    pub budget: usize,
    /// Comma-separated method names (optimiser typetag names, plus `structured` and
    /// `reference`, the dense reference of the gaps).
    #[arg(long, default_value = DEFAULT_METHODS)]
    pub optimizers: String,
    /// Leave out the paper's cases.
    #[arg(long)]
    pub no_paper: bool,
    /// Vehicles per random problem; a comma-separated list of several counts (e.g.
    /// `10,30,100`) runs the swarm sweep instead: the circle-to-circle swarm of each count
    /// (`reform_bench::swarm`), under both assignments, with success, T, separation and wall
    /// time per count.
    #[arg(long, default_value = "3", value_delimiter = ',')]
    pub vehicles: Vec<usize>,
    /// Run the swarm sweep even for a single vehicle count.
    #[arg(long)]
    pub swarm: bool,
    /// Budget of each swarm plan in iterations (`Budget::Iterations`; the scenarios' 200).
    #[arg(long, default_value_t = 200)]
    pub iterations: usize,
    /// Side of the square start region, metres.
    #[arg(long, default_value_t = 400.0, allow_negative_numbers = true)]
    pub region_m: f64,
    /// Target formations: circle, triangle, line, mixed (circle or triangle) or all (circle,
    /// triangle or line).
    #[arg(long, default_value = "circle")]
    pub target: String,
    /// Draw each problem's limits: R_min 50-200 m, v_max 16-30 m/s, v_min 0.5-0.9 v_max,
    /// d_min 10-60 m (instead of --v-min-mps, --v-max-mps, --r-min-m and --d-min-m).
    #[arg(long)]
    pub wide: bool,
    /// Minimum speed, m/s.
    #[arg(long, default_value_t = 15.0, allow_negative_numbers = true)]
    pub v_min_mps: f64,
    /// Maximum speed, m/s.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub v_max_mps: f64,
    /// Minimum turning radius, metres.
    #[arg(long, default_value_t = 150.0, allow_negative_numbers = true)]
    pub r_min_m: f64,
    /// Safety distance, metres.
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    pub d_min_m: f64,
    /// Run only share K of N of the problems (K/N, 1-based).
    #[arg(long, default_value = "1/1")]
    pub shard: String,
    /// Directory for runs.csv, history.csv, summary.md and convergence.svg.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Worker threads of methods that evaluate in parallel (the paper's PSO); 1 by default so
    /// that every method's wall time is a single-core time.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
}

/// The methods named in `list`.
///
/// # Errors
/// When a name is not a registered optimiser.
pub fn methods_of(list: &str) -> anyhow::Result<Vec<Box<dyn Method>>> {
    let formulation = reform_bench::method::reconfiguration();
    list.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|name| -> anyhow::Result<Box<dyn Method>> {
            if name == reform_bench::record::REFERENCE {
                return Ok(Box::new(ReferenceMethod {
                    formulation: Arc::clone(&formulation),
                }));
            }
            if name == reform_optimizers::structured::NAME {
                return Ok(Box::new(StructuredMethod {
                    search: StructuredSearch::default(),
                    formulation: Arc::clone(&formulation),
                }));
            }
            let optimizer: Box<dyn reform_core::optimizer::Optimizer> =
                serde_json::from_value(serde_json::json!({ "type": name }))
                    .with_context(|| format!("--optimizers: {name:?} is not a known optimiser"))?;
            Ok(Box::new(OptimizerMethod {
                optimizer,
                formulation: Arc::clone(&formulation),
            }))
        })
        .collect()
}

/// Most random problems of one sweep: 100,000, far beyond any useful comparison (the default is
/// 20) while bounding what is generated before the first run.
pub const MAX_PROBLEMS: usize = 100_000;

/// Most worker threads: 1,024, far beyond the cores of any machine this runs on.
pub const MAX_THREADS: usize = 1_024;

fn cases_of(a: &SweepArgs) -> anyhow::Result<Vec<Case>> {
    use reform_core::limits::{check_count, MAX_EVALUATIONS, MAX_VEHICLES};
    check_count("--problems", a.problems, 0, MAX_PROBLEMS)?;
    for &n in &a.vehicles {
        check_count("--vehicles", n, 1, MAX_VEHICLES)?;
    }
    check_count("--budget", a.budget, 1, MAX_EVALUATIONS)?;
    check_count("--threads", a.threads, 1, MAX_THREADS)?;
    let spec = ProblemSpec {
        vehicles: a.vehicles[0],
        region_m: a.region_m,
        target: a.target.parse::<TargetKind>()?,
        v_min_mps: a.v_min_mps,
        v_max_mps: a.v_max_mps,
        r_min_m: a.r_min_m,
        d_min_m: a.d_min_m,
        spread: a.wide.then(Spread::wide),
        ..ProblemSpec::default()
    };
    let mut cases = if a.no_paper { vec![] } else { paper_cases() };
    for i in 0..a.problems {
        let problem = random_problem(&spec, a.seed, i as u64)?;
        cases.push(Case {
            name: format!("random-{i:04}"),
            seed: a.seed.wrapping_add(i as u64),
            problem,
        });
    }
    Ok(cases)
}

/// Runs `reform bench`.
///
/// # Errors
/// Bad settings, a failed write.
pub fn run(args: BenchArgs) -> anyhow::Result<ExitCode> {
    if let Some(BenchAction::Merge { dirs, out }) = args.action {
        let inputs: Vec<&std::path::Path> = dirs.iter().map(PathBuf::as_path).collect();
        let records = merge(&inputs, &out)?;
        out!("{}", summary_markdown(&records, ""))?;
        return Ok(ExitCode::SUCCESS);
    }
    let a = args.sweep;
    anyhow::ensure!(!a.vehicles.is_empty(), "--vehicles: no vehicle count given");
    if a.swarm || a.vehicles.len() > 1 {
        return run_swarm_sweep(&a);
    }
    let shard: Shard = a.shard.parse()?;
    let methods = methods_of(&a.optimizers)?;
    anyhow::ensure!(!methods.is_empty(), "--optimizers: no method named");
    let cases = cases_of(&a)?;
    anyhow::ensure!(a.threads >= 1, "--threads: {} must be >= 1", a.threads);
    rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads)
        .build_global()
        .context("--threads: the thread pool cannot be built")?;
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = Arc::clone(&cancel);
        if let Err(e) = ctrlc::set_handler(move || cancel.store(true, Ordering::SeqCst)) {
            errln!("warning: Ctrl-C will not stop the sweep cleanly: {e}");
        }
    }
    let total = cases
        .iter()
        .enumerate()
        .filter(|(i, _)| shard.contains(*i))
        .count();
    let bar = if a.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(total as u64)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} problems, {elapsed} (eta {eta})")
            .context("progress bar template")?,
    );
    let sweep = run_sweep(&cases, &methods, a.budget, shard, &cancel, &mut |done, _| {
        bar.set_position(done as u64)
    })?;
    bar.finish_and_clear();
    let mut notes = format!(
        "Budget {} evaluations per run; base seed {}; shard {}; {} vehicles per random problem, target {}{}.\n",
        a.budget,
        a.seed,
        a.shard,
        a.vehicles[0],
        a.target,
        if a.wide { ", wide limits" } else { "" }
    );
    if sweep.cancelled {
        notes.push_str("Interrupted: only the problems finished before Ctrl-C are counted.\n");
    }
    for (p, m, e) in &sweep.errors {
        notes.push_str(&format!("Error: {m} on {p}: {e}\n"));
    }
    let mut records = sweep.records;
    out!("{}", summary_markdown(&records, &notes))?;
    if let Some(dir) = &a.out {
        write_sweep(dir, &mut records, &sweep.traces, &notes)?;
        errln!("wrote {}", dir.display());
    }
    Ok(if sweep.cancelled {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}

/// The swarm sweep: for each vehicle count, the circle-to-circle swarm planned by the default
/// optimiser (`hybrid`, which runs the swarm search from ten vehicles) with a budget of
/// `--iterations` iterations under the fixed and then the optimal assignment (seed
/// `--seed`, speeds `--v-min-mps`..`--v-max-mps`, `--r-min-m`, `--d-min-m`); a markdown table
/// on stdout, one row per count and assignment, printed as each finishes.
fn run_swarm_sweep(a: &SweepArgs) -> anyhow::Result<ExitCode> {
    use reform_bench::swarm::{run_swarm_case, swarm_markdown, SwarmSpec};
    use reform_core::problem::SlotAssignment;
    anyhow::ensure!(a.iterations >= 1, "--iterations: {} must be >= 1", a.iterations);
    for &n in &a.vehicles {
        reform_core::limits::check_count("--vehicles", n, 2, reform_core::limits::MAX_VEHICLES)?;
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads)
        .build_global()
        .context("--threads: the thread pool cannot be built")?;
    let optimizer = reform_optimizers::Hybrid::default();
    let budget = reform_core::optimizer::Budget::Iterations(a.iterations);
    println!(
        "Swarm sweep: circle to circle, v in [{}, {}] m/s, R_min {} m, d_min {} m, default optimiser (hybrid), budget {} iterations, seed {}, {} thread(s).\n",
        a.v_min_mps, a.v_max_mps, a.r_min_m, a.d_min_m, a.iterations, a.seed, a.threads
    );
    let mut runs = Vec::new();
    for &n in &a.vehicles {
        for assignment in [SlotAssignment::Fixed, SlotAssignment::Optimal] {
            let spec = SwarmSpec {
                vehicles: n,
                speed_range_mps: [a.v_min_mps, a.v_max_mps],
                r_min_m: a.r_min_m,
                d_min_m: a.d_min_m,
                assignment,
            };
            let run = run_swarm_case(&spec, &optimizer, budget, a.seed)?;
            eprintln!(
                "{n} vehicles, {assignment:?}: {} in {:.2} s",
                if run.plan.success() { "success" } else { "failure" },
                run.wall_time_s
            );
            runs.push(run);
        }
    }
    print!("{}", swarm_markdown(&runs));
    Ok(ExitCode::SUCCESS)
}
