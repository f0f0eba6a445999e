//! A formation written outside the formations crate, registered through typetag, read from a
//! scenario file and turned into slots like the built-in ones: the proof that reform's
//! formations are plug-ins.
//!
//! The formation is a V whose opening angle is itself a placement variable, so the planner
//! searches the angle together with the position (the heading is pinned in the scenario). It reuses the public slot
//! machinery of `reform-formations` (the wedge pattern, the `Placement` table and the rigid
//! transform of `SlotOffset`), and adds one variable of its own.
//!
//! It prints the formation's variables, then plans the reconfiguration with the planner of
//! `reform_core::planner` and the scenario's optimiser (the default hybrid when the file names none,
//! through `reform_scenario::Scenario::into_run`),
//! exactly as `reform plan` does for the built-in formations, and prints each vehicle's slot,
//! path and speed.
//!
//! Run: `cargo run --release --example custom_formation [SCENARIO.toml]` (without an argument
//! it reads the scenario embedded below).

use reform_core::formation::{Formation, PlacementVariable};
use reform_core::CoreError;
use reform_formations::placement::{Placement, PLACEMENT_DIMENSION};
use reform_formations::slot_patterns;
use reform_scenario::Scenario;
use serde::{Deserialize, Serialize};

/// A V of `spacing_m` between neighbours on an arm whose included angle (degrees) the planner
/// chooses within `angle_range_deg`; the leader sits at the placement's reference point.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariableV {
    /// Distance between consecutive slots on an arm, metres.
    spacing_m: f64,
    /// Bounds of the included angle, degrees, within (0, 180].
    angle_range_deg: [f64; 2],
    /// Where the leader may be put (the built-in placement table).
    placement: Placement,
}

#[typetag::serde(name = "variable_v")]
impl Formation for VariableV {
    fn validate(&self, n: usize) -> Result<(), CoreError> {
        CoreError::check_positive("formation.spacing_m", self.spacing_m)?;
        let [lo, hi] = self.angle_range_deg;
        CoreError::check_positive("formation.angle_range_deg[0]", lo)?;
        CoreError::check_finite("formation.angle_range_deg[1]", hi)?;
        if lo > hi || hi > 180.0 {
            return Err(CoreError::invalid(
                "formation.angle_range_deg",
                format!("[{lo}, {hi}]"),
                "must satisfy 0 < lo <= hi <= 180",
            ));
        }
        self.placement.validate("formation.placement")?;
        if n == 0 {
            return Err(CoreError::invalid("vehicles", 0, "needs at least one vehicle"));
        }
        Ok(())
    }

    fn variables(&self) -> Vec<PlacementVariable> {
        let mut v = self.placement.variables();
        v.push(PlacementVariable {
            name: "angle".into(),
            unit: "rad".into(),
            lower: self.angle_range_deg[0].to_radians(),
            upper: self.angle_range_deg[1].to_radians(),
            periodic: false,
            pinned: None,
        });
        v
    }

    fn slots(&self, placement: &[f64], n: usize) -> Result<Vec<reform_core::Pose>, CoreError> {
        if placement.len() != PLACEMENT_DIMENSION + 1 {
            return Err(CoreError::Dimension {
                field: "placement".into(),
                expected: PLACEMENT_DIMENSION + 1,
                got: placement.len(),
            });
        }
        let half = placement[PLACEMENT_DIMENSION] / 2.0;
        let offsets = slot_patterns::wedge(n, self.spacing_m * half.cos(), self.spacing_m * half.sin());
        Placement::place(&offsets, &placement[..PLACEMENT_DIMENSION])
    }
}

/// The paper's three UAVs (heading east) re-forming into the variable V ahead of them.
const SCENARIO: &str = r#"
seed = 11

[planner]
d_min_m = 40.0

[budget]
iterations = 100

[[vehicles]]
id = "uav1"
x_m = 0.0
y_m = 0.0
heading_deg = 0.0
v_min_mps = 15.0
v_max_mps = 20.0
r_min_m = 150.0

[[vehicles]]
id = "uav2"
x_m = -100.0
y_m = -100.0
heading_deg = 0.0
v_min_mps = 15.0
v_max_mps = 20.0
r_min_m = 150.0

[[vehicles]]
id = "uav3"
x_m = 100.0
y_m = -100.0
heading_deg = 0.0
v_min_mps = 15.0
v_max_mps = 20.0
r_min_m = 150.0

[formation]
type = "variable_v"
spacing_m = 120.0
angle_range_deg = [40.0, 140.0]

[formation.placement]
x_range_m = [600.0, 1200.0]
y_range_m = [-300.0, 300.0]
heading_deg = 0.0
"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scenario = match std::env::args().nth(1) {
        Some(path) => Scenario::from_path(&path)?,
        None => Scenario::from_toml_str(SCENARIO)?,
    };
    let target = &scenario.problem.target;
    println!(
        "formation {} ({} vehicles)",
        target.typetag_name(),
        scenario.problem.vehicles.len()
    );
    let vars = target.variables();
    for v in &vars {
        match v.pinned {
            Some(x) => println!("  {:<8} pinned at {x:.4} {}", v.name, v.unit),
            None => println!(
                "  {:<8} free in [{:.4}, {:.4}] {}",
                v.name, v.lower, v.upper, v.unit
            ),
        }
    }
    // The scenario's optimiser and budget, or the defaults (the hybrid, the planner's budget).
    let plan = scenario.into_run()?.plan()?;
    println!(
        "planned with {} ({} evaluations, seed {}): decision variables {:?}",
        plan.optimizer.optimizer,
        plan.optimizer.evaluations,
        plan.seed,
        plan.decision_variables
            .iter()
            .map(|d| format!("{} = {:.4} {}", d.name, d.value, d.unit))
            .collect::<Vec<_>>()
    );
    for v in &plan.vehicles {
        println!(
            "  {:<6} slot {} at ({:>8.2}, {:>8.2}) {:>7.2} deg  {} rho {:>6.1} m  length {:>7.1} m  speed {:>5.2} m/s",
            v.id,
            v.slot + 1,
            v.slot_pose.x,
            v.slot_pose.y,
            v.slot_pose.heading.to_degrees(),
            v.path.shape(),
            v.path.min_radius_m(),
            v.length_m(),
            v.speed_mps
        );
    }
    println!(
        "formation time {:.2} s, min separation {:.1} m, success {}{}",
        plan.formation_time_s,
        plan.min_separation_m(),
        plan.success(),
        plan.violations()
            .iter()
            .map(|v| format!("; {v}"))
            .collect::<String>()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    //! `cargo test` runs the example's scenario (`test = true` in the root manifest) and checks
    //! the plan against the geometry of the V, independently of the formation's code.
    use super::*;

    /// The best forming time known for the embedded scenario under the radii alone, 31.32 s
    /// (uav1 and uav2 on 626.3 m paths at full speed), rounded up to the 5 ms of its two
    /// decimals; the default elongation fallback plans 31.02 s (uav3 on a trombone).
    const OPTIMUM_S: f64 = 31.325;

    #[test]
    fn other_seeds_reach_the_same_forming_time() {
        for seed in [1, 2, 3] {
            let mut scenario = Scenario::from_toml_str(SCENARIO).expect("the embedded scenario parses");
            scenario.seed = seed;
            let plan = scenario.into_run().expect("valid problem").plan().expect("plans");
            assert!(plan.success(), "seed {seed}: {:?}", plan.violations());
            assert!(
                plan.formation_time_s <= OPTIMUM_S,
                "seed {seed}: {} s, where {OPTIMUM_S} s is feasible",
                plan.formation_time_s
            );
        }
    }

    #[test]
    fn the_embedded_scenario_plans_a_v_whose_angle_is_in_range() {
        let scenario = Scenario::from_toml_str(SCENARIO).expect("the embedded scenario parses");
        let plan = scenario.into_run().expect("valid problem").plan().expect("plans");
        assert!(plan.success(), "{:?}", plan.violations());
        // The default optimiser reaches the 31.32 s that is feasible here (a PSO seed trapped
        // at 36.17 s with the angle on its lower bound once).
        assert!(
            plan.formation_time_s <= OPTIMUM_S,
            "{} s, where {OPTIMUM_S} s is feasible",
            plan.formation_time_s
        );
        assert!(plan.min_separation_m() >= 40.0, "{}", plan.min_separation_m());
        // The searched angle, within the configured range.
        let angle = plan.decision_variable("angle").expect("the V's angle is named");
        assert!(
            (40f64.to_radians()..=140f64.to_radians()).contains(&angle),
            "{angle}"
        );
        // Three slots of a V: two at the spacing from the leader, the wing tips 2 s sin(a/2)
        // apart (law of cosines), whichever vehicle took which slot.
        let p: Vec<_> = plan.vehicles.iter().map(|v| v.slot_pose).collect();
        let mut d = [
            p[0].distance_to(&p[1]),
            p[0].distance_to(&p[2]),
            p[1].distance_to(&p[2]),
        ];
        d.sort_by(f64::total_cmp);
        let mut want = [120.0, 120.0, 2.0 * 120.0 * (angle / 2.0).sin()];
        want.sort_by(f64::total_cmp);
        // 1e-6 m: the rounding of the slot transform is a few ulps of coordinates of about
        // 1000 m (1e-13 m), while a wrong slot would be off by metres.
        for (got, want) in d.iter().zip(want) {
            assert!((got - want).abs() < 1e-6, "slot distances {d:?}, want {want}");
        }
        // Every path ends on its slot pose, all with the heading pinned at 0.
        for v in &plan.vehicles {
            let end = v.path.end();
            assert!(
                end.distance_to(&v.slot_pose) < 1e-6,
                "{}: {end:?} vs {:?}",
                v.id,
                v.slot_pose
            );
            assert!(reform_core::angle::signed_difference(v.slot_pose.heading, 0.0).abs() < 1e-12);
        }
    }
}
