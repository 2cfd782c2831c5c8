use super::*;
use chassis_model::{LegKind, Side};
use nalgebra::{Point3, Vector3};
use sim::terrain::Terrain;

fn chassis() -> Chassis {
    Chassis::default_asset().expect("shipped chassis")
}

/// Every CSV column but the time is in exactly one plot, so nothing the file has is missing
/// from the recording.
#[test]
fn every_column_is_in_exactly_one_plot() {
    let mut columns = sim::record::metric_columns();
    columns.extend(["target_speed_m_s", "ctrl_u_front_left"].map(String::from));
    let groups = series::groups(&columns);
    let mut seen: Vec<usize> = groups.iter().flat_map(|g| g.columns.clone()).collect();
    seen.sort_unstable();
    assert_eq!(seen, (1..columns.len()).collect::<Vec<_>>());
    let plot = |name: &str| groups.iter().find(|g| g.name == name).expect(name);
    assert_eq!(
        plot("stability_index").names,
        [
            "index_whole",
            "index_front",
            "index_rear",
            "index_polygon_min",
            "index_polygon_static"
        ]
    );
    assert_eq!(plot("wheel_load_n").columns.len(), 6);
    assert_eq!(plot("cylinder_force_n").columns.len(), 6);
    assert_eq!(plot("saturation").columns.len(), 6);
    assert_eq!(plot("speed_m_s").names, ["speed_m_s", "target_speed_m_s"]);
    assert_eq!(plot("controller").names, ["ctrl_u_front_left"]);
}

#[test]
fn barrels_go_from_blue_at_rest_to_red_at_the_limit() {
    let r = *chassis().ratings();
    assert_eq!(force_colour(0.0, &r), [70, 110, 170]);
    assert_eq!(force_colour(0.5 * r.max_push_n, &r), [240, 210, 40]);
    assert_eq!(force_colour(-r.max_pull_n, &r), [220, 30, 30]);
    assert_eq!(force_colour(10.0 * r.max_push_n, &r), [220, 30, 30]);
    // Pulling is measured against the smaller pull limit.
    assert!(force_colour(-0.5 * r.max_push_n, &r)[1] < force_colour(0.5 * r.max_push_n, &r)[1]);
}

/// The CM 1 m above a level ground, the force leaning 45°: it meets the ground 1 m aside.
#[test]
fn the_force_line_meets_the_ground_where_geometry_says() {
    let cm = Point3::new(0.0, 0.0, 1.0);
    let n = Vector3::z();
    let foot = force_line_foot(
        &cm,
        &Vector3::new(0.0, 500.0, -500.0),
        &Point3::origin(),
        &n,
    )
    .expect("into the ground");
    assert!((foot - Point3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
    assert_eq!(
        force_line_foot(&cm, &Vector3::new(0.0, 0.0, 10.0), &Point3::origin(), &n),
        None
    );
}

/// The patch moves in whole checker periods, so the ground's pattern does not slide.
#[test]
fn the_plane_patch_follows_in_whole_checker_periods() {
    let t = Terrain::plane(30.0, Side::Left, 0.8).expect("plane");
    let at = t.ground_frame() * Point3::new(13.3, -4.9, 0.0);
    let off = patch_offset(&t, &at);
    let local = t.ground_frame().inverse() * off;
    assert!(
        (local - Vector3::new(14.0, -4.0, 0.0)).norm() < 1e-9,
        "{local}"
    );
    let patch = plane_patch(&t);
    assert_eq!(patch.positions.len(), 4 * patch.triangles.len() / 2);
    // Every vertex lies in the slope plane.
    for p in &patch.positions {
        let z = t.height_at(f64::from(p[0]), f64::from(p[1]));
        assert!((f64::from(p[2]) - z).abs() < 1e-4);
    }
}

/// The heightfield's mesh is its surface: each vertex is on the ground the collider has.
#[test]
fn the_heightfield_mesh_lies_on_the_ground() {
    let grid = sim::terrain::generate_roughness(3, 0.1, 2.0, [41, 21], [20.0, 10.0]).expect("grid");
    let t = Terrain::heightfield(25.0, Side::Right, 0.7, grid).expect("terrain");
    let mesh = heightfield_mesh(&t).expect("a mesh");
    assert_eq!(mesh.positions.len(), 41 * 21);
    assert_eq!(mesh.triangles.len(), 2 * 40 * 20);
    // Inside the edges: on an edge sample, f32 rounding can put the query just off the grid.
    let inside = |p: &[f32; 3]| {
        let local = t.ground_frame().inverse() * Point3::from(p.map(f64::from));
        local.x.abs() < 9.9 && local.y.abs() < 4.9
    };
    for p in mesh.positions.iter().filter(|p| inside(p)) {
        let (x, y, z) = (f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
        assert!(
            (t.height_at(x, y) - z).abs() < 1e-4,
            "{p:?}: {}",
            t.height_at(x, y)
        );
    }
}

/// A bogie is a 人: two arms to its wheels (each with its axle stub) and the lever to its
/// cylinder's pin; a front leg also reaches the bogie's hinge and the bogie cylinder's base.
#[test]
fn legs_reach_what_they_carry() {
    let c = chassis();
    let bogie = leg_bars(&c, CylinderId::new(LegKind::Bogie, Side::Left));
    assert_eq!(bogie.len(), 5);
    let front = leg_bars(&c, CylinderId::new(LegKind::Front, Side::Left));
    assert_eq!(front.len(), 3);
    let length = c.description().front_leg.length_m;
    assert!(
        front
            .iter()
            .any(|(_, b)| (b - Point3::new(length, 0.0, 0.0)).norm() < 1e-9)
    );
    let rear = leg_bars(&c, CylinderId::new(LegKind::Rear, Side::Right));
    assert_eq!(rear.len(), 3);
}

#[test]
fn the_recording_id_is_the_runs_own() {
    let c = chassis();
    let s = Scenario::default_embedded();
    assert_eq!(recording_id(&s, &c), recording_id(&s.clone(), &c));
    let mut other = s.clone();
    other.seed += 1;
    assert_ne!(recording_id(&other, &c), recording_id(&s, &c));
    assert!(recording_id(&s, &c).starts_with("run-"));
}
