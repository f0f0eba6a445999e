let (from, to) = (reform_core::Pose::new(0.0, 0.0, 0.0), reform_core::Pose::new(600.0, 300.0, 1.0));
