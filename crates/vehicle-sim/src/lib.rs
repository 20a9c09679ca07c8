//! Simulation of a differential-thrust marine vehicle.
//!
//! This crate will hold the 3-DOF vehicle model, heading and speed controllers, guidance
//! (waypoints, line of sight, lawnmower, field following, station keeping), sensors (positioning,
//! lidar, ultrasonic), battery, events, fault injection and CSV logs.
#![deny(missing_docs)]
