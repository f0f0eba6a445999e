//! The upload's trust rules over real sockets (loopback, ports from the OS, every wait
//! bounded): a scripted vehicle that sends what a confused or hostile peer would, and a served
//! vehicle that two ground stations upload to at once. Each test fails without its rule.

use mavlink::dialects::common::{
    MavCmd, MavFrame, MavMessage, MavMissionResult, MavMissionType, MISSION_ACK_DATA, MISSION_COUNT_DATA,
    MISSION_REQUEST_INT_DATA,
};
use mavlink::MavlinkVersion;
use reform_adapters::geodesy::{GeoPoint, LocalFrame};
use reform_adapters::mavlink::channel::MavChannel;
use reform_adapters::mavlink::endpoint::{spawn_endpoint, EndpointConfig};
use reform_adapters::mavlink::mission_wire::{from_wire, to_item_int};
use reform_adapters::mavlink::state_source::PlannedTrajectory;
use reform_adapters::mavlink::transport::{Link, UdpLink};
use reform_adapters::mavlink::upload::{upload_mission, UploadConfig, UploadOutcome};
use reform_adapters::mission::MissionItem;
use reform_adapters::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// Our ground station's ids.
const GCS: (u8, u8) = (255, 190);
/// The scripted vehicle's ids.
const VEHICLE: (u8, u8) = (1, 1);
/// Longest any test waits for one message: far above a loopback round trip, so only a broken
/// protocol reaches it.
const WAIT: Duration = Duration::from_secs(3);

fn loopback() -> UdpLink {
    UdpLink::bind("127.0.0.1:0").unwrap()
}

fn items(n: u16) -> Vec<MissionItem> {
    (0..n)
        .map(|k| MissionItem {
            command: MavCmd::MAV_CMD_NAV_WAYPOINT,
            frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
            current: k == 0,
            autocontinue: true,
            params: [0.0; 4],
            lat_deg: 47.0 + f64::from(k) * 1e-3,
            lon_deg: 8.0,
            alt_m: 100.0,
        })
        .collect()
}

fn config() -> UploadConfig {
    UploadConfig {
        target_system: Some(VEHICLE.0),
        retry_timeout: Duration::from_millis(200),
        max_retries: 5,
        total_timeout: Duration::from_secs(5),
        ..UploadConfig::default()
    }
}

fn ack(result: MavMissionResult, to: (u8, u8)) -> MavMessage {
    MavMessage::MISSION_ACK(MISSION_ACK_DATA {
        target_system: to.0,
        target_component: to.1,
        mavtype: result,
        mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        opaque_id: 0,
    })
}

fn request(seq: u16, to: (u8, u8)) -> MavMessage {
    MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
        seq,
        target_system: to.0,
        target_component: to.1,
        mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
    })
}

/// Receives until `pick` returns a value or `WAIT` passes.
fn wait_for<T>(
    ch: &mut MavChannel<UdpLink>,
    mut pick: impl FnMut(&MavMessage, SocketAddr) -> Option<T>,
) -> Option<T> {
    let end = Instant::now() + WAIT;
    while Instant::now() < end {
        if let Some((m, from)) = ch.recv(Duration::from_millis(50)).unwrap() {
            if let Some(t) = pick(&m.message, from) {
                return Some(t);
            }
        }
    }
    None
}

/// A vehicle that answers MISSION_COUNT with `noise` first, then runs the upload properly;
/// returns the items it received (all of them only if the upload went on after the noise).
fn scripted_vehicle(
    link: UdpLink,
    noise: Vec<(MavChannel<UdpLink>, MavMessage)>,
) -> std::thread::JoinHandle<Vec<MissionItem>> {
    std::thread::spawn(move || {
        let mut ch = MavChannel::new(link, VEHICLE.0, VEHICLE.1);
        let mut noise = noise;
        let Some((count, gcs)) = wait_for(&mut ch, |m, from| match m {
            MavMessage::MISSION_COUNT(c) => Some((c.count, from)),
            _ => None,
        }) else {
            return vec![];
        };
        for (other, m) in &mut noise {
            other.send(m, gcs, MavlinkVersion::V2).unwrap();
        }
        let mut got = Vec::new();
        while got.len() < usize::from(count) {
            ch.send(&request(got.len() as u16, GCS), gcs, MavlinkVersion::V2)
                .unwrap();
            let want = got.len() as u16;
            match wait_for(&mut ch, |m, _| from_wire(m).filter(|(seq, _, _)| *seq == want)) {
                Some((_, _, item)) => got.push(item),
                None => return got,
            }
        }
        ch.send(
            &ack(MavMissionResult::MAV_MISSION_ACCEPTED, GCS),
            gcs,
            MavlinkVersion::V2,
        )
        .unwrap();
        got
    })
}

#[test]
fn an_accepted_ack_before_the_last_item_was_requested_is_not_the_answer() {
    let link = loopback();
    let addr = link.local_addr().unwrap();
    // Straight after MISSION_COUNT, before any request: MAV_MISSION_ACCEPTED.
    let early = MavChannel::new(loopback(), VEHICLE.0, VEHICLE.1);
    let vehicle = scripted_vehicle(
        link,
        vec![(early, ack(MavMissionResult::MAV_MISSION_ACCEPTED, GCS))],
    );
    let mission = items(4);
    let mut ch = MavChannel::new(loopback(), GCS.0, GCS.1);
    let r = upload_mission(&mut ch, Some(addr), &mission, &config()).unwrap();
    let received = vehicle.join().unwrap();
    assert_eq!(r.outcome, UploadOutcome::Accepted { items: 4 });
    assert_eq!(
        received.len(),
        4,
        "every item was sent before the upload counted as accepted"
    );
}

#[test]
fn a_refusal_from_another_component_or_to_another_station_is_not_ours() {
    let link = loopback();
    let addr = link.local_addr().unwrap();
    let noise = vec![
        // The vehicle's camera (component 100) refusing.
        (
            MavChannel::new(loopback(), VEHICLE.0, 100),
            ack(MavMissionResult::MAV_MISSION_NO_SPACE, GCS),
        ),
        // The vehicle refusing another ground station's upload.
        (
            MavChannel::new(loopback(), VEHICLE.0, VEHICLE.1),
            ack(MavMissionResult::MAV_MISSION_DENIED, (42, 190)),
        ),
        // Another vehicle refusing.
        (
            MavChannel::new(loopback(), 2, 1),
            ack(MavMissionResult::MAV_MISSION_NO_SPACE, GCS),
        ),
    ];
    let vehicle = scripted_vehicle(link, noise);
    let mission = items(3);
    let mut ch = MavChannel::new(loopback(), GCS.0, GCS.1);
    let r = upload_mission(&mut ch, Some(addr), &mission, &config()).unwrap();
    assert_eq!(vehicle.join().unwrap().len(), 3);
    assert_eq!(r.outcome, UploadOutcome::Accepted { items: 3 });
}

#[test]
fn a_second_ground_station_cannot_take_over_an_upload_in_progress() {
    let home = GeoPoint::new(47.397742, 8.545594, 488.0, "home").unwrap();
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let mut c = EndpointConfig::new(1, vec![], LocalFrame::new(home));
    // Long enough that no re-sent request interleaves with the script below.
    c.resend_timeout = Duration::from_secs(2);
    let src = PlannedTrajectory::new(plan.vehicles[0].clone(), Some(SAMPLE_CIRCLE), 100.0);
    let ep = spawn_endpoint(loopback(), c, Box::new(src)).unwrap();
    let to = ep.local_addr();
    let mine = items(3);
    let mut a = MavChannel::new(loopback(), GCS.0, GCS.1);
    let mut b = MavChannel::new(loopback(), 254, 190);
    let count = |n: u16| {
        MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
            count: n,
            target_system: 1,
            target_component: 1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
            opaque_id: 0,
        })
    };
    let requested = |ch: &mut MavChannel<UdpLink>| {
        wait_for(ch, |m, _| match m {
            MavMessage::MISSION_REQUEST_INT(r) => Some(r.seq),
            _ => None,
        })
    };
    let acked = |ch: &mut MavChannel<UdpLink>| {
        wait_for(ch, |m, _| match m {
            MavMessage::MISSION_ACK(r) => Some(r.mavtype),
            _ => None,
        })
    };
    a.send(&count(3), to, MavlinkVersion::V2).unwrap();
    assert_eq!(requested(&mut a), Some(0));
    a.send(&to_item_int(&mine[0], 0, VEHICLE), to, MavlinkVersion::V2)
        .unwrap();
    assert_eq!(requested(&mut a), Some(1));
    // Station B starts its own upload in the middle of A's: refused, and A's goes on.
    b.send(&count(2), to, MavlinkVersion::V2).unwrap();
    assert_eq!(acked(&mut b), Some(MavMissionResult::MAV_MISSION_DENIED));
    for k in 1..3_u16 {
        a.send(
            &to_item_int(&mine[usize::from(k)], k, VEHICLE),
            to,
            MavlinkVersion::V2,
        )
        .unwrap();
        if k < 2 {
            assert_eq!(requested(&mut a), Some(2));
        }
    }
    assert_eq!(acked(&mut a), Some(MavMissionResult::MAV_MISSION_ACCEPTED));
    assert_eq!(ep.mission().len(), 3);
    let stats = ep.stop().unwrap();
    assert_eq!((stats.uploads_accepted, stats.uploads_refused), (1, 1));
}

#[test]
fn a_vehicle_that_never_sends_a_heartbeat_fails_fast() {
    let silent = loopback();
    let mut ch = MavChannel::new(loopback(), GCS.0, GCS.1);
    let cfg = UploadConfig {
        target_system: None,
        connect_timeout: Duration::from_millis(300),
        total_timeout: Duration::from_secs(60),
        ..config()
    };
    let t0 = Instant::now();
    let r = upload_mission(&mut ch, Some(silent.local_addr().unwrap()), &items(2), &cfg).unwrap();
    assert!(
        matches!(r.outcome, UploadOutcome::TimedOut { ref waiting_for } if waiting_for.contains("HEARTBEAT")),
        "{r:?}"
    );
    // The connect bound (300 ms) ends it, not the minute of the whole upload.
    assert!(t0.elapsed() < Duration::from_secs(3), "{:?}", t0.elapsed());
}

#[test]
fn time_outs_out_of_their_bounds_are_refused_by_name() {
    let mut ch = MavChannel::new(loopback(), GCS.0, GCS.1);
    let to: SocketAddr = "127.0.0.1:9".parse().unwrap();
    for (field, cfg) in [
        (
            "total_timeout",
            UploadConfig {
                total_timeout: Duration::from_secs(1 << 40),
                ..config()
            },
        ),
        (
            "retry_timeout",
            UploadConfig {
                retry_timeout: Duration::ZERO,
                ..config()
            },
        ),
        (
            "connect_timeout",
            UploadConfig {
                connect_timeout: Duration::MAX,
                ..config()
            },
        ),
    ] {
        let e = upload_mission(&mut ch, Some(to), &items(1), &cfg).unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
}
