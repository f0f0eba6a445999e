//! QGroundControl's `.plan` JSON (file version 1, mission version 2): mission items as
//! `SimpleItem`s with `command`, `frame`, `params` (7: param1-4, lat, lon, alt) and
//! `plannedHomePosition`; empty geofence and rally points.

use super::{Mission, MissionItem};
use crate::error::AdapterError;
use crate::geodesy::GeoPoint;
use serde_json::{json, Value};

const FORMAT: &str = "QGC .plan";

/// MAV_AUTOPILOT_GENERIC: the plan is not tied to PX4 or ArduPilot.
const FIRMWARE_GENERIC: u32 = 0;
/// MAV_TYPE_FIXED_WING.
const VEHICLE_FIXED_WING: u32 = 1;

/// An `f32` as the `f64` its shortest decimal text denotes (19.999828, not
/// 19.999828338623047): the same `f32` when read back, and readable in the file.
fn short(v: f32) -> f64 {
    v.to_string().parse().unwrap_or(f64::from(v))
}

/// The mission as `.plan` JSON; `cruise_speed_mps` fills the plan's `cruiseSpeed`.
pub fn to_qgc_plan(mission: &Mission, cruise_speed_mps: f64) -> Value {
    let items: Vec<Value> = mission
        .items
        .iter()
        .enumerate()
        .map(|(k, it)| {
            let [p1, p2, p3, p4] = it.params;
            json!({
                "type": "SimpleItem",
                "autoContinue": it.autocontinue,
                "command": it.command_id(),
                "doJumpId": k + 1,
                "frame": it.frame_id(),
                "params": [short(p1), short(p2), short(p3), short(p4), it.lat_deg, it.lon_deg, short(it.alt_m)],
                "Altitude": short(it.alt_m),
                "AltitudeMode": 1,
                "AMSLAltAboveTerrain": null,
            })
        })
        .collect();
    json!({
        "fileType": "Plan",
        "groundStation": "reform",
        "version": 1,
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "rallyPoints": {"points": [], "version": 2},
        "mission": {
            "version": 2,
            "firmwareType": FIRMWARE_GENERIC,
            "vehicleType": VEHICLE_FIXED_WING,
            "cruiseSpeed": cruise_speed_mps,
            "hoverSpeed": 0,
            "plannedHomePosition": [mission.home.lat_deg, mission.home.lon_deg, mission.home.alt_m],
            "items": items,
        },
    })
}

fn err(reason: impl Into<String>) -> AdapterError {
    AdapterError::Parse {
        format: FORMAT,
        line: 0,
        reason: reason.into(),
    }
}

fn number(v: &Value, what: &str) -> Result<f64, AdapterError> {
    match v {
        Value::Null => Ok(f64::NAN),
        _ => v
            .as_f64()
            .ok_or_else(|| err(format!("{what} is not a number: {v}"))),
    }
}

/// Parses `.plan` JSON text into the home point and the mission items.
///
/// # Errors
/// [`AdapterError::Parse`] when the text is not JSON, a field is missing or of the wrong kind,
/// an item is not a `SimpleItem` (complex items such as surveys are not read), or a command or
/// frame is not one the common dialect defines.
pub fn parse_qgc_plan(text: &str) -> Result<(GeoPoint, Vec<MissionItem>), AdapterError> {
    let v: Value = serde_json::from_str(text).map_err(|e| err(e.to_string()))?;
    let mission = v.get("mission").ok_or_else(|| err("no \"mission\""))?;
    let home = mission
        .get("plannedHomePosition")
        .and_then(Value::as_array)
        .filter(|a| a.len() == 3)
        .ok_or_else(|| err("\"plannedHomePosition\" is not [lat, lon, alt]"))?;
    let home = GeoPoint::new(
        number(&home[0], "home latitude")?,
        number(&home[1], "home longitude")?,
        number(&home[2], "home altitude")?,
        "plannedHomePosition",
    )
    .map_err(|e| err(e.to_string()))?;
    let items = mission
        .get("items")
        .and_then(Value::as_array)
        .ok_or_else(|| err("no \"items\" array"))?;
    let mut out = Vec::with_capacity(items.len());
    for (k, it) in items.iter().enumerate() {
        if it.get("type").and_then(Value::as_str) != Some("SimpleItem") {
            return Err(err(format!("item {k} is not a SimpleItem")));
        }
        let int = |name: &str| {
            it.get(name)
                .and_then(Value::as_u64)
                .ok_or_else(|| err(format!("item {k}: no integer \"{name}\"")))
        };
        let command = int("command")? as u32;
        let frame = int("frame")? as u32;
        let params = it
            .get("params")
            .and_then(Value::as_array)
            .filter(|a| a.len() == 7)
            .ok_or_else(|| err(format!("item {k}: \"params\" is not 7 numbers")))?;
        let mut p = [0.0_f32; 4];
        for (j, slot) in p.iter_mut().enumerate() {
            *slot = number(&params[j], "param")? as f32;
        }
        let lat = number(&params[4], "latitude")?;
        let lon = number(&params[5], "longitude")?;
        let alt = number(&params[6], "altitude")? as f32;
        let mut item = MissionItem::from_ids(command, frame, p, (lat, lon, alt))
            .map_err(|e| err(format!("item {k}: {e}")))?;
        item.autocontinue = it.get("autoContinue").and_then(Value::as_bool).unwrap_or(true);
        item.current = k == 0;
        out.push(item);
    }
    Ok((home, out))
}
