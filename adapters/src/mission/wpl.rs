//! QGC WPL 110: the tab-separated waypoint text of QGroundControl's old format, read by
//! Mission Planner, MAVProxy (`wp load`) and pymavlink's `mavwp.MAVWPLoader`.
//!
//! Line 1 is `QGC WPL 110`; each next line is
//! `INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE`. Line index 0 is the home
//! point (frame 0, global, altitude above mean sea level), then the mission items.

use super::{Mission, MissionItem};
use crate::error::AdapterError;
use crate::geodesy::GeoPoint;
use std::fmt::Write;

/// The header line.
pub const WPL_HEADER: &str = "QGC WPL 110";

const FORMAT: &str = "QGC WPL 110";

/// Decimal places of latitude and longitude: 1e-10 degrees is 11 micrometres, well under the
/// 1e-7 degrees (11 mm) that MAVLink's integer coordinates carry.
const LAT_LON_DECIMALS: usize = 10;

fn line(out: &mut String, index: usize, item: &MissionItem) {
    let [p1, p2, p3, p4] = item.params;
    // f32 Display prints the shortest text that reads back to the same f32.
    let _ = writeln!(
        out,
        "{index}\t{}\t{}\t{}\t{p1}\t{p2}\t{p3}\t{p4}\t{:.prec$}\t{:.prec$}\t{}\t{}",
        u8::from(item.current),
        item.frame_id(),
        item.command_id(),
        item.lat_deg,
        item.lon_deg,
        item.alt_m,
        u8::from(item.autocontinue),
        prec = LAT_LON_DECIMALS,
    );
}

/// The mission as QGC WPL 110 text, home first.
pub fn to_wpl(mission: &Mission) -> String {
    let mut out = format!("{WPL_HEADER}\n");
    let home = MissionItem {
        command: ::mavlink::dialects::common::MavCmd::MAV_CMD_NAV_WAYPOINT,
        frame: ::mavlink::dialects::common::MavFrame::MAV_FRAME_GLOBAL,
        current: false,
        autocontinue: true,
        params: [0.0; 4],
        lat_deg: mission.home.lat_deg,
        lon_deg: mission.home.lon_deg,
        alt_m: mission.home.alt_m as f32,
    };
    line(&mut out, 0, &home);
    for (k, item) in mission.items.iter().enumerate() {
        line(&mut out, k + 1, item);
    }
    out
}

fn field<T: std::str::FromStr>(s: &str, name: &str, line_no: usize) -> Result<T, AdapterError> {
    s.parse::<T>().map_err(|_| AdapterError::Parse {
        format: FORMAT,
        line: line_no,
        reason: format!("{name} {s:?} is not a number of the expected kind"),
    })
}

fn flag(s: &str, name: &str, line_no: usize) -> Result<bool, AdapterError> {
    match field::<u8>(s, name, line_no)? {
        0 => Ok(false),
        1 => Ok(true),
        v => Err(AdapterError::Parse {
            format: FORMAT,
            line: line_no,
            reason: format!("{name} is {v}, expected 0 or 1"),
        }),
    }
}

/// Parses QGC WPL 110 text into the home point and the items after it.
///
/// # Errors
/// [`AdapterError::Parse`] naming the line: a missing header, a line without 12 fields, an
/// index out of order, a number that does not parse, or a command or frame the common dialect
/// does not define.
pub fn parse_wpl(text: &str) -> Result<(GeoPoint, Vec<MissionItem>), AdapterError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    match lines.next() {
        Some((_, h)) if h.trim() == WPL_HEADER => {}
        _ => {
            return Err(AdapterError::Parse {
                format: FORMAT,
                line: 1,
                reason: format!("the first line must be {WPL_HEADER:?}"),
            })
        }
    }
    let mut home = None;
    let mut items = Vec::new();
    for (expected_index, (k, l)) in lines.enumerate() {
        let line_no = k + 1;
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() != 12 {
            return Err(AdapterError::Parse {
                format: FORMAT,
                line: line_no,
                reason: format!("{} fields, expected 12", f.len()),
            });
        }
        let index: usize = field(f[0], "index", line_no)?;
        if index != expected_index {
            return Err(AdapterError::Parse {
                format: FORMAT,
                line: line_no,
                reason: format!("index {index}, expected {expected_index}"),
            });
        }
        let frame: u32 = field(f[2], "frame", line_no)?;
        let command: u32 = field(f[3], "command", line_no)?;
        let mut params = [0.0_f32; 4];
        for (j, p) in params.iter_mut().enumerate() {
            *p = field(f[4 + j], "param", line_no)?;
        }
        let lat: f64 = field(f[8], "latitude", line_no)?;
        let lon: f64 = field(f[9], "longitude", line_no)?;
        let alt: f32 = field(f[10], "altitude", line_no)?;
        let mut item = MissionItem::from_ids(command, frame, params, (lat, lon, alt)).map_err(|e| {
            AdapterError::Parse {
                format: FORMAT,
                line: line_no,
                reason: e.to_string(),
            }
        })?;
        item.current = flag(f[1], "current", line_no)?;
        item.autocontinue = flag(f[11], "autocontinue", line_no)?;
        if index == 0 {
            home =
                Some(
                    GeoPoint::new(lat, lon, f64::from(alt), "home").map_err(|e| AdapterError::Parse {
                        format: FORMAT,
                        line: line_no,
                        reason: e.to_string(),
                    })?,
                );
        } else {
            items.push(item);
        }
    }
    let home = home.ok_or(AdapterError::Parse {
        format: FORMAT,
        line: 2,
        reason: "no home line (index 0)".into(),
    })?;
    Ok((home, items))
}
