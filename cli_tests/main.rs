//! Tests of the `reform` binary, one module per subcommand; each runs the built binary.

mod bench;
mod check;
mod dubins;
mod export;
mod hostile_input;
mod mavlink;
mod plan;
mod plan_profile;
mod simulate;

/// Runs the `reform` binary with `args` and optional standard input; returns (exit code,
/// stdout, stderr).
pub fn run_reform(args: &[&str], stdin: Option<&str>) -> (i32, String, String) {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_reform"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the reform binary starts");
    {
        let mut input = child.stdin.take().expect("stdin is piped");
        if let Some(s) = stdin {
            input.write_all(s.as_bytes()).expect("stdin accepts input");
        }
    }
    let out = child.wait_with_output().expect("the reform binary finishes");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
