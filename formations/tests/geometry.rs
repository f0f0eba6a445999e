//! Slot geometry of the built-in formations, checked against closed forms and an independent
//! rigid transform (nalgebra's `Isometry2`).

use nalgebra::{Isometry2, Point2, Vector2};
use reform_core::angle::signed_difference;
use reform_core::formation::Formation;
use reform_core::Pose;
use reform_formations::*;
use std::f64::consts::{FRAC_PI_2, TAU};

/// Geometry here is a few sines and cosines of metre-scale numbers: exact to ~1e-13 m.
const EPS_M: f64 = 1e-9;

fn free_box() -> Placement {
    Placement::in_box([-1000.0, 1000.0], [-1000.0, 1000.0], None)
}

fn dist(a: &Pose, b: &Pose) -> f64 {
    a.distance_to(b)
}

#[test]
fn circle_slots_on_circle_equally_spaced_tangent() {
    for (direction, side) in [
        (CircleDirection::Anticlockwise, FRAC_PI_2),
        (CircleDirection::Clockwise, -FRAC_PI_2),
    ] {
        let c = Circle {
            centre_x_m: 300.0,
            centre_y_m: -50.0,
            radius_m: 200.0,
            direction,
            theta_o1_rad: None,
        };
        for n in [1usize, 3, 7, 10] {
            c.validate(n).unwrap();
            let theta0 = 0.7;
            let slots = c.slots(&[theta0], n).unwrap();
            assert_eq!(slots.len(), n);
            let chord = 2.0 * 200.0 * (std::f64::consts::PI / n as f64).sin();
            for (i, s) in slots.iter().enumerate() {
                let r = (s.x - 300.0).hypot(s.y + 50.0);
                assert!((r - 200.0).abs() < EPS_M, "slot {i} off the circle: {r}");
                let angle = (s.y + 50.0).atan2(s.x - 300.0);
                let expected = theta0 + TAU * i as f64 / n as f64;
                assert!(signed_difference(angle, expected).abs() < 1e-12);
                // Tangent: heading perpendicular to the radius, turned by `side`.
                assert!(signed_difference(s.heading, angle + side).abs() < 1e-12);
                if n > 1 {
                    let next = &slots[(i + 1) % n];
                    assert!((dist(s, next) - chord).abs() < EPS_M);
                }
            }
        }
    }
}

#[test]
fn triangle_spacing_exact_and_paper_triangle() {
    let t = Triangle {
        spacing_along_m: 100.0,
        spacing_lateral_m: 100.0,
        placement: free_box(),
    };
    // Heading north, leader at the origin: the paper's start (0,0), (-100,-100), (100,-100).
    let slots = t.slots(&[0.0, 0.0, FRAC_PI_2], 3).unwrap();
    let expected = [(0.0, 0.0), (-100.0, -100.0), (100.0, -100.0)];
    for (s, (x, y)) in slots.iter().zip(expected) {
        assert!((s.x - x).abs() < EPS_M && (s.y - y).abs() < EPS_M, "{s:?}");
        assert!(signed_difference(s.heading, FRAC_PI_2).abs() < 1e-12);
    }
    // Five vehicles, arbitrary heading: ranks spaced exactly, sides mirrored.
    let t = Triangle {
        spacing_along_m: 60.0,
        spacing_lateral_m: 40.0,
        placement: free_box(),
    };
    let psi = 1.1;
    let s = t.slots(&[10.0, 20.0, psi], 5).unwrap();
    let fwd = Vector2::new(psi.cos(), psi.sin());
    let left = Vector2::new(-psi.sin(), psi.cos());
    for (k, slot) in s.iter().enumerate().skip(1) {
        let d = Vector2::new(slot.x - 10.0, slot.y - 20.0);
        let rank = k.div_ceil(2) as f64;
        let side = if k % 2 == 1 { 1.0 } else { -1.0 };
        assert!((d.dot(&fwd) + 60.0 * rank).abs() < EPS_M);
        assert!((d.dot(&left) - side * 40.0 * rank).abs() < EPS_M);
    }
    // The pair in rank 1 sits 2 * lateral apart.
    assert!((dist(&s[1], &s[2]) - 80.0).abs() < EPS_M);
}

#[test]
fn line_and_column_spacing_exact() {
    let psi = 2.3;
    for (arrangement, perpendicular) in [(LineArrangement::Abreast, true), (LineArrangement::Trail, false)] {
        let l = Line {
            arrangement,
            spacing_m: 55.0,
            placement: free_box(),
        };
        let s = l.slots(&[5.0, -7.0, psi], 6).unwrap();
        for k in 1..6 {
            assert!((dist(&s[k - 1], &s[k]) - 55.0).abs() < EPS_M);
            let step = Vector2::new(s[k].x - s[k - 1].x, s[k].y - s[k - 1].y);
            let along = step.dot(&Vector2::new(psi.cos(), psi.sin()));
            if perpendicular {
                assert!(along.abs() < EPS_M);
            } else {
                assert!((along + 55.0).abs() < EPS_M);
            }
        }
    }
    let c = Column {
        spacing_m: 55.0,
        placement: free_box(),
    };
    let trail = Line {
        arrangement: LineArrangement::Trail,
        spacing_m: 55.0,
        placement: free_box(),
    };
    assert_eq!(
        c.slots(&[1.0, 2.0, 0.4], 4).unwrap(),
        trail.slots(&[1.0, 2.0, 0.4], 4).unwrap()
    );
}

#[test]
fn echelon_chevron_diamond_grid_shapes() {
    let e = Echelon {
        side: EchelonSide::Right,
        spacing_along_m: 30.0,
        spacing_lateral_m: 40.0,
        placement: free_box(),
    };
    // Heading east: right is -y.
    let s = e.slots(&[0.0, 0.0, 0.0], 3).unwrap();
    assert!((s[2].x + 60.0).abs() < EPS_M && (s[2].y + 80.0).abs() < EPS_M);
    assert!((dist(&s[0], &s[1]) - 50.0).abs() < EPS_M);
    let e = Echelon {
        side: EchelonSide::Left,
        ..e
    };
    let s = e.slots(&[0.0, 0.0, 0.0], 3).unwrap();
    assert!((s[2].y - 80.0).abs() < EPS_M);

    // V of included angle 90 deg: arms at +-45 deg behind the leader, spacing along the arm.
    let v = Chevron {
        angle_deg: 90.0,
        spacing_m: 50.0,
        placement: free_box(),
    };
    let s = v.slots(&[0.0, 0.0, 0.0], 5).unwrap();
    for k in 1usize..5 {
        let rank = k.div_ceil(2) as f64;
        assert!((dist(&s[0], &s[k]) - 50.0 * rank).abs() < EPS_M);
        let arm = s[k].y.atan2(-s[k].x).abs();
        assert!((arm - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }
    // The angle between the arms as seen from the leader.
    let (a, b) = (Vector2::new(s[1].x, s[1].y), Vector2::new(s[2].x, s[2].y));
    assert!((a.angle(&b) - FRAC_PI_2).abs() < 1e-12);

    let d = Diamond {
        spacing_along_m: 40.0,
        spacing_lateral_m: 30.0,
        placement: free_box(),
    };
    let s = d.slots(&[0.0, 0.0, 0.0], 4).unwrap();
    assert!((dist(&s[0], &s[1]) - 50.0).abs() < EPS_M);
    assert!((dist(&s[1], &s[3]) - 50.0).abs() < EPS_M);
    assert!((dist(&s[2], &s[3]) - 50.0).abs() < EPS_M);
    assert!((dist(&s[0], &s[3]) - 80.0).abs() < EPS_M);
    assert!(d.validate(5).is_err());

    let g = Grid {
        columns: 3,
        rows: Some(2),
        spacing_along_m: 20.0,
        spacing_lateral_m: 25.0,
        placement: free_box(),
    };
    let s = g.slots(&[0.0, 0.0, 0.0], 6).unwrap();
    assert!((dist(&s[0], &s[1]) - 25.0).abs() < EPS_M);
    assert!((dist(&s[0], &s[3]) - 20.0).abs() < EPS_M);
    assert!((dist(&s[0], &s[5]) - 20.0f64.hypot(50.0)).abs() < EPS_M);
    g.validate(6).unwrap();
    assert!(g.validate(7).is_err());
}

#[test]
fn arbitrary_offsets_exact_under_translation_and_rotation() {
    let offsets = vec![
        SlotOffset::new(0.0, 0.0),
        SlotOffset {
            dx_m: -50.0,
            dy_m: 80.0,
            dheading_deg: 10.0,
        },
        SlotOffset {
            dx_m: 33.3,
            dy_m: -12.5,
            dheading_deg: -45.0,
        },
        SlotOffset::new(-120.0, -7.0),
    ];
    let a = Arbitrary {
        slots: offsets.clone(),
        placement: free_box(),
    };
    for &(x, y, psi) in &[
        (0.0, 0.0, 0.0),
        (123.4, -567.8, 0.3),
        (-50.0, 20.0, 3.9),
        (1e3, 1e3, -2.0),
    ] {
        a.validate(4).unwrap();
        let slots = a.slots(&[x, y, psi], 4).unwrap();
        let iso = Isometry2::new(Vector2::new(x, y), psi);
        for (o, s) in offsets.iter().zip(&slots) {
            let p = iso * Point2::new(o.dx_m, o.dy_m);
            assert!(
                (s.x - p.x).abs() < EPS_M && (s.y - p.y).abs() < EPS_M,
                "{s:?} vs {p}"
            );
            let h = psi + o.dheading_deg.to_radians();
            assert!(signed_difference(s.heading, h).abs() < 1e-12);
        }
        // A rigid motion keeps every pairwise distance.
        for i in 0..4 {
            for j in 0..4 {
                let d0 = (offsets[i].dx_m - offsets[j].dx_m).hypot(offsets[i].dy_m - offsets[j].dy_m);
                assert!((dist(&slots[i], &slots[j]) - d0).abs() < EPS_M);
            }
        }
    }
    // Fewer vehicles take the first slots; more is an error naming the vehicles.
    assert_eq!(a.slots(&[0.0, 0.0, 0.0], 2).unwrap().len(), 2);
    let e = a.validate(5).unwrap_err().to_string();
    assert!(e.contains("vehicles: 5") && e.contains("4 slots"), "{e}");
}

#[test]
fn placement_variables_free_and_pinned() {
    let p = Placement {
        x_range_m: Some([0.0, 500.0]),
        y_m: Some(250.0),
        heading_range_deg: Some([-30.0, 30.0]),
        ..Placement::default()
    };
    p.validate("formation.placement").unwrap();
    let v = p.variables();
    assert_eq!(v.len(), 3);
    assert_eq!((v[0].name.as_str(), v[0].lower, v[0].upper), ("x", 0.0, 500.0));
    assert!(v[0].is_free());
    assert_eq!(v[1].pinned, Some(250.0));
    assert!(!v[2].periodic);
    assert!((v[2].upper - 30f64.to_radians()).abs() < 1e-15);
    let full = Placement::in_box([0.0, 1.0], [0.0, 1.0], None).variables();
    assert!(full[2].periodic && (full[2].upper - TAU).abs() < 1e-15);
    let pinned = Placement::pinned(1.0, 2.0, 90.0).variables();
    assert!(pinned.iter().all(|v| !v.is_free()));
    assert!((pinned[2].pinned.unwrap() - FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn degenerate_parameters_name_the_field() {
    let t = Triangle {
        spacing_along_m: 0.0,
        spacing_lateral_m: 10.0,
        placement: free_box(),
    };
    assert!(t
        .validate(3)
        .unwrap_err()
        .to_string()
        .starts_with("formation.spacing_along_m: 0"));
    let l = Line {
        arrangement: LineArrangement::Abreast,
        spacing_m: f64::NAN,
        placement: free_box(),
    };
    assert!(l
        .validate(2)
        .unwrap_err()
        .to_string()
        .contains("formation.spacing_m: NaN"));
    let c = Circle {
        centre_x_m: 0.0,
        centre_y_m: 0.0,
        radius_m: -5.0,
        direction: CircleDirection::Anticlockwise,
        theta_o1_rad: None,
    };
    assert!(c
        .validate(3)
        .unwrap_err()
        .to_string()
        .starts_with("formation.radius_m: -5"));
    let v = Chevron {
        angle_deg: 200.0,
        spacing_m: 10.0,
        placement: free_box(),
    };
    assert!(v
        .validate(3)
        .unwrap_err()
        .to_string()
        .contains("formation.angle_deg: 200"));
    let a = Arbitrary {
        slots: vec![SlotOffset::new(1.0, 1.0), SlotOffset::new(1.0, 1.0)],
        placement: free_box(),
    };
    assert!(a
        .validate(2)
        .unwrap_err()
        .to_string()
        .contains("formation.slots[1]"));
    let no_box = Triangle {
        spacing_along_m: 10.0,
        spacing_lateral_m: 10.0,
        placement: Placement::default(),
    };
    let e = no_box.validate(3).unwrap_err().to_string();
    assert!(e.starts_with("formation.placement.x_range_m"), "{e}");
    let g = Grid {
        columns: 0,
        rows: None,
        spacing_along_m: 1.0,
        spacing_lateral_m: 1.0,
        placement: free_box(),
    };
    assert!(g
        .validate(1)
        .unwrap_err()
        .to_string()
        .starts_with("formation.columns: 0"));
    // A wrong-length placement vector is a dimension error, not a panic.
    assert!(t.slots(&[0.0, 0.0], 3).is_err());
    assert!(free_box().validate("p").is_ok());
    let bad_range = Placement::in_box([5.0, 1.0], [0.0, 1.0], None);
    assert!(bad_range
        .validate("p")
        .unwrap_err()
        .to_string()
        .starts_with("p.x_range_m[0]: 5"));
}
