//! The static geometry: every body's shape in its own frame, and the ground, logged once.
//!
//! Frames are the boxes of their colliders. A leg is drawn as bars from its hinge to everything
//! it carries, in the leg's plane: the wheel axles (then a stub across to the wheel centre), the
//! pin of its own cylinder's rod end, and, for a front leg, the bogie's hinge and the base of the
//! bogie's cylinder; the bogie's two arms and its cylinder pin make the 人. Barrel and rod are
//! capsules as long as the cylinder's retracted length (where the model puts their masses).

use super::paths;
use super::sdk as rerun;
use chassis_model::{BodyId, Chassis, CylinderId, Kinematics, Pose, Tyre};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use rerun::RecordingStream;
use sim::terrain::Terrain;

pub(super) const FRAME_COLOUR: [u8; 3] = [222, 160, 32];
const LEG_COLOUR: [u8; 3] = [72, 76, 82];
/// A tyre on the ground.
pub const TYRE_COLOUR: [u8; 3] = [34, 34, 36];
const SPOKE_COLOUR: [u8; 3] = [200, 200, 200];
const ROD_COLOUR: [u8; 3] = [214, 218, 224];
const LEG_RADIUS_M: f32 = 0.035;
/// The barrel's wall around the bore.
const BARREL_WALL_M: f64 = 0.012;

/// A plane's patch: cells of this size, checkered, this many each way of its centre.
pub(super) const PATCH_CELL_M: f64 = 1.0;
const PATCH_HALF_CELLS: [i32; 2] = [16, 7];
/// The most samples a heightfield's mesh keeps each way; larger grids are thinned evenly.
const MESH_MAX_SAMPLES: usize = 600;

pub(super) fn arr(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

pub(super) fn varr(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

pub(super) fn quat(q: &UnitQuaternion<f64>) -> rerun::Quaternion {
    let c = q.coords;
    rerun::Quaternion::from_xyzw([c.x as f32, c.y as f32, c.z as f32, c.w as f32])
}

/// A capsule from `a` to `b`: rerun's capsules start at their origin and run along +z.
fn capsule(a: &Point3<f64>, b: &Point3<f64>) -> ([f32; 3], rerun::Quaternion, f32) {
    let d = b - a;
    let rot = UnitQuaternion::rotation_between(&Vector3::z(), &d).unwrap_or_else(|| {
        // Exactly opposite +z: half a turn about x.
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    (arr(a), quat(&rot), d.norm() as f32)
}

/// The bars of a leg, in its own frame (origin at the hinge).
pub(crate) fn leg_bars(chassis: &Chassis, id: CylinderId) -> Vec<(Point3<f64>, Point3<f64>)> {
    let k = Kinematics::new(chassis);
    let pose = Pose::nominal(chassis);
    let config = k.configuration(&pose);
    let leg_from_rear = config.body(BodyId::Leg(id)).inverse();
    let o = Point3::origin();
    let in_plane = |p: Point3<f64>| Point3::new(p.x, 0.0, p.z);
    let mut bars = Vec::new();
    for t in Tyre::ALL {
        if Kinematics::wheel_carrier(t) == id {
            let w = leg_from_rear * config.wheel_centres[t.index()];
            bars.push((o, in_plane(w)));
            bars.push((in_plane(w), w));
        }
    }
    let (_, rod_end) = k.cylinder_ends(id, &pose);
    bars.push((o, in_plane(leg_from_rear * rod_end)));
    for other in CylinderId::ALL {
        if Kinematics::cylinder_parent(other) == BodyId::Leg(id) {
            let hinge = leg_from_rear * (config.body(BodyId::Leg(other)) * Point3::origin());
            let (base, _) = k.cylinder_ends(other, &pose);
            bars.push((o, in_plane(hinge)));
            bars.push((o, in_plane(leg_from_rear * base)));
        }
    }
    bars
}

/// Log every body's shape, statically, in its own frame.
pub(super) fn log_machine(
    rec: &RecordingStream,
    chassis: &Chassis,
) -> rerun::RecordingStreamResult<()> {
    let d = chassis.description();
    for (id, f) in [
        (BodyId::RearFrame, &d.rear_frame),
        (BodyId::FrontFrame, &d.front_frame),
    ] {
        rec.log_static(
            paths::body(id),
            &rerun::Boxes3D::from_centers_and_half_sizes(
                [f.box_center_m.map(|v| v as f32)],
                [f.box_half_extents_m.map(|v| v as f32)],
            )
            .with_colors([FRAME_COLOUR])
            .with_fill_mode(rerun::FillMode::Solid),
        )?;
    }
    for id in CylinderId::ALL {
        let bars = leg_bars(chassis, id);
        let (t, (q, l)): (Vec<_>, (Vec<_>, Vec<_>)) = bars
            .iter()
            .map(|(a, b)| {
                let (t, q, l) = capsule(a, b);
                (t, (q, l))
            })
            .unzip();
        rec.log_static(
            paths::body(BodyId::Leg(id)),
            &rerun::Capsules3D::from_lengths_and_radii(l, vec![LEG_RADIUS_M; bars.len()])
                .with_translations(t)
                .with_quaternions(q)
                .with_colors([LEG_COLOUR]),
        )?;
        log_cylinder(rec, chassis, id)?;
    }
    let z_to_y = quat(
        &UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::y())
            .unwrap_or_else(UnitQuaternion::identity),
    );
    let (r, w) = (chassis.wheel_radius(), d.wheel.width_m);
    for t in Tyre::ALL {
        let path = paths::body(BodyId::Wheel(t));
        rec.log_static(
            path.as_str(),
            // No colour here: a static one would hide the colour logged with every frame, black
            // on the ground and red lifted.
            &rerun::Cylinders3D::from_lengths_and_radii([w as f32], [r as f32])
                .with_quaternions([z_to_y])
                .with_fill_mode(rerun::FillMode::Solid),
        )?;
        rec.log_static(
            format!("{path}/spokes"),
            &rerun::LineStrips3D::new(spokes(r, w))
                .with_colors([SPOKE_COLOUR])
                .with_radii([0.012_f32]),
        )?;
    }
    Ok(())
}

/// Three diameters on each face of a wheel, so its turning shows.
fn spokes(r: f64, width: f64) -> Vec<Vec<[f32; 3]>> {
    let mut strips = Vec::new();
    for side in [-1.0, 1.0] {
        let y = side * (0.5 * width + 0.004);
        for k in 0..3 {
            let a = f64::from(k) * std::f64::consts::PI / 3.0;
            let (s, c) = a.sin_cos();
            let e = 0.85 * r;
            strips.push(vec![
                arr(&Point3::new(-e * c, y, -e * s)),
                arr(&Point3::new(e * c, y, e * s)),
            ]);
        }
    }
    strips
}

fn log_cylinder(
    rec: &RecordingStream,
    chassis: &Chassis,
    id: CylinderId,
) -> rerun::RecordingStreamResult<()> {
    let h = &chassis.description().hydraulics;
    let (lo, _) = chassis.mechanism(id.kind).stroke_limits();
    let z_to_x = UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::x())
        .unwrap_or_else(UnitQuaternion::identity);
    // The barrel from its base B towards C; the rod from its end C back towards B.
    rec.log_static(
        paths::body(BodyId::Barrel(id)),
        &rerun::Capsules3D::from_lengths_and_radii(
            [lo as f32],
            [(0.5 * h.bore_m + BARREL_WALL_M) as f32],
        )
        .with_quaternions([quat(&z_to_x)]),
    )?;
    rec.log_static(
        paths::body(BodyId::Rod(id)),
        &rerun::Capsules3D::from_lengths_and_radii([lo as f32], [(0.5 * h.rod_m) as f32])
            .with_translations([[-lo as f32, 0.0, 0.0]])
            .with_quaternions([quat(&z_to_x)])
            .with_colors([ROD_COLOUR]),
    )?;
    Ok(())
}

/// A ground mesh in world coordinates: positions, triangles, vertex colours.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GroundMesh {
    pub positions: Vec<[f32; 3]>,
    pub triangles: Vec<[u32; 3]>,
    pub colours: Vec<[u8; 3]>,
}

const LIGHT: [u8; 3] = [146, 168, 104];
const DARK: [u8; 3] = [112, 134, 80];

/// The plane's checkered patch, centred on the origin in the slope plane, in world coordinates.
/// It is moved with the machine in steps of two cells, so the checkers stay fixed on the ground.
pub(crate) fn plane_patch(terrain: &Terrain) -> GroundMesh {
    let r = terrain.ground_frame();
    let [nx, ny] = PATCH_HALF_CELLS;
    let mut m = GroundMesh {
        positions: Vec::new(),
        triangles: Vec::new(),
        colours: Vec::new(),
    };
    for i in -nx..nx {
        for k in -ny..ny {
            let colour = if (i + k).rem_euclid(2) == 0 {
                LIGHT
            } else {
                DARK
            };
            let base = m.positions.len() as u32;
            for (di, dk) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
                let p = Point3::new(
                    f64::from(i + di) * PATCH_CELL_M,
                    f64::from(k + dk) * PATCH_CELL_M,
                    0.0,
                );
                m.positions.push(arr(&(r * p)));
                m.colours.push(colour);
            }
            m.triangles.push([base, base + 1, base + 2]);
            m.triangles.push([base, base + 2, base + 3]);
        }
    }
    m
}

/// Where the plane's patch goes for a machine at `at` (world): the slope-plane point under it,
/// rounded to two cells, in world coordinates.
pub(crate) fn patch_offset(terrain: &Terrain, at: &Point3<f64>) -> Vector3<f64> {
    let r = terrain.ground_frame();
    let local = r.inverse() * at;
    let step = 2.0 * PATCH_CELL_M;
    let snap = |v: f64| (v / step).round() * step;
    r * Vector3::new(snap(local.x), snap(local.y), 0.0)
}

/// A heightfield's surface, from its samples (thinned evenly on very large grids), coloured by
/// height with a faint two-metre checker for a sense of speed.
pub(crate) fn heightfield_mesh(terrain: &Terrain) -> Option<GroundMesh> {
    let grid = terrain.relief()?;
    let r = terrain.ground_frame();
    let [nx, ny] = grid.samples();
    let [sx, sy] = grid.size_m();
    let [dx, dy] = grid.spacing_m();
    let pick = |n: usize| -> Vec<usize> {
        let stride = n.div_ceil(MESH_MAX_SAMPLES).max(1);
        let mut v: Vec<usize> = (0..n).step_by(stride).collect();
        if v.last() != Some(&(n - 1)) {
            v.push(n - 1);
        }
        v
    };
    let (xs, ys) = (pick(nx), pick(ny));
    let (lo, hi) = grid.min_max();
    let span = (hi - lo).max(1e-9);
    let mut m = GroundMesh {
        positions: Vec::with_capacity(xs.len() * ys.len()),
        triangles: Vec::new(),
        colours: Vec::with_capacity(xs.len() * ys.len()),
    };
    for &k in &ys {
        for &i in &xs {
            let (x, y) = (-0.5 * sx + i as f64 * dx, -0.5 * sy + k as f64 * dy);
            let h = grid.height(i, k);
            m.positions.push(arr(&(r * Point3::new(x, y, h))));
            let checker = if ((x / 2.0).floor() + (y / 2.0).floor()).rem_euclid(2.0) == 0.0 {
                1.0
            } else {
                0.9
            };
            let u = (h - lo) / span;
            let mix =
                |a: u8, b: u8| ((f64::from(a) + u * (f64::from(b) - f64::from(a))) * checker) as u8;
            m.colours.push([mix(96, 170), mix(112, 150), mix(70, 96)]);
        }
    }
    let w = xs.len() as u32;
    for row in 0..ys.len() as u32 - 1 {
        for col in 0..w - 1 {
            let a = row * w + col;
            let (b, c, e) = (a + 1, a + w, a + w + 1);
            m.triangles.push([a, b, e]);
            m.triangles.push([a, e, c]);
        }
    }
    Some(m)
}

/// Log the ground: the heightfield's mesh, or the plane's patch (moved per logged frame).
pub(super) fn log_ground(
    rec: &RecordingStream,
    terrain: &Terrain,
) -> rerun::RecordingStreamResult<()> {
    let mesh = heightfield_mesh(terrain).unwrap_or_else(|| plane_patch(terrain));
    rec.log_static(
        paths::TERRAIN,
        &rerun::Mesh3D::new(mesh.positions)
            .with_triangle_indices(mesh.triangles)
            .with_vertex_colors(mesh.colours),
    )
}
