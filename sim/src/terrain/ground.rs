//! The ground in the rapier world: one fixed body posed at `world_from_slope`, carrying a
//! cuboid (plane) or a heightfield collider.

use rapier3d::geometry::HeightFieldFlags;
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::prelude::{
    Array2, CoefficientCombineRule, ColliderBuilder, ColliderHandle, ColliderSet, RigidBodyBuilder,
    RigidBodySet,
};

use super::Terrain;

/// Half extents of the plane's cuboid in the slope frame, m: 400 m × 400 m × 2 m.
pub const PLANE_HALF_EXTENTS_M: [f32; 3] = [200.0, 200.0, 1.0];

/// How the ground's friction combines with the other collider's: the smaller one wins.
///
/// The scenario's `terrain.friction` is the tyre-ground coefficient, so give the tyres a friction
/// at least as large (2.0, the largest the scenario allows, always is) and any combine rule of
/// lower priority than `Min` (that is `Average`, rapier's default). A tyre collider with a
/// higher-priority rule (`Multiply`, `Max`, `ClampedSum`, `GeometricMean`) overrides this one.
pub const FRICTION_COMBINE_RULE: CoefficientCombineRule = CoefficientCombineRule::Min;

/// Add the ground to a rapier world and return its collider.
///
/// The collider's parent is a new fixed body whose pose is [`Terrain::ground_frame`] (a pure
/// rotation about world x). A tilt table can turn that body into a kinematic one and rotate it;
/// the collider follows. The collider has the terrain's friction combined with
/// [`FRICTION_COMBINE_RULE`], and restitution 0 combined with `Min` (nothing bounces).
///
/// - plane: a 400 m × 400 m × 2 m cuboid whose top face is the slope plane through the origin;
/// - heightfield: rapier's heightfield with `FIX_INTERNAL_EDGES` (no ghost bumps at internal
///   edges), its local y (heights) turned onto the slope normal. Off its extent there is no
///   ground.
pub fn insert_ground(
    terrain: &Terrain,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
) -> ColliderHandle {
    let q = terrain.ground_frame();
    let world_from_slope = Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32);
    let body = bodies.insert(
        RigidBodyBuilder::fixed()
            .pose(Pose::from_parts(Vector::ZERO, world_from_slope.normalize())),
    );
    let shape = match terrain.relief() {
        None => {
            let [hx, hy, hz] = PLANE_HALF_EXTENTS_M;
            ColliderBuilder::cuboid(hx, hy, hz).translation(Vector::new(0.0, 0.0, -hz))
        }
        Some(grid) => {
            let (nrows, ncols, data) = grid.parry_row_col();
            let [sx, sy] = grid.size_m();
            // Local x → slope x, local y (heights) → slope z, local z → slope −y: +90° about x.
            // `HeightGrid::height_at` interpolates in the same local axes.
            ColliderBuilder::heightfield_with_flags(
                Array2::new(nrows, ncols, data),
                Vector::new(sx as f32, 1.0, sy as f32),
                HeightFieldFlags::FIX_INTERNAL_EDGES,
            )
            .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
        }
    };
    let collider = shape
        .friction(terrain.friction() as f32)
        .friction_combine_rule(FRICTION_COMBINE_RULE)
        .restitution(0.0)
        .restitution_combine_rule(CoefficientCombineRule::Min);
    colliders.insert_with_parent(collider, body, bodies)
}
