use reform_core::Pose;
let vehicle = reform_scenario::paper_cases::triangle_to_circle().vehicles[0].clone();
let path = reform_core::dubins::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(300.0, 500.0, std::f64::consts::PI), 150.0)?;
