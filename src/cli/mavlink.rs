//! `reform mavlink`: upload a plan's missions to vehicles (`upload`), or serve the plan's
//! vehicles as simulated MAVLink endpoints (`serve-sim`).

use super::export::{load_plan, load_plan_or_paper_case, mission_options, MissionArgs, SITL_HOME};
use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use reform_adapters::geodesy::LocalFrame;
use reform_adapters::mavlink::address::MavAddress;
use reform_adapters::mavlink::channel::MavChannel;
use reform_adapters::mavlink::endpoint::{spawn_endpoint, EndpointConfig};
use reform_adapters::mavlink::params::plan_params;
use reform_adapters::mavlink::sim_source::simulated_fleet;
use reform_adapters::mavlink::state_source::{MissionSchedule, PlannedTrajectory, StateSource};
use reform_adapters::mavlink::transport::UdpLink;
use reform_adapters::mavlink::upload::{timeout_of_s, MAX_RETRY_TIMEOUT_S, MAX_TOTAL_TIMEOUT_S};
use reform_adapters::mavlink::upload::{upload_mission, UploadConfig, UploadOutcome};
use reform_adapters::mavlink::MavlinkVersion;
use reform_adapters::mission::plan_missions;
use reform_adapters::sim::{AircraftParams, SimConfig};
use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// System id of `reform` as a ground station (255: the conventional GCS id).
const GCS_SYSTEM_ID: u8 = 255;
/// Component id of `reform` as a ground station (MAV_COMP_ID_MISSIONPLANNER).
const GCS_COMPONENT_ID: u8 = 190;

/// Arguments of `reform mavlink`.
#[derive(Debug, Args)]
pub struct MavlinkArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: MavlinkCommand,
}

/// The `mavlink` subcommands.
#[derive(Debug, Subcommand)]
pub enum MavlinkCommand {
    /// Upload each vehicle's mission over MAVLink, all vehicles in parallel.
    Upload(UploadArgs),
    /// Serve each planned vehicle as a simulated MAVLink vehicle on its own UDP port.
    ServeSim(ServeSimArgs),
}

/// Arguments of `reform mavlink upload`.
#[derive(Debug, Args)]
pub struct UploadArgs {
    /// A plan (`reform plan --json` output) or a scenario (planned first).
    pub input: PathBuf,
    /// Home point `LAT,LON,ALT` (degrees, degrees, metres above mean sea level): the origin of
    /// the plan's local frame.
    #[arg(long, allow_hyphen_values = true)]
    pub home: String,
    /// Mission options.
    #[command(flatten)]
    pub mission: MissionArgs,
    /// `ID=URL` per vehicle, URL `udpout:HOST:PORT` or `udpin:HOST:PORT`; repeat.
    #[arg(long = "vehicle", required = true)]
    pub vehicles: Vec<String>,
    /// The vehicles' system id; by default learnt from each one's HEARTBEAT.
    #[arg(long)]
    pub target_system: Option<u8>,
    /// Wait for each answer before re-sending, milliseconds.
    #[arg(long, default_value_t = 500)]
    pub retry_timeout_ms: u64,
    /// Re-sends of one message before giving up.
    #[arg(long, default_value_t = 10)]
    pub max_retries: u32,
    /// Give up on a vehicle that has sent no HEARTBEAT within this, seconds (when its
    /// address or system id is to be learnt from it).
    #[arg(long, default_value_t = 10.0)]
    pub connect_timeout_s: f64,
    /// Bound of each vehicle's whole upload, seconds.
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub total_timeout_s: f64,
    /// Send MAVLink 1 frames (for peers that only speak v1).
    #[arg(long)]
    pub mavlink1: bool,
}

/// Arguments of `reform mavlink serve-sim`.
#[derive(Debug, Args)]
pub struct ServeSimArgs {
    /// A plan (`reform plan --json` output) or a scenario (planned first); none: the paper's
    /// triangle-to-circle case, planned as `reform plan` plans it.
    pub input: Option<PathBuf>,
    /// Home point `LAT,LON,ALT` (degrees, degrees, metres above mean sea level): the origin of
    /// the plan's local frame; by default PX4's and ArduPilot's SITL home.
    #[arg(long, allow_hyphen_values = true, default_value = SITL_HOME)]
    pub home: String,
    /// Mission options (the served mission and the telemetry's home).
    #[command(flatten)]
    pub mission: MissionArgs,
    /// UDP port of the first vehicle; vehicle k (0-based) gets BASE+k and system id k+1.
    /// 0: every port is picked by the OS (printed at start).
    #[arg(long, default_value_t = 14560)]
    pub base_port: u16,
    /// Address to bind.
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: String,
    /// Simulated seconds per wall-clock second.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub speed_up: f64,
    /// Stop after this many wall-clock seconds (default: run until interrupted).
    #[arg(long, allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
    /// What the endpoints stream: `sim` flies the plan with the fixed-wing simulator (L1
    /// guidance, then the hold on the target circle for 30 min), `planned` streams the planned
    /// trajectory itself.
    #[arg(long, value_enum, default_value_t = StateSourceKind::Sim)]
    pub source: StateSourceKind,
    /// A ground station to stream to before it speaks, `HOST:PORT` (e.g. QGroundControl's
    /// 127.0.0.1:14550); repeat.
    #[arg(long = "gcs")]
    pub gcs: Vec<SocketAddr>,
}

/// What `serve-sim` streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StateSourceKind {
    /// The fixed-wing simulator flying the plan.
    Sim,
    /// The planned trajectory.
    Planned,
}

/// How long the simulator holds on the target circle after the forming time, seconds: long
/// enough to watch the formation in a ground station; the state stays as it ended after it.
const SERVE_HOLD_S: f64 = 1800.0;

/// Runs `reform mavlink`.
pub fn run(a: MavlinkArgs) -> anyhow::Result<ExitCode> {
    match a.command {
        MavlinkCommand::Upload(u) => upload(u),
        MavlinkCommand::ServeSim(s) => serve_sim(s),
    }
}

fn upload(a: UploadArgs) -> anyhow::Result<ExitCode> {
    let plan = load_plan(&a.input)?;
    let options = mission_options(&a.mission, &a.home, &plan)?;
    let missions = plan_missions(&plan, &options)?;
    let config = UploadConfig {
        target_system: a.target_system,
        retry_timeout: timeout_of_s(
            "--retry-timeout-ms",
            a.retry_timeout_ms as f64 / 1e3,
            MAX_RETRY_TIMEOUT_S,
        )?,
        max_retries: a.max_retries,
        connect_timeout: timeout_of_s("--connect-timeout-s", a.connect_timeout_s, MAX_TOTAL_TIMEOUT_S)?,
        total_timeout: timeout_of_s("--total-timeout-s", a.total_timeout_s, MAX_TOTAL_TIMEOUT_S)?,
        version: if a.mavlink1 {
            MavlinkVersion::V1
        } else {
            MavlinkVersion::V2
        },
        ..UploadConfig::default()
    };
    let mut jobs = Vec::new();
    for spec in &a.vehicles {
        let Some((id, url)) = spec.split_once('=') else {
            bail!("--vehicle {spec:?}: expected ID=URL");
        };
        let mission = missions
            .iter()
            .find(|m| m.vehicle_id == id)
            .with_context(|| format!("--vehicle {spec:?}: no vehicle {id:?} in the plan"))?;
        let address = MavAddress::parse(url, &format!("--vehicle {id}"))?;
        jobs.push((id.to_string(), address, mission.items.clone()));
    }
    let results: Vec<(String, anyhow::Result<_>)> = std::thread::scope(|s| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|(id, address, items)| {
                let config = &config;
                let h = s.spawn(move || -> anyhow::Result<_> {
                    let (link, remote) = match *address {
                        MavAddress::UdpOut(to) => {
                            let any = if to.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" };
                            (UdpLink::bind(any)?, Some(to))
                        }
                        MavAddress::UdpIn(at) => {
                            (UdpLink::bind(at).with_context(|| format!("binding {at}"))?, None)
                        }
                    };
                    let mut ch = MavChannel::new(link, GCS_SYSTEM_ID, GCS_COMPONENT_ID);
                    Ok(upload_mission(&mut ch, remote, items, config)?)
                });
                (id.clone(), h)
            })
            .collect();
        handles
            .into_iter()
            .map(|(id, h)| {
                let r = h
                    .join()
                    .unwrap_or_else(|_| Err(anyhow::anyhow!("upload thread panicked")));
                (id, r)
            })
            .collect()
    });
    let mut all_ok = true;
    for (id, r) in results {
        match r {
            Ok(rep) => match &rep.outcome {
                UploadOutcome::Accepted { items } => outln!(
                    "{id}: accepted {items} items ({} re-sends, {:.2} s)",
                    rep.retries,
                    rep.elapsed_s
                )?,
                UploadOutcome::Refused { result } => {
                    all_ok = false;
                    outln!("{id}: refused {result}")?;
                }
                UploadOutcome::TimedOut { waiting_for } => {
                    all_ok = false;
                    outln!(
                        "{id}: timed out waiting for {waiting_for} ({} re-sends, {:.2} s)",
                        rep.retries,
                        rep.elapsed_s
                    )?;
                }
            },
            Err(e) => {
                all_ok = false;
                outln!("{id}: error {e:#}")?;
            }
        }
    }
    Ok(if all_ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn serve_sim(a: ServeSimArgs) -> anyhow::Result<ExitCode> {
    let (plan, vehicles) = load_plan_or_paper_case(a.input.as_deref())?;
    let options = mission_options(&a.mission, &a.home, &plan)?;
    let missions = plan_missions(&plan, &options)?;
    let mut sources: Vec<Box<dyn StateSource>> = match a.source {
        StateSourceKind::Planned => plan
            .vehicles
            .iter()
            .map(|v| {
                Box::new(PlannedTrajectory::new(
                    v.clone(),
                    options.loiter,
                    options.altitude_m,
                )) as Box<dyn StateSource>
            })
            .collect(),
        StateSourceKind::Sim => {
            let aircraft: Vec<AircraftParams> = match &vehicles {
                Some(vs) => vs.iter().map(AircraftParams::from_vehicle).collect(),
                None => vec![AircraftParams::paper(); plan.vehicles.len()],
            };
            let config = SimConfig {
                hold_s: SERVE_HOLD_S,
                ..SimConfig::default()
            };
            simulated_fleet(&plan, &aircraft, &config, options.altitude_m)?
                .into_iter()
                .map(|v| Box::new(v) as Box<dyn StateSource>)
                .collect()
        }
    };
    if plan.vehicles.len() > 254 {
        bail!("{} vehicles: at most 254 system ids", plan.vehicles.len());
    }
    if let Some(d) = a.duration_s {
        if !(d.is_finite() && d >= 0.0) {
            bail!("--duration-s must be finite and non-negative, got {d}");
        }
    }
    let frame = LocalFrame::new(options.home);
    let mut handles = Vec::new();
    for (k, (v, m)) in plan.vehicles.iter().zip(&missions).enumerate() {
        let port = if a.base_port == 0 {
            0
        } else {
            a.base_port
                .checked_add(k as u16)
                .context("--base-port + vehicle index exceeds 65535")?
        };
        let bind = format!("{}:{port}", a.bind);
        let link = UdpLink::bind(bind.as_str()).with_context(|| format!("binding {bind}"))?;
        let system_id = (k + 1) as u8;
        let mut config = EndpointConfig::new(system_id, m.items.clone(), frame.clone());
        let vehicle = vehicles.as_ref().and_then(|vs| vs.iter().find(|x| x.id == v.id));
        config.params = plan_params(system_id, &plan, k, vehicle)?;
        // An uploaded mission is flown at the vehicle's least turning radius (from the plan's
        // problem echo or the scenario), else at the radius of its planned path.
        config.turn_radius_m = Some(vehicle.map_or(v.path.min_radius_m(), |x| x.r_min_m));
        config.speed_up = a.speed_up;
        config.initial_peers = a.gcs.clone();
        // The vehicle reports its progress through the served mission by the items' planned
        // times (MISSION_CURRENT, MISSION_ITEM_REACHED) until a ground station changes it.
        let source = Box::new(MissionSchedule::new(sources.remove(0), m.planned_times_s.clone()));
        let h = spawn_endpoint(link, config, source)?;
        outln!(
            "{} system {} udp {} ({} mission items)",
            v.id,
            system_id,
            h.local_addr(),
            m.items.len()
        )?;
        handles.push((v.id.clone(), h));
    }
    std::io::stdout().flush()?;
    // SIGINT (Ctrl-C), SIGTERM and SIGHUP end the run like `--duration-s` does: the endpoints
    // stop and their counts are printed.
    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = Arc::clone(&interrupted);
        if let Err(e) = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst)) {
            errln!("warning: an interrupt will end serve-sim without its counts: {e}");
        }
    }
    let start = Instant::now();
    loop {
        if a.duration_s.is_some_and(|d| start.elapsed().as_secs_f64() >= d) {
            break;
        }
        if interrupted.load(Ordering::SeqCst) {
            break;
        }
        if handles.iter().any(|(_, h)| h.is_finished()) {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    for (id, h) in handles {
        let s = h.stop()?;
        outln!("{id}: {}", serde_json::to_string(&s)?)?;
    }
    Ok(ExitCode::SUCCESS)
}
