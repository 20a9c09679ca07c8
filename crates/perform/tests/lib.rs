//! Integration tests of the perform crate, one module per topic.

mod alog;
mod formats;
mod hostile;
mod metrics;
mod mission;
mod ompl;
mod param;
mod report_schema;
mod ros2;
mod run;
mod scenario;
mod score;
mod study;
mod vary;

/// Path of a file under the repository's `fixtures/`.
pub fn fixture(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}
