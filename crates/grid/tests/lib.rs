//! Integration tests of the grid crate, one module per topic.

mod checker;
mod common;
mod distance;
mod frame;
mod garbage;
mod geo;
mod geometry;
mod layers;
mod limits;
mod los;
mod map;
mod movingai;
mod obstacle_set;
mod plot;
mod ros;
mod svg;
mod toml_source;
