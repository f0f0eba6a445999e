//! The parameter protocol of a served vehicle (the MAVLink parameter microservice): a
//! read-only table of named `REAL32` values that a ground station can list
//! (PARAM_REQUEST_LIST), read by name or index (PARAM_REQUEST_READ) and try to set
//! (PARAM_SET).
//!
//! The values describe the vehicle and the plan it flies (its system id, turning radius,
//! speed, slot), so they cannot be changed: a PARAM_SET is answered, as the protocol asks, with
//! a PARAM_VALUE that carries the current value, which tells the ground station that the set
//! did not take. Unknown names and indices get no answer (the classic protocol: the ground
//! station times out on them).

use crate::error::AdapterError;
use ::mavlink::dialects::common::{MavMessage, MavParamType, PARAM_VALUE_DATA};
use ::mavlink::types::CharArray;
use reform_core::plan::Plan;
use reform_core::vehicle::Vehicle;

/// Longest parameter name: the 16 bytes of `param_id` (no terminating NUL when full).
pub const PARAM_ID_LEN: usize = 16;

/// A read-only table of named parameters, in a fixed order (the protocol's indices).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamTable {
    names: Vec<String>,
    values: Vec<f32>,
}

impl ParamTable {
    /// A table of `(name, value)` entries, in that order.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming the entry when a name is empty, longer than
    /// [`PARAM_ID_LEN`] bytes, not printable ASCII, or repeated; when a value is not finite or
    /// beyond the range of `f32`; or when there are more entries than the 16-bit index holds.
    pub fn new<S: Into<String>>(entries: impl IntoIterator<Item = (S, f64)>) -> Result<Self, AdapterError> {
        let mut table = ParamTable::default();
        for (k, (name, value)) in entries.into_iter().enumerate() {
            let name: String = name.into();
            let field = format!("params[{k}]");
            if name.is_empty() || name.len() > PARAM_ID_LEN || !name.bytes().all(|b| b.is_ascii_graphic()) {
                return Err(AdapterError::invalid(
                    field,
                    &name,
                    format!("a parameter name is 1 to {PARAM_ID_LEN} printable ASCII characters"),
                ));
            }
            if table.names.contains(&name) {
                return Err(AdapterError::invalid(
                    field,
                    &name,
                    "the name is already in the table",
                ));
            }
            if !(value.is_finite() && value.abs() <= f64::from(f32::MAX)) {
                return Err(AdapterError::invalid(
                    format!("{field}.value ({name})"),
                    value,
                    "must be finite and within the range of a 32-bit float",
                ));
            }
            table.names.push(name);
            table.values.push(value as f32);
        }
        if table.names.len() > usize::from(u16::MAX) {
            return Err(AdapterError::invalid(
                "params",
                table.names.len(),
                format!("at most {} parameters fit the protocol's index", u16::MAX),
            ));
        }
        Ok(table)
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The value of the parameter `name`.
    pub fn get(&self, name: &str) -> Option<f32> {
        self.index_of(name).map(|k| self.values[k])
    }

    fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The PARAM_VALUE of the parameter at `index`.
    pub fn value_message(&self, index: usize) -> Option<MavMessage> {
        let name = self.names.get(index)?;
        Some(MavMessage::PARAM_VALUE(PARAM_VALUE_DATA {
            param_value: self.values[index],
            param_count: self.names.len() as u16,
            param_index: index as u16,
            param_id: CharArray::from(name.as_str()),
            param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
        }))
    }

    /// The answer to a parameter request: every PARAM_VALUE for PARAM_REQUEST_LIST, the one
    /// asked for by PARAM_REQUEST_READ (by index, or by name when the index is -1), the
    /// unchanged value for PARAM_SET; nothing for unknown parameters or other messages.
    pub fn answer(&self, request: &MavMessage) -> Vec<MavMessage> {
        let by_name = |id: &CharArray<PARAM_ID_LEN>| id.to_str().ok().and_then(|n| self.index_of(n));
        let index = match request {
            MavMessage::PARAM_REQUEST_LIST(_) => {
                return (0..self.len()).filter_map(|k| self.value_message(k)).collect();
            }
            MavMessage::PARAM_REQUEST_READ(r) if r.param_index == -1 => by_name(&r.param_id),
            MavMessage::PARAM_REQUEST_READ(r) => usize::try_from(r.param_index).ok(),
            MavMessage::PARAM_SET(s) => by_name(&s.param_id),
            _ => None,
        };
        index.and_then(|k| self.value_message(k)).into_iter().collect()
    }
}

/// The parameters of vehicle `index` of `plan`, served as system `system_id`:
/// `SYSID_THISMAV`; its part of the plan, `RF_SLOT_INDEX` (0-based), `RF_RADIUS_M`,
/// `RF_LENGTH_M`, `RF_SPEED_MPS` (the constant speed `length / T`), `RF_FORM_TIME_S` (the
/// formation time T); and when the vehicle is known, its limits `RF_V_MIN_MPS`,
/// `RF_V_MAX_MPS`, `RF_R_MIN_M`.
///
/// # Errors
/// [`AdapterError::InvalidParameter`] when `index` is not a vehicle of the plan or a value
/// is not finite.
pub fn plan_params(
    system_id: u8,
    plan: &Plan,
    index: usize,
    vehicle: Option<&Vehicle>,
) -> Result<ParamTable, AdapterError> {
    let v = plan.vehicles.get(index).ok_or_else(|| {
        AdapterError::invalid(
            "index",
            index,
            format!("the plan has {} vehicles", plan.vehicles.len()),
        )
    })?;
    let mut entries = vec![
        ("SYSID_THISMAV", f64::from(system_id)),
        ("RF_SLOT_INDEX", v.slot as f64),
        ("RF_RADIUS_M", v.path.min_radius_m()),
        ("RF_LENGTH_M", v.length_m()),
        ("RF_SPEED_MPS", v.speed_mps),
        ("RF_FORM_TIME_S", plan.formation_time_s),
    ];
    if let Some(vehicle) = vehicle {
        entries.extend([
            ("RF_V_MIN_MPS", vehicle.v_min_mps),
            ("RF_V_MAX_MPS", vehicle.v_max_mps),
            ("RF_R_MIN_M", vehicle.r_min_m),
        ]);
    }
    ParamTable::new(entries)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ::mavlink::dialects::common::{PARAM_REQUEST_LIST_DATA, PARAM_REQUEST_READ_DATA, PARAM_SET_DATA};

    fn table() -> ParamTable {
        ParamTable::new([
            ("SYSID_THISMAV", 2.0),
            ("RF_RADIUS_M", 243.25),
            ("RF_SPEED_MPS", 19.98),
        ])
        .unwrap()
    }

    fn value(m: &MavMessage) -> (String, f32, u16, u16) {
        let MavMessage::PARAM_VALUE(v) = m else {
            panic!("not a PARAM_VALUE: {m:?}")
        };
        (
            v.param_id.to_str().unwrap().to_string(),
            v.param_value,
            v.param_index,
            v.param_count,
        )
    }

    #[test]
    fn the_list_holds_every_parameter_with_its_index_and_the_count() {
        let t = table();
        let got: Vec<_> = t
            .answer(&MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA::default()))
            .iter()
            .map(value)
            .collect();
        assert_eq!(
            got,
            vec![
                ("SYSID_THISMAV".to_string(), 2.0, 0, 3),
                ("RF_RADIUS_M".to_string(), 243.25, 1, 3),
                ("RF_SPEED_MPS".to_string(), 19.98_f32, 2, 3),
            ]
        );
    }

    #[test]
    fn read_by_name_by_index_and_set_leaves_the_value() {
        let t = table();
        let read = |index: i16, name: &str| {
            t.answer(&MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
                param_index: index,
                param_id: name.into(),
                ..Default::default()
            }))
        };
        assert_eq!(value(&read(-1, "RF_RADIUS_M")[0]).1, 243.25);
        // With an index the name is ignored.
        assert_eq!(value(&read(2, "RF_RADIUS_M")[0]).0, "RF_SPEED_MPS");
        assert!(read(3, "").is_empty());
        assert!(read(-1, "NO_SUCH").is_empty());
        assert!(read(-2, "").is_empty());
        let set = t.answer(&MavMessage::PARAM_SET(PARAM_SET_DATA {
            param_value: 100.0,
            param_id: "RF_RADIUS_M".into(),
            param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
            ..Default::default()
        }));
        assert_eq!(value(&set[0]), ("RF_RADIUS_M".to_string(), 243.25, 1, 3));
        assert_eq!(t.get("RF_RADIUS_M"), Some(243.25));
    }

    #[test]
    fn a_plan_gives_each_vehicle_its_own_values() {
        use crate::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};
        let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
        let t = plan_params(2, &plan, 1, None).unwrap();
        let v = &plan.vehicles[1];
        assert_eq!(t.len(), 6);
        assert_eq!(t.get("SYSID_THISMAV"), Some(2.0));
        assert_eq!(t.get("RF_RADIUS_M"), Some(v.path.min_radius_m() as f32));
        assert_eq!(t.get("RF_SPEED_MPS"), Some(v.speed_mps as f32));
        assert_eq!(t.get("RF_FORM_TIME_S"), Some(plan.formation_time_s as f32));
        assert!(plan_params(1, &plan, 3, None)
            .unwrap_err()
            .to_string()
            .contains("index"));
    }

    #[test]
    fn a_full_sixteen_byte_name_round_trips() {
        let t = ParamTable::new([("ABCDEFGHIJKLMNOP", 1.0)]).unwrap();
        assert_eq!(value(&t.value_message(0).unwrap()).0, "ABCDEFGHIJKLMNOP");
    }

    #[test]
    fn bad_entries_are_errors_naming_them() {
        let err = |entries: Vec<(&str, f64)>| ParamTable::new(entries).unwrap_err().to_string();
        assert!(err(vec![("A", 1.0), ("", 2.0)]).contains("params[1]"));
        assert!(err(vec![("ABCDEFGHIJKLMNOPQ", 1.0)]).contains("ABCDEFGHIJKLMNOPQ"));
        assert!(err(vec![("HAS SPACE", 1.0)]).contains("printable"));
        assert!(err(vec![("A", 1.0), ("A", 2.0)]).contains("already"));
        let e = err(vec![("RF_V", f64::NAN)]);
        assert!(e.contains("params[0].value (RF_V)") && e.contains("NaN"), "{e}");
        assert!(err(vec![("BIG", 1e39)]).contains("32-bit"));
    }
}
