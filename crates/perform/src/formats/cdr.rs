//! The ROS 2 messages a bag's track is read from, decoded from CDR.
//!
//! A ROS 2 message in a bag is a 4-byte encapsulation header (representation identifier
//! `0x0000` CDR big-endian or `0x0001` CDR little-endian, then two option bytes) followed by
//! the message in plain (XCDR1) CDR, aligned relative to the first byte after the header.
//! The [`cdr_encoding`] crate decodes the body into the fixed layouts below, which follow
//! the `.msg` definitions field for field (ROS 2 Humble and later):
//!
//! - `nav_msgs/msg/Odometry`: `std_msgs/Header header` (`builtin_interfaces/Time stamp`:
//!   `int32 sec`, `uint32 nanosec`; `string frame_id`), `string child_frame_id`,
//!   `geometry_msgs/PoseWithCovariance pose` (`Pose pose`: `Point position` x y z,
//!   `Quaternion orientation` x y z w; `float64[36] covariance`),
//!   `geometry_msgs/TwistWithCovariance twist` (`Twist twist`: `Vector3 linear`,
//!   `Vector3 angular`; `float64[36] covariance`);
//! - `geometry_msgs/msg/PoseStamped`: `std_msgs/Header header`, `geometry_msgs/Pose pose`.
//!
//! The covariances are stepped over (their values are not used, and a NaN there, which
//! some drivers write for "unknown", does not refuse the message). Every number the track
//! takes (stamp, position, orientation, linear velocity) must be finite.

use super::topics::TrackType;
use byteorder::{BigEndian, LittleEndian};
use grid::{Real, wrap_angle};
use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use std::fmt;

/// Nanoseconds in a second.
const NANOS: i128 = 1_000_000_000;

/// A message that cannot be decoded, or holds a value the track cannot take.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MessageError {
    /// Shorter than the encapsulation header. Fix: the bag is damaged; re-record or repair it.
    #[error("{len} bytes are too few for the 4-byte CDR encapsulation header")]
    NoHeader {
        /// The message's length, bytes.
        len: usize,
    },
    /// An encapsulation other than plain CDR (e.g. XCDR2 or a parameter list). Fix: record
    /// with a ROS 2 middleware that writes plain CDR (every ROS 2 distribution's default).
    #[error("encapsulation {id:#06x} is not plain CDR (0x0000 big-endian or 0x0001 little-endian)")]
    Encapsulation {
        /// The representation identifier read.
        id: u16,
    },
    /// The bytes do not hold the message type's layout (cut short, a string running past
    /// the end, invalid UTF-8). Fix: check the topic's type; the bag may be damaged.
    #[error("not a valid {msg_type} in CDR")]
    Cdr {
        /// The ROS 2 type.
        msg_type: &'static str,
        /// The decoder's error.
        #[source]
        source: cdr_encoding::Error,
    },
    /// A number the track takes is NaN or infinite. Fix: drop or repair the message.
    #[error("{field} is {value}, not a finite number")]
    NotFinite {
        /// The field, e.g. `pose.pose.position.x`.
        field: &'static str,
        /// The value read.
        value: f64,
    },
    /// A header stamp whose nanoseconds are a second or more.
    #[error("header.stamp.nanosec is {nanosec}, not below 1000000000")]
    Nanosec {
        /// The value read.
        nanosec: u32,
    },
}

/// What one message gives the track.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoded {
    /// The header stamp, nanoseconds since the epoch of the bag's clock.
    pub stamp_ns: i128,
    /// The header's frame.
    pub frame_id: String,
    /// Position x, y, metres.
    pub x: Real,
    /// Position y, metres.
    pub y: Real,
    /// Yaw about z from the orientation, radians counter-clockwise from x; `None` for the
    /// all-zero quaternion (unset).
    pub yaw: Option<Real>,
    /// Speed, m/s: the length of the twist's linear x, y (odometry only).
    pub speed: Option<Real>,
}

#[derive(Deserialize)]
struct Time {
    sec: i32,
    nanosec: u32,
}

#[derive(Deserialize)]
struct Header {
    stamp: Time,
    frame_id: String,
}

#[derive(Deserialize)]
struct Xyz {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Deserialize)]
struct Quaternion {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

#[derive(Deserialize)]
struct Pose {
    position: Xyz,
    orientation: Quaternion,
}

#[derive(Deserialize)]
struct PoseWithCovariance {
    pose: Pose,
    #[serde(rename = "covariance")]
    _covariance: Covariance,
}

#[derive(Deserialize)]
struct Twist {
    linear: Xyz,
    #[serde(rename = "angular")]
    _angular: Xyz,
}

#[derive(Deserialize)]
struct TwistWithCovariance {
    twist: Twist,
    #[serde(rename = "covariance")]
    _covariance: Covariance,
}

#[derive(Deserialize)]
struct Odometry {
    header: Header,
    #[serde(rename = "child_frame_id")]
    _child_frame_id: String,
    pose: PoseWithCovariance,
    twist: TwistWithCovariance,
}

#[derive(Deserialize)]
struct PoseStamped {
    header: Header,
    pose: Pose,
}

/// A `float64[36]`, stepped over (serde's arrays stop at 32 elements).
struct Covariance;

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Covariance, D::Error> {
        struct Skip;
        impl<'de> Visitor<'de> for Skip {
            type Value = Covariance;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("36 float64 values")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Covariance, A::Error> {
                for i in 0..36 {
                    seq.next_element::<f64>()?
                        .ok_or_else(|| de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance)
            }
        }
        d.deserialize_tuple(36, Skip)
    }
}

/// Decodes one message of type `kind` (encapsulation header included).
///
/// # Errors
/// [`MessageError`]: a short or non-CDR header, bytes that do not hold the layout, a
/// non-finite number the track takes, a stamp's nanoseconds of a second or more.
pub fn decode(kind: TrackType, data: &[u8]) -> Result<Decoded, MessageError> {
    let (head, body) = data
        .split_at_checked(4)
        .ok_or(MessageError::NoHeader { len: data.len() })?;
    let id = u16::from_be_bytes([head[0], head[1]]);
    let little = match id {
        0x0000 => false,
        0x0001 => true,
        _ => return Err(MessageError::Encapsulation { id }),
    };
    match kind {
        TrackType::Odometry => {
            let m: Odometry = body_of(body, little, kind)?;
            let speed = Some(
                finite("twist.twist.linear.x", m.twist.twist.linear.x)?
                    .hypot(finite("twist.twist.linear.y", m.twist.twist.linear.y)?),
            );
            sample(m.header, &m.pose.pose, speed)
        }
        TrackType::PoseStamped => {
            let m: PoseStamped = body_of(body, little, kind)?;
            sample(m.header, &m.pose, None)
        }
    }
}

fn body_of<T: for<'de> Deserialize<'de>>(
    body: &[u8],
    little: bool,
    kind: TrackType,
) -> Result<T, MessageError> {
    let decoded = if little {
        cdr_encoding::from_bytes::<T, LittleEndian>(body)
    } else {
        cdr_encoding::from_bytes::<T, BigEndian>(body)
    };
    decoded.map(|(m, _)| m).map_err(|source| MessageError::Cdr {
        msg_type: kind.name(),
        source,
    })
}

fn finite(field: &'static str, value: f64) -> Result<f64, MessageError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MessageError::NotFinite { field, value })
    }
}

fn sample(header: Header, pose: &Pose, speed: Option<Real>) -> Result<Decoded, MessageError> {
    let Time { sec, nanosec } = header.stamp;
    if i128::from(nanosec) >= NANOS {
        return Err(MessageError::Nanosec { nanosec });
    }
    let q = &pose.orientation;
    let (qx, qy, qz, qw) = (
        finite("orientation.x", q.x)?,
        finite("orientation.y", q.y)?,
        finite("orientation.z", q.z)?,
        finite("orientation.w", q.w)?,
    );
    let x = finite("position.x", pose.position.x)?;
    let y = finite("position.y", pose.position.y)?;
    finite("position.z", pose.position.z)?;
    Ok(Decoded {
        stamp_ns: i128::from(sec) * NANOS + i128::from(nanosec),
        frame_id: header.frame_id,
        x,
        y,
        yaw: quaternion_yaw(qx, qy, qz, qw),
        speed,
    })
}

/// The yaw (rotation about z, counter-clockwise from x) of the quaternion (x, y, z, w),
/// wrapped to (-pi, pi]; `None` for the zero quaternion. The homogeneous form
/// atan2(2(wz + xy), w² + x² - y² - z²) needs no normalisation: scaling q scales both
/// arguments by |q|².
pub fn quaternion_yaw(x: Real, y: Real, z: Real, w: Real) -> Option<Real> {
    let norm2 = x * x + y * y + z * z + w * w;
    if !(norm2 > 1e-12 && norm2.is_finite()) {
        return None;
    }
    Some(wrap_angle(
        (2.0 * (w * z + x * y)).atan2(w * w + x * x - y * y - z * z),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn quaternion_yaw_of_rotations_about_z() {
        // A rotation by a about z is (0, 0, sin(a/2), cos(a/2)).
        for a in [0.0, 0.3, FRAC_PI_2, 2.0, -1.0, -2.5] {
            let (s, c) = (a / 2.0_f64).sin_cos();
            let yaw = quaternion_yaw(0.0, 0.0, s, c).unwrap();
            assert!((yaw - a).abs() < 1e-12, "{a}: {yaw}");
            // Scaled by 3: the same yaw.
            let yaw = quaternion_yaw(0.0, 0.0, 3.0 * s, 3.0 * c).unwrap();
            assert!((yaw - a).abs() < 1e-12, "{a}: {yaw}");
        }
        // A half turn about z is pi, from either sign of the quaternion.
        assert!((quaternion_yaw(0.0, 0.0, 1.0, 0.0).unwrap() - PI).abs() < 1e-12);
        assert!((quaternion_yaw(0.0, 0.0, -1.0, 0.0).unwrap() - PI).abs() < 1e-12);
        assert_eq!(quaternion_yaw(0.0, 0.0, 0.0, 0.0), None);
    }

    #[test]
    fn quaternion_yaw_ignores_a_roll() {
        // Roll 0.4 about x, then yaw 1.1 about z (q = q_z * q_x): yaw stays 1.1.
        let (sr, cr) = 0.2_f64.sin_cos();
        let (sy, cy) = 0.55_f64.sin_cos();
        let (x, y, z, w) = (cy * sr, sy * sr, sy * cr, cy * cr);
        assert!((quaternion_yaw(x, y, z, w).unwrap() - 1.1).abs() < 1e-12);
    }

    /// A PoseStamped in little-endian CDR, laid out by hand: after the encapsulation
    /// header, sec (offset 0), nanosec (4), the frame "map" as length 4 incl. NUL (8) and
    /// its bytes (12), which leaves the seven doubles at offset 16, 8-aligned: no padding.
    fn pose_stamped(values: [f64; 7]) -> Vec<u8> {
        let mut b = vec![0x00, 0x01, 0x00, 0x00];
        b.extend(7_i32.to_le_bytes());
        b.extend(500_000_000_u32.to_le_bytes());
        b.extend(4_u32.to_le_bytes());
        b.extend(b"map\0");
        for v in values {
            b.extend(v.to_le_bytes());
        }
        b
    }

    #[test]
    fn a_hand_laid_pose_stamped_decodes() {
        let (s, c) = 0.25_f64.sin_cos();
        let d = decode(
            TrackType::PoseStamped,
            &pose_stamped([1.5, -2.0, 0.0, 0.0, 0.0, s, c]),
        )
        .unwrap();
        assert_eq!(d.stamp_ns, 7_500_000_000);
        assert_eq!(d.frame_id, "map");
        assert_eq!((d.x, d.y), (1.5, -2.0));
        assert!((d.yaw.unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(d.speed, None);
    }

    #[test]
    fn big_endian_cdr_decodes_alike() {
        let mut b = vec![0x00, 0x00, 0x00, 0x00];
        b.extend(7_i32.to_be_bytes());
        b.extend(500_000_000_u32.to_be_bytes());
        b.extend(4_u32.to_be_bytes());
        b.extend(b"map\0");
        for v in [1.5, -2.0, 0.0, 0.0, 0.0, 0.0, 1.0_f64] {
            b.extend(v.to_be_bytes());
        }
        let d = decode(TrackType::PoseStamped, &b).unwrap();
        assert_eq!(
            (d.stamp_ns, d.x, d.y, d.yaw),
            (7_500_000_000, 1.5, -2.0, Some(0.0))
        );
    }

    #[test]
    fn bad_messages_are_typed_errors() {
        let nan = pose_stamped([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        assert!(matches!(
            decode(TrackType::PoseStamped, &nan),
            Err(MessageError::NotFinite {
                field: "position.x",
                ..
            })
        ));
        let good = pose_stamped([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        assert!(matches!(
            decode(TrackType::PoseStamped, &good[..good.len() - 1]),
            Err(MessageError::Cdr { .. })
        ));
        assert!(matches!(
            decode(TrackType::PoseStamped, &good[..3]),
            Err(MessageError::NoHeader { len: 3 })
        ));
        let mut xcdr2 = good.clone();
        xcdr2[1] = 0x07;
        assert!(matches!(
            decode(TrackType::PoseStamped, &xcdr2),
            Err(MessageError::Encapsulation { id: 0x0007 })
        ));
        // A string length far past the end is an error, not an allocation.
        let mut long = good;
        long[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(
            decode(TrackType::PoseStamped, &long),
            Err(MessageError::Cdr { .. })
        ));
    }
}
