//! `reform dubins`: one query from the command line, or a CSV batch.

use anyhow::{bail, Context};
use clap::Args;
use reform_core::dubins::{self, DubinsPath};
use reform_core::Pose;
use std::io::{BufRead, Write};
use std::process::ExitCode;

/// Arguments of `reform dubins`.
#[derive(Debug, Args)]
pub struct DubinsArgs {
    /// Start pose `X,Y,HEADING_DEG` (metres, degrees counter-clockwise from east).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<String>,
    /// Goal pose `X,Y,HEADING_DEG`.
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<String>,
    /// Turning radius, metres.
    #[arg(long)]
    pub radius: Option<f64>,
    /// CSV file with header `x0,y0,th0,x1,y1,th1,rho` (headings in radians); `-` for stdin.
    #[arg(long)]
    pub batch: Option<String>,
}

fn parse_pose_deg(field: &str, s: &str) -> anyhow::Result<Pose> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        bail!("--{field}: expected X,Y,HEADING_DEG, got {s:?}");
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p
            .parse()
            .with_context(|| format!("--{field}: {p:?} is not a number"))?;
    }
    Pose::try_new(v[0], v[1], v[2].to_radians()).map_err(|e| anyhow::anyhow!("--{field}: {e}"))
}

fn print_path(p: &DubinsPath) {
    let [a, b, c] = p.segment_lengths_m;
    println!("word     {}", p.word());
    println!("segments {a:.6} {b:.6} {c:.6} m");
    println!("length   {:.6} m", p.length());
}

/// Runs `reform dubins`.
pub fn run(a: DubinsArgs) -> anyhow::Result<ExitCode> {
    if let Some(batch) = a.batch {
        return run_batch(&batch);
    }
    let (Some(from), Some(to), Some(radius)) = (a.from, a.to, a.radius) else {
        bail!("give --from, --to and --radius, or --batch FILE");
    };
    let from = parse_pose_deg("from", &from)?;
    let to = parse_pose_deg("to", &to)?;
    let p = dubins::shortest(from, to, radius)?;
    print_path(&p);
    Ok(ExitCode::SUCCESS)
}

fn run_batch(src: &str) -> anyhow::Result<ExitCode> {
    let reader: Box<dyn BufRead> = if src == "-" {
        Box::new(std::io::BufReader::new(std::io::stdin()))
    } else {
        Box::new(std::io::BufReader::new(
            std::fs::File::open(src).with_context(|| format!("cannot open {src}"))?,
        ))
    };
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(reader);
    let headers = rdr.headers().context("reading the CSV header")?.clone();
    let expected = ["x0", "y0", "th0", "x1", "y1", "th1", "rho"];
    if headers.iter().collect::<Vec<_>>() != expected {
        bail!("line 1: header must be {}", expected.join(","));
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    writeln!(out, "length,word")?;
    let mut failed = 0usize;
    for (k, rec) in rdr.records().enumerate() {
        let line = k + 2;
        let row: anyhow::Result<DubinsPath> = (|| {
            let rec = rec.with_context(|| format!("line {line}"))?;
            if rec.len() != 7 {
                bail!("line {line}: expected 7 fields, got {}", rec.len());
            }
            let mut v = [0.0; 7];
            for (i, f) in rec.iter().enumerate() {
                v[i] = f
                    .parse()
                    .with_context(|| format!("line {line}: {}: {f:?} is not a number", expected[i]))?;
            }
            dubins::shortest(Pose::new(v[0], v[1], v[2]), Pose::new(v[3], v[4], v[5]), v[6])
                .map_err(|e| anyhow::anyhow!("line {line}: {e}"))
        })();
        match row {
            Ok(p) => writeln!(out, "{},{}", p.length(), p.word())?,
            Err(e) => {
                failed += 1;
                writeln!(out, ",")?;
                eprintln!("error: {e:#}");
            }
        }
    }
    out.flush()?;
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
