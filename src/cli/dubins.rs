//! `reform dubins`: one query from the command line, or a CSV batch.

use anyhow::{bail, Context};
use clap::Args;
use reform_core::dubins::{self, DubinsPath};
use reform_core::Pose;
use std::io::{Read, Write};
use std::process::ExitCode;

/// Arguments of `reform dubins`.
#[derive(Debug, Args)]
pub struct DubinsArgs {
    /// Start pose `X,Y,HEADING_DEG` (metres, degrees counter-clockwise from east).
    #[arg(long, allow_hyphen_values = true, requires_all = ["to", "radius"], conflicts_with = "batch")]
    pub from: Option<String>,
    /// Goal pose `X,Y,HEADING_DEG`.
    #[arg(long, allow_hyphen_values = true, requires = "from", conflicts_with = "batch")]
    pub to: Option<String>,
    /// Turning radius, metres.
    #[arg(long, allow_hyphen_values = true, requires = "from", conflicts_with = "batch")]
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

fn print_path(p: &DubinsPath) -> std::io::Result<()> {
    let [a, b, c] = p.segment_lengths_m;
    outln!("word     {}", p.word())?;
    outln!("segments {a:.6} {b:.6} {c:.6} m")?;
    outln!("length   {:.6} m", p.length())?;
    Ok(())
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
    print_path(&p)?;
    Ok(ExitCode::SUCCESS)
}

/// Line numbers of byte offsets in a text, for records read in order. The csv reader's own
/// line count points at the blank lines it skips before a record; this skips them too.
struct LineCounter<'a> {
    text: &'a [u8],
    byte: usize,
    line: u64,
}

impl<'a> LineCounter<'a> {
    fn new(text: &'a str) -> Self {
        LineCounter {
            text: text.as_bytes(),
            byte: 0,
            line: 1,
        }
    }

    /// The 1-based line of the first non-blank byte at or after `byte` (offsets must not
    /// decrease between calls).
    fn line_at(&mut self, byte: u64) -> u64 {
        let byte = usize::try_from(byte).unwrap_or(usize::MAX);
        let mut b = byte.max(self.byte).min(self.text.len());
        while b < self.text.len() && matches!(self.text[b], b'\n' | b'\r') {
            b += 1;
        }
        self.line += self.text[self.byte..b].iter().filter(|&&c| c == b'\n').count() as u64;
        self.byte = b;
        self.line
    }
}

/// The header of a batch file, in order.
const BATCH_HEADER: [&str; 7] = ["x0", "y0", "th0", "x1", "y1", "th1", "rho"];

/// One batch row: its fields parsed and the path computed, or an error naming the line.
fn batch_row(line: u64, rec: &csv::StringRecord) -> anyhow::Result<DubinsPath> {
    if rec.len() != BATCH_HEADER.len() {
        bail!(
            "line {line}: expected {} fields, got {}",
            BATCH_HEADER.len(),
            rec.len()
        );
    }
    let mut v = [0.0; 7];
    for (i, f) in rec.iter().enumerate() {
        v[i] = f
            .parse()
            .with_context(|| format!("line {line}: {}: {f:?} is not a number", BATCH_HEADER[i]))?;
    }
    let from = Pose {
        x: v[0],
        y: v[1],
        heading: v[2],
    };
    let to = Pose {
        x: v[3],
        y: v[4],
        heading: v[5],
    };
    dubins::shortest(from, to, v[6]).map_err(|e| anyhow::anyhow!("line {line}: {e}"))
}

/// `reform dubins --batch SRC`: one output row per input row, in order; a bad row gives an
/// empty output row, an error on stderr naming its line, and exit status 1 at the end.
fn run_batch(src: &str) -> anyhow::Result<ExitCode> {
    let text = if src == "-" {
        let mut t = String::new();
        std::io::stdin()
            .read_to_string(&mut t)
            .context("reading standard input")?;
        t
    } else {
        std::fs::read_to_string(src).with_context(|| format!("cannot read {src}"))?
    };
    let mut lines = LineCounter::new(&text);
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = rdr.headers().context("line 1: reading the CSV header")?.clone();
    if headers.iter().collect::<Vec<_>>() != BATCH_HEADER {
        bail!(
            "line 1: header must be {}, got {}",
            BATCH_HEADER.join(","),
            headers.iter().collect::<Vec<_>>().join(",")
        );
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    writeln!(out, "length,word")?;
    let mut failed = 0usize;
    let mut rec = csv::StringRecord::new();
    loop {
        let row = match rdr.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => batch_row(lines.line_at(rec.position().map_or(0, |p| p.byte())), &rec),
            Err(e) => {
                let line = lines.line_at(e.position().map_or(0, |p| p.byte()));
                Err(anyhow::anyhow!("line {line}: {e}"))
            }
        };
        match row {
            Ok(p) => writeln!(out, "{},{}", p.length(), p.word())?,
            Err(e) => {
                failed += 1;
                writeln!(out, ",")?;
                errln!("error: {e:#}");
            }
        }
    }
    out.flush()?;
    if failed > 0 {
        errln!("error: {failed} bad row(s)");
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
