//! A simulated vehicle as a MAVLink endpoint on its own UDP socket: HEARTBEAT at 1 Hz (fixed
//! wing, armed, in the air, custom mode AUTO.MISSION), GLOBAL_POSITION_INT, ATTITUDE, VFR_HUD and
//! EXTENDED_SYS_STATE at 5 Hz, the mission download protocol for
//! its mission, mission upload (which replaces it, and which the vehicle then flies when
//! `turn_radius_m` is set: [`super::mission_trajectory`], with MISSION_CURRENT at 1 Hz and
//! MISSION_ITEM_REACHED), the parameter protocol for a read-only
//! table ([`super::params`]) and a COMMAND_ACK for every command ([`super::command`]).
//!
//! Like a vehicle on `udpin`, it waits for a peer to speak first, then streams to every peer
//! it has heard from (and to any `initial_peers`, for ground stations that listen, such as
//! QGroundControl on 14550). It answers each peer in the MAVLink version the peer last used.
//! Being the side that must not stall, it re-sends MISSION_COUNT (download) and
//! MISSION_REQUEST_INT (upload) on time-out, as MAVProxy never does. Malformed datagrams and
//! messages for other systems are counted and ignored.

use super::channel::{ChannelStats, MavChannel};
use super::command::{self, Requested};
use super::mission_protocol::{ReceiverAction, ReceiverConfig, UploadReceiver};
use super::mission_trajectory::MissionTrajectory;
use super::mission_wire::{from_wire, to_item_float, to_item_int};
use super::params::ParamTable;
use super::state_source::StateSource;
use super::transport::Link;
use crate::error::AdapterError;
use crate::geodesy::LocalFrame;
use crate::mission::MissionItem;
use ::mavlink::dialects::common::{
    MavAutopilot, MavLandedState, MavMessage, MavMissionResult, MavMissionType, MavModeFlag, MavSeverity,
    MavState, MavType, MavVtolState, MissionState, ATTITUDE_DATA, EXTENDED_SYS_STATE_DATA,
    GLOBAL_POSITION_INT_DATA, HEARTBEAT_DATA, MISSION_ACK_DATA, MISSION_COUNT_DATA, MISSION_CURRENT_DATA,
    MISSION_ITEM_REACHED_DATA, MISSION_REQUEST_INT_DATA, STATUSTEXT_DATA, VFR_HUD_DATA,
};
use ::mavlink::MavlinkVersion;
use serde::Serialize;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Longest single wait of the endpoint's loop: bounds how late it sees the stop flag and how
/// late a telemetry tick may be (a tenth of the 200 ms telemetry period).
const LOOP_WAIT: Duration = Duration::from_millis(20);

/// HEARTBEAT `custom_mode` of a vehicle flying its mission, in PX4's layout (main mode in bits
/// 16-23, sub mode in bits 24-31): AUTO (4), MISSION (4). MAVSDK decodes the custom mode of
/// every autopilot that is not ArduPilot this way, and reports no flight mode without it;
/// with `MAV_MODE_FLAG_CUSTOM_MODE_ENABLED` it reports MISSION.
const CUSTOM_MODE_AUTO_MISSION: u32 = (4 << 16) | (4 << 24);

/// Most peers streamed to; the oldest is forgotten past this (a vehicle has a few ground
/// stations, not a crowd; bounds the work of a flood of spoofed senders).
const MAX_PEERS: usize = 8;

/// Settings of a vehicle endpoint.
#[derive(Debug, Clone)]
pub struct EndpointConfig {
    /// Our system id.
    pub system_id: u8,
    /// Our component id (1: autopilot).
    pub component_id: u8,
    /// The mission served for download (replaced by an accepted upload).
    pub mission: Vec<MissionItem>,
    /// Most items an upload may have; more are refused with MAV_MISSION_NO_SPACE.
    pub capacity: usize,
    /// Local frame of the telemetry (its origin is the home point).
    pub frame: LocalFrame,
    /// Period of HEARTBEAT.
    pub heartbeat_period: Duration,
    /// Period of GLOBAL_POSITION_INT, ATTITUDE and VFR_HUD.
    pub telemetry_period: Duration,
    /// Wait for the peer's next message in a mission transfer before re-sending ours.
    pub resend_timeout: Duration,
    /// Re-sends before a transfer is abandoned.
    pub max_resends: u32,
    /// Simulated seconds per wall-clock second.
    pub speed_up: f64,
    /// Peers to stream to before any has spoken (e.g. a ground station's listening port).
    pub initial_peers: Vec<SocketAddr>,
    /// The read-only parameters served by the parameter protocol.
    pub params: ParamTable,
    /// Turning radius at which the vehicle flies an uploaded mission, metres; `None`: an
    /// uploaded mission is stored and served back, but the vehicle keeps its state source.
    pub turn_radius_m: Option<f64>,
}

impl EndpointConfig {
    /// Defaults: component 1, capacity 1000 items, 1 Hz heartbeat, 5 Hz telemetry, 500 ms
    /// re-send time-out, 10 re-sends, real time, no initial peers, one parameter
    /// (`SYSID_THISMAV`, the system id), uploaded missions stored but not flown.
    pub fn new(system_id: u8, mission: Vec<MissionItem>, frame: LocalFrame) -> Self {
        EndpointConfig {
            system_id,
            component_id: 1,
            mission,
            capacity: 1000,
            frame,
            heartbeat_period: Duration::from_secs(1),
            telemetry_period: Duration::from_millis(200),
            resend_timeout: Duration::from_millis(500),
            max_resends: 10,
            speed_up: 1.0,
            initial_peers: Vec::new(),
            params: ParamTable::new([("SYSID_THISMAV", f64::from(system_id))])
                .expect("a valid one-entry table"),
            turn_radius_m: None,
        }
    }
}

/// What an endpoint has done and seen.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct EndpointStats {
    /// The channel's counts (datagrams, messages, malformed, garbage bytes).
    pub channel: ChannelStats,
    /// Messages addressed to another system, ignored.
    pub foreign_messages: u64,
    /// Uploads accepted.
    pub uploads_accepted: u64,
    /// Uploads refused.
    pub uploads_refused: u64,
    /// Uploads abandoned after `max_resends`.
    pub uploads_abandoned: u64,
    /// Downloads completed (the peer's MISSION_ACK received).
    pub downloads_completed: u64,
    /// Heartbeats sent.
    pub heartbeats_sent: u64,
    /// Telemetry messages sent.
    pub telemetry_sent: u64,
    /// Commands answered with a COMMAND_ACK.
    pub commands_acked: u64,
    /// PARAM_VALUE messages sent.
    pub param_values_sent: u64,
    /// Uploaded missions the vehicle switched to flying.
    pub missions_flown: u64,
    /// Uploaded missions it could not fly (their state or radius was not valid).
    pub missions_not_flown: u64,
}

#[derive(Debug, Clone, Copy)]
struct Peer {
    addr: SocketAddr,
    version: MavlinkVersion,
    target: (u8, u8),
}

#[derive(Debug)]
struct Serving {
    peer: Peer,
    requested_any: bool,
    deadline: Instant,
    resends: u32,
}

struct Endpoint<L> {
    channel: MavChannel<L>,
    config: EndpointConfig,
    source: Box<dyn StateSource>,
    peers: Vec<Peer>,
    mission: Arc<Mutex<Vec<MissionItem>>>,
    stats: Arc<Mutex<EndpointStats>>,
    /// The upload protocol's vehicle side (one upload at a time), peers known by address.
    upload: UploadReceiver<SocketAddr>,
    serving: Option<Serving>,
    last_reached: Option<u16>,
    /// Whether the source's mission progress belongs to the stored mission (false after an
    /// upload it does not fly, or a clear).
    progress_valid: bool,
    started: Instant,
}

/// A running endpoint; dropping it stops and joins its thread.
#[derive(Debug)]
pub struct EndpointHandle {
    addr: SocketAddr,
    system_id: u8,
    stop: Arc<AtomicBool>,
    stats: Arc<Mutex<EndpointStats>>,
    mission: Arc<Mutex<Vec<MissionItem>>>,
    thread: Option<JoinHandle<Result<(), AdapterError>>>,
}

impl EndpointHandle {
    /// The UDP address it listens on.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// Its system id.
    pub fn system_id(&self) -> u8 {
        self.system_id
    }

    /// Counts so far.
    pub fn stats(&self) -> EndpointStats {
        *self.stats.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The mission it holds now.
    pub fn mission(&self) -> Vec<MissionItem> {
        self.mission.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// Whether its thread has ended (it only ends on stop or a socket error).
    pub fn is_finished(&self) -> bool {
        self.thread.as_ref().is_none_or(JoinHandle::is_finished)
    }

    /// Stops the endpoint, waits for its thread (at most one loop wait, 20 ms) and returns
    /// its final counts.
    ///
    /// # Errors
    /// The socket error that ended the thread early, if any.
    pub fn stop(mut self) -> Result<EndpointStats, AdapterError> {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            match t.join() {
                Ok(r) => r?,
                Err(_) => {
                    return Err(AdapterError::io(
                        "endpoint thread",
                        std::io::Error::other("panicked"),
                    ))
                }
            }
        }
        Ok(self.stats())
    }
}

impl Drop for EndpointHandle {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Starts an endpoint on `link` in its own thread.
///
/// # Errors
/// [`AdapterError::InvalidParameter`] for a speed-up that is not finite and positive;
/// [`AdapterError::Io`] when the link has no local address.
pub fn spawn_endpoint<L: Link + 'static>(
    link: L,
    config: EndpointConfig,
    source: Box<dyn StateSource>,
) -> Result<EndpointHandle, AdapterError> {
    if !(config.speed_up.is_finite() && config.speed_up > 0.0) {
        return Err(AdapterError::invalid(
            "speed_up",
            config.speed_up,
            "must be finite and positive",
        ));
    }
    let channel = MavChannel::new(link, config.system_id, config.component_id);
    let addr = channel.local_addr()?;
    let stop = Arc::new(AtomicBool::new(false));
    let stats = Arc::new(Mutex::new(EndpointStats::default()));
    let mission = Arc::new(Mutex::new(config.mission.clone()));
    let peers = config
        .initial_peers
        .iter()
        .map(|&addr| Peer {
            addr,
            version: MavlinkVersion::V2,
            target: (0, 0),
        })
        .collect();
    let system_id = config.system_id;
    let upload = UploadReceiver::new(ReceiverConfig {
        capacity: config.capacity,
        resend_timeout: config.resend_timeout,
        max_resends: config.max_resends,
    });
    let mut ep = Endpoint {
        channel,
        config,
        source,
        peers,
        mission: Arc::clone(&mission),
        stats: Arc::clone(&stats),
        upload,
        serving: None,
        last_reached: None,
        progress_valid: true,
        started: Instant::now(),
    };
    let stop_flag = Arc::clone(&stop);
    let thread = std::thread::Builder::new()
        .name(format!("mavlink-sys{system_id}"))
        .spawn(move || ep.run(&stop_flag))
        .map_err(|e| AdapterError::io("starting the endpoint thread", e))?;
    Ok(EndpointHandle {
        addr,
        system_id,
        stop,
        stats,
        mission,
        thread: Some(thread),
    })
}

impl<L: Link> Endpoint<L> {
    fn stats_mut(&self) -> std::sync::MutexGuard<'_, EndpointStats> {
        self.stats.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn send(&mut self, m: &MavMessage, peer: Peer) -> Result<(), AdapterError> {
        self.channel.send(m, peer.addr, peer.version)
    }

    fn run(&mut self, stop: &AtomicBool) -> Result<(), AdapterError> {
        let mut next_heartbeat = Instant::now();
        let mut next_telemetry = Instant::now();
        while !stop.load(Ordering::SeqCst) {
            let now = Instant::now();
            if now >= next_heartbeat {
                self.broadcast_heartbeat()?;
                next_heartbeat = now + self.config.heartbeat_period;
            }
            if now >= next_telemetry {
                self.broadcast_telemetry()?;
                self.report_reached()?;
                next_telemetry = now + self.config.telemetry_period;
            }
            self.check_timeouts()?;
            let wake = next_heartbeat.min(next_telemetry);
            let wait = wake.saturating_duration_since(Instant::now()).min(LOOP_WAIT);
            if let Some((m, from)) = self.channel.recv(wait)? {
                self.handle(m, from)?;
            }
            let ch = self.channel.stats();
            self.stats_mut().channel = ch;
        }
        Ok(())
    }

    fn heartbeat(&self) -> MavMessage {
        MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: CUSTOM_MODE_AUTO_MISSION,
            mavtype: MavType::MAV_TYPE_FIXED_WING,
            autopilot: MavAutopilot::MAV_AUTOPILOT_GENERIC,
            base_mode: MavModeFlag::MAV_MODE_FLAG_AUTO_ENABLED
                | MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED
                | MavModeFlag::MAV_MODE_FLAG_STABILIZE_ENABLED
                | MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
            system_status: MavState::MAV_STATE_ACTIVE,
            mavlink_version: 3,
        })
    }

    fn broadcast_heartbeat(&mut self) -> Result<(), AdapterError> {
        let hb = self.heartbeat();
        let current = self.progress().map(|p| self.mission_current(p.current_seq));
        for p in self.peers.clone() {
            self.send(&hb, p)?;
            self.stats_mut().heartbeats_sent += 1;
            if let Some(m) = &current {
                self.send(m, p)?;
            }
        }
        Ok(())
    }

    /// MISSION_CURRENT of item `seq` of the mission being flown.
    fn mission_current(&self, seq: u16) -> MavMessage {
        MavMessage::MISSION_CURRENT(MISSION_CURRENT_DATA {
            seq,
            total: self.mission_len().min(usize::from(u16::MAX)) as u16,
            mission_state: MissionState::MISSION_STATE_ACTIVE,
            ..Default::default()
        })
    }

    /// The progress through the stored mission, when the source's belongs to it.
    fn progress(&self) -> Option<super::state_source::MissionProgress> {
        let len = self.mission_len();
        self.source
            .mission_progress(self.sim_time_s())
            .filter(|p| self.progress_valid && usize::from(p.current_seq) < len)
    }

    /// Simulated seconds since the start.
    fn sim_time_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64() * self.config.speed_up
    }

    /// MISSION_ITEM_REACHED to every peer when the vehicle has reached a new item.
    fn report_reached(&mut self) -> Result<(), AdapterError> {
        let Some(seq) = self.progress().and_then(|p| p.reached_seq) else {
            return Ok(());
        };
        if self.last_reached == Some(seq) {
            return Ok(());
        }
        self.last_reached = Some(seq);
        let m = MavMessage::MISSION_ITEM_REACHED(MISSION_ITEM_REACHED_DATA { seq });
        for p in self.peers.clone() {
            self.send(&m, p)?;
        }
        Ok(())
    }

    /// Switches the vehicle to flying `items` from item `first` on, from where it is now
    /// (when the endpoint has a turning radius); whether it does.
    fn fly(&mut self, items: &[MissionItem], first: usize) -> bool {
        let Some(radius) = self.config.turn_radius_m else {
            return false;
        };
        let t = self.sim_time_s();
        let state = self.source.state_at(t);
        match MissionTrajectory::from_item(state, t, items, first, &self.config.frame, radius) {
            Ok(m) => {
                self.source = Box::new(m);
                self.last_reached = None;
                self.progress_valid = true;
                self.stats_mut().missions_flown += 1;
                true
            }
            Err(_) => {
                self.stats_mut().missions_not_flown += 1;
                false
            }
        }
    }

    /// Flies the stored mission from item `seq` on; whether the vehicle does (the item exists
    /// and the endpoint flies missions).
    fn jump(&mut self, seq: u16) -> bool {
        let items = self.mission.lock().unwrap_or_else(|e| e.into_inner()).clone();
        usize::from(seq) < items.len() && self.fly(&items, usize::from(seq))
    }

    /// MISSION_SET_CURRENT: the vehicle flies its mission from item `seq` and says so with
    /// MISSION_CURRENT; a sequence number beyond the mission, or an endpoint that does not
    /// fly missions, gets a STATUSTEXT warning and nothing changes (the mission protocol).
    fn set_current(&mut self, seq: u16, peer: Peer) -> Result<(), AdapterError> {
        let m = if self.jump(seq) {
            self.mission_current(seq)
        } else {
            let len = self.mission_len();
            let text = if usize::from(seq) < len {
                format!("mission item {seq} not flown: this vehicle flies its plan")
            } else {
                format!("no mission item {seq}: the mission has {len} items")
            };
            MavMessage::STATUSTEXT(STATUSTEXT_DATA {
                severity: MavSeverity::MAV_SEVERITY_WARNING,
                text: text.as_str().into(),
                ..Default::default()
            })
        };
        self.send(&m, peer)
    }

    fn broadcast_telemetry(&mut self) -> Result<(), AdapterError> {
        if self.peers.is_empty() {
            return Ok(());
        }
        let msgs = self.telemetry();
        for p in self.peers.clone() {
            for m in &msgs {
                self.send(m, p)?;
            }
            self.stats_mut().telemetry_sent += msgs.len() as u64;
        }
        Ok(())
    }

    /// GLOBAL_POSITION_INT, ATTITUDE, VFR_HUD and EXTENDED_SYS_STATE of the vehicle's state
    /// now. EXTENDED_SYS_STATE says the vehicle is in the air, which is where MAVSDK's in-air
    /// state comes from (pymavlink needs none of it).
    fn telemetry(&self) -> [MavMessage; 4] {
        let elapsed = self.started.elapsed();
        let t_s = elapsed.as_secs_f64() * self.config.speed_up;
        let time_boot_ms = u32::try_from(elapsed.as_millis()).unwrap_or(u32::MAX);
        let s = self.source.state_at(t_s);
        let (lat, lon) = self.config.frame.to_geodetic(s.east_m, s.north_m);
        let home_alt_m = self.config.frame.home().alt_m;
        // Compass heading: clockwise from north, [0, 360).
        let compass_deg = (90.0 - s.heading_rad.to_degrees()).rem_euclid(360.0);
        let (vn, ve) = (
            s.speed_mps * s.heading_rad.sin(),
            s.speed_mps * s.heading_rad.cos(),
        );
        let yaw = compass_deg.to_radians();
        [
            MavMessage::GLOBAL_POSITION_INT(GLOBAL_POSITION_INT_DATA {
                time_boot_ms,
                lat: (lat * 1e7).round() as i32,
                lon: (lon * 1e7).round() as i32,
                alt: ((home_alt_m + s.alt_m) * 1e3).round() as i32,
                relative_alt: (s.alt_m * 1e3).round() as i32,
                vx: (vn * 100.0).round() as i16,
                vy: (ve * 100.0).round() as i16,
                vz: 0,
                hdg: (compass_deg * 100.0).round() as u16 % 36_000,
            }),
            MavMessage::ATTITUDE(ATTITUDE_DATA {
                time_boot_ms,
                roll: s.bank_rad as f32,
                pitch: 0.0,
                yaw: (if yaw > std::f64::consts::PI {
                    yaw - std::f64::consts::TAU
                } else {
                    yaw
                }) as f32,
                rollspeed: 0.0,
                pitchspeed: 0.0,
                yawspeed: -s.turn_rate_rps as f32,
            }),
            MavMessage::VFR_HUD(VFR_HUD_DATA {
                airspeed: s.speed_mps as f32,
                groundspeed: s.speed_mps as f32,
                alt: (home_alt_m + s.alt_m) as f32,
                climb: 0.0,
                heading: compass_deg.round() as i16 % 360,
                throttle: 50,
            }),
            MavMessage::EXTENDED_SYS_STATE(EXTENDED_SYS_STATE_DATA {
                vtol_state: MavVtolState::MAV_VTOL_STATE_UNDEFINED,
                landed_state: MavLandedState::MAV_LANDED_STATE_IN_AIR,
            }),
        ]
    }

    /// Answers a COMMAND_LONG or COMMAND_INT: its COMMAND_ACK, then the message it asks for.
    fn answer_command(
        &mut self,
        cmd: ::mavlink::dialects::common::MavCmd,
        param1: f32,
        peer: Peer,
    ) -> Result<(), AdapterError> {
        use ::mavlink::dialects::common::{MavCmd, MavResult};
        use ::mavlink::Message;
        if cmd == MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT {
            // The command form of MISSION_SET_CURRENT: ACCEPTED and MISSION_CURRENT when the
            // vehicle flies from that item, DENIED otherwise.
            let seq = command::whole_number(param1, u32::from(u16::MAX)).map(|s| s as u16);
            let flown = seq.is_some_and(|s| self.jump(s));
            let result = if flown {
                MavResult::MAV_RESULT_ACCEPTED
            } else {
                MavResult::MAV_RESULT_DENIED
            };
            self.send(&command::ack(cmd, result, peer.target), peer)?;
            self.stats_mut().commands_acked += 1;
            return match seq.filter(|_| flown) {
                Some(s) => {
                    let m = self.mission_current(s);
                    self.send(&m, peer)
                }
                None => Ok(()),
            };
        }
        let (result, requested) = command::decide(cmd, param1);
        self.send(&command::ack(cmd, result, peer.target), peer)?;
        self.stats_mut().commands_acked += 1;
        let reply = match requested {
            None => return Ok(()),
            Some(Requested::Heartbeat) => self.heartbeat(),
            Some(Requested::Telemetry(id)) => {
                let Some(m) = self.telemetry().into_iter().find(|m| m.message_id() == id) else {
                    return Ok(());
                };
                m
            }
            Some(Requested::AutopilotVersion) => command::autopilot_version(self.config.system_id),
            Some(Requested::HomePosition) => {
                let time_usec = u64::try_from(self.started.elapsed().as_micros()).unwrap_or(u64::MAX);
                command::home_position(&self.config.frame.home(), time_usec)
            }
        };
        self.send(&reply, peer)
    }

    fn request(&mut self, seq: usize, peer: Peer) -> Result<(), AdapterError> {
        let m = MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
            seq: seq as u16,
            target_system: peer.target.0,
            target_component: peer.target.1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        });
        self.send(&m, peer)
    }

    fn ack(
        &mut self,
        result: MavMissionResult,
        mission_type: MavMissionType,
        peer: Peer,
    ) -> Result<(), AdapterError> {
        let m = MavMessage::MISSION_ACK(MISSION_ACK_DATA {
            target_system: peer.target.0,
            target_component: peer.target.1,
            mavtype: result,
            mission_type,
            opaque_id: 0,
        });
        self.send(&m, peer)
    }

    fn count(&mut self, n: usize, mission_type: MavMissionType, peer: Peer) -> Result<(), AdapterError> {
        let m = MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
            count: n as u16,
            target_system: peer.target.0,
            target_component: peer.target.1,
            mission_type,
            opaque_id: 0,
        });
        self.send(&m, peer)
    }

    fn check_timeouts(&mut self) -> Result<(), AdapterError> {
        let now = Instant::now();
        let timeout = self.config.resend_timeout;
        for action in self.upload.on_tick(now) {
            self.act(action, None)?;
        }
        if let Some(s) = &mut self.serving {
            if now >= s.deadline {
                if s.resends >= self.config.max_resends || s.requested_any {
                    // After the first request the peer drives the download; we only re-send
                    // MISSION_COUNT, so a stalled peer just ends the transfer.
                    self.serving = None;
                } else {
                    s.resends += 1;
                    s.deadline = now + timeout;
                    let peer = s.peer;
                    let n = self.mission_len();
                    self.count(n, MavMissionType::MAV_MISSION_TYPE_MISSION, peer)?;
                }
            }
        }
        Ok(())
    }

    fn mission_len(&self) -> usize {
        self.mission.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Records the peer; a new one gets our heartbeat at once, so it need not wait for the
    /// next 1 Hz tick to learn who we are.
    fn note_peer(
        &mut self,
        from: SocketAddr,
        version: MavlinkVersion,
        target: (u8, u8),
    ) -> Result<Peer, AdapterError> {
        let peer = Peer {
            addr: from,
            version,
            target,
        };
        if let Some(p) = self.peers.iter_mut().find(|p| p.addr == from) {
            *p = peer;
        } else {
            if self.peers.len() >= MAX_PEERS {
                self.peers.remove(0);
            }
            self.peers.push(peer);
            let hb = self.heartbeat();
            self.send(&hb, peer)?;
            self.stats_mut().heartbeats_sent += 1;
        }
        Ok(peer)
    }

    fn handle(&mut self, m: super::codec::Received, from: SocketAddr) -> Result<(), AdapterError> {
        use ::mavlink::Message;
        if let Some(t) = m.message.target_system_id() {
            if t != 0 && t != self.config.system_id {
                self.stats_mut().foreign_messages += 1;
                return Ok(());
            }
        }
        let peer = self.note_peer(from, m.version, (m.header.system_id as u8, m.header.component_id))?;
        let timeout = self.config.resend_timeout;
        match &m.message {
            MavMessage::MISSION_REQUEST_LIST(r) => {
                if r.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION {
                    let n = self.mission_len();
                    self.count(n, r.mission_type, peer)?;
                    self.serving = Some(Serving {
                        peer,
                        requested_any: false,
                        deadline: Instant::now() + timeout,
                        resends: 0,
                    });
                } else {
                    self.count(0, r.mission_type, peer)?;
                }
            }
            MavMessage::MISSION_REQUEST_INT(r)
                if r.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION =>
            {
                self.serve_item(usize::from(r.seq), true, peer)?;
            }
            MavMessage::MISSION_REQUEST(r) if r.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION => {
                self.serve_item(usize::from(r.seq), false, peer)?;
            }
            MavMessage::MISSION_ACK(a)
                if a.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION && self.serving.is_some() =>
            {
                self.serving = None;
                self.stats_mut().downloads_completed += 1;
            }
            MavMessage::MISSION_COUNT(c) => {
                self.start_upload(usize::from(c.count), c.mission_type, peer)?;
            }
            MavMessage::MISSION_ITEM_INT(_) | MavMessage::MISSION_ITEM(_) => {
                if let Some((seq, mt, item)) = from_wire(&m.message) {
                    if mt == MavMissionType::MAV_MISSION_TYPE_MISSION {
                        self.receive_item(usize::from(seq), item, peer)?;
                    }
                }
            }
            MavMessage::COMMAND_LONG(c) if self.for_us(c.target_component) => {
                self.answer_command(c.command, c.param1, peer)?;
            }
            MavMessage::COMMAND_INT(c) if self.for_us(c.target_component) => {
                self.answer_command(c.command, c.param1, peer)?;
            }
            MavMessage::PARAM_REQUEST_LIST(_)
            | MavMessage::PARAM_REQUEST_READ(_)
            | MavMessage::PARAM_SET(_)
                if m.message.target_component_id().is_none_or(|c| self.for_us(c)) =>
            {
                for v in self.config.params.answer(&m.message) {
                    self.send(&v, peer)?;
                    self.stats_mut().param_values_sent += 1;
                }
            }
            MavMessage::MISSION_SET_CURRENT(c) if self.for_us(c.target_component) => {
                self.set_current(c.seq, peer)?;
            }
            MavMessage::MISSION_CLEAR_ALL(c) => {
                if c.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION {
                    self.mission.lock().unwrap_or_else(|e| e.into_inner()).clear();
                    self.progress_valid = false;
                }
                self.ack(MavMissionResult::MAV_MISSION_ACCEPTED, c.mission_type, peer)?;
            }
            _ => {}
        }
        Ok(())
    }

    /// Whether a message for `component` is ours: our component id, or 0 (every component).
    fn for_us(&self, component: u8) -> bool {
        component == 0 || component == self.config.component_id
    }

    fn serve_item(&mut self, seq: usize, int: bool, peer: Peer) -> Result<(), AdapterError> {
        let item = self
            .mission
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(seq)
            .copied();
        let Some(item) = item else {
            return self.ack(
                MavMissionResult::MAV_MISSION_INVALID_SEQUENCE,
                MavMissionType::MAV_MISSION_TYPE_MISSION,
                peer,
            );
        };
        if let Some(s) = &mut self.serving {
            s.requested_any = true;
            s.deadline = Instant::now() + self.config.resend_timeout * (self.config.max_resends + 1);
        }
        let m = if int {
            to_item_int(&item, seq as u16, peer.target)
        } else {
            to_item_float(&item, seq as u16, peer.target)
        };
        self.send(&m, peer)
    }

    fn start_upload(
        &mut self,
        n: usize,
        mission_type: MavMissionType,
        peer: Peer,
    ) -> Result<(), AdapterError> {
        if mission_type != MavMissionType::MAV_MISSION_TYPE_MISSION {
            let r = if n == 0 {
                MavMissionResult::MAV_MISSION_ACCEPTED
            } else {
                MavMissionResult::MAV_MISSION_UNSUPPORTED
            };
            return self.ack(r, mission_type, peer);
        }
        let actions = self.upload.on_count(Instant::now(), peer.addr, n);
        for action in actions {
            self.act(action, Some(peer))?;
        }
        Ok(())
    }

    /// The peer at `addr`: `hint` when it is that one, else the one heard from there (the
    /// upload's peer may have been heard from again since).
    fn peer_at(&self, addr: SocketAddr, hint: Option<Peer>) -> Option<Peer> {
        hint.filter(|p| p.addr == addr)
            .or_else(|| self.peers.iter().find(|p| p.addr == addr).copied())
    }

    /// Does what the upload protocol asks.
    fn act(&mut self, action: ReceiverAction<SocketAddr>, hint: Option<Peer>) -> Result<(), AdapterError> {
        let mission = MavMissionType::MAV_MISSION_TYPE_MISSION;
        match action {
            ReceiverAction::Request { peer, seq } => match self.peer_at(peer, hint) {
                Some(p) => self.request(usize::from(seq), p),
                None => Ok(()),
            },
            ReceiverAction::Accept { peer, items } => {
                if !self.fly(&items, 0) {
                    // Stored but not flown: the source's progress is that of the old mission.
                    self.progress_valid = false;
                }
                *self.mission.lock().unwrap_or_else(|e| e.into_inner()) = items;
                self.stats_mut().uploads_accepted += 1;
                match self.peer_at(peer, hint) {
                    Some(p) => self.ack(MavMissionResult::MAV_MISSION_ACCEPTED, mission, p),
                    None => Ok(()),
                }
            }
            ReceiverAction::AckAgain { peer } => match self.peer_at(peer, hint) {
                Some(p) => self.ack(MavMissionResult::MAV_MISSION_ACCEPTED, mission, p),
                None => Ok(()),
            },
            ReceiverAction::Refuse { peer, result } => {
                self.stats_mut().uploads_refused += 1;
                match self.peer_at(peer, hint) {
                    Some(p) => self.ack(result, mission, p),
                    None => Ok(()),
                }
            }
            ReceiverAction::Abandoned { .. } => {
                self.stats_mut().uploads_abandoned += 1;
                Ok(())
            }
        }
    }

    fn receive_item(&mut self, seq: usize, item: MissionItem, peer: Peer) -> Result<(), AdapterError> {
        let actions = self.upload.on_item(Instant::now(), peer.addr, seq, item);
        for action in actions {
            self.act(action, Some(peer))?;
        }
        Ok(())
    }
}
