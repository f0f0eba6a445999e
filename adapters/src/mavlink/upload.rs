//! The mission upload protocol, ground-station side: MISSION_COUNT, then one MISSION_ITEM_INT
//! per MISSION_REQUEST_INT (or MISSION_REQUEST), until MISSION_ACK. A lost message is re-sent
//! after `retry_timeout`, at most `max_retries` times in a row; the whole upload is bounded by
//! `total_timeout`. <https://mavlink.io/en/services/mission.html>

use super::channel::MavChannel;
use super::mission_wire::to_item_int;
use super::transport::Link;
use crate::error::AdapterError;
use crate::mission::MissionItem;
use ::mavlink::dialects::common::{
    MavAutopilot, MavMessage, MavMissionResult, MavMissionType, MavModeFlag, MavState, MavType,
    HEARTBEAT_DATA, MISSION_COUNT_DATA,
};
use ::mavlink::MavlinkVersion;
use serde::Serialize;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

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
    /// Bound of the whole upload.
    pub total_timeout: Duration,
    /// Version of the frames we send.
    pub version: MavlinkVersion,
}

impl Default for UploadConfig {
    /// Target learnt from its heartbeat, component 1, 500 ms per answer (a radio link's
    /// round trip is 50-300 ms), 10 re-sends, 60 s in all, MAVLink 2.
    fn default() -> Self {
        UploadConfig {
            target_system: None,
            target_component: 1,
            retry_timeout: Duration::from_millis(500),
            max_retries: 10,
            total_timeout: Duration::from_secs(60),
            version: MavlinkVersion::V2,
        }
    }
}

/// How an upload ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum UploadOutcome {
    /// The vehicle acknowledged with MAV_MISSION_ACCEPTED.
    Accepted {
        /// Items uploaded.
        items: usize,
    },
    /// The vehicle acknowledged with another MAV_MISSION_RESULT.
    Refused {
        /// The result's name, e.g. `MAV_MISSION_NO_SPACE`.
        result: String,
    },
    /// No answer within the bounds.
    TimedOut {
        /// What we were waiting for.
        waiting_for: String,
    },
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
/// `udpin`).
///
/// # Errors
/// [`AdapterError::Io`] or [`AdapterError::Encode`] on a socket or encoding failure; a
/// refusal or a time-out is an [`UploadOutcome`], not an error.
pub fn upload_mission<L: Link>(
    channel: &mut MavChannel<L>,
    remote: Option<SocketAddr>,
    items: &[MissionItem],
    config: &UploadConfig,
) -> Result<UploadReport, AdapterError> {
    let start = Instant::now();
    let end = start + config.total_timeout;
    let count = u16::try_from(items.len())
        .map_err(|_| AdapterError::invalid("items", items.len(), "more than 65535 items"))?;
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
    // Bounded by the whole upload's time-out only: the vehicle's own heartbeat comes at 1 Hz,
    // slower than our re-sends.
    while remote.is_none() || target.is_none() {
        if let Some(r) = remote {
            channel.send(&gcs_heartbeat(), r, config.version)?;
        }
        let wait_end = (Instant::now() + config.retry_timeout).min(end);
        while let Some((m, from)) = channel.recv(wait_end.saturating_duration_since(Instant::now()))? {
            if let MavMessage::HEARTBEAT(h) = &m.message {
                if h.mavtype != MavType::MAV_TYPE_GCS {
                    remote.get_or_insert(from);
                    target.get_or_insert(m.header.system_id as u8);
                    break;
                }
            }
        }
        if Instant::now() >= end {
            return Ok(timed_out("the vehicle's HEARTBEAT", retries));
        }
    }
    let (Some(remote), Some(target)) = (remote, target) else {
        return Ok(timed_out("the vehicle's HEARTBEAT", retries));
    };
    let target_pair = (target, config.target_component);

    let mut last = MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
        count,
        target_system: target,
        target_component: config.target_component,
        mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        opaque_id: 0,
    });
    let mut waiting_for = "MISSION_REQUEST_INT for item 0".to_string();
    let mut misses = 0;
    channel.send(&last, remote, config.version)?;
    let mut wait_end = Instant::now() + config.retry_timeout;
    loop {
        let now = Instant::now();
        if now >= end {
            return Ok(timed_out(&waiting_for, retries));
        }
        let got = channel.recv(wait_end.min(end).saturating_duration_since(now))?;
        let Some((m, _from)) = got else {
            if Instant::now() >= wait_end {
                misses += 1;
                if misses > config.max_retries {
                    return Ok(timed_out(&waiting_for, retries));
                }
                retries += 1;
                channel.send(&last, remote, config.version)?;
                wait_end = Instant::now() + config.retry_timeout;
            }
            continue;
        };
        if m.header.system_id != u32::from(target) {
            continue;
        }
        let requested = match &m.message {
            MavMessage::MISSION_REQUEST_INT(r)
                if r.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION =>
            {
                Some(r.seq)
            }
            MavMessage::MISSION_REQUEST(r) if r.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION => {
                Some(r.seq)
            }
            MavMessage::MISSION_ACK(a) if a.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION => {
                let outcome = if a.mavtype == MavMissionResult::MAV_MISSION_ACCEPTED {
                    UploadOutcome::Accepted { items: items.len() }
                } else {
                    UploadOutcome::Refused {
                        result: format!("{:?}", a.mavtype),
                    }
                };
                return Ok(report(outcome, retries));
            }
            _ => None,
        };
        if let Some(seq) = requested {
            if let Some(item) = items.get(usize::from(seq)) {
                last = to_item_int(item, seq, target_pair);
                channel.send(&last, remote, config.version)?;
                misses = 0;
                wait_end = Instant::now() + config.retry_timeout;
                waiting_for = if usize::from(seq) + 1 == items.len() {
                    "MISSION_ACK".to_string()
                } else {
                    format!("MISSION_REQUEST_INT for item {}", seq + 1)
                };
            }
        }
    }
}
