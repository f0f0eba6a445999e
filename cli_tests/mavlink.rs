//! `reform mavlink upload` against `reform mavlink serve-sim`, both as processes, over
//! loopback with ports from the OS.

use crate::run_reform;
use reform_adapters::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

#[test]
fn upload_to_served_vehicles_is_accepted_and_a_silent_one_times_out() {
    let dir = std::env::temp_dir().join(format!("reform-mavlink-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan_path = dir.join("plan.json");
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    std::fs::write(&plan_path, serde_json::to_string(&plan).unwrap()).unwrap();
    let p = plan_path.display().to_string();
    let home = "47.397742,8.545594,488";
    // The server stops by itself after 4 s, so this test cannot hang on it.
    let mut server = Command::new(env!("CARGO_BIN_EXE_reform"))
        .args(["mavlink", "serve-sim", &p, "--home", home, "--base-port", "0"])
        .args(["--speed-up", "10", "--duration-s", "4"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(server.stdout.take().unwrap()).lines();
    let mut addrs = Vec::new();
    for _ in 0..plan.vehicles.len() {
        let l = lines.next().unwrap().unwrap();
        // "uav1 system 1 udp 127.0.0.1:PORT (N mission items)"
        let f: Vec<&str> = l.split_whitespace().collect();
        assert_eq!(f[1], "system", "{l}");
        addrs.push((f[0].to_string(), f[4].to_string()));
    }
    let mut args: Vec<String> = ["mavlink", "upload", &p, "--home", home]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for (id, a) in &addrs {
        args.push("--vehicle".into());
        args.push(format!("{id}=udpout:{a}"));
    }
    args.extend(["--retry-timeout-ms", "100", "--total-timeout-s", "3"].map(String::from));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = run_reform(&a, None);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_eq!(out.matches("accepted").count(), 3, "{out}");

    // A socket that never answers: reported as timed out, exit code 1, within the bound.
    let silent = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let url = format!("uav1=udpout:{}", silent.local_addr().unwrap());
    let (code, out, _) = run_reform(
        &[
            "mavlink",
            "upload",
            &p,
            "--home",
            home,
            "--vehicle",
            &url,
            "--retry-timeout-ms",
            "50",
            "--max-retries",
            "2",
            "--total-timeout-s",
            "1",
        ],
        None,
    );
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("uav1: timed out waiting for"), "{out}");

    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    let status = server.wait().unwrap();
    assert!(status.success());
    // Final per-vehicle counts: one accepted upload each.
    assert_eq!(
        rest.iter()
            .filter(|l| l.contains("\"uploads_accepted\":1"))
            .count(),
        3,
        "{rest:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
