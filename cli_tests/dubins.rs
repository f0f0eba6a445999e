//! `reform dubins`.

use crate::run_reform;

#[test]
fn single_query_prints_word_and_length() {
    let (code, out, err) = run_reform(
        &["dubins", "--from", "0,0,0", "--to", "500,0,0", "--radius", "100"],
        None,
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("LSL") || out.contains("RSR"), "{out}");
    assert!(out.contains("500.000000"), "{out}");
}

#[test]
fn batch_reports_bad_row_by_line() {
    let input = "x0,y0,th0,x1,y1,th1,rho\n0,0,0,100,0,0,10\n0,0,0,1,1,x,10\n";
    let (code, out, err) = run_reform(&["dubins", "--batch", "-"], Some(input));
    assert_ne!(code, 0);
    assert!(err.contains("line 3"), "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "length,word");
    assert!(lines[1].starts_with("100,"), "{out}");
}
