use reform_core::planner::DEFAULT_BUDGET;
let problem = reform_scenario::paper_cases::triangle_to_circle();
let vehicles = problem.vehicles.clone();
let plan = reform_core::Planner::new(problem)?.plan(&reform_optimizers::Pso::default(), DEFAULT_BUDGET, 7)?;
