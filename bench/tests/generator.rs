//! The random problems: seeded, valid, within the spec, starts at least d_min apart.

use reform_bench::generator::{random_problem, ProblemSpec, TargetKind};
use reform_bench::paper_cases::paper_cases;

#[test]
fn problems_are_seeded_valid_and_within_the_spec() {
    let spec = ProblemSpec {
        vehicles: 6,
        ..ProblemSpec::default()
    };
    for i in 0..20 {
        let p = random_problem(&spec, 7, i).unwrap();
        let q = random_problem(&spec, 7, i).unwrap();
        assert_eq!(
            serde_json::to_string(&p).unwrap(),
            serde_json::to_string(&q).unwrap()
        );
        assert_eq!(p.vehicles.len(), 6);
        p.validate().unwrap();
        for (a, va) in p.vehicles.iter().enumerate() {
            assert!(va.start.x.abs() <= spec.region_m / 2.0 && va.start.y.abs() <= spec.region_m / 2.0);
            for vb in &p.vehicles[a + 1..] {
                assert!(va.start.distance_to(&vb.start) >= spec.d_min_m);
            }
        }
        let json = serde_json::to_value(&p.target).unwrap();
        let (cx, cy) = (
            json["centre_x_m"].as_f64().unwrap(),
            json["centre_y_m"].as_f64().unwrap(),
        );
        let d = cx.hypot(cy);
        assert!(
            d >= spec.target_distance_m[0] - 1e-9 && d <= spec.target_distance_m[1] + 1e-9,
            "{d}"
        );
    }
    let a = serde_json::to_string(&random_problem(&spec, 7, 0).unwrap()).unwrap();
    let b = serde_json::to_string(&random_problem(&spec, 7, 1).unwrap()).unwrap();
    assert_ne!(a, b);
}

#[test]
fn impossible_specs_are_errors_naming_the_field() {
    let crowded = ProblemSpec {
        vehicles: 200,
        region_m: 100.0,
        ..ProblemSpec::default()
    };
    let e = random_problem(&crowded, 1, 0).unwrap_err();
    assert!(e.to_string().contains("region_m"), "{e}");
    assert!("square"
        .parse::<TargetKind>()
        .unwrap_err()
        .to_string()
        .contains("target"));
}

#[test]
fn paper_cases_are_valid() {
    let cases = paper_cases();
    assert_eq!(cases.len(), 4);
    for c in &cases {
        c.problem.validate().unwrap();
    }
    assert_eq!(cases[1].problem.vehicles.len(), 10);
}

#[test]
fn triangle_targets_are_drawn_through_their_typetag_name() {
    let spec = ProblemSpec {
        target: TargetKind::Triangle,
        ..ProblemSpec::default()
    };
    let p = random_problem(&spec, 3, 0).unwrap();
    let json = serde_json::to_value(&p.target).unwrap();
    assert_eq!(json["type"], "triangle");
    // The leader's x and y are searched, the heading pinned.
    let free = p.target.variables().iter().filter(|v| v.is_free()).count();
    assert_eq!(free, 2);
    assert!(paper_cases().iter().any(|c| c.name == "paper-circle-to-triangle"));
}
