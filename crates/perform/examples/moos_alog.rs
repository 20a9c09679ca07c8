//! Reads the real MOOS-IvP transit log and checks its total distance and duration against
//! the reference metrics computed independently (fixtures/data/moos/transit.json).

use perform::alog::{Alog, AlogTrackOptions};
use perform::metrics::total_distance;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/data/moos/transit.alog"
    );
    let log = Alog::read(path)?;
    let track = log.track(&AlogTrackOptions::default())?;
    assert_eq!(log.duplicates_removed(), 770);
    assert!((total_distance(&track) - 415.867).abs() < 5e-4);
    assert!((track.duration() - 256.51368).abs() < 1e-6);
    Ok(())
}
