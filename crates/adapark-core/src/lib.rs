//! Simulation core of adapark: the vehicle-size-adaptive fuzzy parking
//! planner of Nakrani & Joshi (2021), "An adaptive motion planning algorithm
//! for obstacle avoidance in autonomous vehicle parking", IAES IJ-AI 10(3).
//!
//! Pure Rust, no Python: [`vehicle`] (dimensions, presets, bicycle model),
//! [`world`] (scenarios, obstacles, generator), [`sensors`] (12 ultrasonic
//! sensors, eq. (1)), [`fuzzy`] (Mamdani engine), [`control`] (parking
//! controller, adaptive motion planner, decision module, eqs. (2)-(12)), [`sim`]
//! (one episode), [`batch`] (many episodes) and [`render`] (frames). Units are SI throughout.
#![warn(missing_docs)]

pub mod batch;
pub mod control;
pub mod fuzzy;
pub mod render;
pub mod sensors;
pub mod sim;
pub mod vehicle;
pub mod world;

#[cfg(test)]
mod testing;
