//! What the plan knows, and the sensors' supervision of the manoeuvre.
//!
//! The paper's car "does not have any prior information about the
//! environment". The plan knows a body once any ultrasonic reading has
//! returned from it (object level: from then on its shape is known), and at
//! the hand-over the slot as a park-assist measures it while passing: the
//! bodies that bound it (the kerb, the parked cars or the wall at its ends).
//!
//! During the manoeuvre the supervisor reads every tick's readings against
//! what the plan knew:
//! - a reading from a static body the plan did not know (the reading is
//!   shorter than the plan's world predicts there) makes it known; when the
//!   rest of the plan no longer clears it the car stops and replans;
//! - a reading from a moving body stops the car while the body is within
//!   [`MOVING_MARGIN_M`] of the next [`LOOK_AHEAD_M`] of the plan, and the
//!   car waits until it has passed (at most [`MAX_WAIT_TICKS`]).

use super::clearance::{body_box, Clearance};
use super::tracker::PathTracker;
use crate::vehicle::VehicleSpec;
use crate::world::{ParkingSlot, World};

/// Clearance a moving body must keep from the next stretch of the plan,
/// metres.
pub const MOVING_MARGIN_M: f64 = 0.4;
/// Stretch of the plan ahead watched for moving bodies, metres.
pub const LOOK_AHEAD_M: f64 = 3.0;
/// Longest wait for a moving body, ticks.
pub const MAX_WAIT_TICKS: u32 = 600;
/// Reach of the slot's measurement beyond its ends and below its kerb,
/// metres.
pub const SLOT_REACH_M: f64 = 0.6;

/// The bodies the plan knows, and the supervisor's wait.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Supervisor {
    /// Per body of the world: the plan knows it.
    pub known: Vec<bool>,
    /// Ticks waited so far for a moving body.
    pub waited: u32,
}

impl Supervisor {
    /// Marks as known the static bodies that bound `slot` (the slot as
    /// measured at the hand-over).
    pub fn measure_slot(&mut self, world: &World, slot: &ParkingSlot) {
        self.known.resize(world.bodies.len(), false);
        let (x0, x1) = (slot.x_min_m - SLOT_REACH_M, slot.x_max_m + SLOT_REACH_M);
        let (y0, y1) = (slot.kerb_y_m - SLOT_REACH_M, slot.kerb_y_m + slot.depth_m);
        for (k, b) in self.known.iter_mut().zip(&world.bodies) {
            if b.active && !b.moving {
                let [bx0, by0, bx1, by1] = body_box(b);
                if bx0 <= x1 && bx1 >= x0 && by0 <= y1 && by1 >= y0 {
                    *k = true;
                }
            }
        }
    }

    /// Learns the static bodies the sensors have returned from (`seen`, per
    /// body); true when one of them was not known before.
    pub fn learn(&mut self, world: &World, seen: &[bool]) -> bool {
        self.known.resize(world.bodies.len(), false);
        let mut new = false;
        for ((k, &s), b) in self.known.iter_mut().zip(seen).zip(&world.bodies) {
            if s && !*k && b.active && !b.moving {
                *k = true;
                new = true;
            }
        }
        new
    }

    /// The static bodies the plan knows, against the footprint of `vehicle`.
    pub fn clearance<'a>(&self, world: &'a World, vehicle: &VehicleSpec) -> Clearance<'a> {
        Clearance::among(world, vehicle, |i, b| {
            !b.moving && self.known.get(i).copied().unwrap_or(false)
        })
    }

    /// True when a moving body the sensors have returned from (`seen`)
    /// comes within [`MOVING_MARGIN_M`] of the next [`LOOK_AHEAD_M`] of the
    /// plan `tracker` follows.
    pub fn moving_in_the_way(
        &self,
        world: &World,
        seen: &[bool],
        vehicle: &VehicleSpec,
        tracker: &PathTracker,
    ) -> bool {
        let watched = |i: usize, b: &crate::world::Body| {
            b.moving && b.active && seen.get(i).copied().unwrap_or(false)
        };
        if !world.bodies.iter().enumerate().any(|(i, b)| watched(i, b)) {
            return false;
        }
        let clear = Clearance::among(world, vehicle, watched);
        let n = (LOOK_AHEAD_M / super::moves::SAMPLE_STEP_M) as usize;
        !clear.samples_clear(tracker.remaining_samples().take(n), MOVING_MARGIN_M)
    }
}
