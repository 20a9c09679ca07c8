//! What can go wrong writing a run for a viewer.

use std::path::PathBuf;

/// An export that could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// GeoJSON asked for a scenario without `[origin]`: its world frame has no place on
    /// the Earth. Fix: add `[origin]` with `lat` and `lon` (degrees, WGS 84) to the scenario.
    #[error(
        "GeoJSON needs the scenario's place on the Earth: add [origin] with lat and lon (degrees north and east, WGS 84) to {}",
        scenario.display()
    )]
    NoOrigin {
        /// The scenario file.
        scenario: PathBuf,
    },
    /// A world position that the scenario's origin cannot turn into latitude and longitude
    /// (farther than [`grid::geo::MAX_GEODETIC_EXTENT`] from it, or past UTM's latitudes).
    #[error("cannot place {what} on the Earth")]
    Geo {
        /// What was being placed, e.g. `trajectory of "PRM" (instance 0)`.
        what: String,
        /// Why.
        #[source]
        source: grid::geo::GeoError,
    },
    /// A time that is negative, not finite or beyond [`crate::export::mcap::MAX_TIME`]
    /// (136 years, the seconds a Foxglove timestamp holds).
    #[error("time {t} s of {what} cannot be an MCAP log time (finite, 0 to 4294967295 s)")]
    InvalidTime {
        /// The time, s.
        t: f64,
        /// Whose time.
        what: String,
    },
    /// A message that could not be encoded (protobuf or JSON).
    #[error("cannot encode a message on {topic}")]
    Encode {
        /// The topic.
        topic: String,
        /// The encoder's reason.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The MCAP writer failed (an I/O error, too many channels).
    #[error("cannot write MCAP file {}", path.display())]
    Mcap {
        /// The file.
        path: PathBuf,
        /// The writer's reason.
        #[source]
        source: mcap::McapError,
    },
}
