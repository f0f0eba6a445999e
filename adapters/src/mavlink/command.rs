//! The command protocol of a served vehicle (the MAVLink command microservice): every
//! COMMAND_LONG or COMMAND_INT addressed to it gets a COMMAND_ACK, so a ground station never
//! waits out its retries on a silent vehicle.
//!
//! A simulated vehicle flies its plan, so it accepts only the commands that ask it for
//! information, and answers them with the message asked for after the acknowledgement:
//!
//! - `MAV_CMD_REQUEST_MESSAGE` (param 1: a message id) for HEARTBEAT, ATTITUDE,
//!   GLOBAL_POSITION_INT, VFR_HUD, AUTOPILOT_VERSION and HOME_POSITION; other ids are
//!   `MAV_RESULT_DENIED` (the command is understood, its parameter is not served);
//! - `MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES` (param 1 = 1): AUTOPILOT_VERSION;
//! - `MAV_CMD_GET_HOME_POSITION`: HOME_POSITION.
//!
//! `MAV_CMD_DO_SET_MISSION_CURRENT` is answered by the endpoint, which holds the mission
//! ([`super::endpoint`]); every other command is `MAV_RESULT_UNSUPPORTED`. A command re-sent with a higher
//! `confirmation` is answered again in the same way.

use crate::geodesy::GeoPoint;
use ::mavlink::dialects::common::{
    MavCmd, MavMessage, MavProtocolCapability, MavResult, AUTOPILOT_VERSION_DATA, COMMAND_ACK_DATA,
    HOME_POSITION_DATA,
};

/// A message that a command asks the vehicle to send, by its MAVLink message id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Requested {
    /// HEARTBEAT (id 0).
    Heartbeat,
    /// ATTITUDE (30), GLOBAL_POSITION_INT (33), VFR_HUD (74) or EXTENDED_SYS_STATE (245): one of the telemetry
    /// messages, by id.
    Telemetry(u32),
    /// AUTOPILOT_VERSION (148).
    AutopilotVersion,
    /// HOME_POSITION (242).
    HomePosition,
}

impl Requested {
    /// The message that `REQUEST_MESSAGE` asks for by `id`, if a served vehicle has it.
    pub fn from_message_id(id: u32) -> Option<Requested> {
        match id {
            0 => Some(Requested::Heartbeat),
            30 | 33 | 74 | 245 => Some(Requested::Telemetry(id)),
            148 => Some(Requested::AutopilotVersion),
            242 => Some(Requested::HomePosition),
            _ => None,
        }
    }
}

/// A command parameter that must be a whole number in `[0, max]` (a message id, a mission
/// item): `None` for anything else, NaN and infinities included.
pub fn whole_number(param: f32, max: u32) -> Option<u32> {
    (param.is_finite() && param >= 0.0 && param.fract() == 0.0 && f64::from(param) <= f64::from(max))
        .then_some(param as u32)
}

/// The result of `command` with first parameter `param1`, and the message to send after
/// the acknowledgement.
pub fn decide(command: MavCmd, param1: f32) -> (MavResult, Option<Requested>) {
    match command {
        MavCmd::MAV_CMD_REQUEST_MESSAGE => {
            // A message id is a whole number below 2^24; anything else names no message.
            let id = whole_number(param1, 16_777_215).and_then(Requested::from_message_id);
            match id {
                Some(r) => (MavResult::MAV_RESULT_ACCEPTED, Some(r)),
                None => (MavResult::MAV_RESULT_DENIED, None),
            }
        }
        MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES if param1 == 1.0 => {
            (MavResult::MAV_RESULT_ACCEPTED, Some(Requested::AutopilotVersion))
        }
        MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES => (MavResult::MAV_RESULT_DENIED, None),
        MavCmd::MAV_CMD_GET_HOME_POSITION => (MavResult::MAV_RESULT_ACCEPTED, Some(Requested::HomePosition)),
        _ => (MavResult::MAV_RESULT_UNSUPPORTED, None),
    }
}

/// The COMMAND_ACK of `command` for the sender `target` (system, component).
pub fn ack(command: MavCmd, result: MavResult, target: (u8, u8)) -> MavMessage {
    MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
        command,
        result,
        progress: 0,
        result_param2: 0,
        target_system: target.0,
        target_component: target.1,
    })
}

/// AUTOPILOT_VERSION of a served vehicle: what it speaks (MAVLink 2, missions as float and
/// int items, COMMAND_INT), reform's version as the flight software version (major, minor,
/// patch, and `FIRMWARE_VERSION_TYPE_DEV` in the low byte), and the system id as its uid.
pub fn autopilot_version(system_id: u8) -> MavMessage {
    let part = |s: &str| s.parse::<u32>().unwrap_or(0) & 0xff;
    let version = part(env!("CARGO_PKG_VERSION_MAJOR")) << 24
        | part(env!("CARGO_PKG_VERSION_MINOR")) << 16
        | part(env!("CARGO_PKG_VERSION_PATCH")) << 8;
    MavMessage::AUTOPILOT_VERSION(AUTOPILOT_VERSION_DATA {
        capabilities: MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MISSION_INT
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_COMMAND_INT
            | MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MAVLINK2,
        uid: u64::from(system_id),
        flight_sw_version: version,
        ..Default::default()
    })
}

/// HOME_POSITION: the home point, which is the origin of the vehicle's local frame (so the
/// local position is zero), with the identity attitude quaternion.
pub fn home_position(home: &GeoPoint, time_usec: u64) -> MavMessage {
    MavMessage::HOME_POSITION(HOME_POSITION_DATA {
        latitude: (home.lat_deg * 1e7).round() as i32,
        longitude: (home.lon_deg * 1e7).round() as i32,
        altitude: (home.alt_m * 1e3).round() as i32,
        q: [1.0, 0.0, 0.0, 0.0],
        time_usec,
        ..Default::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn information_requests_are_accepted_with_their_message() {
        let req = MavCmd::MAV_CMD_REQUEST_MESSAGE;
        assert_eq!(
            decide(req, 148.0),
            (MavResult::MAV_RESULT_ACCEPTED, Some(Requested::AutopilotVersion))
        );
        assert_eq!(
            decide(req, 33.0),
            (MavResult::MAV_RESULT_ACCEPTED, Some(Requested::Telemetry(33)))
        );
        assert_eq!(
            decide(req, 0.0),
            (MavResult::MAV_RESULT_ACCEPTED, Some(Requested::Heartbeat))
        );
        assert_eq!(
            decide(MavCmd::MAV_CMD_GET_HOME_POSITION, 0.0),
            (MavResult::MAV_RESULT_ACCEPTED, Some(Requested::HomePosition))
        );
        assert_eq!(
            decide(MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1.0),
            (MavResult::MAV_RESULT_ACCEPTED, Some(Requested::AutopilotVersion))
        );
    }

    #[test]
    fn unknown_messages_are_denied_and_other_commands_unsupported() {
        let req = MavCmd::MAV_CMD_REQUEST_MESSAGE;
        for id in [147.0, 33.5, -1.0, f32::NAN, 1e30] {
            assert_eq!(decide(req, id), (MavResult::MAV_RESULT_DENIED, None), "{id}");
        }
        assert_eq!(
            decide(MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 0.0),
            (MavResult::MAV_RESULT_DENIED, None)
        );
        for c in [
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            MavCmd::MAV_CMD_NAV_RETURN_TO_LAUNCH,
            MavCmd::MAV_CMD_DO_SET_MODE,
        ] {
            assert_eq!(decide(c, 1.0), (MavResult::MAV_RESULT_UNSUPPORTED, None), "{c:?}");
        }
    }

    #[test]
    fn the_version_carries_the_crate_version_and_the_system_id() {
        let MavMessage::AUTOPILOT_VERSION(v) = autopilot_version(7) else {
            panic!()
        };
        assert_eq!(v.uid, 7);
        let major: u32 = env!("CARGO_PKG_VERSION_MAJOR").parse().unwrap();
        let minor: u32 = env!("CARGO_PKG_VERSION_MINOR").parse().unwrap();
        assert_eq!(v.flight_sw_version >> 24, major);
        assert_eq!((v.flight_sw_version >> 16) & 0xff, minor);
        assert!(v
            .capabilities
            .contains(MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MAVLINK2));
    }
}
