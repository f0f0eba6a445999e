//! Live MAVLink (common dialect, the `mavlink` crate for every byte on the wire): datagram
//! codec, UDP transports (with a seeded lossy wrapper for tests), the mission upload protocol as
//! socket-free state machines ([`mission_protocol`]) and its client ([`upload`]),
//! and simulated vehicles as MAVLink endpoints that a ground station can watch.
//!
//! Each vehicle endpoint owns its own UDP socket and answers every peer at the address it
//! spoke from, in the MAVLink version it spoke (v1 peers such as pymavlink's default get v1
//! frames). Every wait is bounded by a configured timeout.

pub mod address;
pub mod channel;
pub mod codec;
// REQUEST_AUTOPILOT_CAPABILITIES and GET_HOME_POSITION are superseded by REQUEST_MESSAGE but
// still sent by ground stations, which a vehicle must answer.
#[allow(deprecated)]
pub mod command;
// MISSION_REQUEST and MISSION_ITEM are deprecated (2020) but still sent by older peers, which
// the endpoint and the upload client must understand.
#[allow(deprecated)]
pub mod endpoint;
// MISSION_REQUEST is deprecated (2020) but still sent by older peers.
#[allow(deprecated)]
pub mod mission_protocol;
#[allow(deprecated)]
pub mod mission_wire;
// The `_INT` frames are superseded (2024) but older ground stations still send them.
#[allow(deprecated)]
pub mod mission_trajectory;
pub mod params;
pub mod sim_source;
pub mod state_source;
pub mod transport;
#[allow(deprecated)]
pub mod upload;

pub use ::mavlink::dialects::common::MavMessage;
pub use ::mavlink::MavlinkVersion;
