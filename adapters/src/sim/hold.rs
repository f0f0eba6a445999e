//! What the vehicles fly after arrival, so the run shows the formation holding: an orbit of
//! the formation's circle (the paper's observation circle) at the formation speed, or a
//! straight flight along the slot headings for formations that translate.

use reform_core::Pose;
use serde::{Deserialize, Serialize};

/// Relative tolerance of the circle test in [`HoldPattern::infer`]: slots computed from
/// docs/model.md (8), (9) lie on their circle to rounding (about 1e-15 relative); 1e-6 accepts them
/// and rejects any formation that is not a circle by more than a millimetre per kilometre.
const CIRCLE_FIT_TOLERANCE: f64 = 1e-6;

/// Smallest |sin| of the angle between two slot normals for them to fix a centre: below it
/// the normals are (nearly) parallel and the slots do not lie on one finite circle.
const PARALLEL_NORMALS_SIN: f64 = 1e-9;

/// The pattern flown after arrival.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum HoldPattern {
    /// Orbit a circle through the slot poses.
    Orbit {
        /// Centre, east, metres.
        centre_x_m: f64,
        /// Centre, north, metres.
        centre_y_m: f64,
        /// Radius, metres.
        radius_m: f64,
        /// `true` for counter-clockwise flight.
        anticlockwise: bool,
    },
    /// Keep flying straight along the slot heading.
    Straight,
}

impl HoldPattern {
    /// The pattern that the slot poses imply: an orbit when every slot lies on one circle with
    /// its heading tangent to it in one sense (as docs/model.md (8), (9) slots do), else straight.
    pub fn infer(slots: &[Pose]) -> HoldPattern {
        let [a, b, ..] = slots else {
            return HoldPattern::Straight;
        };
        // Left normals n = (-sin psi, cos psi); centre c = p_a + t_a n_a = p_b + t_b n_b.
        let na = (-a.heading.sin(), a.heading.cos());
        let nb = (-b.heading.sin(), b.heading.cos());
        let cross = na.0 * nb.1 - na.1 * nb.0;
        if cross.abs() < PARALLEL_NORMALS_SIN {
            return HoldPattern::Straight;
        }
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let t_a = (dx * nb.1 - dy * nb.0) / cross;
        let (cx, cy) = (a.x + t_a * na.0, a.y + t_a * na.1);
        let radius = t_a.abs();
        let anticlockwise = t_a > 0.0;
        let sign = if anticlockwise { 1.0 } else { -1.0 };
        let tolerance = CIRCLE_FIT_TOLERANCE * radius.max(1.0);
        let on_circle = slots.iter().all(|p| {
            // The centre must sit at `sign * radius` along the slot's left normal.
            let ex = p.x - sign * radius * p.heading.sin() - cx;
            let ey = p.y + sign * radius * p.heading.cos() - cy;
            ex.hypot(ey) <= tolerance
        });
        if on_circle && radius > 0.0 {
            HoldPattern::Orbit {
                centre_x_m: cx,
                centre_y_m: cy,
                radius_m: radius,
                anticlockwise,
            }
        } else {
            HoldPattern::Straight
        }
    }

    /// Signed curvature of the pattern, 1/m (positive = left).
    pub fn curvature_per_m(&self) -> f64 {
        match *self {
            HoldPattern::Orbit {
                radius_m,
                anticlockwise,
                ..
            } => {
                if anticlockwise {
                    1.0 / radius_m
                } else {
                    -1.0 / radius_m
                }
            }
            HoldPattern::Straight => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, TAU};

    fn circle_slots(cx: f64, cy: f64, r: f64, n: usize, theta0: f64, ccw: bool) -> Vec<Pose> {
        (0..n)
            .map(|i| {
                let th = theta0 + TAU * i as f64 / n as f64;
                let h = if ccw { th + FRAC_PI_2 } else { th - FRAC_PI_2 };
                Pose::new(cx + r * th.cos(), cy + r * th.sin(), h)
            })
            .collect()
    }

    #[test]
    fn circle_slots_give_their_circle() {
        for ccw in [true, false] {
            let h = HoldPattern::infer(&circle_slots(300.0, 300.0, 200.0, 3, 0.7, ccw));
            let HoldPattern::Orbit {
                centre_x_m,
                centre_y_m,
                radius_m,
                anticlockwise,
            } = h
            else {
                panic!("expected an orbit, got {h:?}");
            };
            assert!((centre_x_m - 300.0).abs() < 1e-9 && (centre_y_m - 300.0).abs() < 1e-9);
            assert!((radius_m - 200.0).abs() < 1e-9 && anticlockwise == ccw);
        }
    }

    #[test]
    fn a_line_abreast_holds_straight() {
        let slots: Vec<Pose> = (0..3).map(|i| Pose::new(0.0, 50.0 * i as f64, 0.3)).collect();
        assert_eq!(HoldPattern::infer(&slots), HoldPattern::Straight);
    }

    #[test]
    fn a_slot_off_the_circle_holds_straight() {
        let mut slots = circle_slots(0.0, 0.0, 100.0, 4, 0.0, true);
        slots[3].x += 1.0;
        assert_eq!(HoldPattern::infer(&slots), HoldPattern::Straight);
        assert_eq!(HoldPattern::infer(&slots[..1]), HoldPattern::Straight);
    }
}
