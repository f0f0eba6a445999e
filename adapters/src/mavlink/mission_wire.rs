//! Mission items on the wire: MISSION_ITEM_INT (latitude and longitude as degrees x 1e7) and
//! the older float MISSION_ITEM, which some peers still request.

use crate::mission::MissionItem;
use ::mavlink::dialects::common::{MavMessage, MavMissionType, MISSION_ITEM_DATA, MISSION_ITEM_INT_DATA};

/// Degrees to MISSION_ITEM_INT's integer units.
pub const DEG_E7: f64 = 1e7;

/// The fields MISSION_ITEM_INT and MISSION_ITEM share, written from `$item`: the two
/// generated message types differ only in the type of `x` and `y`.
macro_rules! wire_item {
    ($variant:ident, $data:ident, $item:expr, $seq:expr, $target:expr, $x:expr, $y:expr) => {
        MavMessage::$variant($data {
            param1: $item.params[0],
            param2: $item.params[1],
            param3: $item.params[2],
            param4: $item.params[3],
            x: $x,
            y: $y,
            z: $item.alt_m,
            seq: $seq,
            command: $item.command,
            target_system: $target.0,
            target_component: $target.1,
            frame: $item.frame,
            current: u8::from($item.current),
            autocontinue: u8::from($item.autocontinue),
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        })
    };
}

/// The item a MISSION_ITEM_INT or MISSION_ITEM message `$d` carries, its position in degrees
/// given as `$lat`, `$lon`.
macro_rules! item_of_wire {
    ($d:expr, $lat:expr, $lon:expr) => {
        Some((
            $d.seq,
            $d.mission_type,
            MissionItem {
                command: $d.command,
                frame: $d.frame,
                current: $d.current != 0,
                autocontinue: $d.autocontinue != 0,
                params: [$d.param1, $d.param2, $d.param3, $d.param4],
                lat_deg: $lat,
                lon_deg: $lon,
                alt_m: $d.z,
            },
        ))
    };
}

/// The MISSION_ITEM_INT carrying `item` as number `seq`.
pub fn to_item_int(item: &MissionItem, seq: u16, target: (u8, u8)) -> MavMessage {
    let (x, y) = (
        (item.lat_deg * DEG_E7).round() as i32,
        (item.lon_deg * DEG_E7).round() as i32,
    );
    wire_item!(MISSION_ITEM_INT, MISSION_ITEM_INT_DATA, item, seq, target, x, y)
}

/// The float MISSION_ITEM carrying `item` as number `seq`.
pub fn to_item_float(item: &MissionItem, seq: u16, target: (u8, u8)) -> MavMessage {
    let (x, y) = (item.lat_deg as f32, item.lon_deg as f32);
    wire_item!(MISSION_ITEM, MISSION_ITEM_DATA, item, seq, target, x, y)
}

/// The item a MISSION_ITEM_INT or MISSION_ITEM carries, with its sequence number and mission
/// type; `None` for other messages.
pub fn from_wire(message: &MavMessage) -> Option<(u16, MavMissionType, MissionItem)> {
    match message {
        MavMessage::MISSION_ITEM_INT(d) => {
            item_of_wire!(d, f64::from(d.x) / DEG_E7, f64::from(d.y) / DEG_E7)
        }
        MavMessage::MISSION_ITEM(d) => item_of_wire!(d, f64::from(d.x), f64::from(d.y)),
        _ => None,
    }
}
