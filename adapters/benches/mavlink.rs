//! Mission export and MAVLink figures: building a plan's missions, writing and parsing WPL,
//! decoding a MISSION_ITEM_INT frame, and one whole mission upload over loopback.
//!
//! `cargo bench -p reform-adapters --bench mavlink -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_main, Criterion};
use reform_adapters::geodesy::{GeoPoint, LocalFrame};
use reform_adapters::mavlink::channel::MavChannel;
use reform_adapters::mavlink::codec::{decode_datagram, encode};
use reform_adapters::mavlink::endpoint::{spawn_endpoint, EndpointConfig};
use reform_adapters::mavlink::mission_wire::to_item_int;
use reform_adapters::mavlink::state_source::PlannedTrajectory;
use reform_adapters::mavlink::transport::UdpLink;
use reform_adapters::mavlink::upload::{upload_mission, UploadConfig};
use reform_adapters::mission::{plan_missions, wpl, MissionOptions};
use reform_adapters::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
    let home = GeoPoint::new(47.397742, 8.545594, 488.0, "home").unwrap();
    let options = MissionOptions {
        loiter: Some(SAMPLE_CIRCLE),
        ..MissionOptions::new(home)
    };
    c.bench_function("plan_missions (3 vehicles)", |b| {
        b.iter(|| plan_missions(black_box(&plan), &options).unwrap())
    });
    let missions = plan_missions(&plan, &options).unwrap();
    let text = wpl::to_wpl(&missions[0]);
    c.bench_function("to_wpl (1 vehicle)", |b| {
        b.iter(|| wpl::to_wpl(black_box(&missions[0])))
    });
    c.bench_function("parse_wpl (1 vehicle)", |b| {
        b.iter(|| wpl::parse_wpl(black_box(&text)).unwrap())
    });
    let frame_bytes = encode(
        mavlink::MavHeader {
            system_id: 1,
            component_id: 1,
            sequence: 0,
        },
        mavlink::MavlinkVersion::V2,
        &to_item_int(&missions[0].items[1], 1, (1, 1)),
    )
    .unwrap();
    c.bench_function("decode MISSION_ITEM_INT datagram", |b| {
        b.iter(|| decode_datagram(black_box(&frame_bytes)))
    });

    let items = missions[0].items.clone();
    let ep = spawn_endpoint(
        UdpLink::bind("127.0.0.1:0").unwrap(),
        EndpointConfig::new(1, items.clone(), LocalFrame::new(home)),
        Box::new(PlannedTrajectory::new(
            plan.vehicles[0].clone(),
            Some(SAMPLE_CIRCLE),
            100.0,
        )),
    )
    .unwrap();
    let mut ch = MavChannel::new(UdpLink::bind("127.0.0.1:0").unwrap(), 255, 190);
    let cfg = UploadConfig {
        target_system: Some(1),
        ..UploadConfig::default()
    };
    c.bench_function(&format!("upload {} items over loopback", items.len()), |b| {
        b.iter(|| upload_mission(&mut ch, Some(ep.local_addr()), &items, &cfg).unwrap())
    });
    drop(ep);
}

// The macro's generated function has no doc comment.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(mavlink_benches, super::benches);
}
criterion_main!(group::mavlink_benches);
