//! A mission as CSV, one row per item (home excluded), for spreadsheets and scripts.

use super::Mission;
use crate::error::AdapterError;
use serde::Serialize;

#[derive(Serialize)]
struct Row<'a> {
    seq: usize,
    command: u16,
    command_name: String,
    frame: u8,
    current: u8,
    autocontinue: u8,
    param1: f32,
    param2: f32,
    param3: f32,
    param4: f32,
    lat_deg: f64,
    lon_deg: f64,
    alt_m: f32,
    vehicle_id: &'a str,
}

/// The mission as CSV text with a header row.
///
/// # Errors
/// [`AdapterError::Io`] when the CSV writer fails (it writes to memory, so only on a bug).
pub fn to_csv(mission: &Mission) -> Result<String, AdapterError> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    for (seq, it) in mission.items.iter().enumerate() {
        w.serialize(Row {
            seq,
            command: it.command_id(),
            command_name: format!("{:?}", it.command),
            frame: it.frame_id(),
            current: u8::from(it.current),
            autocontinue: u8::from(it.autocontinue),
            param1: it.params[0],
            param2: it.params[1],
            param3: it.params[2],
            param4: it.params[3],
            lat_deg: it.lat_deg,
            lon_deg: it.lon_deg,
            alt_m: it.alt_m,
            vehicle_id: &mission.vehicle_id,
        })
        .map_err(|e| AdapterError::io("writing CSV", std::io::Error::other(e)))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| AdapterError::io("writing CSV", std::io::Error::other(e.to_string())))?;
    String::from_utf8(bytes).map_err(|e| AdapterError::io("writing CSV", std::io::Error::other(e)))
}
