//! GeoJSON (RFC 7946) of a whole plan: per vehicle its planned path (its ground track, for a
//! plan made for a wind) as a `LineString` with the
//! plan's figures as properties, and its mission's positioned items as `Point`s. Coordinates
//! are `[longitude, latitude]`, as the RFC orders them.

use super::Mission;
use crate::geodesy::LocalFrame;
use reform_core::plan::Plan;
use serde_json::{json, Value};

/// Most vertices of one path's `LineString`: 10,000, a vertex every 10 m of a 100 km path
/// (far below what a map shows); a longer path gets a wider spacing instead of more memory.
pub const MAX_PATH_VERTICES: usize = 10_000;

/// One `FeatureCollection` for all vehicles. `sample_step_m` is the spacing of the path's
/// vertices along its arc length (widened when a path would get more than
/// [`MAX_PATH_VERTICES`]); `missions` are those of `plan`'s vehicles in order.
pub fn plan_geojson(plan: &Plan, missions: &[Mission], frame: &LocalFrame, sample_step_m: f64) -> Value {
    let mut features = Vec::new();
    for (v, m) in plan.vehicles.iter().zip(missions) {
        let len = v.path.length();
        let n = if sample_step_m > 0.0 && len.is_finite() {
            (len / sample_step_m).ceil().clamp(1.0, MAX_PATH_VERTICES as f64) as usize
        } else {
            1
        };
        let coords: Vec<Value> = (0..=n)
            .map(|k| {
                // Over the ground at the planned time (the air-frame path plus the drift of a
                // plan made for a wind, docs/model.md (23)).
                let s = len * k as f64 / n as f64;
                let p = plan
                    .wind()
                    .ground_pose(v.path.pose_at(s), super::time_at_arc_length(v, s));
                let (lat, lon) = frame.to_geodetic(p.x, p.y);
                json!([lon, lat])
            })
            .collect();
        features.push(json!({
            "type": "Feature",
            "geometry": {"type": "LineString", "coordinates": coords},
            "properties": {
                "kind": "path",
                "vehicle_id": v.id,
                "slot": v.slot,
                "word": v.path.shape(),
                "radius_m": v.path.min_radius_m(),
                "length_m": v.length_m(),
                "speed_mps": v.speed_mps,
                "formation_time_s": plan.formation_time_s,
            },
        }));
        for (seq, it) in m.items.iter().enumerate().filter(|(_, it)| it.has_position()) {
            features.push(json!({
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [it.lon_deg, it.lat_deg]},
                "properties": {
                    "kind": "mission_item",
                    "vehicle_id": v.id,
                    "seq": seq,
                    "command": it.command_id(),
                    "command_name": format!("{:?}", it.command),
                    "alt_m": it.alt_m,
                    "params": it.params,
                },
            }));
        }
    }
    json!({"type": "FeatureCollection", "features": features})
}
