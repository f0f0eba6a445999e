let starts = vec![reform_core::Pose::new(0.0, 0.0, 0.0), reform_core::Pose::new(-100.0, -100.0, 0.0)];
let slots = vec![reform_core::Pose::new(300.0, 500.0, 3.0), reform_core::Pose::new(500.0, 300.0, 1.6)];
let (radii, v_max) = (vec![150.0, 150.0], vec![20.0, 20.0]);
