//! `reform dubins`: one query from the command line, or a CSV batch.

use crate::run_reform;
use reform_core::dubins::shortest;
use reform_core::Pose;
use std::f64::consts::PI;

/// Reads the `length` line of a single-query output.
fn printed_length(out: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with("length"))
        .expect("a length line");
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn single_query_prints_word_segments_and_length() {
    // A U-turn to the left lane two radii away: one half circle, pi * rho.
    let (code, out, err) = run_reform(
        &[
            "dubins",
            "--from",
            "0,0,0",
            "--to",
            "0,300,180",
            "--radius",
            "150",
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("word     LSL") || out.contains("word     LRL"),
        "{out}"
    );
    assert!((printed_length(&out) - PI * 150.0).abs() < 1e-5, "{out}");
    let seg_line = out
        .lines()
        .find(|l| l.starts_with("segments"))
        .expect("segments line");
    let segs: Vec<f64> = seg_line
        .split_whitespace()
        .skip(1)
        .take(3)
        .map(|s| s.parse().unwrap())
        .collect();
    assert!((segs.iter().sum::<f64>() - PI * 150.0).abs() < 1e-5, "{out}");
}

#[test]
fn single_query_takes_negative_numbers_and_degrees() {
    // Straight ahead heading south (-90 deg): the distance.
    let (code, out, err) = run_reform(
        &[
            "dubins",
            "--from",
            "-100,-50,-90",
            "--to",
            "-100,-550,270",
            "--radius",
            "80",
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    assert!((printed_length(&out) - 500.0).abs() < 1e-5, "{out}");
}

#[test]
fn bad_single_queries_are_errors_naming_the_value() {
    let (code, _, err) = run_reform(
        &["dubins", "--from", "0,0,0", "--to", "1,1,0", "--radius", "-5"],
        None,
    );
    assert_ne!(code, 0);
    assert!(err.contains("radius") && err.contains("-5"), "{err}");
    let (code, _, err) = run_reform(
        &["dubins", "--from", "0,0", "--to", "1,1,0", "--radius", "5"],
        None,
    );
    assert_ne!(code, 0);
    assert!(err.contains("--from"), "{err}");
    let (code, _, err) = run_reform(
        &["dubins", "--from", "0,x,0", "--to", "1,1,0", "--radius", "5"],
        None,
    );
    assert_ne!(code, 0);
    assert!(err.contains("\"x\""), "{err}");
    let (code, _, _) = run_reform(&["dubins", "--from", "0,0,0"], None);
    assert_ne!(code, 0);
}

#[test]
fn batch_writes_one_row_per_input_in_order() {
    let rows = [
        (0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 10.0),
        (0.0, 0.0, 0.0, 0.0, 300.0, PI, 150.0),
        (5.0, -3.0, 1.0, 5.0, -3.0, 1.0, 20.0),
        (1e6, 1e6, 0.3, 1e6 + 400.0, 1e6 - 250.0, 4.0, 120.0),
        (0.0, 0.0, 1.5, 30.0, 20.0, 5.0, 40.0),
    ];
    let mut input = String::from("x0,y0,th0,x1,y1,th1,rho\n");
    for r in rows {
        input.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            r.0, r.1, r.2, r.3, r.4, r.5, r.6
        ));
    }
    let (code, out, err) = run_reform(&["dubins", "--batch", "-"], Some(&input));
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "length,word");
    assert_eq!(lines.len(), rows.len() + 1, "{out}");
    for (r, line) in rows.iter().zip(&lines[1..]) {
        let (len, word) = line.split_once(',').unwrap();
        let p = shortest(Pose::new(r.0, r.1, r.2), Pose::new(r.3, r.4, r.5), r.6).unwrap();
        assert_eq!(len.parse::<f64>().unwrap(), p.length(), "{line}");
        assert_eq!(word, p.word().as_str());
    }
    // Closed forms: straight ahead 100, half turn pi * 150, same pose 0.
    assert!(lines[1].starts_with("100,"), "{out}");
    assert!((lines[2].split(',').next().unwrap().parse::<f64>().unwrap() - PI * 150.0).abs() < 1e-9);
    assert!(lines[3].split(',').next().unwrap().parse::<f64>().unwrap() < 1e-9);
}

#[test]
fn batch_reports_bad_rows_by_line_and_keeps_the_order() {
    let input = "x0,y0,th0,x1,y1,th1,rho\n0,0,0,100,0,0,10\n0,0,0,1,1,x,10\n\n0,0,0,1,1\n0,0,0,1,1,0,0\n0,0,0,50,0,0,10\n";
    let (code, out, err) = run_reform(&["dubins", "--batch", "-"], Some(input));
    assert_ne!(code, 0);
    assert!(err.contains("line 3") && err.contains("th1"), "{err}");
    assert!(err.contains("line 5") && err.contains("fields"), "{err}");
    assert!(err.contains("line 6") && err.contains("radius"), "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines,
        ["length,word", "100,LSL", ",", ",", ",", "50,LSL"],
        "{out}"
    );
}

#[test]
fn batch_reads_a_file_and_checks_the_header() {
    let path = std::env::temp_dir().join(format!("reform_dubins_batch_{}.csv", std::process::id()));
    std::fs::write(
        &path,
        "x0,y0,th0,x1,y1,th1,rho\n0,0,0,0,300,3.141592653589793,150\n",
    )
    .unwrap();
    let (code, out, err) = run_reform(&["dubins", "--batch", path.to_str().unwrap()], None);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 2, "{out}");
    let (code, _, err) = run_reform(&["dubins", "--batch", "-"], Some("a,b,c\n1,2,3\n"));
    assert_ne!(code, 0);
    assert!(
        err.contains("line 1") && err.contains("x0,y0,th0,x1,y1,th1,rho"),
        "{err}"
    );
    let (code, _, err) = run_reform(&["dubins", "--batch", "/nonexistent/reform.csv"], None);
    assert_ne!(code, 0);
    assert!(err.contains("/nonexistent/reform.csv"), "{err}");
}

#[test]
fn a_reader_that_closes_the_pipe_early_ends_the_batch_quietly() {
    use std::io::{BufRead, BufReader, Write};
    use std::process::{Command, Stdio};
    // 20,000 rows give about 500 kB of output, far more than a pipe buffers (64 kB on Linux),
    // so the writes after the reader has gone surely fail with a broken pipe.
    let mut input = String::from("x0,y0,th0,x1,y1,th1,rho\n");
    for k in 0..20_000 {
        input.push_str(&format!("0,0,0,{},{},1,50\n", 100 + k % 900, k % 700));
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("queries.csv");
    std::fs::File::create(&file)
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_reform"))
        .args(["dubins", "--batch", file.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // The reader is dropped here: the pipe is closed after one line.
    assert_eq!(first, "length,word\n");
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "status {:?}: {err}", out.status);
    assert!(err.is_empty(), "{err}");
}
