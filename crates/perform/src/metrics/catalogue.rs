//! The metric catalogue: every performance parameter a run or a log provides, by name.

use serde::{Serialize, Serializer};
use std::fmt;

macro_rules! catalogue {
    ($($variant:ident => $name:literal, $unit:literal, $doc:literal;)+) => {
        /// A performance parameter that PERFORM extracts from a trajectory (see
        /// [`crate::metrics`] for the definitions). Fuzzy inputs bind to these by name.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[non_exhaustive]
        pub enum Metric {
            $(#[doc = concat!($doc, " (", $unit, "); named `", $name, "`.")] $variant,)+
        }

        impl Metric {
            /// Every metric, in catalogue order.
            pub const ALL: &'static [Metric] = &[$(Metric::$variant,)+];

            /// The name scenarios and reports use, e.g. `total_distance`.
            pub fn name(self) -> &'static str {
                match self { $(Metric::$variant => $name,)+ }
            }

            /// The unit, or `boolean` / `count` / `rank` where it has none.
            pub fn unit(self) -> &'static str {
                match self { $(Metric::$variant => $unit,)+ }
            }

            /// What it measures, in a few words.
            pub fn description(self) -> &'static str {
                match self { $(Metric::$variant => $doc,)+ }
            }
        }
    };
}

catalogue! {
    TotalDistance => "total_distance", "m", "distance travelled, eq 7.1";
    TotalDistanceUncertainty => "total_distance_uncertainty", "m", "combined uncertainty of the distance, eq 7.2";
    Duration => "duration", "s", "time from the first to the last sample";
    AverageSpeed => "average_speed", "m/s", "distance over time";
    MeanSpeed => "mean_speed", "m/s", "mean of the logged speed";
    Cpa => "cpa", "m", "closest point of approach to any obstacle";
    CpaTime => "cpa_time", "s", "time of the closest approach since the task started";
    PathPercentError => "path_percent_error", "%", "flown against planned length";
    CrossTrackMean => "cross_track_mean", "m", "mean distance from the planned path";
    CrossTrackMax => "cross_track_max", "m", "largest distance from the planned path";
    CrossTrackRms => "cross_track_rms", "m", "RMS distance from the planned path";
    SurveyCompletion => "survey_completion", "%", "share of the survey lines flown";
    BatteryRemaining => "battery_remaining", "%", "state of charge at the end";
    BatteryUsed => "battery_used", "%", "state of charge used";
    StationKeepingRadius => "station_keeping_radius", "m", "furthest from the station after entering the zone";
    StationKeepingMean => "station_keeping_mean", "m", "mean distance from the station after entering the zone";
    StationKeepingRms => "station_keeping_rms", "m", "RMS distance from the station after entering the zone";
    DockingTime => "docking_time", "s", "from the approach radius to capture";
    DetectionLocationError => "detection_location_error", "m", "distance of the matched detection from the object";
    DetectionTime => "detection_time", "s", "time of the matched detection since the task started";
    DetectionRank => "detection_rank", "rank", "1 when the true object is first in the detection list";
    FinalDistanceToGoal => "final_distance_to_goal", "m", "distance from the last position to the goal";
    Replans => "replans", "count", "replans after detections";
    Completed => "completed", "boolean", "the task reached its end condition";
}

impl Metric {
    /// The metric called `name`, if it is in the catalogue.
    ///
    /// ```
    /// use perform::metrics::Metric;
    /// assert_eq!(Metric::from_name("cpa"), Some(Metric::Cpa));
    /// assert_eq!(Metric::from_name("image_clarity"), None); // a given value, not measured
    /// ```
    pub fn from_name(name: &str) -> Option<Metric> {
        Metric::ALL.iter().copied().find(|m| m.name() == name)
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Metric {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A metric's value: a number, a boolean outcome or a linguistic term.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum MetricValue {
    /// A number in the metric's unit.
    Number(f64),
    /// A binary outcome.
    Bool(bool),
    /// A linguistic term given by the test engineer, e.g. `"clear"` (Table 8.8).
    Term(String),
}

impl fmt::Display for MetricValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MetricValue::Number(v) => write!(f, "{v:.3}"),
            MetricValue::Bool(b) => write!(f, "{b}"),
            MetricValue::Term(t) => write!(f, "{t}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Metric;

    #[test]
    fn names_are_unique_and_round_trip() {
        for (i, m) in Metric::ALL.iter().enumerate() {
            assert_eq!(Metric::from_name(m.name()), Some(*m));
            assert!(Metric::ALL[..i].iter().all(|o| o.name() != m.name()));
        }
        assert_eq!(Metric::ALL.len(), 24);
    }
}
