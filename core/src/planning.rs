//! The problem and its plan: vehicles, formations, slot assignment, arrival windows, the objective, exact separation, the planner, the plan file and its re-check.

pub mod arrival;
pub mod assignment;
pub mod formation;
pub mod objective;
pub mod path_family;
pub mod plan;
pub mod plan_check;
pub mod planner;
pub mod problem;
pub mod separation;
pub mod separation_broad_phase;
pub mod vehicle;
