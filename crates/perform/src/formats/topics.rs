//! A bag's topics as its errors list them, and the message types a track is read from.

use std::fmt;

/// The ROS 2 message types a track can be read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum TrackType {
    /// `nav_msgs/msg/Odometry`: pose, orientation and twist.
    #[serde(rename = "nav_msgs/msg/Odometry")]
    Odometry,
    /// `geometry_msgs/msg/PoseStamped`: pose and orientation, no speed.
    #[serde(rename = "geometry_msgs/msg/PoseStamped")]
    PoseStamped,
}

impl TrackType {
    /// The type a bag's schema name means, `nav_msgs/msg/Odometry` or
    /// `geometry_msgs/msg/PoseStamped` (also without the `msg/`, as ROS 1 spells them).
    pub fn of(name: &str) -> Option<TrackType> {
        match name {
            "nav_msgs/msg/Odometry" | "nav_msgs/Odometry" => Some(TrackType::Odometry),
            "geometry_msgs/msg/PoseStamped" | "geometry_msgs/PoseStamped" => {
                Some(TrackType::PoseStamped)
            }
            _ => None,
        }
    }

    /// The ROS 2 name, e.g. `nav_msgs/msg/Odometry`.
    pub fn name(self) -> &'static str {
        match self {
            TrackType::Odometry => "nav_msgs/msg/Odometry",
            TrackType::PoseStamped => "geometry_msgs/msg/PoseStamped",
        }
    }
}

/// One topic of a bag.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct TopicInfo {
    /// The topic, e.g. `/odom`.
    pub name: String,
    /// Its schema's name (`nav_msgs/msg/Odometry`), or `?` where the channel has none.
    pub msg_type: String,
    /// Its message encoding (`cdr` in a ROS 2 bag).
    pub encoding: String,
    /// Its messages in the bag.
    pub messages: u64,
}

/// Topics, as an error lists them: `/odom (nav_msgs/msg/Odometry, 176 messages), ...`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TopicList(pub Vec<TopicInfo>);

impl fmt::Display for TopicList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("none");
        }
        for (i, t) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            let plural = if t.messages == 1 { "" } else { "s" };
            write!(
                f,
                "{} ({}, {} message{plural})",
                t.name, t.msg_type, t.messages
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_topic_list_reads_as_a_sentence() {
        let t = |name: &str, messages| TopicInfo {
            name: name.into(),
            msg_type: "nav_msgs/msg/Odometry".into(),
            encoding: "cdr".into(),
            messages,
        };
        assert_eq!(TopicList(vec![]).to_string(), "none");
        assert_eq!(
            TopicList(vec![t("/a", 1), t("/b", 2)]).to_string(),
            "/a (nav_msgs/msg/Odometry, 1 message), /b (nav_msgs/msg/Odometry, 2 messages)"
        );
        assert_eq!(
            TrackType::of("nav_msgs/Odometry"),
            Some(TrackType::Odometry)
        );
        assert_eq!(TrackType::of("sensor_msgs/msg/NavSatFix"), None);
    }
}
