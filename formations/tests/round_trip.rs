//! Every built-in formation survives JSON and TOML through its typetag registration (an empty
//! registry fails only at run time, so each type is exercised here).

use reform_core::formation::Formation;
use reform_formations::*;

fn all() -> Vec<(&'static str, Box<dyn Formation>)> {
    let placement = Placement {
        x_range_m: Some([-100.0, 400.0]),
        y_range_m: Some([0.0, 800.0]),
        heading_deg: Some(45.0),
        ..Placement::default()
    };
    vec![
        (
            "circle",
            Box::new(Circle {
                centre_x_m: 300.0,
                centre_y_m: 300.0,
                radius_m: 200.0,
                direction: CircleDirection::Clockwise,
                theta_o1_rad: Some(0.25),
            }),
        ),
        (
            "triangle",
            Box::new(Triangle {
                spacing_along_m: 100.0,
                spacing_lateral_m: 90.0,
                placement: placement.clone(),
            }),
        ),
        (
            "line",
            Box::new(Line {
                arrangement: LineArrangement::Trail,
                spacing_m: 70.0,
                placement: placement.clone(),
            }),
        ),
        (
            "column",
            Box::new(Column {
                spacing_m: 70.0,
                placement: Placement::pinned(1.0, 2.0, 3.0),
            }),
        ),
        (
            "echelon",
            Box::new(Echelon {
                side: EchelonSide::Left,
                spacing_along_m: 30.0,
                spacing_lateral_m: 40.0,
                placement: placement.clone(),
            }),
        ),
        (
            "chevron",
            Box::new(Chevron {
                angle_deg: 60.0,
                spacing_m: 50.0,
                placement: placement.clone(),
            }),
        ),
        (
            "diamond",
            Box::new(Diamond {
                spacing_along_m: 40.0,
                spacing_lateral_m: 30.0,
                placement: placement.clone(),
            }),
        ),
        (
            "grid",
            Box::new(Grid {
                columns: 2,
                rows: Some(3),
                spacing_along_m: 20.0,
                spacing_lateral_m: 25.0,
                placement: Placement {
                    heading_range_deg: Some([-20.0, 20.0]),
                    heading_deg: None,
                    ..placement.clone()
                },
            }),
        ),
        (
            "arbitrary",
            Box::new(Arbitrary {
                slots: vec![
                    SlotOffset::new(0.0, 0.0),
                    SlotOffset {
                        dx_m: -50.0,
                        dy_m: 80.0,
                        dheading_deg: 10.0,
                    },
                    SlotOffset::new(-20.0, -60.0),
                ],
                placement,
            }),
        ),
    ]
}

/// Same slots and same variables: the deserialised formation is the same formation.
fn assert_same(name: &str, a: &dyn Formation, b: &dyn Formation) {
    assert_eq!(a.typetag_name(), b.typetag_name());
    assert_eq!(a.variables(), b.variables(), "{name}");
    let placement: Vec<f64> = a
        .variables()
        .iter()
        .map(|v| v.pinned.unwrap_or(0.5 * (v.lower + v.upper)))
        .collect();
    a.validate(3).unwrap();
    b.validate(3).unwrap();
    assert_eq!(
        a.slots(&placement, 3).unwrap(),
        b.slots(&placement, 3).unwrap(),
        "{name}"
    );
}

#[test]
fn every_builtin_round_trips_through_json() {
    for (name, f) in all() {
        let json = serde_json::to_string(&f).unwrap();
        assert!(json.contains(&format!("\"type\":\"{name}\"")), "{json}");
        let back: Box<dyn Formation> = serde_json::from_str(&json).unwrap();
        assert_same(name, f.as_ref(), back.as_ref());
        assert_eq!(serde_json::to_string(&back).unwrap(), json);
    }
}

#[test]
fn every_builtin_round_trips_through_toml() {
    for (name, f) in all() {
        let text = toml::to_string(&f).unwrap();
        assert!(text.contains(&format!("type = \"{name}\"")), "{text}");
        let back: Box<dyn Formation> = toml::from_str(&text).unwrap();
        assert_same(name, f.as_ref(), back.as_ref());
        assert_eq!(toml::to_string(&back).unwrap(), text);
    }
}

#[test]
fn unknown_type_and_unknown_field_are_errors() {
    let e = serde_json::from_str::<Box<dyn Formation>>(r#"{"type":"hexagon"}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("hexagon"), "{e}");
    // The error lists the registered types, so the user sees what is available.
    assert!(e.contains("`triangle`") && e.contains("`circle`"), "{e}");
    let e = serde_json::from_str::<Box<dyn Formation>>(
        r#"{"type":"line","spacing_m":5,"spacnig":1,"placement":{"x_m":0,"y_m":0}}"#,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("spacnig"), "{e}");
}
