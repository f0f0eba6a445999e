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

/// Starts `reform mavlink serve-sim` with `args` (stdout piped) and reads the lines that name
/// the served vehicles: (id, address).
fn start_serve_sim(
    args: &[&str],
) -> (
    std::process::Child,
    Vec<(String, String)>,
    impl Iterator<Item = String>,
) {
    let mut server = Command::new(env!("CARGO_BIN_EXE_reform"))
        .args(["mavlink", "serve-sim"])
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(server.stdout.take().unwrap())
        .lines()
        .map_while(Result::ok);
    let mut served = Vec::new();
    for l in lines.by_ref() {
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.get(1) != Some(&"system") {
            break;
        }
        served.push((f[0].to_string(), f[4].to_string()));
        if served.len() == 3 {
            break;
        }
    }
    (server, served, lines)
}

/// The first GLOBAL_POSITION_INT of the vehicle at `addr`, after a ground station's heartbeat
/// (every wait bounded: 5 s in all).
fn first_position(addr: &str) -> (f64, f64, f64) {
    use reform_adapters::mavlink::channel::MavChannel;
    use reform_adapters::mavlink::transport::UdpLink;
    use reform_adapters::mavlink::{MavMessage, MavlinkVersion};
    use std::time::{Duration, Instant};
    let to: std::net::SocketAddr = addr.parse().unwrap();
    let mut ch = MavChannel::new(UdpLink::bind("127.0.0.1:0").unwrap(), 255, 190);
    let hb = MavMessage::HEARTBEAT(Default::default());
    ch.send(&hb, to, MavlinkVersion::V2).unwrap();
    let deadline = Instant::now() + Duration::from_secs(5);
    while Instant::now() < deadline {
        if let Some((r, _)) = ch.recv(Duration::from_millis(100)).unwrap() {
            if let MavMessage::GLOBAL_POSITION_INT(p) = r.message {
                return (
                    f64::from(p.lat) * 1e-7,
                    f64::from(p.lon) * 1e-7,
                    f64::from(p.alt - p.relative_alt) * 1e-3,
                );
            }
        }
    }
    panic!("no GLOBAL_POSITION_INT from {addr} within 5 s");
}

#[test]
fn serve_sim_without_input_serves_the_paper_case_about_the_sitl_home() {
    // As the README's usage line gives it: no input, no --home.
    let (mut server, served, rest) =
        start_serve_sim(&["--base-port", "0", "--speed-up", "10", "--duration-s", "3"]);
    let ids: Vec<&str> = served.iter().map(|(id, _)| id.as_str()).collect();
    assert_eq!(ids, ["uav1", "uav2", "uav3"], "the paper's three vehicles");
    // uav1 starts at the local origin, which is the home point: PX4/ArduPilot SITL's default.
    let (lat, lon, home_alt) = first_position(&served[0].1);
    assert!(
        (lat - 47.397742).abs() < 0.01 && (lon - 8.545594).abs() < 0.01,
        "{lat} {lon}"
    );
    assert!((home_alt - 488.0).abs() < 1e-3, "{home_alt}");
    let rest: Vec<String> = rest.collect();
    assert!(server.wait().unwrap().success());
    assert_eq!(
        rest.iter().filter(|l| l.contains("\"heartbeats_sent\"")).count(),
        3,
        "{rest:?}"
    );
}

/// SIGINT (Ctrl-C) and SIGTERM end serve-sim with its counts printed and exit code 0.
#[cfg(unix)]
#[test]
fn serve_sim_prints_its_counts_on_sigint_and_sigterm() {
    for signal in ["-INT", "-TERM"] {
        // --duration-s only as a bound should the signal be lost: far beyond the wait below.
        let (mut server, served, rest) =
            start_serve_sim(&["--base-port", "0", "--speed-up", "10", "--duration-s", "60"]);
        assert_eq!(served.len(), 3);
        let started = std::time::Instant::now();
        let _ = first_position(&served[1].1);
        let killed = Command::new("kill")
            .args([signal, &server.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let rest: Vec<String> = rest.collect();
        let status = server.wait().unwrap();
        assert!(
            started.elapsed().as_secs_f64() < 30.0,
            "{signal}: ended by --duration-s, not the signal"
        );
        assert!(status.success(), "{signal}: {status:?}");
        let counts: Vec<&String> = rest
            .iter()
            .filter(|l| l.contains("\"heartbeats_sent\""))
            .collect();
        assert_eq!(counts.len(), 3, "{signal}: {rest:?}");
        assert!(
            counts[1].starts_with("uav2: ") && counts[1].contains("\"uploads_accepted\":0"),
            "{counts:?}"
        );
    }
}

#[test]
fn upload_time_outs_out_of_their_bounds_are_refused_naming_the_flag() {
    // No vehicle is contacted: the options are checked first (exit 2, not a panic's 101).
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/triangle_to_circle.toml");
    let vehicle = "uav1=udpout:127.0.0.1:9";
    for (flag, value) in [
        ("--total-timeout-s", "1e20"),
        ("--total-timeout-s", "nan"),
        ("--connect-timeout-s", "0"),
        ("--connect-timeout-s", "inf"),
        ("--retry-timeout-ms", "18446744073709551615"),
    ] {
        let (code, out, err) = run_reform(
            &[
                "mavlink",
                "upload",
                file,
                "--home",
                "47.397742,8.545594,488",
                "--vehicle",
                vehicle,
                flag,
                value,
            ],
            None,
        );
        assert_eq!(code, 2, "{flag} {value}: {out}\n{err}");
        assert!(err.contains(flag), "{flag} {value}: {err}");
    }
}
