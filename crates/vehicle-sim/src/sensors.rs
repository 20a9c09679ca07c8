//! Sensors: positioning, heading, speed and yaw rate with noise; a 2-D lidar; the
//! three-beam ultrasonic layout of TUPPS 2.0; and the frame transforms that place a range
//! return in the world (dissertation eqs. 3.8-3.11).

use crate::error::{SimError, in_range, non_negative, positive};
use crate::world::{BeamFan, RayHit, World};
use grid::{Point, Real, Vector};
use rand::RngExt;
use rand::rngs::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Additive measurement noise. In TOML: `{ kind = "gaussian", sigma = 0.5 }`.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum NoiseModel {
    /// Exact measurement.
    #[default]
    None,
    /// Zero-mean normal noise with standard deviation `sigma` (Box-Muller on the run's
    /// seeded generator).
    Gaussian {
        /// Standard deviation, in the measured quantity's unit.
        sigma: Real,
    },
    /// Uniform noise in `[-half_width, half_width]` (a "+/- x" accuracy figure).
    Uniform {
        /// Bound, in the measured quantity's unit.
        half_width: Real,
    },
}

impl NoiseModel {
    /// Checks the spread is finite and not negative.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self, name: &str) -> Result<(), SimError> {
        match *self {
            NoiseModel::None => Ok(()),
            NoiseModel::Gaussian { sigma } => non_negative(&format!("{name}.sigma"), sigma),
            NoiseModel::Uniform { half_width } => {
                non_negative(&format!("{name}.half_width"), half_width)
            }
        }
    }

    /// One noise sample.
    pub fn sample(&self, rng: &mut ChaCha8Rng) -> Real {
        match *self {
            NoiseModel::None => 0.0,
            NoiseModel::Gaussian { sigma } => {
                // Box-Muller; 1 - u keeps the logarithm's argument in (0, 1].
                let u1: Real = 1.0 - rng.random::<Real>();
                let u2: Real = rng.random::<Real>();
                sigma * (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
            }
            NoiseModel::Uniform { half_width } => half_width * (2.0 * rng.random::<Real>() - 1.0),
        }
    }

    /// Two independent samples; for Gaussian noise both outputs of one Box-Muller draw, so
    /// half the cost per sample of [`NoiseModel::sample`].
    pub fn sample_pair(&self, rng: &mut ChaCha8Rng) -> [Real; 2] {
        match *self {
            NoiseModel::Gaussian { sigma } => {
                let u1: Real = 1.0 - rng.random::<Real>();
                let u2: Real = rng.random::<Real>();
                let r = sigma * (-2.0 * u1.ln()).sqrt();
                let (s, c) = (TAU * u2).sin_cos();
                [r * c, r * s]
            }
            _ => [self.sample(rng), self.sample(rng)],
        }
    }
}

/// Where a sensor sits on the vehicle (frame 1 of eqs. 3.8-3.11).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Mount {
    /// Offset forward of the vehicle reference point, m. Default: 0.
    pub forward: Real,
    /// Offset to port, m. Default: 0.
    pub left: Real,
    /// Rotation of the sensor's x axis from the vehicle's, radians CCW. Default: 0.
    pub yaw: Real,
}

/// The world position of a range return (eq. 3.11): vehicle pose `(x_v, y_v, heading)`,
/// sensor `mount`, `range` (m) and `bearing` (radians CCW in the sensor frame).
///
/// # Frames (eqs. 3.8-3.11)
///
/// Frame 0 is the world, frame 1 the vehicle (origin at its reference point, x forward, y to
/// port), frame 2 the sensor, mounted at `(forward, left)` in frame 1 and rotated by `yaw`.
/// A return at range `r` and bearing `b` (radians CCW in frame 2) is `P2 = (r cos b, r sin
/// b, 1)`, and in the world `P0 = T01 T12 P2` with
///
/// ```text
/// T01 = | cos th  -sin th  x_v |     T12 = | cos m  -sin m  forward |
///       | sin th   cos th  y_v |           | sin m   cos m  left    |
///       |   0        0      1  |           |   0       0      1     |
/// ```
///
/// where `(x_v, y_v, th)` is the vehicle pose from the positioning system and heading sensor
/// (so navigation error moves the detection) and `m` the mount yaw (0 in eq. 3.9, where the
/// VLP-16 sits at `(0, 0.2)`). This function computes `P0`.
///
/// ```
/// use vehicle_sim::{Mount, sensor_to_world};
/// // Vehicle at (10, 5) heading north, sensor 0.2 m to port (eq. 3.9), obstacle 3 m ahead.
/// let mount = Mount { forward: 0.0, left: 0.2, yaw: 0.0 };
/// let p = sensor_to_world(10.0, 5.0, std::f64::consts::FRAC_PI_2, mount, 3.0, 0.0);
/// // Port of a north-facing vehicle is west.
/// assert!((p.x - 9.8).abs() < 1e-12 && (p.y - 8.0).abs() < 1e-12);
/// ```
pub fn sensor_to_world(
    x_v: Real,
    y_v: Real,
    heading: Real,
    mount: Mount,
    range: Real,
    bearing: Real,
) -> Point {
    // P1 = T12 P2
    let (sm, cm) = (mount.yaw + bearing).sin_cos();
    let p1 = Vector::new(mount.forward + range * cm, mount.left + range * sm);
    // P0 = T01 P1
    let (s, c) = heading.sin_cos();
    Point::new(x_v + c * p1.x - s * p1.y, y_v + s * p1.x + c * p1.y)
}

/// A positioning system: noise per axis and update rate; between fixes the last fix holds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PositionSensorParams {
    /// Noise added to each of x and y, m. Default: uniform +/-0.02 m (indoor).
    pub noise: NoiseModel,
    /// Fixes per second, Hz. Default: 8.
    pub rate_hz: Real,
}

impl Default for PositionSensorParams {
    fn default() -> Self {
        Self::indoor()
    }
}

impl PositionSensorParams {
    /// The Marvelmind indoor positioning of TUPPS 2.0 and 3.0: "+/- 2 cm precision"
    /// (dissertation section 3.4.2, ref. \[2\]), modelled as uniform +/-0.02 m per axis, 8 Hz.
    pub fn indoor() -> Self {
        Self {
            noise: NoiseModel::Uniform { half_width: 0.02 },
            rate_hz: 8.0,
        }
    }

    /// A generic GPS of "1 m accuracy" (dissertation section 8.4.1.1), read as 1 m
    /// horizontal RMS: Gaussian with sigma = 1/sqrt(2) m per axis, 5 Hz.
    pub fn gps() -> Self {
        Self {
            noise: NoiseModel::Gaussian {
                sigma: std::f64::consts::FRAC_1_SQRT_2,
            },
            rate_hz: 5.0,
        }
    }

    /// Perfect positioning at 100 Hz (for tests and model-only studies).
    pub fn exact() -> Self {
        Self {
            noise: NoiseModel::None,
            rate_hz: 100.0,
        }
    }
}

/// Navigation sensors: positioning, heading, speed over ground and yaw rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NavSensorParams {
    /// Positioning. Default: indoor.
    pub position: PositionSensorParams,
    /// Heading noise, rad. Default: Gaussian, sigma 1 degree (an IMU compass away from the
    /// tank's rebar).
    pub heading_noise: NoiseModel,
    /// Speed-over-ground noise, m/s. Default: Gaussian, sigma 0.02.
    pub speed_noise: NoiseModel,
    /// Yaw-rate (gyro) noise, rad/s. Default: Gaussian, sigma 0.5 deg/s.
    pub yaw_rate_noise: NoiseModel,
}

impl Default for NavSensorParams {
    fn default() -> Self {
        Self {
            position: PositionSensorParams::indoor(),
            heading_noise: NoiseModel::Gaussian {
                sigma: 1.0_f64.to_radians(),
            },
            speed_noise: NoiseModel::Gaussian { sigma: 0.02 },
            yaw_rate_noise: NoiseModel::Gaussian {
                sigma: 0.5_f64.to_radians(),
            },
        }
    }
}

impl NavSensorParams {
    /// Exact navigation (no noise, 100 Hz fixes).
    pub fn exact() -> Self {
        Self {
            position: PositionSensorParams::exact(),
            heading_noise: NoiseModel::None,
            speed_noise: NoiseModel::None,
            yaw_rate_noise: NoiseModel::None,
        }
    }

    /// Checks noise spreads and the rate.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        self.position.noise.validate("nav.position.noise")?;
        positive("nav.position.rate_hz", self.position.rate_hz)?;
        self.heading_noise.validate("nav.heading_noise")?;
        self.speed_noise.validate("nav.speed_noise")?;
        self.yaw_rate_noise.validate("nav.yaw_rate_noise")
    }
}

/// A 2-D scanning lidar.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LidarParams {
    /// Largest range reported, m. Default: 10 (the 8-10 m "maximum update range" the
    /// dissertation found workable on TUPPS 3.0's laptop, section 3.4.3).
    pub max_range: Real,
    /// Returns closer than this are dropped, m. Default: 0.1.
    pub min_range: Real,
    /// Field of view, rad, centred on the mount's x axis; 2 pi = all round. Default: 2 pi
    /// (VLP-16).
    pub fov: Real,
    /// Angle between beams, rad. Default: 1 degree (360 beams).
    pub resolution: Real,
    /// Scans per second, Hz. Default: 10.
    pub rate_hz: Real,
    /// Range noise, m. Default: Gaussian, sigma 0.03 (VLP-16 "+/- 3 cm").
    pub range_noise: NoiseModel,
    /// Mounting. Default: `(0, 0.2)`, eq. 3.9.
    pub mount: Mount,
}

impl Default for LidarParams {
    fn default() -> Self {
        Self {
            max_range: 10.0,
            min_range: 0.1,
            fov: TAU,
            resolution: 1.0_f64.to_radians(),
            rate_hz: 10.0,
            range_noise: NoiseModel::Gaussian { sigma: 0.03 },
            mount: Mount {
                forward: 0.0,
                left: 0.2,
                yaw: 0.0,
            },
        }
    }
}

/// Ultrasonic range finders, one beam each, every beam a cone sampled by several rays whose
/// nearest echo is reported on the beam axis (an ultrasonic sensor cannot tell where in its
/// cone the echo came from).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UltrasonicParams {
    /// Beam axes, radians CCW from the mount's x axis. Default: TUPPS 2.0's forward (0),
    /// left (+30 deg) and right (-30 deg), which the dissertation writes as 0, 330 and 30
    /// degrees clockwise.
    pub beams: Vec<Real>,
    /// Largest range, m. Default: 2 (the sensors' 5 m cut to 2 m to limit noise).
    pub max_range: Real,
    /// Half-angle of each beam's cone, rad. Default: 15 degrees, so three beams cover about
    /// +/-45 degrees; the dissertation's figure 3.12 shows about +/-60 degrees of coverage
    /// with wider side lobes.
    pub cone_half_angle: Real,
    /// Rays sampled across each cone (odd keeps one on the axis). Default: 5.
    pub rays_per_beam: usize,
    /// Readings per second, Hz. Default: 10.
    pub rate_hz: Real,
    /// Range noise, m. Default: Gaussian, sigma 0.02.
    pub range_noise: NoiseModel,
    /// Mounting. Default: at the bow of the 0.9 m hull, `(0.45, 0)`.
    pub mount: Mount,
}

impl Default for UltrasonicParams {
    fn default() -> Self {
        Self {
            beams: vec![0.0, 30.0_f64.to_radians(), -30.0_f64.to_radians()],
            max_range: 2.0,
            cone_half_angle: 15.0_f64.to_radians(),
            rays_per_beam: 5,
            rate_hz: 10.0,
            range_noise: NoiseModel::Gaussian { sigma: 0.02 },
            mount: Mount {
                forward: 0.45,
                left: 0.0,
                yaw: 0.0,
            },
        }
    }
}

/// One range return.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeReturn {
    /// Bearing in the sensor frame, rad CCW.
    pub bearing: Real,
    /// Unit direction of the return in the vehicle frame (frame 1: the bearing turned by the
    /// mount yaw).
    pub direction: Vector,
    /// Measured range (noise included), m.
    pub range: Real,
    /// The obstacle that produced it (simulation truth; a real sensor would not know).
    pub obstacle: usize,
}

/// A prepared range sensor (lidar or ultrasonic): beam directions precomputed once.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeSensor {
    mount: Mount,
    max_range: Real,
    min_range: Real,
    noise: NoiseModel,
    period: Real,
    /// Ray bearings in the sensor frame (a contiguous fan for a lidar).
    rays: Vec<Real>,
    /// Ray directions in the vehicle frame (the bearings turned by the mount yaw).
    rel_dirs: Vec<Vector>,
    /// For ultrasonic sensors: (axis bearing, first ray, ray count) per beam.
    beams: Vec<(Real, usize, usize)>,
    /// For ultrasonic sensors: each beam axis in the vehicle frame.
    beam_dirs: Vec<Vector>,
    full_circle: bool,
    first: Real,
    step: Real,
    lidar: bool,
}

impl RangeSensor {
    /// A lidar.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a bad range, field of view, resolution or rate.
    pub fn lidar(p: &LidarParams) -> Result<Self, SimError> {
        positive("lidar.max_range", p.max_range)?;
        in_range("lidar.min_range", p.min_range, 0.0, p.max_range)?;
        in_range("lidar.fov", p.fov, 0.0, TAU)?;
        positive("lidar.resolution", p.resolution)?;
        positive("lidar.rate_hz", p.rate_hz)?;
        p.range_noise.validate("lidar.range_noise")?;
        let full_circle = p.fov >= TAU - 1e-9;
        let n = if full_circle {
            (TAU / p.resolution).round().max(1.0)
        } else {
            (p.fov / p.resolution + 1e-9).floor() + 1.0
        };
        if n > 100_000.0 {
            return Err(SimError::invalid(
                "lidar.resolution",
                p.resolution,
                "gives more than 100000 beams",
            ));
        }
        let n = n as usize;
        let (first, step) = if full_circle {
            (-PI, TAU / n as Real)
        } else {
            (-(n as Real - 1.0) * p.resolution / 2.0, p.resolution)
        };
        let rays: Vec<Real> = (0..n).map(|i| first + i as Real * step).collect();
        Ok(Self {
            mount: p.mount,
            max_range: p.max_range,
            min_range: p.min_range,
            noise: p.range_noise,
            period: 1.0 / p.rate_hz,
            rel_dirs: vehicle_frame(&rays, p.mount.yaw),
            rays,
            beams: Vec::new(),
            beam_dirs: Vec::new(),
            full_circle,
            first,
            step,
            lidar: true,
        })
    }

    /// Ultrasonic range finders.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for no beams, a bad range, cone or rate.
    pub fn ultrasonic(p: &UltrasonicParams) -> Result<Self, SimError> {
        if p.beams.is_empty() || p.beams.len() > 64 {
            return Err(SimError::invalid(
                "ultrasonic.beams",
                p.beams.len(),
                "needs 1 to 64 beams",
            ));
        }
        for (i, b) in p.beams.iter().enumerate() {
            crate::error::finite(&format!("ultrasonic.beams[{i}]"), *b)?;
        }
        positive("ultrasonic.max_range", p.max_range)?;
        in_range(
            "ultrasonic.cone_half_angle",
            p.cone_half_angle,
            0.0,
            PI / 2.0,
        )?;
        if p.rays_per_beam == 0 || p.rays_per_beam > 1000 {
            return Err(SimError::invalid(
                "ultrasonic.rays_per_beam",
                p.rays_per_beam,
                "must be 1 to 1000",
            ));
        }
        positive("ultrasonic.rate_hz", p.rate_hz)?;
        p.range_noise.validate("ultrasonic.range_noise")?;
        let k = p.rays_per_beam;
        let mut rays = Vec::new();
        let mut beams = Vec::new();
        for &axis in &p.beams {
            beams.push((axis, rays.len(), k));
            for j in 0..k {
                let f = if k == 1 {
                    0.0
                } else {
                    2.0 * j as Real / (k - 1) as Real - 1.0
                };
                rays.push(axis + f * p.cone_half_angle);
            }
        }
        Ok(Self {
            mount: p.mount,
            max_range: p.max_range,
            min_range: 0.0,
            noise: p.range_noise,
            period: 1.0 / p.rate_hz,
            rel_dirs: vehicle_frame(&rays, p.mount.yaw),
            rays,
            beam_dirs: vehicle_frame(&p.beams, p.mount.yaw),
            beams,
            full_circle: false,
            first: 0.0,
            step: 0.0,
            lidar: false,
        })
    }

    /// Seconds between readings.
    pub fn period(&self) -> Real {
        self.period
    }

    /// The mount.
    pub fn mount(&self) -> Mount {
        self.mount
    }

    /// Number of rays cast per reading.
    pub fn ray_count(&self) -> usize {
        self.rays.len()
    }

    /// One reading from the true pose `(x, y, yaw)` of the vehicle: the returns (hits only;
    /// beams that see nothing within range give none), with noise from `rng`.
    /// `scratch` holds the per-ray hits between calls to avoid allocation.
    pub fn read(
        &self,
        world: &World,
        pose: (Real, Real, Real),
        rng: &mut ChaCha8Rng,
        scratch: &mut ScanScratch,
        out: &mut Vec<RangeReturn>,
    ) {
        out.clear();
        let (x, y, yaw) = pose;
        let heading = yaw + self.mount.yaw;
        let (s, c) = yaw.sin_cos();
        let origin = Point::new(
            x + c * self.mount.forward - s * self.mount.left,
            y + s * self.mount.forward + c * self.mount.left,
        );
        scratch.dirs.clear();
        scratch.dirs.extend(
            self.rel_dirs
                .iter()
                .map(|d| Vector::new(c * d.x - s * d.y, s * d.x + c * d.y)),
        );
        if self.lidar {
            let fan = BeamFan {
                first: heading + self.first,
                step: self.step,
                dirs: &scratch.dirs,
                full_circle: self.full_circle,
            };
            world.scan(origin, &fan, self.max_range, &mut scratch.hits);
            scratch.raw.clear();
            scratch.raw.extend(
                scratch
                    .hits
                    .iter()
                    .enumerate()
                    .filter_map(|(i, h)| h.map(|h| (self.rays[i], self.rel_dirs[i], h))),
            );
        } else {
            scratch.raw.clear();
            for (b, &(axis, start, count)) in self.beams.iter().enumerate() {
                let mut best: Option<RayHit> = None;
                for d in &scratch.dirs[start..start + count] {
                    let limit = best.map_or(self.max_range, |h| h.range);
                    if let Some(h) = world.cast_ray(origin, *d, limit) {
                        best = Some(h);
                    }
                }
                if let Some(h) = best {
                    scratch.raw.push((axis, self.beam_dirs[b], h));
                }
            }
        }
        // Noise in pairs (one Box-Muller draw gives two samples).
        for pair in scratch.raw.chunks(2) {
            let noise = self.noise.sample_pair(rng);
            for (&(bearing, direction, h), n) in pair.iter().zip(noise) {
                let range = (h.range + n).min(self.max_range);
                if range >= self.min_range && range > 0.0 {
                    out.push(RangeReturn {
                        bearing,
                        direction,
                        range,
                        obstacle: h.obstacle,
                    });
                }
            }
        }
    }

    /// World positions of `returns` seen from the vehicle pose `(x_v, y_v, heading)`
    /// (eq. 3.11, as [`sensor_to_world`], with one sine and cosine per call).
    pub fn world_points<'a>(
        &'a self,
        returns: &'a [RangeReturn],
        pose: (Real, Real, Real),
    ) -> impl Iterator<Item = Point> + 'a {
        let (x, y, th) = pose;
        let (s, c) = th.sin_cos();
        let (f, l) = (self.mount.forward, self.mount.left);
        returns.iter().map(move |r| {
            let p1 = Vector::new(f + r.range * r.direction.x, l + r.range * r.direction.y);
            Point::new(x + c * p1.x - s * p1.y, y + s * p1.x + c * p1.y)
        })
    }
}

/// Unit vectors of `bearings` turned by `yaw`.
fn vehicle_frame(bearings: &[Real], yaw: Real) -> Vec<Vector> {
    bearings
        .iter()
        .map(|a| {
            let (s, c) = (a + yaw).sin_cos();
            Vector::new(c, s)
        })
        .collect()
}

/// Reusable buffers for [`RangeSensor::read`].
#[derive(Clone, Debug, Default)]
pub struct ScanScratch {
    dirs: Vec<Vector>,
    hits: Vec<Option<RayHit>>,
    raw: Vec<(Real, Vector, RayHit)>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn homogeneous_transform_matches_eq_3_11() {
        // Build T01 T12 P2 as 3x3 matrices and compare.
        let (xv, yv, th): (Real, Real, Real) = (3.0, -2.0, 0.7);
        let m = Mount {
            forward: 0.3,
            left: 0.2,
            yaw: -0.4,
        };
        let (r, b): (Real, Real) = (4.0, 0.25);
        let t01 = grid::na::Matrix3::new(
            th.cos(),
            -th.sin(),
            xv,
            th.sin(),
            th.cos(),
            yv,
            0.0,
            0.0,
            1.0,
        );
        let t12 = grid::na::Matrix3::new(
            m.yaw.cos(),
            -m.yaw.sin(),
            m.forward,
            m.yaw.sin(),
            m.yaw.cos(),
            m.left,
            0.0,
            0.0,
            1.0,
        );
        let p2 = grid::na::Vector3::new(r * b.cos(), r * b.sin(), 1.0);
        let p0 = t01 * t12 * p2;
        let q = sensor_to_world(xv, yv, th, m, r, b);
        assert!((q.x - p0.x).abs() < 1e-12 && (q.y - p0.y).abs() < 1e-12);
    }

    #[test]
    fn world_points_agree_with_the_transform() {
        let world = World::from_obstacles(
            &[grid::Obstacle::Circle {
                center: [4.0, 1.0],
                radius: 1.5,
            }],
            &[],
        )
        .unwrap();
        let mount = Mount {
            forward: 0.3,
            left: -0.2,
            yaw: 0.4,
        };
        let lidar = RangeSensor::lidar(&LidarParams {
            mount,
            ..LidarParams::default()
        })
        .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut out = Vec::new();
        lidar.read(
            &world,
            (0.5, -0.2, 0.3),
            &mut rng,
            &mut ScanScratch::default(),
            &mut out,
        );
        assert!(out.len() > 10);
        let pose = (0.6, -0.1, 0.25);
        for (r, p) in out.iter().zip(lidar.world_points(&out, pose)) {
            let q = sensor_to_world(pose.0, pose.1, pose.2, mount, r.range, r.bearing);
            assert!((p - q).norm() < 1e-12);
        }
    }

    #[test]
    fn noise_statistics() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let g = NoiseModel::Gaussian { sigma: 2.0 };
        let n = 20000;
        let xs: Vec<Real> = (0..n).map(|_| g.sample(&mut rng)).collect();
        let mean = xs.iter().sum::<Real>() / n as Real;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<Real>() / n as Real;
        assert!(mean.abs() < 0.05, "{mean}");
        assert!((var.sqrt() - 2.0).abs() < 0.05, "{var}");
        let u = NoiseModel::Uniform { half_width: 0.02 };
        assert!((0..1000).all(|_| u.sample(&mut rng).abs() <= 0.02));
    }

    #[test]
    fn lidar_beam_layout() {
        let full = RangeSensor::lidar(&LidarParams::default()).unwrap();
        assert_eq!(full.ray_count(), 360);
        let front = RangeSensor::lidar(&LidarParams {
            fov: 180.0_f64.to_radians(),
            ..LidarParams::default()
        })
        .unwrap();
        assert_eq!(front.ray_count(), 181);
        assert!((front.rays[0] + PI / 2.0).abs() < 1e-12);
        let us = RangeSensor::ultrasonic(&UltrasonicParams::default()).unwrap();
        assert_eq!(us.ray_count(), 15);
    }
}
