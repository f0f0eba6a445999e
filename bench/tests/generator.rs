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

#[test]
fn the_wide_population_draws_every_target_and_its_limits_within_the_spread() {
    use reform_bench::generator::Spread;
    let spread = Spread::wide();
    let spec = ProblemSpec {
        target: TargetKind::All,
        spread: Some(spread.clone()),
        ..ProblemSpec::default()
    };
    let mut kinds = std::collections::BTreeSet::new();
    let mut r_mins = vec![];
    for i in 0..60 {
        let p = random_problem(&spec, 11, i).unwrap();
        p.validate().unwrap();
        let json = serde_json::to_value(&p.target).unwrap();
        kinds.insert(json["type"].as_str().unwrap().to_string());
        let v = &p.vehicles[0];
        assert!(p
            .vehicles
            .iter()
            .all(|w| w.r_min_m == v.r_min_m && w.v_max_mps == v.v_max_mps));
        assert!(
            (spread.r_min_m[0]..=spread.r_min_m[1]).contains(&v.r_min_m),
            "{}",
            v.r_min_m
        );
        assert!((spread.v_max_mps[0]..=spread.v_max_mps[1]).contains(&v.v_max_mps));
        let f = v.v_min_mps / v.v_max_mps;
        assert!(
            f >= spread.v_min_fraction[0] - 1e-12 && f <= spread.v_min_fraction[1] + 1e-12,
            "{f}"
        );
        let d = p.options.d_min_m;
        assert!((spread.d_min_m[0]..=spread.d_min_m[1]).contains(&d), "{d}");
        for (a, va) in p.vehicles.iter().enumerate() {
            for vb in &p.vehicles[a + 1..] {
                assert!(va.start.distance_to(&vb.start) >= d);
            }
        }
        r_mins.push(v.r_min_m);
    }
    let kinds: Vec<&str> = kinds.iter().map(String::as_str).collect();
    assert_eq!(kinds, ["circle", "line", "triangle"]);
    // Spread over the range, not stuck at one end.
    let (lo, hi) = r_mins
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    assert!(lo < 80.0 && hi > 170.0, "{lo} {hi}");
    // The fixed limits draw nothing extra: the paper-limit streams are unchanged.
    let fixed = ProblemSpec::default();
    let p = random_problem(&fixed, 11, 0).unwrap();
    assert_eq!(p.vehicles[0].r_min_m, 150.0);
    assert_eq!(p.options.d_min_m, 40.0);
}

#[test]
fn bad_spreads_are_errors_naming_the_field() {
    use reform_bench::generator::Spread;
    let spec = ProblemSpec {
        spread: Some(Spread {
            v_min_fraction: [0.5, 1.5],
            ..Spread::wide()
        }),
        ..ProblemSpec::default()
    };
    let e = random_problem(&spec, 1, 0).unwrap_err();
    assert!(e.to_string().contains("spread.v_min_fraction"), "{e}");
    let spec = ProblemSpec {
        spread: Some(Spread {
            r_min_m: [f64::NAN, 100.0],
            ..Spread::wide()
        }),
        ..ProblemSpec::default()
    };
    let e = random_problem(&spec, 1, 0).unwrap_err();
    assert!(e.to_string().contains("spread.r_min_m"), "{e}");
}
