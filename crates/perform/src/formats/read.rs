//! One entry point for every log `perform-cli score` reads, told apart by name.

use super::FormatError;
use super::file::read_limited;
use super::nmea::{self, NmeaReport};
use super::ros2::{self, BagOptions, BagReport};
use crate::alog::{Alog, AlogTrackOptions};
use crate::{PerformError, Track};
use grid::geo::GeoFrame;
use grid::{Limit, Limits};
use std::path::Path;

/// The kinds of log a track is read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum LogKind {
    /// A vehicle-sim CSV (any name not listed below).
    Csv,
    /// A MOOS-IvP `.alog`.
    Alog,
    /// NMEA 0183 (`.nmea`, `.log`).
    Nmea,
    /// A ROS 2 bag: an `.mcap` file, a rosbag2 directory or its `metadata.yaml`.
    Ros2Bag,
}

impl LogKind {
    /// The kind of the log at `path`, by its extension (case-insensitive), or
    /// [`LogKind::Ros2Bag`] for a directory.
    pub fn of(path: &Path) -> LogKind {
        if ros2::is_bag(path) {
            return LogKind::Ros2Bag;
        }
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("alog") => LogKind::Alog,
            Some("nmea" | "log") => LogKind::Nmea,
            _ => LogKind::Csv,
        }
    }
}

/// How [`read_track`] reads a log.
#[derive(Clone, Debug, Default)]
pub struct ReadOptions<'a> {
    /// The scenario's geodetic origin, for NMEA and a geodetic alog. By default none.
    pub origin: Option<&'a GeoFrame>,
    /// For an alog: the vehicle and battery. By default [`AlogTrackOptions::default`].
    pub alog: AlogTrackOptions,
    /// For an alog: positions from `NAV_LAT`/`NAV_LONG` through `origin`
    /// ([`Alog::geodetic_track`]). By default false.
    pub geodetic_alog: bool,
    /// For a ROS 2 bag: the topic and the time source. By default [`BagOptions::default`].
    pub bag: BagOptions,
    /// File size and sample bounds. By default [`Limits::DEFAULT`].
    pub limits: Limits,
}

/// A track read from a log, with what reading it found.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldTrack {
    /// The trajectory, world frame.
    pub track: Track,
    /// For an NMEA log: its sentence counts.
    pub nmea: Option<NmeaReport>,
    /// For a ROS 2 bag: the topic read and the bag's topics.
    pub bag: Option<BagReport>,
}

impl FieldTrack {
    fn plain(track: Track) -> FieldTrack {
        FieldTrack {
            track,
            nmea: None,
            bag: None,
        }
    }
}

/// Reads the log at `path` as [`LogKind::of`] tells, within `options.limits` (the file's
/// size; the CSV's rows, the bag topic's messages and every log's samples): CSV as
/// [`crate::read_track`] does, an alog by its `NAV_X`/`NAV_Y` or, with
/// `options.geodetic_alog`, its `NAV_LAT`/`NAV_LONG` through the origin, NMEA through the
/// origin ([`nmea::parse`]), a ROS 2 bag as [`ros2::read`] does.
///
/// # Errors
/// The reader's: [`FormatError::Perform`] for CSV and alog, the errors of [`nmea::parse`]
/// and [`ros2::read`]; [`FormatError::NoOrigin`] for a geodetic read without an origin;
/// [`FormatError::Limit`] and [`FormatError::Io`].
pub fn read_track(path: &Path, options: &ReadOptions<'_>) -> Result<FieldTrack, FormatError> {
    let limits = &options.limits;
    let origin = || {
        options.origin.ok_or_else(|| FormatError::NoOrigin {
            path: path.to_path_buf(),
        })
    };
    let read = match LogKind::of(path) {
        LogKind::Ros2Bag => {
            let read = ros2::read(path, &options.bag, limits)?;
            FieldTrack {
                track: read.track,
                nmea: None,
                bag: Some(read.report),
            }
        }
        LogKind::Nmea => {
            let frame = origin()?;
            let bytes = read_limited(path, limits)?;
            let read = nmea::parse(&String::from_utf8_lossy(&bytes), path, frame)?;
            FieldTrack {
                track: read.track,
                nmea: Some(read.report),
                bag: None,
            }
        }
        LogKind::Alog => {
            let frame = if options.geodetic_alog {
                Some(origin()?)
            } else {
                None
            };
            let bytes = read_limited(path, limits)?;
            // Values are free text; a stray non-UTF-8 byte must not make the log unreadable.
            let log = Alog::parse(
                &String::from_utf8_lossy(&bytes),
                &path.display().to_string(),
            )?;
            FieldTrack::plain(match frame {
                Some(frame) => log.geodetic_track(frame, &options.alog)?,
                None => log.track(&options.alog)?,
            })
        }
        LogKind::Csv => FieldTrack::plain(csv_track(path, limits)?),
    };
    limits
        .check(Limit::Samples, read.track.len() as u64)
        .map_err(|source| FormatError::Limit {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(read)
}

/// A vehicle-sim CSV log within `limits`, as [`crate::read_track`] reads it.
fn csv_track(path: &Path, limits: &Limits) -> Result<Track, FormatError> {
    let log = vehicle_sim::TrajectoryLog::read_csv_file_with(path, limits).map_err(|source| {
        PerformError::Log {
            path: path.to_path_buf(),
            source,
        }
    })?;
    if log.records.is_empty() {
        return Err(PerformError::Csv {
            source_name: path.display().to_string(),
            line: 0,
            reason: "the log has a header but no rows".into(),
        }
        .into());
    }
    Ok(crate::track_from_log(&log)?)
}
