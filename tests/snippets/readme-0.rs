use reform_core::planner::DEFAULT_BUDGET;
let problem = reform_scenario::paper_cases::triangle_to_circle();
let (seed, t) = (7, 30.0);
