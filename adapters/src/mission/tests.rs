//! Tests of mission building and the file formats, against the path itself, closed forms and
//! round trips.

use super::*;
use crate::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};
use ::mavlink::dialects::common::MavCmd;
use reform_core::speed_profile::SpeedProfile;

/// Coordinates must survive a file round trip to this, degrees (the bar; MAVLink's
/// integer coordinates resolve 1e-7 degrees).
const COORD_TOL_DEG: f64 = 1e-7;

/// A waypoint converted back to the local frame must lie on the path to this, metres: the
/// geodesic round trip is good to nanometres, so a millimetre catches any misplacement.
const ON_PATH_TOL_M: f64 = 1e-3;

fn home() -> GeoPoint {
    GeoPoint::new(-35.363261, 149.165230, 584.0, "home").unwrap()
}

fn options() -> MissionOptions {
    MissionOptions {
        loiter: Some(SAMPLE_CIRCLE),
        ..MissionOptions::new(home())
    }
}

#[test]
fn waypoints_lie_on_the_path_with_every_segment_end() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let frame = LocalFrame::new(home());
    for v in &plan.vehicles {
        let m = vehicle_mission(v, &options()).unwrap();
        let wps: Vec<&MissionItem> = m
            .items
            .iter()
            .filter(|i| i.command == MavCmd::MAV_CMD_NAV_WAYPOINT)
            .collect();
        let s = waypoint_arc_lengths(v, 50.0);
        assert_eq!(wps.len(), s.len());
        for (wp, &sk) in wps.iter().zip(&s) {
            let (e, n) = frame.to_local(wp.lat_deg, wp.lon_deg);
            let p = v.path.pose_at(sk);
            assert!((e - p.x).hypot(n - p.y) < ON_PATH_TOL_M);
        }
        // Every segment end is a waypoint, the last is the slot.
        let mut end = 0.0;
        for &len in &v.path.as_dubins().unwrap().segment_lengths_m {
            end += len;
            if len >= MIN_SEGMENT_M {
                assert!(s.iter().any(|&x| (x - end).abs() < 1e-9), "segment end {end}");
            }
        }
        let last = s.last().unwrap();
        assert!((v.path.pose_at(*last).x - v.slot_pose.x).abs() < 1e-6);
        // Arc spacing: consecutive waypoints are at most 50 m apart along arcs.
        let mut prev = 0.0;
        for &x in &s {
            let mid = 0.5 * (prev + x);
            let dirs = v.path.as_dubins().unwrap().word.directions();
            let seg = if mid < v.path.as_dubins().unwrap().segment_lengths_m[0] {
                0
            } else if mid
                < v.path.as_dubins().unwrap().segment_lengths_m[0]
                    + v.path.as_dubins().unwrap().segment_lengths_m[1]
            {
                1
            } else {
                2
            };
            if dirs[seg] != 0.0 {
                assert!(x - prev <= 50.0 + 1e-9);
            }
            prev = x;
        }
    }
}

#[test]
fn constant_speed_plan_commands_one_speed_and_ends_on_the_circle() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let frame = LocalFrame::new(home());
    for v in &plan.vehicles {
        let m = vehicle_mission(v, &options()).unwrap();
        let speeds: Vec<&MissionItem> = m
            .items
            .iter()
            .filter(|i| i.command == MavCmd::MAV_CMD_DO_CHANGE_SPEED)
            .collect();
        assert_eq!(speeds.len(), 1);
        assert!((f64::from(speeds[0].params[1]) - v.speed_mps).abs() < 1e-5);
        assert!(m.items[0].current && m.items.iter().skip(1).all(|i| !i.current));
        let last = m.items.last().unwrap();
        assert_eq!(last.command, MavCmd::MAV_CMD_NAV_LOITER_UNLIM);
        // Anticlockwise: negative radius; centre at (300, 300).
        assert_eq!(last.params[2], -200.0);
        let (e, n) = frame.to_local(last.lat_deg, last.lon_deg);
        assert!((e - 300.0).abs() < ON_PATH_TOL_M && (n - 300.0).abs() < ON_PATH_TOL_M);
    }
}

/// With a speed profile, flying each leg at its commanded speed reaches every waypoint at the
/// planned time. Independent truth: the profile's own `arc_length_at_time` inverts our
/// `time_at_arc_length`, and the sum of leg times is the profile's arrival time.
#[test]
fn profile_speeds_arrive_on_time() {
    let mut plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let v = &mut plan.vehicles[0];
    let l = v.length_m();
    // 15 -> 20 m/s over the first half, constant after; times from s = (v0 + v1) / 2 * t.
    let t_half = (0.5 * l) / 17.5;
    let t_end = t_half + 0.5 * l / 20.0;
    v.profile = Some(SpeedProfile {
        s_m: vec![0.0, 0.5 * l, l],
        speed_mps: vec![15.0, 20.0, 20.0],
        time_s: vec![0.0, t_half, t_end],
    });
    let v = &plan.vehicles[0];
    let p = v.profile.as_ref().unwrap();
    for k in 0..=20 {
        let s = l * k as f64 / 20.0;
        let t = time_at_arc_length(v, s);
        assert!((p.arc_length_at_time(t) - s).abs() < 1e-6, "s {s} t {t}");
    }
    let m = vehicle_mission(v, &options()).unwrap();
    let (mut speed, mut t, mut s_prev) = (0.0_f64, 0.0, 0.0);
    let mut changes = 0;
    for (it, s) in m
        .items
        .iter()
        .filter(|i| i.command != MavCmd::MAV_CMD_NAV_LOITER_UNLIM)
        .scan(waypoint_arc_lengths(v, 50.0).into_iter(), |it_s, i| {
            let s = (i.command == MavCmd::MAV_CMD_NAV_WAYPOINT).then(|| it_s.next().unwrap());
            Some((i, s))
        })
    {
        match s {
            None => {
                speed = f64::from(it.params[1]);
                changes += 1;
            }
            Some(s) => {
                t += (s - s_prev) / speed;
                s_prev = s;
                // f32 speeds: relative error 6e-8 over ~100 s.
                assert!((t - time_at_arc_length(v, s)).abs() < 1e-3);
            }
        }
    }
    assert!((t - t_end).abs() < 1e-3);
    assert!(changes > 2, "the accelerating half needs several speed changes");
}

fn assert_same_items(a: &[MissionItem], b: &[MissionItem]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.command, y.command);
        assert_eq!(x.frame, y.frame);
        assert_eq!(x.params, y.params);
        assert_eq!(x.current, y.current);
        assert_eq!(x.autocontinue, y.autocontinue);
        assert_eq!(x.alt_m, y.alt_m);
        assert!((x.lat_deg - y.lat_deg).abs() < COORD_TOL_DEG);
        assert!((x.lon_deg - y.lon_deg).abs() < COORD_TOL_DEG);
    }
}

#[test]
fn wpl_round_trip_keeps_every_item() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    for m in plan_missions(&plan, &options()).unwrap() {
        let text = wpl::to_wpl(&m);
        assert!(text.starts_with("QGC WPL 110\n0\t"));
        let (h, items) = wpl::parse_wpl(&text).unwrap();
        assert!((h.lat_deg - m.home.lat_deg).abs() < COORD_TOL_DEG);
        assert!((h.lon_deg - m.home.lon_deg).abs() < COORD_TOL_DEG);
        assert_eq!(h.alt_m, m.home.alt_m);
        assert_same_items(&m.items, &items);
    }
}

#[test]
fn qgc_plan_round_trip_keeps_every_item() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    for m in plan_missions(&plan, &options()).unwrap() {
        let text = serde_json::to_string_pretty(&qgc_plan::to_qgc_plan(&m, 18.0)).unwrap();
        let (h, items) = qgc_plan::parse_qgc_plan(&text).unwrap();
        assert!((h.lat_deg - m.home.lat_deg).abs() < COORD_TOL_DEG);
        assert_same_items(&m.items, &items);
    }
}

#[test]
fn bad_files_name_the_line() {
    let e = wpl::parse_wpl("QGC WPL 100\n").unwrap_err().to_string();
    assert!(e.contains("line 1"), "{e}");
    let e = wpl::parse_wpl("QGC WPL 110\n0\t1\t0\t16\t0\t0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 2") && e.contains("6 fields"), "{e}");
    let e = wpl::parse_wpl("QGC WPL 110\n0\t1\t0\t99999\t0\t0\t0\t0\t1\t2\t3\t1\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("99999"), "{e}");
    assert!(qgc_plan::parse_qgc_plan("{}").is_err());
    assert!(qgc_plan::parse_qgc_plan("not json").is_err());
}

#[test]
fn geojson_and_csv_cover_every_vehicle_and_item() {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let missions = plan_missions(&plan, &options()).unwrap();
    let frame = LocalFrame::new(home());
    let g = geojson::plan_geojson(&plan, &missions, &frame, 10.0);
    let features = g["features"].as_array().unwrap();
    let positioned: usize = missions
        .iter()
        .map(|m| m.items.iter().filter(|i| i.has_position()).count())
        .sum();
    assert_eq!(features.len(), plan.vehicles.len() + positioned);
    // The first path starts at the first vehicle's start, [lon, lat] order.
    let c0 = &features[0]["geometry"]["coordinates"][0];
    let (lat, lon) = frame.to_geodetic(0.0, 0.0);
    assert!((c0[0].as_f64().unwrap() - lon).abs() < 1e-12);
    assert!((c0[1].as_f64().unwrap() - lat).abs() < 1e-12);
    let csv = csv_table::to_csv(&missions[0]).unwrap();
    assert_eq!(csv.lines().count(), missions[0].items.len() + 1);
    assert!(csv.starts_with("seq,command,command_name,frame"));
}

#[test]
fn invalid_options_are_named() {
    let mut o = options();
    o.arc_spacing_m = 0.0;
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let e = vehicle_mission(&plan.vehicles[0], &o).unwrap_err().to_string();
    assert!(e.contains("arc_spacing_m"), "{e}");
    assert!(GeoPoint::parse("47.1,8.5", "home").is_err());
    assert!(GeoPoint::parse("91,8.5,3", "home").is_err());
    let h = GeoPoint::parse("47.5, 8.25 ,400", "home").unwrap();
    assert_eq!((h.lat_deg, h.lon_deg, h.alt_m), (47.5, 8.25, 400.0));
}

#[test]
fn a_plan_made_for_a_wind_exports_ground_positions_and_ground_speeds() {
    // The sample plan's paths read as air-frame paths in 5 m/s from the west (the air mass
    // moves east): every waypoint is the planned ground position at its planned time, and on
    // a straight leg the commanded ground speed is |v u + W| (the wind triangle, closed form).
    let mut plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let wind = Wind::from_speed_and_direction(5.0, std::f64::consts::PI).unwrap();
    plan.problem.wind = wind;
    let frame = LocalFrame::new(home());
    let o = MissionOptions {
        loiter: None,
        ..options()
    };
    let missions = plan_missions(&plan, &o).unwrap();
    for (k, (v, m)) in plan.vehicles.iter().zip(&missions).enumerate() {
        let s = waypoint_arc_lengths(v, o.arc_spacing_m);
        let mut waypoint = 0;
        let mut speed = None;
        let mut straight_legs = 0;
        for (item, t) in m.items.iter().zip(&m.planned_times_s) {
            if item.command == MavCmd::MAV_CMD_DO_CHANGE_SPEED {
                assert_eq!(item.params[0], 1.0, "{}: a ground speed", v.id);
                speed = Some(f64::from(item.params[1]));
                continue;
            }
            let t = t.unwrap();
            let truth = plan.ground_pose_at_time(k, t).unwrap();
            let (x, y) = frame.to_local(item.lat_deg, item.lon_deg);
            assert!(
                (x - truth.x).hypot(y - truth.y) < ON_PATH_TOL_M,
                "{} waypoint {waypoint}: ({x}, {y}) against {truth:?}",
                v.id
            );
            // The leg that ends here: on a straight, the ground speed of the wind triangle.
            let s0 = if waypoint == 0 { 0.0 } else { s[waypoint - 1] };
            let mid = v.path.pose_at(0.5 * (s0 + s[waypoint]));
            if v.path.curvature_at(0.5 * (s0 + s[waypoint])) == 0.0 && s[waypoint] - s0 > 1.0 {
                let (gx, gy) = wind.ground_velocity_mps(mid.heading, v.speed_mps);
                let c = speed.unwrap();
                assert!(
                    (c - gx.hypot(gy)).abs() < 1e-3,
                    "{} leg {waypoint}: {c} m/s, triangle {}",
                    v.id,
                    gx.hypot(gy)
                );
                straight_legs += 1;
            }
            waypoint += 1;
        }
        assert_eq!(waypoint, s.len());
        assert!(straight_legs >= 1, "{}: no straight leg checked", v.id);
        // The last waypoint is the slot over the ground at T.
        let truth = plan.ground_pose_at_time(k, plan.formation_time_s).unwrap();
        let last = m.items.iter().rev().find(|i| i.has_position()).unwrap();
        let (x, y) = frame.to_local(last.lat_deg, last.lon_deg);
        assert!((x - truth.x).hypot(y - truth.y) < ON_PATH_TOL_M);
    }
    // In calm air the same plan commands airspeeds.
    plan.problem.wind = Wind::CALM;
    for m in plan_missions(&plan, &o).unwrap() {
        for item in m
            .items
            .iter()
            .filter(|i| i.command == MavCmd::MAV_CMD_DO_CHANGE_SPEED)
        {
            assert_eq!(item.params[0], 0.0);
        }
    }
}
