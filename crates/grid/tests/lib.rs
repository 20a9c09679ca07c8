//! Integration tests of the grid crate, one module per topic.

mod checker;
mod common;
mod distance;
mod garbage;
mod layers;
mod los;
mod map;
mod movingai;
mod ros;
mod svg;
