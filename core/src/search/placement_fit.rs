//! The reduced problem seen from the placement alone (docs/model.md (13)): for a placement of
//! the target formation, each vehicle's earliest arrival, and the turning radii that let every
//! vehicle arrive at one forming time T. Optimisers that search the placement only (a
//! search whose dimension does not grow with N) reach it through
//! [`crate::optimizer::Objective::placement_fit`].
//!
//! For a fixed placement the slots are fixed, and the shortest Dubins path of vehicle `i` to
//! its slot with radius `rho` has a length `l_i(rho)` that never decreases with `rho`: a path
//! whose curvature stays below `1 / rho'` also stays below `1 / rho` for `rho < rho'`, so the
//! shortest path under the looser limit is at most as long (Dubins 1957; with every word of
//! the set, [`crate::dubins::WordSet::ALL`], the shortest of the six words is that shortest
//! path). Hence:
//! - the earliest arrival of vehicle `i` is its path at `R_min` flown at `v_max`, and no
//!   candidate of the placement has a forming time below the latest of these
//!   ([`EarliestArrivals::latest_s`], the relaxation of the windows and of separation);
//! - for a forming time `T`, the radii whose arrival window holds `T` form one interval of
//!   `rho` (a monotone length meets the band `[T v_min, T v_max]` in an interval), found by
//!   bisection; where the length jumps over the band (the shortest path gains a loop), no
//!   radius arrives at `T` and the earliest `T` beyond the jump is known from the length just
//!   past it ([`PlacementFit::fit`]).
//!
//! With another word set or the profile speed model the length or the window need not be
//! monotone in `rho`; the same fit is then a heuristic, and [`PlacementFit::drift`] says
//! `None`, so no bound is called proven.

use crate::pose::Pose;

/// Each vehicle's earliest arrival at its slot for one placement.
#[derive(Debug, Clone, PartialEq)]
pub struct EarliestArrivals {
    /// The slot poses, indexed by slot.
    pub slots: Vec<Pose>,
    /// The slot of each vehicle (the problem's assignment rule, for paths at `R_min`).
    pub assignment: Vec<usize>,
    /// The arrival window of each vehicle on its path at `R_min`, seconds.
    pub windows_s: Vec<[f64; 2]>,
    /// The latest earliest arrival, `max_i windows_s[i][0]`, seconds: no candidate of this
    /// placement forms earlier (infinite when a slot cannot be built or reached).
    pub latest_s: f64,
    /// Dubins queries spent.
    pub dubins_queries: usize,
}

/// What a fit aims at, besides the earliest forming time of the placement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitAim<'a> {
    /// The forming time is at least this, seconds (0: the earliest the placement allows).
    /// When it is later than the placement's earliest, the latest vehicle is stretched to
    /// arrive then at full speed.
    pub not_before_s: f64,
    /// Where in its window a vehicle that must be stretched is put, in `[0, 1]`: its latest
    /// arrival aimed at `T (1 + f (v_max / v_min - 1))`, i.e. under constant speeds a path of
    /// length `T (v_min + f (v_max - v_min))`: 0 is the least stretch (it flies at `v_min`),
    /// 1 the most (at `v_max`).
    pub window_fraction: f64,
    /// One window fraction per vehicle instead of [`FitAim::window_fraction`] for all
    /// (`None`: the common one). With them no vehicle is singled out to set the forming
    /// time: a vehicle at fraction 1 arrives at T at full speed, and where no vehicle does, the
    /// candidate forms earlier than aimed (its T is the evaluation's, docs/model.md (3)).
    pub vehicle_fractions: Option<&'a [f64]>,
    /// How close to its aim each stretched vehicle's latest arrival must come, as a fraction
    /// of its window's width (the bisection stops there).
    pub tolerance: f64,
    /// Whether a vehicle whose length jumps over its window (or stays short of it on every
    /// radius) keeps the radius just short of it, for the evaluation to elongate its path
    /// ([`crate::problem::Elongation::Fallback`]), or `R_min` where no elongation reaches from
    /// there (its path needs the most extra length, which a loiter of `R_min` may reach);
    /// otherwise T moves past the jump, to the radius that gains the loop (or, with
    /// [`FitAim::loiter`], no later than a loiter needs).
    pub elongate: bool,
    /// Radii to stay near, one per vehicle (`None`: the fit searches each vehicle's whole
    /// radius interval). With them, each vehicle first tries its own radius (kept when its
    /// window meets the aim there, or when its path is too short there and the evaluation
    /// elongates it to T, docs/model.md (13b)), then the nearest radius on either side that
    /// meets the aim, and only then the whole interval. A window can be met in more than one
    /// way: on a radius whose path has the aimed length, or on a shorter radius whose path is
    /// elongated; and the search of the whole interval elongates only at the interval's end or
    /// where the length jumps, and where no elongation exists there, moves T past the jump. A
    /// search that moves a plan a little (a polish) must keep the plan's own way.
    pub near_radii_m: Option<&'a [f64]>,
    /// Whether a vehicle whose length jumps over its window at the forming time, and that no
    /// elongation reaches there, moves T no later than its path at `R_min` with one loiter
    /// of `R_min` needs (docs/model.md (13b): a loiter adds every length from `2 pi R_min`
    /// up, the trombone only up to a bound on a short straight), rather than past the jump;
    /// only with the elongation fallback. Off, T moves past the jump, to the radius that
    /// gains the loop.
    pub loiter: bool,
}

impl FitAim<'_> {
    /// The common aim: T at least `not_before_s`, every stretched vehicle at `window_fraction`.
    pub fn common(not_before_s: f64, window_fraction: f64) -> FitAim<'static> {
        FitAim {
            not_before_s,
            window_fraction,
            vehicle_fractions: None,
            tolerance: crate::objective::FIT_AIM_TOLERANCE,
            elongate: true,
            near_radii_m: None,
            loiter: false,
        }
    }

    /// This aim without elongation ([`FitAim::elongate`]).
    pub fn without_elongation(self) -> Self {
        FitAim {
            elongate: false,
            ..self
        }
    }

    /// The radius to stay near for vehicle `i` ([`FitAim::near_radii_m`]).
    pub fn near_radius_of(&self, i: usize) -> Option<f64> {
        self.near_radii_m
            .and_then(|r| r.get(i).copied())
            .filter(|r| r.is_finite())
    }

    /// The window fraction aimed at for vehicle `i`.
    pub fn fraction_of(&self, i: usize) -> f64 {
        self.vehicle_fractions
            .and_then(|f| f.get(i).copied())
            .unwrap_or(self.window_fraction)
    }
}

/// The radii fitted to one placement.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedPlacement {
    /// The decision vector (the free placement variables, then one radius per vehicle), each
    /// vehicle's window holding [`FittedPlacement::formation_time_s`]; `None` when a vehicle
    /// cannot arrive that late even on its largest radius (then no later T helps either).
    pub x: Option<Vec<f64>>,
    /// The forming time the radii were fitted to, seconds: the earliest T at least
    /// [`FitAim::not_before_s`] that every vehicle's radius interval allows.
    pub formation_time_s: f64,
    /// Dubins queries spent.
    pub dubins_queries: usize,
    /// Whether some vehicle's radius was left short for the evaluation to elongate
    /// ([`FitAim::elongate`]).
    pub elongated: bool,
}

/// The fits of every vertex of the window fractions at one placement
/// ([`PlacementFit::fit_vertices`]).
#[derive(Debug, Clone, PartialEq)]
pub struct VertexFits {
    /// One fit per vertex `v` in `0..2^n`, vehicle `i` at fraction `(v >> i) & 1`.
    pub fits: Vec<FittedPlacement>,
    /// Dubins queries spent on them all, work shared by several vertices counted once (a view
    /// that shares work leaves each fit's own [`FittedPlacement::dubins_queries`] at 0).
    pub dubins_queries: usize,
}

/// The most vehicles [`PlacementFit::fit_vertices`] fits the vertices of (`2^20` vertices).
pub const MAX_VERTEX_VEHICLES: usize = 20;

/// Where a decision vector sits in the fitted parametrisation: its forming time and each
/// vehicle's window fraction (the inverse of a fit with [`FitAim::vehicle_fractions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WindowFractions {
    /// The decision vector's forming time, seconds.
    pub formation_time_s: f64,
    /// Each vehicle's fraction in `[0, 1]`: its latest arrival is `T (1 + f (v_max / v_min -
    /// 1))` ([`FitAim::window_fraction`]); 0 for a vehicle whose speed range is one value or
    /// whose path is elongated to `T v_min`.
    pub fractions: Vec<f64>,
}

/// How the slots move along one placement variable, for a proven lower bound of T between
/// sampled placements.
///
/// When the variable moves by `delta >= 0` in the direction `forward_sign`, every slot moves
/// forward along a flyable path of length `metres_per_unit * delta` whose turns have a radius
/// of at least `turn_radius_m` (a circle's slots slide along the circle). Then for any vehicle
/// with `R_min <= turn_radius_m`, by the triangle inequality of the Dubins distance `D`:
/// `D(start, slot(p)) >= D(start, slot(p + forward_sign * delta)) - metres_per_unit * delta`,
/// a one-sided Lipschitz bound (the Dubins distance itself is not continuous in the goal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotDrift {
    /// Index of the variable into [`crate::formation::Formation::variables`].
    pub variable: usize,
    /// `+1` when the slots move forward as the variable grows, `-1` when as it falls.
    pub forward_sign: f64,
    /// Path length of each slot's motion per unit of the variable, metres.
    pub metres_per_unit: f64,
    /// Smallest turning radius along those motions, metres.
    pub turn_radius_m: f64,
}

/// The bound that a [`SlotDrift`] gives on the earliest forming time: for placements `p` and
/// `p' = p + forward_sign * delta` along the free variable `variable` (`delta >= 0`),
/// `T(p) >= T(p') - seconds_per_unit * delta`, where `T` is [`EarliestArrivals::latest_s`]
/// (each vehicle's earliest arrival drops by at most `metres_per_unit * delta / v_max`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarliestDrift {
    /// Index of the variable among the free placement variables.
    pub variable: usize,
    /// `+1` when the slots move forward as the variable grows, `-1` when as it falls.
    pub forward_sign: f64,
    /// The one-sided slope bound, seconds per unit of the variable: the drift's
    /// `metres_per_unit` over the smallest `v_max` of the vehicles.
    pub seconds_per_unit: f64,
}

/// The placement-level interface of an objective whose decision vector is the placement
/// followed by one turning radius per vehicle (module docs). `None` from a method means the
/// caller's budget is spent (a counting wrapper refuses the work).
pub trait PlacementFit: Sync {
    /// Number of free placement variables (the first entries of a decision vector).
    fn placement_dimension(&self) -> usize;

    /// Number of vehicles (one radius each after the placement).
    fn vehicle_count(&self) -> usize;

    /// The earliest arrivals at the placement `placement` (free variables only).
    fn earliest(&self, placement: &[f64]) -> Option<EarliestArrivals>;

    /// Radii for `placement` such that every vehicle's arrival window holds one forming time,
    /// the earliest that `aim` allows; `earliest` is [`PlacementFit::earliest`] of the same
    /// placement.
    fn fit(&self, placement: &[f64], earliest: &EarliestArrivals, aim: FitAim<'_>)
        -> Option<FittedPlacement>;

    /// [`PlacementFit::fit`] of `aim` at every vertex of the window fractions: for each `v` in
    /// `0..2^n`, vehicle `i` at fraction `(v >> i) & 1` (in place of
    /// [`FitAim::vehicle_fractions`]), in that order. `None` as for `fit`, or for more than
    /// [`MAX_VERTEX_VEHICLES`] vehicles. The default fits each vertex in turn; a view that
    /// fits each vehicle on its own once the forming time is set can fit each vehicle at each
    /// end once, `2 n` vehicle fits instead of `n 2^n`.
    fn fit_vertices(
        &self,
        placement: &[f64],
        earliest: &EarliestArrivals,
        aim: FitAim<'_>,
    ) -> Option<VertexFits> {
        let n = self.vehicle_count();
        if n > MAX_VERTEX_VEHICLES {
            return None;
        }
        let mut fractions = vec![0.0; n];
        let mut out = VertexFits {
            fits: Vec::with_capacity(1 << n),
            dubins_queries: 0,
        };
        for v in 0..(1usize << n) {
            for (i, f) in fractions.iter_mut().enumerate() {
                *f = ((v >> i) & 1) as f64;
            }
            let fit = self.fit(
                placement,
                earliest,
                FitAim {
                    vehicle_fractions: Some(&fractions),
                    ..aim
                },
            )?;
            out.dubins_queries += fit.dubins_queries;
            out.fits.push(fit);
        }
        Some(out)
    }

    /// Whether [`EarliestArrivals::latest_s`] is a proven lower bound of the forming time of
    /// every candidate of its placement: under constant speeds, with every Dubins word (the
    /// length is then monotone in the radius, module docs) and the fixed assignment (the
    /// optimal one also tries the identity and the conflict repair's swaps).
    fn earliest_is_bound(&self) -> bool;

    /// The forming time and window fractions of the decision vector `x` (placement, then one
    /// radius per vehicle): the point of the fitted parametrisation that `x` corresponds to, up
    /// to the fit's tolerance. `None` when `x` has no finite forming time, does not match the
    /// objective's dimension, or the view does not provide it (the default).
    fn window_fractions(&self, _x: &[f64]) -> Option<WindowFractions> {
        None
    }

    /// The drift bound of the earliest forming time between placements: `Some` only when
    /// [`PlacementFit::earliest_is_bound`] holds, the formation declares a [`SlotDrift`] of a
    /// free variable, and its turn radius is at least every vehicle's `R_min` (so each slot's
    /// motion is flyable by every vehicle).
    fn drift(&self) -> Option<EarliestDrift>;
}
