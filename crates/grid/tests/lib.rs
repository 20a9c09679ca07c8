//! Integration tests of the grid crate, one module per topic.

mod common;
mod movingai;
