//! The mission upload protocol, ground-station side: MISSION_COUNT, then one MISSION_ITEM_INT
//! per MISSION_REQUEST_INT (or MISSION_REQUEST), until MISSION_ACK. The rules (whose messages
//! count, when an ACCEPTED counts) are [`super::mission_protocol::UploadSender`]'s; this module
//! owns the socket and the clock. A lost message is re-sent after `retry_timeout`, at most
//! `max_retries` times in a row; a vehicle that never sends a HEARTBEAT is given up after
//! `connect_timeout`; the whole upload is bounded by `total_timeout`.
//! <https://mavlink.io/en/services/mission.html>

use super::channel::MavChannel;
pub use super::mission_protocol::UploadOutcome;
use super::mission_protocol::{SenderStep, UploadSender, MAX_MISSION_ITEMS};
use super::transport::Link;
use crate::error::AdapterError;
use crate::mission::MissionItem;
use ::mavlink::dialects::common::{MavAutopilot, MavMessage, MavModeFlag, MavState, MavType, HEARTBEAT_DATA};
use ::mavlink::MavlinkVersion;
use serde::Serialize;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// Longest wait for one answer, seconds: a minute is beyond any radio link's round trip
/// (50-300 ms; satellite links a few seconds) and keeps a re-send loop responsive.
pub const MAX_RETRY_TIMEOUT_S: f64 = 60.0;

/// Longest whole upload, seconds: a day. The largest mission (65,535 items) at a slow link's
/// 300 ms per item takes 5.5 hours; a bound keeps every deadline a representable instant.
pub const MAX_TOTAL_TIMEOUT_S: f64 = 86_400.0;

/// A time-out setting in seconds as a [`Duration`]: finite, positive and at most `max_s`.
///
/// # Errors
/// [`AdapterError::InvalidParameter`] naming `field` and the value otherwise (a NaN, an
/// infinity, `1e20`, zero or a negative number).
pub fn timeout_of_s(field: &str, value_s: f64, max_s: f64) -> Result<Duration, AdapterError> {
    if !(value_s.is_finite() && value_s > 0.0 && value_s <= max_s) {
        return Err(AdapterError::invalid(
            field,
            value_s,
            format!("must be a finite number of seconds in (0, {max_s}]"),
        ));
    }
    Ok(Duration::from_secs_f64(value_s))
}

/// Settings of an upload.
#[derive(Debug, Clone, PartialEq)]
pub struct UploadConfig {
    /// The vehicle's system id; `None` learns it from the first HEARTBEAT heard.
    pub target_system: Option<u8>,
    /// The vehicle's component id (1: the autopilot).
    pub target_component: u8,
    /// Wait for an answer before re-sending, per message.
    pub retry_timeout: Duration,
    /// Re-sends of one message before giving up.
    pub max_retries: u32,
    /// Give up when the vehicle has sent no HEARTBEAT within this (only when its address or
    /// system id is to be learnt from it).
    pub connect_timeout: Duration,
    /// Bound of the whole upload.
    pub total_timeout: Duration,
    /// Version of the frames we send.
    pub version: MavlinkVersion,
}

impl Default for UploadConfig {
    /// Target learnt from its heartbeat, component 1, 500 ms per answer (a radio link's
    /// round trip is 50-300 ms), 10 re-sends, 10 s for the first heartbeat (ten of a vehicle's
    /// 1 Hz heartbeats), 60 s in all, MAVLink 2.
    fn default() -> Self {
        UploadConfig {
            target_system: None,
            target_component: 1,
            retry_timeout: Duration::from_millis(500),
            max_retries: 10,
            connect_timeout: Duration::from_secs(10),
            total_timeout: Duration::from_secs(60),
            version: MavlinkVersion::V2,
        }
    }
}

impl UploadConfig {
    /// Checks the time-outs: each positive, the retry one at most [`MAX_RETRY_TIMEOUT_S`], the
    /// others at most [`MAX_TOTAL_TIMEOUT_S`].
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming the first bad time-out.
    pub fn validate(&self) -> Result<(), AdapterError> {
        for (field, d, max_s) in [
            ("retry_timeout", self.retry_timeout, MAX_RETRY_TIMEOUT_S),
            ("connect_timeout", self.connect_timeout, MAX_TOTAL_TIMEOUT_S),
            ("total_timeout", self.total_timeout, MAX_TOTAL_TIMEOUT_S),
        ] {
            timeout_of_s(field, d.as_secs_f64(), max_s)?;
        }
        Ok(())
    }
}

/// An upload's outcome with its figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UploadReport {
    /// The outcome.
    #[serde(flatten)]
    pub outcome: UploadOutcome,
    /// Messages re-sent after a time-out.
    pub retries: u32,
    /// Wall time, seconds.
    pub elapsed_s: f64,
}

fn gcs_heartbeat() -> MavMessage {
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        custom_mode: 0,
        mavtype: MavType::MAV_TYPE_GCS,
        autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
        base_mode: MavModeFlag::empty(),
        system_status: MavState::MAV_STATE_ACTIVE,
        mavlink_version: 3,
    })
}

/// Uploads `items` to the vehicle at `remote` (`None`: the first peer that speaks, as on
/// `udpin`). Only the target system and component are listened to, and their MAV_MISSION_ACCEPTED
/// counts only once the last item was requested ([`UploadSender`]).
///
/// # Errors
/// [`AdapterError::InvalidParameter`] for more than 65,535 items or a time-out out of its
/// bounds ([`UploadConfig::validate`]); [`AdapterError::Io`] or [`AdapterError::Encode`] on a
/// socket or encoding failure. A refusal or a time-out is an [`UploadOutcome`], not an error.
pub fn upload_mission<L: Link>(
    channel: &mut MavChannel<L>,
    remote: Option<SocketAddr>,
    items: &[MissionItem],
    config: &UploadConfig,
) -> Result<UploadReport, AdapterError> {
    config.validate()?;
    if items.len() > MAX_MISSION_ITEMS {
        return Err(AdapterError::invalid(
            "items",
            items.len(),
            format!("more than {MAX_MISSION_ITEMS} items (MISSION_COUNT is 16 bits)"),
        ));
    }
    let start = Instant::now();
    let end = start + config.total_timeout;
    let mut retries = 0;
    let report = |outcome, retries| UploadReport {
        outcome,
        retries,
        elapsed_s: start.elapsed().as_secs_f64(),
    };
    let timed_out = |what: &str, retries| {
        report(
            UploadOutcome::TimedOut {
                waiting_for: what.to_string(),
            },
            retries,
        )
    };

    // Find the vehicle: speak first (a udpin endpoint waits for that), learn its id.
    let mut remote = remote;
    let mut target = config.target_system;
    // Bounded by the connect time-out: the vehicle's own heartbeat comes at 1 Hz, slower than
    // our re-sends, so each wait is one retry time-out and the loop ends at the bound.
    let connect_end = (start + config.connect_timeout).min(end);
    while remote.is_none() || target.is_none() {
        if let Some(r) = remote {
            channel.send(&gcs_heartbeat(), r, config.version)?;
        }
        let wait_end = (Instant::now() + config.retry_timeout).min(connect_end);
        while let Some((m, from)) = channel.recv(wait_end.saturating_duration_since(Instant::now()))? {
            if let MavMessage::HEARTBEAT(h) = &m.message {
                if h.mavtype != MavType::MAV_TYPE_GCS {
                    remote.get_or_insert(from);
                    target.get_or_insert(m.header.system_id as u8);
                    break;
                }
            }
        }
        if (remote.is_none() || target.is_none()) && Instant::now() >= connect_end {
            return Ok(timed_out("the vehicle's HEARTBEAT", retries));
        }
    }
    let (Some(remote), Some(target)) = (remote, target) else {
        return Ok(timed_out("the vehicle's HEARTBEAT", retries));
    };
    let mut sender = UploadSender::new(items, (target, config.target_component), channel.system_id())?;
    let mut misses = 0;
    channel.send(sender.last(), remote, config.version)?;
    let mut wait_end = Instant::now() + config.retry_timeout;
    loop {
        let now = Instant::now();
        if now >= end {
            return Ok(timed_out(&sender.waiting_for(), retries));
        }
        let got = channel.recv(wait_end.min(end).saturating_duration_since(now))?;
        let Some((m, _from)) = got else {
            if Instant::now() >= wait_end {
                misses += 1;
                if misses > config.max_retries {
                    return Ok(timed_out(&sender.waiting_for(), retries));
                }
                retries += 1;
                channel.send(sender.last(), remote, config.version)?;
                wait_end = Instant::now() + config.retry_timeout;
            }
            continue;
        };
        let Ok(system) = u8::try_from(m.header.system_id) else {
            continue;
        };
        let from = (system, m.header.component_id);
        match sender.on_message(from, &m.message) {
            SenderStep::Send(item) => {
                channel.send(&item, remote, config.version)?;
                misses = 0;
                wait_end = Instant::now() + config.retry_timeout;
            }
            SenderStep::Finished(outcome) => return Ok(report(outcome, retries)),
            SenderStep::Ignored => {}
        }
    }
}
