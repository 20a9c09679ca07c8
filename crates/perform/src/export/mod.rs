//! Runs written for viewers and GIS tools (issue 17): one MCAP file per run for Foxglove
//! ([`mcap`]) and the run set as GeoJSON ([`mod@geojson`]), both from the same per-run world
//! ([`scene`]). [`crate::report::write_outputs`] writes them into the output directory when
//! [`crate::report::WriteOptions`] asks.

mod error;
pub mod geojson;
pub mod mcap;
pub mod scene;

pub use error::ExportError;
pub use geojson::{GEOJSON_NAME, geojson};
pub use mcap::{mcap_name, write_mcap};
pub use scene::RunScene;
