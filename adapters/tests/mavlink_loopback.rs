//! MAVLink over loopback (ports from the OS, every wait bounded): upload through 20 % seeded
//! loss both ways, refusal, a silent endpoint, garbage, MAVLink 1 peers, download, telemetry,
//! parameters and commands.

use mavlink::dialects::common::{
    MavCmd, MavFrame, MavMessage, MavMissionResult, MavMissionType, MavParamType, MavResult, MavType,
    COMMAND_INT_DATA, COMMAND_LONG_DATA, HEARTBEAT_DATA, MISSION_ACK_DATA, MISSION_REQUEST_INT_DATA,
    MISSION_REQUEST_LIST_DATA, PARAM_REQUEST_LIST_DATA, PARAM_SET_DATA,
};
use mavlink::MavlinkVersion;
use reform_adapters::geodesy::{GeoPoint, LocalFrame};
use reform_adapters::mavlink::channel::MavChannel;
use reform_adapters::mavlink::endpoint::{spawn_endpoint, EndpointConfig, EndpointHandle};
use reform_adapters::mavlink::mission_wire::from_wire;
use reform_adapters::mavlink::params::plan_params;
use reform_adapters::mavlink::state_source::PlannedTrajectory;
use reform_adapters::mavlink::transport::{Link, LossyLink, UdpLink};
use reform_adapters::mavlink::upload::{upload_mission, UploadConfig, UploadOutcome};
use reform_adapters::mission::{vehicle_mission, MissionItem, MissionOptions};
use reform_adapters::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// Coordinates survive MISSION_ITEM_INT to half its resolution, degrees.
const WIRE_TOL_DEG: f64 = 1e-7;

/// Short protocol time-outs for loopback (round trip well under a millisecond), so tests
/// finish in a second even when a fifth of the datagrams vanish.
const FAST: Duration = Duration::from_millis(25);

fn home() -> GeoPoint {
    GeoPoint::new(47.397742, 8.545594, 488.0, "home").unwrap()
}

fn mission(k: usize) -> Vec<MissionItem> {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let o = MissionOptions {
        loiter: Some(SAMPLE_CIRCLE),
        ..MissionOptions::new(home())
    };
    vehicle_mission(&plan.vehicles[k], &o).unwrap().items
}

fn endpoint<L: Link + 'static>(link: L, system_id: u8, capacity: usize) -> EndpointHandle {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let mut c = EndpointConfig::new(system_id, mission(0), LocalFrame::new(home()));
    c.capacity = capacity;
    c.resend_timeout = FAST;
    c.max_resends = 50;
    let src = PlannedTrajectory::new(plan.vehicles[0].clone(), Some(SAMPLE_CIRCLE), 100.0);
    spawn_endpoint(link, c, Box::new(src)).unwrap()
}

fn loopback() -> UdpLink {
    UdpLink::bind("127.0.0.1:0").unwrap()
}

fn fast_config(target: Option<u8>) -> UploadConfig {
    UploadConfig {
        target_system: target,
        retry_timeout: FAST,
        max_retries: 50,
        total_timeout: Duration::from_secs(10),
        ..UploadConfig::default()
    }
}

fn assert_same(a: &[MissionItem], b: &[MissionItem]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(
            (x.command, x.frame, x.params, x.alt_m),
            (y.command, y.frame, y.params, y.alt_m)
        );
        assert!((x.lat_deg - y.lat_deg).abs() < WIRE_TOL_DEG);
        assert!((x.lon_deg - y.lon_deg).abs() < WIRE_TOL_DEG);
    }
}

#[test]
fn upload_survives_20_percent_loss_both_ways() {
    for seed in [1_u64, 2, 3] {
        let ep = endpoint(LossyLink::new(loopback(), 0.2, seed), 3, 1000);
        let items = mission(1);
        let mut ch = MavChannel::new(LossyLink::new(loopback(), 0.2, 100 + seed), 255, 190);
        // The vehicle's heartbeat comes at 1 Hz and a fifth of the datagrams is lost each way,
        // while the file's other tests run in parallel on the same cores (CI has two): 30 s
        // for the connection and the upload leave room for scheduling delays that the 10 s of
        // `fast_config` do not, and every wait stays bounded.
        let config = UploadConfig {
            connect_timeout: Duration::from_secs(30),
            total_timeout: Duration::from_secs(30),
            ..fast_config(None)
        };
        let r = upload_mission(&mut ch, Some(ep.local_addr()), &items, &config).unwrap();
        assert_eq!(
            r.outcome,
            UploadOutcome::Accepted { items: items.len() },
            "seed {seed}: {r:?}"
        );
        assert!(
            r.retries > 0,
            "with 20 % loss some message must have been re-sent"
        );
        assert_same(&ep.mission(), &items);
        let stats = ep.stop().unwrap();
        assert_eq!(stats.uploads_accepted, 1);
    }
}

#[test]
fn refused_upload_reports_the_result() {
    let ep = endpoint(loopback(), 1, 3);
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let r = upload_mission(&mut ch, Some(ep.local_addr()), &mission(0), &fast_config(Some(1))).unwrap();
    assert_eq!(
        r.outcome,
        UploadOutcome::Refused {
            result: "MAV_MISSION_NO_SPACE".into()
        }
    );
    assert_eq!(ep.stop().unwrap().uploads_refused, 1);
}

#[test]
fn silent_endpoint_times_out_within_its_bound() {
    let silent = loopback();
    let addr = silent.local_addr().unwrap();
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let cfg = UploadConfig {
        max_retries: 3,
        ..fast_config(Some(1))
    };
    let t0 = Instant::now();
    let r = upload_mission(&mut ch, Some(addr), &mission(0), &cfg).unwrap();
    assert_eq!(
        r.outcome,
        UploadOutcome::TimedOut {
            waiting_for: "MISSION_REQUEST_INT for item 0".into()
        }
    );
    assert_eq!(r.retries, 3);
    // 4 waits of 25 ms; a second is the bound with any scheduling slack.
    assert!(t0.elapsed() < Duration::from_secs(1));
    // Without a target id it waits for a heartbeat that never comes.
    let r = upload_mission(
        &mut ch,
        Some(addr),
        &mission(0),
        &UploadConfig {
            target_system: None,
            total_timeout: Duration::from_millis(300),
            ..cfg
        },
    )
    .unwrap();
    assert!(
        matches!(r.outcome, UploadOutcome::TimedOut { ref waiting_for } if waiting_for.contains("HEARTBEAT"))
    );
    drop(silent);
}

fn heartbeat() -> MavMessage {
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        mavtype: MavType::MAV_TYPE_GCS,
        ..HEARTBEAT_DATA::default()
    })
}

/// Downloads the mission as a ground station would, in `version`; bounded by `deadline`.
fn download<L: Link>(
    ch: &mut MavChannel<L>,
    to: SocketAddr,
    version: MavlinkVersion,
    deadline: Instant,
) -> Vec<MissionItem> {
    ch.send(
        &MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
            target_system: 1,
            target_component: 1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        }),
        to,
        version,
    )
    .unwrap();
    let mut n = None;
    let mut items = Vec::new();
    while Instant::now() < deadline {
        let Some((m, _)) = ch.recv(Duration::from_millis(100)).unwrap() else {
            continue;
        };
        assert_eq!(m.version, version, "the endpoint answers in the peer's version");
        let want = match &m.message {
            MavMessage::MISSION_COUNT(c) => {
                n = Some(usize::from(c.count));
                Some(0)
            }
            MavMessage::MISSION_ITEM_INT(_) => {
                let (seq, _, item) = from_wire(&m.message).unwrap();
                if usize::from(seq) == items.len() {
                    items.push(item);
                }
                Some(items.len())
            }
            _ => None,
        };
        if let (Some(next), Some(n)) = (want, n) {
            if next == n {
                ch.send(
                    &MavMessage::MISSION_ACK(MISSION_ACK_DATA {
                        target_system: 1,
                        target_component: 1,
                        mavtype: MavMissionResult::MAV_MISSION_ACCEPTED,
                        ..MISSION_ACK_DATA::default()
                    }),
                    to,
                    version,
                )
                .unwrap();
                return items;
            }
            ch.send(
                &MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
                    seq: next as u16,
                    target_system: 1,
                    target_component: 1,
                    mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
                }),
                to,
                version,
            )
            .unwrap();
        }
    }
    panic!("download did not finish in time ({} items)", items.len());
}

#[test]
fn garbage_and_foreign_messages_are_counted_and_the_endpoint_keeps_serving() {
    let ep = endpoint(loopback(), 1, 1000);
    let raw = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    for k in 0..5u8 {
        raw.send_to(&[0xFD, k, 0, 0, 0xFF, 0x13, 0x37, 9, 9, 9], ep.local_addr())
            .unwrap();
    }
    let mut ch = MavChannel::new(loopback(), 255, 190);
    // A request for system 9 is foreign to system 1.
    ch.send(
        &MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
            target_system: 9,
            target_component: 1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        }),
        ep.local_addr(),
        MavlinkVersion::V2,
    )
    .unwrap();
    let items = download(
        &mut ch,
        ep.local_addr(),
        MavlinkVersion::V2,
        Instant::now() + Duration::from_secs(5),
    );
    assert_same(&items, &mission(0));
    // Our final MISSION_ACK may still be in flight: wait for it, bounded.
    let deadline = Instant::now() + Duration::from_secs(2);
    while ep.stats().downloads_completed == 0 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    let s = ep.stop().unwrap();
    assert_eq!(s.channel.malformed_datagrams, 5);
    assert_eq!(s.channel.garbage_bytes, 50);
    assert_eq!(s.foreign_messages, 1);
    assert_eq!(s.downloads_completed, 1);
}

#[test]
fn mavlink1_peer_gets_telemetry_and_the_mission_in_mavlink1() {
    let ep = endpoint(loopback(), 1, 1000);
    let mut ch = MavChannel::new(loopback(), 255, 190);
    // Speak first (as a GCS on udpout does), then watch the stream.
    ch.send(&heartbeat(), ep.local_addr(), MavlinkVersion::V1)
        .unwrap();
    let mut seen = std::collections::BTreeSet::new();
    let deadline = Instant::now() + Duration::from_secs(3);
    while seen.len() < 5 && Instant::now() < deadline {
        if let Some((m, _)) = ch.recv(Duration::from_millis(100)).unwrap() {
            assert_eq!(m.version, MavlinkVersion::V1);
            assert_eq!(m.header.system_id, 1);
            match &m.message {
                MavMessage::HEARTBEAT(h) => {
                    assert_eq!(h.mavtype, MavType::MAV_TYPE_FIXED_WING);
                    // What MAVSDK reads as flight mode MISSION: the custom-mode flag and
                    // PX4's AUTO (main mode 4, bits 16-23) / MISSION (sub mode 4, bits 24-31).
                    assert!(h
                        .base_mode
                        .contains(mavlink::dialects::common::MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED));
                    assert_eq!((h.custom_mode >> 16) & 0xff, 4);
                    assert_eq!(h.custom_mode >> 24, 4);
                    seen.insert("HEARTBEAT");
                }
                MavMessage::EXTENDED_SYS_STATE(e) => {
                    // MAVSDK's in-air state.
                    assert_eq!(
                        e.landed_state,
                        mavlink::dialects::common::MavLandedState::MAV_LANDED_STATE_IN_AIR
                    );
                    seen.insert("EXTENDED_SYS_STATE");
                }
                MavMessage::GLOBAL_POSITION_INT(g) => {
                    // Near home (the sample flies within 1 km), 100 m above it.
                    assert!((f64::from(g.lat) / 1e7 - home().lat_deg).abs() < 0.01);
                    assert_eq!(g.relative_alt, 100_000);
                    seen.insert("GLOBAL_POSITION_INT");
                }
                MavMessage::ATTITUDE(_) => {
                    seen.insert("ATTITUDE");
                }
                MavMessage::VFR_HUD(v) => {
                    let planned = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3).vehicles[0].speed_mps;
                    assert!((f64::from(v.groundspeed) - planned).abs() < 1e-4);
                    seen.insert("VFR_HUD");
                }
                _ => {}
            }
        }
    }
    assert_eq!(seen.len(), 5, "{seen:?}");
    let items = download(
        &mut ch,
        ep.local_addr(),
        MavlinkVersion::V1,
        Instant::now() + Duration::from_secs(5),
    );
    assert_same(&items, &mission(0));
    ep.stop().unwrap();
}

/// A COMMAND_LONG of `command` with first parameter `param1` for `target` (system,
/// component).
fn command_long(target: (u8, u8), command: MavCmd, param1: f32) -> MavMessage {
    MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        param1,
        command,
        target_system: target.0,
        target_component: target.1,
        ..Default::default()
    })
}

/// Receives until `pick` returns a value or `deadline` passes; messages it skips (telemetry,
/// heartbeats) are dropped.
fn wait_for<L: Link, T>(
    ch: &mut MavChannel<L>,
    deadline: Instant,
    mut pick: impl FnMut(&MavMessage) -> Option<T>,
) -> Option<T> {
    while Instant::now() < deadline {
        if let Some((m, _)) = ch.recv(Duration::from_millis(50)).unwrap() {
            if let Some(t) = pick(&m.message) {
                return Some(t);
            }
        }
    }
    None
}

#[test]
fn parameters_are_listed_read_and_kept_read_only() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let mut c = EndpointConfig::new(2, mission(1), LocalFrame::new(home()));
    c.params = plan_params(2, &plan, 1, None).unwrap();
    let want = c.params.clone();
    let src = PlannedTrajectory::new(plan.vehicles[1].clone(), Some(SAMPLE_CIRCLE), 100.0);
    let ep = spawn_endpoint(loopback(), c, Box::new(src)).unwrap();
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let to = ep.local_addr();
    let send = |ch: &mut MavChannel<UdpLink>, m: MavMessage| ch.send(&m, to, MavlinkVersion::V2).unwrap();
    send(
        &mut ch,
        MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA {
            target_system: 2,
            target_component: 1,
        }),
    );
    let mut got = std::collections::BTreeMap::new();
    let deadline = Instant::now() + Duration::from_secs(3);
    let done = wait_for(&mut ch, deadline, |m| {
        if let MavMessage::PARAM_VALUE(v) = m {
            assert_eq!(usize::from(v.param_count), want.len());
            assert_eq!(v.param_type, MavParamType::MAV_PARAM_TYPE_REAL32);
            got.insert(
                v.param_index,
                (v.param_id.to_str().unwrap().to_string(), v.param_value),
            );
        }
        (got.len() == want.len()).then_some(())
    });
    assert!(done.is_some(), "only {} of {} parameters", got.len(), want.len());
    for (name, value) in got.values() {
        assert_eq!(want.get(name), Some(*value), "{name}");
    }
    let radius = f64::from(want.get("RF_RADIUS_M").unwrap());
    assert!((radius - plan.vehicles[1].path.min_radius_m()).abs() < 1e-4 * radius);
    // A set does not take: the answer carries the value unchanged.
    send(
        &mut ch,
        MavMessage::PARAM_SET(PARAM_SET_DATA {
            param_value: 1.0,
            target_system: 2,
            target_component: 1,
            param_id: "RF_RADIUS_M".into(),
            param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
        }),
    );
    let after = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
        MavMessage::PARAM_VALUE(v) if v.param_id.to_str() == Ok("RF_RADIUS_M") => Some(v.param_value),
        _ => None,
    });
    assert_eq!(after, want.get("RF_RADIUS_M"));
    let stats = ep.stop().unwrap();
    assert_eq!(stats.param_values_sent, want.len() as u64 + 1);
}

#[test]
fn every_command_gets_an_ack_and_information_requests_their_message() {
    let ep = endpoint(loopback(), 4, 1000);
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let to = ep.local_addr();
    let command = |ch: &mut MavChannel<UdpLink>, command: MavCmd, param1: f32, component: u8| {
        ch.send(
            &command_long((4, component), command, param1),
            to,
            MavlinkVersion::V2,
        )
        .unwrap();
    };
    let ack_of = |ch: &mut MavChannel<UdpLink>, want: MavCmd| {
        wait_for(ch, Instant::now() + Duration::from_secs(2), |m| match m {
            MavMessage::COMMAND_ACK(a) if a.command == want => {
                Some((a.result, a.target_system, a.target_component))
            }
            _ => None,
        })
    };
    // AUTOPILOT_VERSION by REQUEST_MESSAGE: the ack (to the sender), then the message.
    command(&mut ch, MavCmd::MAV_CMD_REQUEST_MESSAGE, 148.0, 1);
    assert_eq!(
        ack_of(&mut ch, MavCmd::MAV_CMD_REQUEST_MESSAGE),
        Some((MavResult::MAV_RESULT_ACCEPTED, 255, 190))
    );
    let version = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
        MavMessage::AUTOPILOT_VERSION(v) => Some(v.uid),
        _ => None,
    });
    assert_eq!(version, Some(4));
    // An unknown message id is denied, an action unsupported.
    command(&mut ch, MavCmd::MAV_CMD_REQUEST_MESSAGE, 147.0, 0);
    assert_eq!(
        ack_of(&mut ch, MavCmd::MAV_CMD_REQUEST_MESSAGE).map(|a| a.0),
        Some(MavResult::MAV_RESULT_DENIED)
    );
    command(&mut ch, MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, 1.0, 1);
    assert_eq!(
        ack_of(&mut ch, MavCmd::MAV_CMD_COMPONENT_ARM_DISARM).map(|a| a.0),
        Some(MavResult::MAV_RESULT_UNSUPPORTED)
    );
    // HOME_POSITION by COMMAND_INT: the home point.
    let m = MavMessage::COMMAND_INT(COMMAND_INT_DATA {
        param1: 242.0,
        command: MavCmd::MAV_CMD_REQUEST_MESSAGE,
        target_system: 4,
        target_component: 1,
        ..Default::default()
    });
    ch.send(&m, to, MavlinkVersion::V2).unwrap();
    let home_pos = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
        MavMessage::HOME_POSITION(h) => Some((h.latitude, h.longitude, h.altitude)),
        _ => None,
    })
    .unwrap();
    assert!((f64::from(home_pos.0) / 1e7 - home().lat_deg).abs() < WIRE_TOL_DEG);
    assert!((f64::from(home_pos.1) / 1e7 - home().lon_deg).abs() < WIRE_TOL_DEG);
    assert_eq!(home_pos.2, 488_000);
    // A command for another component of the system is not ours to answer.
    command(&mut ch, MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, 1.0, 100);
    assert_eq!(
        wait_for(
            &mut ch,
            Instant::now() + Duration::from_millis(300),
            |m| match m {
                MavMessage::COMMAND_ACK(a) => Some(a.command),
                _ => None,
            }
        ),
        None
    );
    assert_eq!(ep.stop().unwrap().commands_acked, 4);
}

#[test]
fn an_uploaded_mission_is_flown_and_its_progress_reported() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let mut c = EndpointConfig::new(5, mission(0), LocalFrame::new(home()));
    c.resend_timeout = FAST;
    c.turn_radius_m = Some(100.0);
    // 40 simulated seconds per second: the legs below take a few wall seconds.
    c.speed_up = 40.0;
    let src = PlannedTrajectory::new(plan.vehicles[0].clone(), Some(SAMPLE_CIRCLE), 100.0);
    let ep = spawn_endpoint(loopback(), c, Box::new(src)).unwrap();
    let frame = LocalFrame::new(home());
    let at = |east: f64, north: f64, command: MavCmd, param3: f32| {
        let (lat_deg, lon_deg) = frame.to_geodetic(east, north);
        MissionItem {
            command,
            frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
            current: false,
            autocontinue: true,
            params: [0.0, 0.0, param3, 0.0],
            lat_deg,
            lon_deg,
            alt_m: 100.0,
        }
    };
    // One waypoint, then a clockwise loiter of 150 m around (-600, 400).
    let items = vec![
        at(-600.0, -200.0, MavCmd::MAV_CMD_NAV_WAYPOINT, 0.0),
        at(-600.0, 400.0, MavCmd::MAV_CMD_NAV_LOITER_UNLIM, 150.0),
    ];
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let r = upload_mission(&mut ch, Some(ep.local_addr()), &items, &fast_config(Some(5))).unwrap();
    assert_eq!(r.outcome, UploadOutcome::Accepted { items: 2 });
    // The progress: the waypoint (seq 0) reached, then the loiter (seq 1) reached when the
    // vehicle is on its circle; from then on every reported position is on the circle.
    let mut reached = Vec::new();
    let mut current = Vec::new();
    let mut on_circle = 0;
    let deadline = Instant::now() + Duration::from_secs(20);
    while on_circle < 5 && Instant::now() < deadline {
        let Some((m, _)) = ch.recv(Duration::from_millis(50)).unwrap() else {
            continue;
        };
        match m.message {
            MavMessage::MISSION_ITEM_REACHED(r) => reached.push(r.seq),
            MavMessage::MISSION_CURRENT(c) => {
                assert_eq!(c.total, 2);
                current.push(c.seq);
            }
            MavMessage::GLOBAL_POSITION_INT(g) if reached.last() == Some(&1) => {
                let (e, n) = frame.to_local(f64::from(g.lat) / 1e7, f64::from(g.lon) / 1e7);
                let r = (e + 600.0).hypot(n - 400.0);
                // At 150 m, to the 1e-7 degree resolution of the position (about 1 cm).
                assert!((r - 150.0).abs() < 0.05, "{r} m from the loiter centre");
                on_circle += 1;
            }
            _ => {}
        }
    }
    assert_eq!(
        reached,
        vec![0, 1],
        "MISSION_ITEM_REACHED of the waypoint, then the loiter"
    );
    assert!(
        current.first() == Some(&0) || current.first() == Some(&1),
        "{current:?}"
    );
    assert!(
        current.windows(2).all(|w| w[0] <= w[1]),
        "progress never goes back: {current:?}"
    );
    assert_eq!(on_circle, 5, "positions on the loiter circle");
    assert_same(&ep.mission(), &items);
    let stats = ep.stop().unwrap();
    assert_eq!(stats.missions_flown, 1);
}

// MISSION_SET_CURRENT is superseded by MAV_CMD_DO_SET_MISSION_CURRENT, but older ground
// stations send it; both are tested.
#[allow(deprecated)]
#[test]
fn set_current_jumps_within_the_mission_and_warns_beyond_it() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let mut c = EndpointConfig::new(6, mission(0), LocalFrame::new(home()));
    c.turn_radius_m = Some(100.0);
    let n = c.mission.len();
    let src = PlannedTrajectory::new(plan.vehicles[0].clone(), Some(SAMPLE_CIRCLE), 100.0);
    let ep = spawn_endpoint(loopback(), c, Box::new(src)).unwrap();
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let set = |ch: &mut MavChannel<UdpLink>, seq: u16| {
        let m = MavMessage::MISSION_SET_CURRENT(mavlink::dialects::common::MISSION_SET_CURRENT_DATA {
            seq,
            target_system: 6,
            target_component: 1,
        });
        ch.send(&m, ep.local_addr(), MavlinkVersion::V2).unwrap();
    };
    // The served (plan) mission, flown from its third item on: MISSION_CURRENT at once (the
    // vehicle sent none while it flew its plan).
    set(&mut ch, 2);
    let current = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
        MavMessage::MISSION_CURRENT(c) => Some(c.seq),
        MavMessage::STATUSTEXT(t) => panic!("{:?}", t.text.to_str()),
        _ => None,
    });
    assert_eq!(current, Some(2));
    // Beyond the mission: a warning naming the count, and the vehicle keeps its mission.
    set(&mut ch, n as u16);
    let warning = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
        MavMessage::STATUSTEXT(t) => Some(t.text.to_str().unwrap_or("").to_string()),
        _ => None,
    })
    .unwrap();
    assert!(warning.contains(&format!("{n} items")), "{warning}");
    let still = wait_for(&mut ch, Instant::now() + Duration::from_secs(3), |m| match m {
        MavMessage::MISSION_CURRENT(c) => Some(c.seq),
        _ => None,
    });
    assert!(still.is_some_and(|s| s >= 2), "{still:?}");
    // The command form: ACCEPTED and MISSION_CURRENT within the mission, DENIED beyond it.
    for (seq, want) in [
        (1.0, MavResult::MAV_RESULT_ACCEPTED),
        (n as f32, MavResult::MAV_RESULT_DENIED),
    ] {
        let m = command_long((6, 1), MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT, seq);
        ch.send(&m, ep.local_addr(), MavlinkVersion::V2).unwrap();
        let ack = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
            MavMessage::COMMAND_ACK(a) if a.command == MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT => {
                Some(a.result)
            }
            _ => None,
        });
        assert_eq!(ack, Some(want), "seq {seq}");
        if want == MavResult::MAV_RESULT_ACCEPTED {
            // MISSION_CURRENT follows the acknowledgement at once.
            let current = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
                MavMessage::MISSION_CURRENT(c) => Some(c.seq),
                _ => None,
            });
            assert_eq!(current, Some(1));
        }
    }
    assert_eq!(ep.stop().unwrap().missions_flown, 2);
}

#[test]
fn a_vehicle_that_flies_only_its_plan_refuses_to_jump() {
    let ep = endpoint(loopback(), 7, 1000);
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let m = command_long((7, 1), MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT, 1.0);
    ch.send(&m, ep.local_addr(), MavlinkVersion::V2).unwrap();
    let ack = wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |m| match m {
        MavMessage::COMMAND_ACK(a) => Some(a.result),
        _ => None,
    });
    assert_eq!(ack, Some(MavResult::MAV_RESULT_DENIED));
    let stats = ep.stop().unwrap();
    assert_eq!((stats.missions_flown, stats.missions_not_flown), (0, 0));
}

/// Hostile values in well-formed messages (NaN and infinite parameters, coordinates off the
/// globe, sequence numbers at the top of their range) are answered or ignored: the endpoint
/// never stops, keeps answering, and an uploaded mission it cannot fly is counted, not flown.
#[test]
fn hostile_values_never_stop_the_endpoint() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let mut c = EndpointConfig::new(1, mission(0), LocalFrame::new(home()));
    c.resend_timeout = FAST;
    c.turn_radius_m = Some(100.0);
    let src = PlannedTrajectory::new(plan.vehicles[0].clone(), Some(SAMPLE_CIRCLE), 100.0);
    let ep = spawn_endpoint(loopback(), c, Box::new(src)).unwrap();
    let mut ch = MavChannel::new(loopback(), 255, 190);
    let to = ep.local_addr();
    let send = |ch: &mut MavChannel<UdpLink>, m: MavMessage| ch.send(&m, to, MavlinkVersion::V2).unwrap();
    for (command, param1) in [
        (MavCmd::MAV_CMD_REQUEST_MESSAGE, f32::NAN),
        (MavCmd::MAV_CMD_REQUEST_MESSAGE, f32::INFINITY),
        (MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT, f32::NAN),
        (MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT, 1e30),
        (MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT, -1.0),
    ] {
        send(&mut ch, command_long((1, 1), command, param1));
    }
    send(
        &mut ch,
        MavMessage::PARAM_SET(PARAM_SET_DATA {
            param_value: f32::NAN,
            target_system: 1,
            target_component: 1,
            param_id: "SYSID_THISMAV".into(),
            param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
        }),
    );
    // A mission of items off the globe and at infinite altitude: accepted (the protocol has
    // nothing to refuse), and flown by skipping them (the vehicle loiters where it is).
    let frame = LocalFrame::new(home());
    let (lat_deg, lon_deg) = frame.to_geodetic(0.0, 500.0);
    let bad = |lat_deg: f64, lon_deg: f64, alt_m: f32| MissionItem {
        command: MavCmd::MAV_CMD_NAV_WAYPOINT,
        frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
        current: false,
        autocontinue: true,
        params: [f32::NAN; 4],
        lat_deg,
        lon_deg,
        alt_m,
    };
    let items = vec![bad(214.0, 400.0, 100.0), bad(lat_deg, lon_deg, f32::INFINITY)];
    let r = upload_mission(&mut ch, Some(to), &items, &fast_config(Some(1))).unwrap();
    assert_eq!(r.outcome, UploadOutcome::Accepted { items: 2 });
    // Still answering: every command got its acknowledgement, and a download works.
    let got = download(
        &mut ch,
        to,
        MavlinkVersion::V2,
        Instant::now() + Duration::from_secs(3),
    );
    assert_eq!(got.len(), 2);
    assert!(!ep.is_finished());
    let stats = ep.stop().unwrap();
    assert_eq!(stats.commands_acked, 5);
    assert_eq!((stats.missions_flown, stats.missions_not_flown), (1, 0));
}

/// The served plan's mission with its planned times: MISSION_CURRENT names the first item
/// still ahead, with the mission's count, until the mission is cleared.
#[test]
fn the_plan_mission_reports_its_progress_until_cleared() {
    use reform_adapters::mavlink::state_source::MissionSchedule;
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let o = MissionOptions {
        loiter: Some(SAMPLE_CIRCLE),
        ..MissionOptions::new(home())
    };
    let m = vehicle_mission(&plan.vehicles[0], &o).unwrap();
    let first_timed = m.planned_times_s.iter().position(Option::is_some).unwrap() as u16;
    assert_eq!(m.planned_times_s.len(), m.items.len());
    let src = PlannedTrajectory::new(plan.vehicles[0].clone(), Some(SAMPLE_CIRCLE), 100.0);
    let c = EndpointConfig::new(1, m.items.clone(), LocalFrame::new(home()));
    let ep = spawn_endpoint(
        loopback(),
        c,
        Box::new(MissionSchedule::new(src, m.planned_times_s.clone())),
    )
    .unwrap();
    let mut ch = MavChannel::new(loopback(), 255, 190);
    ch.send(&heartbeat(), ep.local_addr(), MavlinkVersion::V2)
        .unwrap();
    let current = wait_for(
        &mut ch,
        Instant::now() + Duration::from_secs(3),
        |msg| match msg {
            MavMessage::MISSION_CURRENT(c) => Some((c.seq, c.total)),
            _ => None,
        },
    );
    // Within the first simulated seconds the vehicle flies to the first or second waypoint.
    let (seq, total) = current.unwrap();
    assert_eq!(usize::from(total), m.items.len());
    assert!(seq >= first_timed && seq <= first_timed + 1, "{seq}");
    let clear = MavMessage::MISSION_CLEAR_ALL(mavlink::dialects::common::MISSION_CLEAR_ALL_DATA {
        target_system: 1,
        target_component: 1,
        mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
    });
    ch.send(&clear, ep.local_addr(), MavlinkVersion::V2).unwrap();
    // After the ack, no MISSION_CURRENT for the cleared mission (two heartbeat periods).
    wait_for(&mut ch, Instant::now() + Duration::from_secs(2), |msg| {
        matches!(msg, MavMessage::MISSION_ACK(_)).then_some(())
    })
    .unwrap();
    let stale = wait_for(
        &mut ch,
        Instant::now() + Duration::from_millis(2200),
        |msg| match msg {
            MavMessage::MISSION_CURRENT(c) => Some(c.seq),
            _ => None,
        },
    );
    assert_eq!(stale, None);
    ep.stop().unwrap();
}
