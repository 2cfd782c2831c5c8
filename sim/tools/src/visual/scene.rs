//! The moving 3D scene: body poses, cylinder and tyre colours, contact forces, the support
//! polygon, the tilt axis, the CM and its effective force, and the point the view follows.
//! Collected per logged frame and sent in columns (one chunk per entity per flush), which costs a
//! small fraction of a row-by-row log.

use super::paths;
use super::sdk as rerun;
use super::shapes::{TYRE_COLOUR, arr, patch_offset, quat, varr};
use chassis_model::stability;
use chassis_model::{BodyId, Chassis, CylinderId, CylinderRatings, Tyre};
use nalgebra::{Point3, Vector3};
use rerun::RecordingStream;
use sim::run::LogTick;
use sim::terrain::Terrain;

/// Drawn a little above the ground so the lines are not hidden in it, m.
const LIFT_M: f64 = 0.015;

/// A tyre below the lift-off threshold.
pub const LIFTED_TYRE_COLOUR: [u8; 3] = [240, 40, 40];

/// What the scene needs from the chassis, copied at the start.
#[derive(Debug, Clone)]
pub(super) struct SceneConfig {
    pub bodies: Vec<BodyId>,
    pub ratings: CylinderRatings,
    /// Arrow length per newton of contact load: the machine's weight is three metres.
    pub metres_per_newton: f64,
    pub tilt_axis_right_downhill: [Tyre; 2],
    pub tilt_axis_left_downhill: [Tyre; 2],
    /// The plane's patch follows the machine; a heightfield's mesh stays put.
    pub patch_follows: bool,
    pub terrain: Terrain,
}

impl SceneConfig {
    pub fn new(chassis: &Chassis, terrain: &Terrain) -> Self {
        let weight = chassis.total_mass() * chassis_model::GRAVITY_M_S2;
        Self {
            bodies: BodyId::all(),
            ratings: *chassis.ratings(),
            metres_per_newton: 3.0 / weight,
            tilt_axis_right_downhill: chassis.tilt_axis(chassis_model::Side::Right),
            tilt_axis_left_downhill: chassis.tilt_axis(chassis_model::Side::Left),
            patch_follows: terrain.relief().is_none(),
            terrain: terrain.clone(),
        }
    }
}

/// The barrels' colour scale, N: twice the heaviest cylinder load of the machine standing at
/// the start (the first logged step), in whole kilonewtons, at least 1 kN and at most the push
/// rating. A cylinder carrying its share of the weight is yellow, one carrying twice the heaviest
/// static load red; the rating (70 kN on the shipped chassis, about ten times the static loads)
/// would leave every barrel pale.
pub(crate) fn force_scale_n(static_forces_n: &[f64], ratings: &CylinderRatings) -> f64 {
    let heaviest = static_forces_n
        .iter()
        .map(|f| f.abs())
        .filter(|f| f.is_finite())
        .fold(0.0, f64::max);
    let kn = (2.0 * heaviest / 1000.0).ceil().max(1.0);
    (kn * 1000.0).min(ratings.max_push_n.max(1000.0))
}

/// The colour of a barrel for a force `f` (either way) on the scale `scale_n`: steel blue at
/// rest, through yellow at half the scale, to red at the scale and beyond.
pub(crate) fn force_colour(force_n: f64, scale_n: f64) -> [u8; 3] {
    let u = (force_n.abs() / scale_n).clamp(0.0, 1.0);
    let lerp = |a: [f64; 3], b: [f64; 3], s: f64| {
        [0, 1, 2].map(|i| (a[i] + s * (b[i] - a[i])).round() as u8)
    };
    let (rest, half, full) = (
        [70.0, 110.0, 170.0],
        [240.0, 210.0, 40.0],
        [220.0, 30.0, 30.0],
    );
    if u < 0.5 {
        lerp(rest, half, 2.0 * u)
    } else {
        lerp(half, full, 2.0 * u - 1.0)
    }
}

/// Where the line of the effective force `f` through the CM meets the ground plane through
/// `on_ground` with normal `n`; `None` when the force does not point into the ground.
pub(crate) fn force_line_foot(
    cm: &Point3<f64>,
    f: &Vector3<f64>,
    on_ground: &Point3<f64>,
    n: &Vector3<f64>,
) -> Option<Point3<f64>> {
    let into = f.dot(n);
    if into >= -1e-9 {
        return None;
    }
    let s = (on_ground - cm).dot(n) / into;
    (s > 0.0).then(|| cm + s * f)
}

/// Frames collected since the last flush.
#[derive(Debug, Default)]
pub(super) struct SceneBuffer {
    times: Vec<f64>,
    /// Per body (model order): translations and rotations.
    translations: Vec<Vec<[f32; 3]>>,
    rotations: Vec<Vec<rerun::Quaternion>>,
    barrel_colours: [Vec<[u8; 3]>; 6],
    /// Per tyre: black on the ground, red lifted.
    tyre_colours: [Vec<[u8; 3]>; 6],
    /// The ground point under the CM.
    follow: Vec<[f32; 3]>,
    /// Six per frame, in tyre order.
    contact_origins: Vec<[f32; 3]>,
    contact_vectors: Vec<[f32; 3]>,
    polygons: Vec<Vec<[f32; 3]>>,
    tilt_axes: Vec<Vec<[f32; 3]>>,
    cms: Vec<[f32; 3]>,
    force_origins: Vec<[f32; 3]>,
    force_vectors: Vec<[f32; 3]>,
    patch: Vec<[f32; 3]>,
}

impl SceneBuffer {
    pub fn new(config: &SceneConfig) -> Self {
        Self {
            translations: vec![Vec::new(); config.bodies.len()],
            rotations: vec![Vec::new(); config.bodies.len()],
            ..Self::default()
        }
    }

    /// Add the machine as it is at this logged step, the barrels coloured on `force_scale_n`.
    pub fn push(&mut self, config: &SceneConfig, tick: &LogTick<'_>, force_scale_n: f64) {
        let s = tick.sample;
        let m = &tick.outcome.metrics;
        self.times.push(tick.time_s);
        for (k, id) in config.bodies.iter().enumerate() {
            let pose = tick.pose(*id);
            self.translations[k].push(varr(&pose.translation.vector));
            self.rotations[k].push(quat(&pose.rotation));
        }
        for id in CylinderId::ALL {
            let c = &s.cylinders[id.index()];
            self.barrel_colours[id.index()].push(force_colour(c.force_n, force_scale_n));
        }
        for (t, lifted) in m.unloaded.iter().enumerate() {
            let colour = if *lifted {
                LIFTED_TYRE_COLOUR
            } else {
                TYRE_COLOUR
            };
            self.tyre_colours[t].push(colour);
        }
        let n = s.ground_normal;
        for t in &s.tyres {
            self.contact_origins.push(arr(&t.contact_m));
            self.contact_vectors
                .push(varr(&(n * t.load_n * config.metres_per_newton)));
        }
        let lifted = |p: &Point3<f64>| arr(&(p + LIFT_M * n));
        let loaded: Vec<Point3<f64>> = s
            .tyres
            .iter()
            .zip(&m.unloaded)
            .filter(|(_, u)| !**u)
            .map(|(t, _)| t.contact_m)
            .collect();
        let hull = stability::support_polygon(&loaded, &n);
        let mut strip: Vec<[f32; 3]> = hull.iter().map(|&i| lifted(&loaded[i])).collect();
        if hull.len() > 2 {
            strip.push(lifted(&loaded[hull[0]]));
        }
        self.polygons.push(strip);
        let axis = match s.downhill {
            chassis_model::Side::Right => config.tilt_axis_right_downhill,
            chassis_model::Side::Left => config.tilt_axis_left_downhill,
        };
        let [p, q] = axis.map(|t| s.tyres[t.index()].contact_m);
        self.tilt_axes.push(vec![lifted(&p), lifted(&q)]);
        let cm = m.cm_m;
        self.cms.push(arr(&cm));
        self.follow
            .push(arr(&config.terrain.surface_point_below(&cm)));
        let f =
            stability::effective_force(s.whole.mass_kg, &s.gravity_m_s2, &s.whole.cm_accel_m_s2);
        let foot = force_line_foot(&cm, &f, &p, &n)
            .unwrap_or_else(|| cm + f.try_normalize(1e-12).unwrap_or_else(Vector3::zeros));
        self.force_origins.push(arr(&cm));
        self.force_vectors.push(varr(&(foot - cm)));
        if config.patch_follows {
            self.patch.push(varr(&patch_offset(&config.terrain, &cm)));
        }
    }

    /// Send everything collected as columns, and start over.
    pub fn flush(
        &mut self,
        rec: &RecordingStream,
        config: &SceneConfig,
    ) -> rerun::RecordingStreamResult<()> {
        if self.times.is_empty() {
            return Ok(());
        }
        let n = self.times.len();
        let times = || {
            [rerun::TimeColumn::new_duration_secs(
                paths::TIMELINE,
                self.times.iter().copied(),
            )]
        };
        for (k, id) in config.bodies.iter().enumerate() {
            rec.send_columns(
                paths::body(*id),
                times(),
                rerun::Transform3D::update_fields()
                    .with_many_translation(std::mem::take(&mut self.translations[k]))
                    .with_many_quaternion(std::mem::take(&mut self.rotations[k]))
                    .columns_of_unit_batches()?,
            )?;
        }
        for id in CylinderId::ALL {
            rec.send_columns(
                paths::body(BodyId::Barrel(id)),
                times(),
                rerun::Capsules3D::update_fields()
                    .with_colors(std::mem::take(&mut self.barrel_colours[id.index()]))
                    .columns_of_unit_batches()?,
            )?;
        }
        for t in Tyre::ALL {
            rec.send_columns(
                paths::body(BodyId::Wheel(t)),
                times(),
                rerun::Cylinders3D::update_fields()
                    .with_colors(std::mem::take(&mut self.tyre_colours[t.index()]))
                    .columns_of_unit_batches()?,
            )?;
        }
        rec.send_columns(
            paths::FOLLOW,
            times(),
            rerun::Transform3D::update_fields()
                .with_many_translation(std::mem::take(&mut self.follow))
                .columns_of_unit_batches()?,
        )?;
        rec.send_columns(
            paths::CONTACT_FORCES,
            times(),
            rerun::Arrows3D::update_fields()
                .with_origins(std::mem::take(&mut self.contact_origins))
                .with_vectors(std::mem::take(&mut self.contact_vectors))
                .columns(vec![6; n])?,
        )?;
        rec.send_columns(
            paths::SUPPORT_POLYGON,
            times(),
            rerun::LineStrips3D::update_fields()
                .with_strips(std::mem::take(&mut self.polygons))
                .columns_of_unit_batches()?,
        )?;
        rec.send_columns(
            paths::TILT_AXIS,
            times(),
            rerun::LineStrips3D::update_fields()
                .with_strips(std::mem::take(&mut self.tilt_axes))
                .columns_of_unit_batches()?,
        )?;
        rec.send_columns(
            paths::CM,
            times(),
            rerun::Points3D::update_fields()
                .with_positions(std::mem::take(&mut self.cms))
                .columns_of_unit_batches()?,
        )?;
        rec.send_columns(
            paths::EFFECTIVE_FORCE,
            times(),
            rerun::Arrows3D::update_fields()
                .with_origins(std::mem::take(&mut self.force_origins))
                .with_vectors(std::mem::take(&mut self.force_vectors))
                .columns_of_unit_batches()?,
        )?;
        if config.patch_follows {
            rec.send_columns(
                paths::TERRAIN,
                times(),
                rerun::Transform3D::update_fields()
                    .with_many_translation(std::mem::take(&mut self.patch))
                    .columns_of_unit_batches()?,
            )?;
        }
        self.times.clear();
        Ok(())
    }
}

/// The styles of the moving entities, logged once.
pub(super) fn log_styles(rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
    rec.log_static(
        paths::CONTACT_FORCES,
        &rerun::Arrows3D::update_fields()
            .with_colors([[40, 190, 70]])
            .with_radii([0.02_f32])
            .with_labels(Tyre::ALL.map(|t| format!("{}", t.number))),
    )?;
    rec.log_static(
        paths::SUPPORT_POLYGON,
        &rerun::LineStrips3D::update_fields()
            .with_colors([[30, 200, 230]])
            .with_radii([0.015_f32]),
    )?;
    rec.log_static(
        paths::TILT_AXIS,
        &rerun::LineStrips3D::update_fields()
            .with_colors([[220, 40, 200]])
            .with_radii([0.025_f32]),
    )?;
    rec.log_static(
        paths::CM,
        &rerun::Points3D::update_fields()
            .with_colors([[230, 30, 30]])
            .with_radii([0.07_f32]),
    )?;
    rec.log_static(
        paths::EFFECTIVE_FORCE,
        &rerun::Arrows3D::update_fields()
            .with_colors([[230, 30, 30]])
            .with_radii([0.018_f32]),
    )?;
    rec.log_static(
        paths::ROLLOVER_MARKER,
        &rerun::SeriesPoints::new()
            .with_names(["rollover"])
            .with_colors([[255, 40, 40]])
            .with_markers([rerun::components::MarkerShape::Diamond])
            .with_marker_sizes([9.0_f32]),
    )
}

/// Gravity and the slope's rise, drawn under [`paths::FOLLOW`] (logged once, they move with the
/// machine): a white arrow "g" down through the space above it, an arrow "uphill" up the fall
/// line on the ground beside it, on its uphill side, and a level line across the slope.
pub(super) fn log_markers(
    rec: &RecordingStream,
    terrain: &Terrain,
) -> rerun::RecordingStreamResult<()> {
    rec.log_static(paths::FOLLOW, &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    rec.log_static(
        paths::GRAVITY,
        &rerun::Arrows3D::from_vectors([[0.0, 0.0, -GRAVITY_ARROW_M as f32]])
            .with_origins([[0.0, 0.0, GRAVITY_ARROW_TOP_M as f32]])
            .with_colors([[245, 245, 245]])
            .with_radii([0.04_f32])
            .with_labels(["g"]),
    )?;
    rec.log_static(
        paths::LEVEL,
        &rerun::LineStrips3D::new([level_line(terrain)])
            .with_colors([[250, 230, 60]])
            .with_radii([0.012_f32])
            .with_labels(["level"]),
    )?;
    let (origin, vector) = uphill_arrow(terrain);
    let label = format!("uphill {:.0}°", terrain.slope_rad().to_degrees());
    rec.log_static(
        paths::UPHILL,
        &rerun::Arrows3D::from_vectors([varr(&vector)])
            .with_origins([arr(&origin)])
            .with_colors([[250, 230, 60]])
            .with_radii([0.05_f32])
            .with_labels([label]),
    )
}

/// The gravity arrow: this long, its tail this high above the ground point under the CM, m.
const GRAVITY_ARROW_M: f64 = 1.5;
const GRAVITY_ARROW_TOP_M: f64 = 4.0;

/// The uphill arrow, relative to the ground point under the CM: its tail on the slope plane 1 m
/// behind (along the world's x, the slope's level direction) and 3.5 m uphill, clear of the
/// machine seen from the camera; 2.5 m up the fall line.
pub(crate) fn uphill_arrow(terrain: &Terrain) -> (Point3<f64>, Vector3<f64>) {
    let (ahead, up) = slope_directions(terrain);
    let tail = Point3::origin() - 1.0 * ahead + 3.5 * up + LIFT_M * terrain.normal();
    (tail, 2.5 * up)
}

/// The slope's level direction (the world's x on the slope plane) and its fall line upwards (zero
/// on level ground), both in the slope plane.
pub(crate) fn slope_directions(terrain: &Terrain) -> (Vector3<f64>, Vector3<f64>) {
    let n = terrain.normal();
    let along = |v: Vector3<f64>| (v - v.dot(&n) * n).try_normalize(1e-9);
    let level = along(Vector3::x()).unwrap_or_else(Vector3::x);
    let up = along(Vector3::z()).unwrap_or_else(|| n.cross(&level));
    (level, up)
}

/// The level line through the followed point, across the slope (world horizontal, normal to the
/// level direction), 6 m each way: against it the slope's angle shows.
fn level_line(terrain: &Terrain) -> Vec<[f32; 3]> {
    let (level, _) = slope_directions(terrain);
    let across = Vector3::z()
        .cross(&level)
        .try_normalize(1e-9)
        .unwrap_or_else(Vector3::y);
    [-6.0, 6.0]
        .map(|s| arr(&(Point3::origin() + s * across + LIFT_M * Vector3::z())))
        .to_vec()
}
