//! The fits of every vertex of the window fractions at once (`PlacementFit::fit_vertices`):
//! the same fits as one `PlacementFit::fit` per vertex, for fewer Dubins queries, since each
//! vehicle's fit at an end of its window does not depend on the other vehicles' fractions.

#[path = "common/wide_problem.rs"]
mod wide_problem;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_core::counted::{CountedObjective, QUERIES_PER_VEHICLE};
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::Objective;
use reform_core::placement_fit::{
    EarliestArrivals, EarliestDrift, FitAim, FittedPlacement, PlacementFit, MAX_VERTEX_VEHICLES,
};
use reform_optimizers::fitted_swarm::FIT_TOLERANCE;
use wide_problem::wide_problem;

/// The fitted parametrisation's aim of a forming time of at least `not_before_s` (the
/// fractions are the vertices').
fn vertex_aim(not_before_s: f64) -> FitAim<'static> {
    FitAim {
        tolerance: FIT_TOLERANCE,
        ..FitAim::common(not_before_s, 0.5)
    }
}

#[test]
fn the_vertices_fitted_at_once_are_the_fits_of_each_vertex() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let (mut shared, mut alone, mut moved_t) = (0, 0, 0);
    for (vehicles, seed) in [(3, 8006), (3, 8032), (4, 9000), (4, 9031), (5, 10019), (5, 10006)] {
        let problem = wide_problem(vehicles, seed);
        let objective = ReconfigurationObjective::new(&problem).unwrap();
        let space = objective.search_space().clone();
        let k = objective.placement_dimension();
        for _ in 0..12 {
            let placement: Vec<f64> = (0..k)
                .map(|j| rng.random_range(space.lower[j]..=space.upper[j]))
                .collect();
            let earliest = objective.earliest(&placement).unwrap();
            let delay = rng.random_range(0.0..2.0);
            let aim = vertex_aim(earliest.latest_s * (1.0 + delay));
            let all = objective.fit_vertices(&placement, &earliest, aim).unwrap();
            assert_eq!(all.fits.len(), 1 << vehicles);
            let mut spent = 0;
            for (v, fit) in all.fits.iter().enumerate() {
                let fractions: Vec<f64> = (0..vehicles).map(|i| ((v >> i) & 1) as f64).collect();
                let one = objective
                    .fit(
                        &placement,
                        &earliest,
                        FitAim {
                            vehicle_fractions: Some(&fractions),
                            ..aim
                        },
                    )
                    .unwrap();
                spent += one.dubins_queries;
                assert_eq!(fit.x, one.x, "{seed} at {placement:?}, delay {delay}, vertex {v}");
                assert_eq!(fit.formation_time_s.to_bits(), one.formation_time_s.to_bits());
                assert_eq!(fit.elongated, one.elongated);
                if one.formation_time_s > aim.not_before_s.max(earliest.latest_s) {
                    moved_t += 1;
                }
            }
            assert!(
                all.dubins_queries <= spent,
                "{} against {spent}",
                all.dubins_queries
            );
            shared += all.dubins_queries;
            alone += spent;
        }
    }
    println!("queries: {shared} at once, {alone} vertex by vertex; {moved_t} fits moved T");
    assert!(2 * shared < alone, "{shared} against {alone}");
}

/// A view that keeps `PlacementFit::fit_vertices`'s default: one fit per vertex.
struct VertexByVertex<'a>(&'a ReconfigurationObjective<'a>);

impl PlacementFit for VertexByVertex<'_> {
    fn placement_dimension(&self) -> usize {
        self.0.placement_dimension()
    }
    fn vehicle_count(&self) -> usize {
        self.0.vehicle_count()
    }
    fn earliest(&self, placement: &[f64]) -> Option<EarliestArrivals> {
        self.0.earliest(placement)
    }
    fn fit(
        &self,
        placement: &[f64],
        earliest: &EarliestArrivals,
        aim: FitAim<'_>,
    ) -> Option<FittedPlacement> {
        self.0.fit(placement, earliest, aim)
    }
    fn earliest_is_bound(&self) -> bool {
        self.0.earliest_is_bound()
    }
    fn drift(&self) -> Option<EarliestDrift> {
        self.0.drift()
    }
}

#[test]
fn the_default_fits_each_vertex_and_counts_every_query() {
    let problem = wide_problem(4, 9031);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let by_vertex = VertexByVertex(&objective);
    let placement = [363.0, 142.6];
    let earliest = objective.earliest(&placement).unwrap();
    let aim = vertex_aim(earliest.latest_s * 1.104);
    let shared = objective.fit_vertices(&placement, &earliest, aim).unwrap();
    let each = by_vertex.fit_vertices(&placement, &earliest, aim).unwrap();
    assert_eq!(each.fits.len(), 16);
    let x = |f: &[FittedPlacement]| f.iter().map(|f| f.x.clone()).collect::<Vec<_>>();
    assert_eq!(x(&shared.fits), x(&each.fits));
    assert_eq!(
        each.dubins_queries,
        each.fits.iter().map(|f| f.dubins_queries).sum::<usize>()
    );
    assert!(shared.dubins_queries < each.dubins_queries);
    // Counted, the shared work is charged once: its queries at QUERIES_PER_VEHICLE n each.
    let counted = CountedObjective::new(&objective, None);
    let view = counted.placement_fit().unwrap();
    let again = view.fit_vertices(&placement, &earliest, aim).unwrap();
    assert_eq!(x(&again.fits), x(&shared.fits));
    assert_eq!(
        counted.evaluations(),
        shared.dubins_queries.div_ceil(QUERIES_PER_VEHICLE * 4)
    );
}

#[test]
fn too_many_vehicles_have_no_vertex_fits() {
    // 2^21 vertices: refused rather than fitted.
    let problem = wide_problem(MAX_VERTEX_VEHICLES + 1, 8000);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    let k = objective.placement_dimension();
    let earliest = objective.earliest(&space.lower[..k]).unwrap();
    let aim = FitAim::common(earliest.latest_s, 0.5);
    assert!(objective
        .fit_vertices(&space.lower[..k], &earliest, aim)
        .is_none());
    assert!(VertexByVertex(&objective)
        .fit_vertices(&space.lower[..k], &earliest, aim)
        .is_none());
}
