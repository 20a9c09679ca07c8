//! A vehicle's trajectory as perform scores it, whatever it came from.
//!
//! A [`Track`] is a time-ordered list of [`TrackSample`]s in the workspace frame (x east,
//! y north, metres; heading as yaw in radians counter-clockwise from east; see the `grid`
//! crate docs). Simulated runs, vehicle-sim CSV logs and MOOS-IvP `.alog` files
//! ([`crate::alog`]) all become a `Track` before metrics are extracted
//! ([`crate::metrics`]).

use crate::PerformError;
use grid::{Point, Real};

/// One sample of a trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackSample {
    /// Time, seconds (any origin; only differences matter).
    pub t: Real,
    /// Position, world frame, metres.
    pub position: Point,
    /// Heading as yaw, radians counter-clockwise from east, if logged.
    pub yaw: Option<Real>,
    /// Speed through the water or over ground, m/s, if logged.
    pub speed: Option<Real>,
    /// Battery state of charge as a fraction in [0, 1], if logged.
    pub battery: Option<Real>,
}

impl TrackSample {
    /// A sample with only time and position.
    pub fn at(t: Real, x: Real, y: Real) -> TrackSample {
        TrackSample {
            t,
            position: Point::new(x, y),
            yaw: None,
            speed: None,
            battery: None,
        }
    }
}

/// A trajectory: at least one sample, every value finite, times non-decreasing.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    samples: Vec<TrackSample>,
}

impl Track {
    /// A track of `samples`.
    ///
    /// # Errors
    /// [`PerformError::InvalidTrack`] for an empty list, a NaN or infinite value, a battery
    /// fraction outside [0, 1], or a time earlier than the sample before it.
    ///
    /// ```
    /// use perform::{Track, TrackSample};
    /// let t = Track::new(vec![TrackSample::at(0.0, 0.0, 0.0), TrackSample::at(1.0, 3.0, 4.0)])?;
    /// assert_eq!(t.duration(), 1.0);
    /// assert!(Track::new(vec![TrackSample::at(1.0, 0.0, 0.0), TrackSample::at(0.0, 0.0, 0.0)]).is_err());
    /// # Ok::<(), perform::PerformError>(())
    /// ```
    pub fn new(samples: Vec<TrackSample>) -> Result<Track, PerformError> {
        if samples.is_empty() {
            return Err(PerformError::InvalidTrack {
                index: 0,
                reason: "a trajectory needs at least one sample".into(),
            });
        }
        for (i, s) in samples.iter().enumerate() {
            let bad = |reason: String| PerformError::InvalidTrack { index: i, reason };
            if !s.t.is_finite() {
                return Err(bad(format!("time {} is not finite", s.t)));
            }
            if !(s.position.x.is_finite() && s.position.y.is_finite()) {
                return Err(bad(format!(
                    "position ({}, {}) is not finite",
                    s.position.x, s.position.y
                )));
            }
            for (what, v) in [("heading", s.yaw), ("speed", s.speed)] {
                if let Some(v) = v
                    && !v.is_finite()
                {
                    return Err(bad(format!("{what} {v} is not finite")));
                }
            }
            if let Some(b) = s.battery
                && !(0.0..=1.0).contains(&b)
            {
                return Err(bad(format!(
                    "battery {b} is not a state-of-charge fraction in [0, 1]"
                )));
            }
            if i > 0 && s.t < samples[i - 1].t {
                return Err(bad(format!(
                    "time {} is earlier than the previous sample's {}; sort the log by time",
                    s.t,
                    samples[i - 1].t
                )));
            }
        }
        Ok(Track { samples })
    }

    /// A track through `points` at one sample per second (for planned paths and tests).
    ///
    /// # Errors
    /// As [`Track::new`].
    pub fn from_points(points: &[Point]) -> Result<Track, PerformError> {
        Track::new(
            points
                .iter()
                .enumerate()
                .map(|(i, p)| TrackSample::at(i as Real, p.x, p.y))
                .collect(),
        )
    }

    /// The samples, in time order.
    pub fn samples(&self) -> &[TrackSample] {
        &self.samples
    }

    /// Number of samples (never zero).
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Always false: a track has at least one sample.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The positions, in time order.
    pub fn positions(&self) -> impl ExactSizeIterator<Item = Point> + '_ {
        self.samples.iter().map(|s| s.position)
    }

    /// Time of the first sample.
    pub fn start_time(&self) -> Real {
        self.samples[0].t
    }

    /// Time of the last sample.
    pub fn end_time(&self) -> Real {
        self.samples[self.samples.len() - 1].t
    }

    /// Seconds from the first sample to the last.
    pub fn duration(&self) -> Real {
        self.end_time() - self.start_time()
    }

    /// The samples with `from <= t <= to`, or `None` if there are none.
    pub fn window(&self, from: Real, to: Real) -> Option<Track> {
        let samples: Vec<TrackSample> = self
            .samples
            .iter()
            .filter(|s| s.t >= from && s.t <= to)
            .copied()
            .collect();
        if samples.is_empty() {
            None
        } else {
            Some(Track { samples })
        }
    }
}
