//! PERFORM: the Performance Evaluation and Review Framework of Robotic Missions.
//!
//! This crate will hold the mission model (missions, tasks, events, behaviours, scenarios),
//! metric extraction from trajectory logs, the scoring tree of IT2 fuzzy systems, and runs.
#![deny(missing_docs)]
