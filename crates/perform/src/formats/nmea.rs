//! NMEA 0183 logs (`.nmea`, `.log`): raw GPS and heading-sensor sentences as a track.
//!
//! # What is read
//!
//! One sentence per line; anything before the line's first `$` (a logger's time stamp) is
//! skipped, lines without `$` are not sentences. Sentences are framed and checksummed by
//! the [`nmea`] crate; of their types these are used:
//!
//! | sentence | gives |
//! | --- | --- |
//! | RMC | UTC time and date, position (status `A` or `D`), speed over ground, course over ground |
//! | GGA | UTC time, position (fix quality above 0) |
//! | VTG | course and speed over ground |
//! | HDT | true heading |
//! | HDG | magnetic heading, deviation and variation: true heading = magnetic + deviation + variation (east positive); without a variation it is not used |
//!
//! RMC and GGA sentences with the same UTC time are one *epoch*, one sample of the track;
//! VTG, HDT and HDG carry no time and belong to the latest epoch before them. A sample's
//! heading is the true heading (HDT, else HDG), or the course over ground where the log has
//! no heading sensor. Time is seconds since the first epoch, across midnight by the RMC date
//! (or, without one, by a jump back of more than 12 h); an epoch earlier than the one before
//! it is dropped. Speed is knots times 1852/3600 m/s.
//!
//! # Bad sentences
//!
//! A wrong checksum, a missing checksum (`*hh`) and a malformed sentence are counted in the
//! [`NmeaReport`] with their lines, and the sentence is skipped: the rest of the log is still
//! read. Other sentence types (GSV, GSA, proprietary ...) are counted as ignored.
//!
//! # Frame
//!
//! Latitude and longitude become world metres through the scenario's `[origin]`
//! ([`GeoFrame`], whose docs give the projection and its error); true headings become world
//! yaw with [`GeoFrame::true_to_grid_yaw`].
//!
//! Grid north and true north: with `projection = "utm"` the frame's y axis is UTM grid
//! north, which differs from true north by the meridian convergence (about
//! Δlon·sin(lat) from the zone's central meridian: up to 2° at a zone's edge at 45° N), and
//! `true_to_grid_yaw` adds it. With the tangent plane (the default) y is true north at the
//! origin and no correction is made; at a point Δx metres east of the origin true north
//! leans from y by about tan(lat)·Δx/R radians (R the Earth's radius): 0.05° at 5 km east at
//! 45° N, 0.08° at 5 km at 60° N, within what a ship's heading sensor resolves. A magnetic
//! HDG without a variation is not turned into a true heading (the deviation alone does not
//! make one): its heading is not used, the sample falls back to the course over ground, and
//! [`NmeaReport::hdg_without_variation`] counts it.

use super::FormatError;
use crate::{Track, TrackSample};
use chrono::{Datelike, Timelike};
use grid::geo::GeoFrame;
use grid::{Real, compass_deg_to_yaw};
use nmea::{Error as NmeaError, ParseResult, SentenceType};
use std::path::Path;

/// Metres per second in a knot.
pub const KNOT: Real = 1852.0 / 3600.0;

/// How many bad sentences a report lists (all are counted).
pub const LISTED_BAD: usize = 20;

/// A sentence that was skipped, and why.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BadSentence {
    /// 1-based line.
    pub line: usize,
    /// Why it was skipped.
    pub reason: String,
}

/// What reading an NMEA log found.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct NmeaReport {
    /// Lines with a sentence (a `$`).
    pub sentences: usize,
    /// RMC, GGA, VTG, HDT and HDG sentences that were used.
    pub used: usize,
    /// Sentences whose checksum did not match.
    pub bad_checksum: usize,
    /// Sentences without a `*hh` checksum.
    pub no_checksum: usize,
    /// Sentences that could not be parsed.
    pub malformed: usize,
    /// Sentences of other types.
    pub ignored: usize,
    /// RMC or GGA sentences without a valid fix (status `V`, quality 0, no position).
    pub no_fix: usize,
    /// HDG sentences without a magnetic variation (heading not used).
    pub hdg_without_variation: usize,
    /// Epochs earlier than the one before them (dropped).
    pub out_of_order: usize,
    /// The first [`LISTED_BAD`] bad sentences (checksum, missing checksum, malformed).
    pub bad: Vec<BadSentence>,
}

impl NmeaReport {
    /// Bad sentences: wrong or missing checksum, or malformed.
    pub fn bad_count(&self) -> usize {
        self.bad_checksum + self.no_checksum + self.malformed
    }

    fn reject(&mut self, line: usize, reason: String) {
        if self.bad.len() < LISTED_BAD {
            self.bad.push(BadSentence { line, reason });
        }
    }

    /// A one-line summary, e.g. for a warning.
    pub fn summary(&self) -> String {
        format!(
            "{} sentences: {} used, {} with a bad checksum, {} without a checksum, {} malformed, {} without a fix, {} of other types",
            self.sentences,
            self.used,
            self.bad_checksum,
            self.no_checksum,
            self.malformed,
            self.no_fix,
            self.ignored
        )
    }
}

/// A track read from an NMEA log, with what the reading found.
#[derive(Clone, Debug, PartialEq)]
pub struct NmeaTrack {
    /// The trajectory, world frame.
    pub track: Track,
    /// Counts of used and rejected sentences.
    pub report: NmeaReport,
}

/// Reads the NMEA log at `path` into the world frame of `frame` (the scenario's origin).
///
/// # Errors
/// [`FormatError::NoOrigin`] without a frame, [`FormatError::Io`] if the file cannot be
/// read, and the errors of [`parse`].
pub fn read_file(path: &Path, frame: Option<&GeoFrame>) -> Result<NmeaTrack, FormatError> {
    let frame = frame.ok_or_else(|| FormatError::NoOrigin {
        path: path.to_path_buf(),
    })?;
    let bytes = std::fs::read(path).map_err(|source| FormatError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&String::from_utf8_lossy(&bytes), path, frame)
}

/// Reads NMEA `text` (named `path` in messages) into the world frame of `frame`.
///
/// # Errors
/// [`FormatError::NoFixes`] if no epoch has a valid position, [`FormatError::Geo`] for a
/// position the projection refuses.
///
/// ```
/// use grid::geo::{GeoFrame, Projection};
/// use perform::formats::nmea;
/// let frame = GeoFrame::new(43.8253, -70.3304, Projection::Tangent)?;
/// let text = "$GPRMC,120000.00,A,4349.5180,N,07019.8240,W,0.0,,161226,,,A*66\n\
///             $GPRMC,120000.00,A,4349.5180,N,07019.8240,W,0.0,,161226,,,A*00\n";
/// let read = nmea::parse(text, "inline.nmea".as_ref(), &frame)?;
/// assert_eq!(read.track.len(), 1);
/// assert_eq!(read.report.bad_checksum, 1);
/// let p = read.track.samples()[0].position;
/// assert!(p.x.abs() < 1e-6 && p.y.abs() < 1e-6); // 43 deg 49.518' N 70 deg 19.824' W
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn parse(text: &str, path: &Path, frame: &GeoFrame) -> Result<NmeaTrack, FormatError> {
    let mut report = NmeaReport::default();
    let mut epochs: Vec<Epoch> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let Some(start) = raw.find('$') else { continue };
        let sentence = raw[start..].trim_end();
        report.sentences += 1;
        if !sentence.contains('*') {
            report.no_checksum += 1;
            report.reject(line, "no *hh checksum".into());
            continue;
        }
        match read_sentence(sentence) {
            Ok(Some(s)) => {
                report.used += 1;
                apply(&mut epochs, &mut report, s, line);
            }
            Ok(None) => report.ignored += 1,
            Err(Rejected::Checksum(reason)) => {
                report.bad_checksum += 1;
                report.reject(line, reason);
            }
            Err(Rejected::Malformed(reason)) => {
                report.malformed += 1;
                report.reject(line, reason);
            }
        }
    }
    let samples = samples(&epochs, frame, &mut report, path)?;
    if samples.is_empty() {
        return Err(FormatError::NoFixes {
            path: path.to_path_buf(),
            summary: report.summary(),
        });
    }
    let track = Track::new(samples).map_err(|source| FormatError::Track {
        path: path.to_path_buf(),
        source: Box::new(source),
    })?;
    Ok(NmeaTrack { track, report })
}

/// What one used sentence says.
#[derive(Clone, Copy, Debug)]
enum Sentence {
    /// RMC or GGA: a time of day (s), a date (days from the common era) and a position
    /// (`None` without a valid fix), speed (kn) and course (deg).
    Fix {
        time_of_day: Real,
        day: Option<i64>,
        position: Option<(Real, Real)>,
        speed_kn: Option<Real>,
        course_deg: Option<Real>,
    },
    /// VTG.
    Motion {
        speed_kn: Option<Real>,
        course_deg: Option<Real>,
    },
    /// HDT, or HDG with a variation: true heading, deg (`None`: HDG without variation).
    Heading(Option<Real>),
}

enum Rejected {
    Checksum(String),
    Malformed(String),
}

fn read_sentence(sentence: &str) -> Result<Option<Sentence>, Rejected> {
    let parsed = match nmea::parse_str(sentence) {
        Ok(p) => p,
        Err(NmeaError::ChecksumMismatch { calculated, found }) => {
            return Err(Rejected::Checksum(format!(
                "checksum {found:02X} does not match the sentence's {calculated:02X}"
            )));
        }
        Err(NmeaError::Unsupported(_) | NmeaError::Unknown(_) | NmeaError::DisabledSentence) => {
            return Ok(None);
        }
        Err(e) => return Err(Rejected::Malformed(format!("malformed sentence: {e}"))),
    };
    let f = |v: Option<f32>| v.map(Real::from);
    Ok(match parsed {
        ParseResult::RMC(r) => {
            let valid = !matches!(
                r.status_of_fix,
                nmea::sentences::rmc::RmcStatusOfFix::Invalid
            );
            let Some(t) = r.fix_time else {
                return Err(Rejected::Malformed("RMC without a time".into()));
            };
            Some(Sentence::Fix {
                time_of_day: seconds_of_day(t),
                day: r.fix_date.map(|d| i64::from(d.num_days_from_ce())),
                position: r.lat.zip(r.lon).filter(|_| valid),
                speed_kn: f(r.speed_over_ground),
                course_deg: f(r.true_course),
            })
        }
        ParseResult::GGA(g) => {
            let valid = g
                .fix_type
                .is_some_and(|q| !matches!(q, nmea::sentences::FixType::Invalid));
            let Some(t) = g.fix_time else {
                return Err(Rejected::Malformed("GGA without a time".into()));
            };
            Some(Sentence::Fix {
                time_of_day: seconds_of_day(t),
                day: None,
                position: g.latitude.zip(g.longitude).filter(|_| valid),
                speed_kn: None,
                course_deg: None,
            })
        }
        ParseResult::VTG(v) => Some(Sentence::Motion {
            speed_kn: f(v.speed_over_ground),
            course_deg: f(v.true_course),
        }),
        ParseResult::HDT(h) => Some(Sentence::Heading(f(h.heading))),
        ParseResult::Unsupported(SentenceType::HDG) => Some(hdg(sentence)?),
        _ => None,
    })
}

fn seconds_of_day(t: chrono::NaiveTime) -> Real {
    Real::from(t.num_seconds_from_midnight()) + Real::from(t.nanosecond()) * 1e-9
}

/// HDG (which the `nmea` crate frames and checksums but does not parse):
/// `heading,deviation,E|W,variation,E|W`.
fn hdg(sentence: &str) -> Result<Sentence, Rejected> {
    let s = nmea::parse_nmea_sentence(sentence)
        .map_err(|e| Rejected::Malformed(format!("malformed sentence: {e}")))?;
    let fields: Vec<&str> = s.data.split(',').collect();
    let bad = || Rejected::Malformed(format!("malformed HDG fields {:?}", s.data));
    let number = |i: usize| -> Result<Option<Real>, Rejected> {
        match fields.get(i).map(|v| v.trim()) {
            None | Some("") => Ok(None),
            Some(v) => v
                .parse::<Real>()
                .ok()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(bad),
        }
    };
    let signed = |i: usize| -> Result<Option<Real>, Rejected> {
        let Some(v) = number(i)? else { return Ok(None) };
        match fields.get(i + 1).map(|h| h.trim()) {
            Some("E") => Ok(Some(v)),
            Some("W") => Ok(Some(-v)),
            _ => Err(bad()),
        }
    };
    let magnetic = number(0)?.ok_or_else(bad)?;
    let deviation = signed(1)?.unwrap_or(0.0);
    Ok(Sentence::Heading(
        signed(3)?.map(|variation| magnetic + deviation + variation),
    ))
}

/// One sample in the making: the sentences of one UTC time.
#[derive(Clone, Copy, Debug, Default)]
struct Epoch {
    time_of_day: Real,
    day: Option<i64>,
    line: usize,
    position: Option<(Real, Real)>,
    speed_kn: Option<Real>,
    course_deg: Option<Real>,
    heading_deg: Option<Real>,
}

fn apply(epochs: &mut Vec<Epoch>, report: &mut NmeaReport, s: Sentence, line: usize) {
    if let Sentence::Fix {
        time_of_day,
        day,
        position,
        speed_kn,
        course_deg,
    } = s
    {
        if position.is_none() {
            report.no_fix += 1;
        }
        let same = epochs.last().is_some_and(|e| {
            e.time_of_day == time_of_day && (day.is_none() || e.day.is_none() || e.day == day)
        });
        if !same {
            epochs.push(Epoch {
                time_of_day,
                line,
                ..Epoch::default()
            });
        }
        if let Some(e) = epochs.last_mut() {
            e.day = e.day.or(day);
            e.position = e.position.or(position);
            e.speed_kn = speed_kn.or(e.speed_kn);
            e.course_deg = course_deg.or(e.course_deg);
        }
        return;
    }
    let Some(e) = epochs.last_mut() else { return };
    match s {
        Sentence::Motion {
            speed_kn,
            course_deg,
        } => {
            e.speed_kn = speed_kn.or(e.speed_kn);
            e.course_deg = course_deg.or(e.course_deg);
        }
        Sentence::Heading(Some(h)) => e.heading_deg = Some(h),
        Sentence::Heading(None) => report.hdg_without_variation += 1,
        Sentence::Fix { .. } => {}
    }
}

/// The epochs with a position as track samples, time from the first.
fn samples(
    epochs: &[Epoch],
    frame: &GeoFrame,
    report: &mut NmeaReport,
    path: &Path,
) -> Result<Vec<TrackSample>, FormatError> {
    let mut out: Vec<TrackSample> = Vec::new();
    let (mut day, mut last_tod, mut t0, mut last_t) = (0i64, None::<Real>, None::<Real>, None);
    for e in epochs {
        // The date where RMC gives one; else the previous epoch's, a day later past midnight.
        match (e.day, last_tod) {
            (Some(d), _) => day = d,
            (None, Some(prev)) if e.time_of_day < prev - 43_200.0 => day += 1,
            _ => {}
        }
        last_tod = Some(e.time_of_day);
        let Some((lat, lon)) = e.position else {
            continue;
        };
        let absolute = day as Real * 86_400.0 + e.time_of_day;
        if last_t.is_some_and(|l| absolute < l) {
            report.out_of_order += 1;
            continue;
        }
        last_t = Some(absolute);
        let t = absolute - *t0.get_or_insert(absolute);
        let geo = |source| FormatError::Geo {
            path: path.to_path_buf(),
            line: e.line,
            source,
        };
        let position = frame.to_local(lat, lon).map_err(geo)?;
        let yaw = match e.heading_deg.or(e.course_deg) {
            Some(h) => Some(
                frame
                    .true_to_grid_yaw(compass_deg_to_yaw(h), lat, lon)
                    .map_err(geo)?,
            ),
            None => None,
        };
        out.push(TrackSample {
            t,
            position,
            yaw,
            speed: e.speed_kn.map(|v| v * KNOT),
            battery: None,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use grid::geo::Projection;

    /// `body` framed as a sentence with its checksum (XOR of the bytes between `$` and `*`).
    fn sentence(body: &str) -> String {
        let sum = body.bytes().fold(0u8, |a, b| a ^ b);
        format!("${body}*{sum:02X}")
    }

    /// The yaw of the one sample of an RMC fix (course 45 degrees) followed by `hdg`.
    fn yaw_with(hdg: &str) -> (Real, NmeaReport) {
        let frame = GeoFrame::new(43.8253, -70.3304, Projection::Tangent).unwrap();
        let text = format!(
            "{}\n{}\n",
            sentence("GPRMC,120000.00,A,4349.5180,N,07019.8240,W,0.0,45.0,161226,,,A"),
            sentence(hdg)
        );
        let read = parse(&text, Path::new("hdg.nmea"), &frame).unwrap();
        assert_eq!(read.report.bad_count(), 0, "{:?}", read.report);
        (read.track.samples()[0].yaw.unwrap(), read.report)
    }

    fn compass(yaw: Real) -> Real {
        grid::yaw_to_compass_deg(yaw)
    }

    #[test]
    fn hdg_with_variation_and_deviation_is_a_true_heading() {
        // 100 magnetic, deviation 2 W, variation 5 E: 100 - 2 + 5 = 103 true.
        let (yaw, report) = yaw_with("HCHDG,100.0,2.0,W,5.0,E");
        assert!((compass(yaw) - 103.0).abs() < 1e-9, "{}", compass(yaw));
        assert_eq!(report.hdg_without_variation, 0);
        // Without a deviation: 100 + 5 = 105.
        let (yaw, _) = yaw_with("HCHDG,100.0,,,5.0,E");
        assert!((compass(yaw) - 105.0).abs() < 1e-9, "{}", compass(yaw));
        // A west variation: 100 - 5 = 95.
        let (yaw, _) = yaw_with("HCHDG,100.0,,,5.0,W");
        assert!((compass(yaw) - 95.0).abs() < 1e-9, "{}", compass(yaw));
    }

    #[test]
    fn hdg_without_variation_falls_back_to_the_course() {
        for hdg in ["HCHDG,100.0,,,,", "HCHDG,100.0,2.0,E,,"] {
            let (yaw, report) = yaw_with(hdg);
            assert!(
                (compass(yaw) - 45.0).abs() < 1e-9,
                "{hdg}: {}",
                compass(yaw)
            );
            assert_eq!(report.hdg_without_variation, 1, "{hdg}");
        }
    }

    #[test]
    fn tangent_north_leans_by_tan_lat_dx_over_r() {
        // The documented figure against the frame itself: at 60 N, 5 km east of the origin,
        // a step due north (in latitude) goes this far from the frame's y axis.
        let frame = GeoFrame::new(60.0, 10.0, Projection::Tangent).unwrap();
        let r = 6_371_000.0;
        let dlon = (5000.0 / (r * 60.0_f64.to_radians().cos())).to_degrees();
        let a = frame.to_local(60.0, 10.0 + dlon).unwrap();
        let b = frame.to_local(60.001, 10.0 + dlon).unwrap();
        let lean = (b.x - a.x).atan2(b.y - a.y).abs();
        let predicted = 60.0_f64.to_radians().tan() * 5000.0 / r;
        assert!(
            (lean - predicted).abs() < 0.02 * predicted,
            "{lean} vs {predicted}"
        );
        assert!(lean.to_degrees() < 0.1);
    }
}
