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
    let mut seen: Vec<usize> = groups
        .iter()
        .filter(|g| !g.angle_of_index)
        .flat_map(|g| g.columns.clone())
        .collect();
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
    let angles = plot("stability_angle_deg");
    assert!(angles.angle_of_index);
    assert_eq!(angles.columns, plot("stability_index").columns);
    assert_eq!(angles.names[0], "gamma_whole_deg");
    assert_eq!(
        groups[0].name, "stability_angle_deg",
        "the angles come first"
    );
    assert_eq!(plot("wheel_load_n").columns.len(), 6);
    assert_eq!(plot("cylinder_force_n").columns.len(), 6);
    assert_eq!(plot("saturation").columns.len(), 6);
    assert_eq!(plot("speed_m_s").names, ["speed_m_s", "target_speed_m_s"]);
    assert_eq!(plot("controller").names, ["ctrl_u_front_left"]);
}

#[test]
fn barrels_go_from_blue_at_rest_to_red_at_the_scale() {
    let scale = 8000.0;
    assert_eq!(force_colour(0.0, scale), [70, 110, 170]);
    assert_eq!(force_colour(4000.0, scale), [240, 210, 40]);
    assert_eq!(force_colour(-4000.0, scale), [240, 210, 40]);
    assert_eq!(force_colour(-scale, scale), [220, 30, 30]);
    assert_eq!(force_colour(10.0 * scale, scale), [220, 30, 30]);
}

/// The scale is twice the heaviest static load in whole kilonewtons, so a cylinder at its static
/// load is about yellow; it never passes the rating, and a machine standing on nothing still
/// gets a scale.
#[test]
fn the_barrel_scale_comes_from_the_static_loads() {
    let r = *chassis().ratings();
    assert_eq!(force_scale_n(&[300.0, -3500.0, 1700.0], &r), 7000.0);
    assert_eq!(force_scale_n(&[3501.0], &r), 8000.0);
    assert_eq!(force_scale_n(&[0.0, f64::NAN], &r), 1000.0);
    assert_eq!(force_scale_n(&[1e9], &r), r.max_push_n);
    // The shipped chassis standing on the paper's slope carries about 3.5 kN in its heaviest
    // cylinder, a twentieth of the 70 kN rating the scale used to be.
    assert!(r.max_push_n >= 10.0 * force_scale_n(&[3500.0], &r) / 2.0);
}

/// The stability angle is bounded where the index is not: ±90° at ±∞, the index's sign kept.
#[test]
fn stability_angles_are_bounded() {
    use series::stability_angle_deg as gamma;
    assert_eq!(gamma(0.0), 0.0);
    assert!((gamma(1.0) - 45.0).abs() < 1e-12);
    assert!((gamma(-400.0) + 89.857).abs() < 1e-3);
    assert_eq!(gamma(f64::INFINITY), 90.0);
    assert_eq!(gamma(f64::NEG_INFINITY), -90.0);
    for i in [-1e300, -3.0, -0.2, 0.18, 7.0, 1e300] {
        assert!(
            gamma(i).abs() <= 90.0 && gamma(i).signum() == i.signum(),
            "{i}"
        );
    }
}

/// Front-frame series are blue or teal, rear-frame ones orange: told apart by hue, left from
/// right by lightness.
#[test]
fn series_are_coloured_by_frame() {
    let hue = |c: [u8; 3]| {
        if c[2] > c[0] { "blue" } else { "orange" }
    };
    let c = |n: &str| series::colour(n).unwrap_or_else(|| panic!("{n} has a colour"));
    for n in [
        "load_w1_n",
        "load_w4_n",
        "cyl_front_left_force_n",
        "cyl_bogie_right_force_n",
    ] {
        assert_eq!(hue(c(n)), "blue", "{n}");
    }
    for n in [
        "load_w5_n",
        "load_w6_n",
        "cyl_rear_left_force_n",
        "gamma_rear_deg",
    ] {
        assert_eq!(hue(c(n)), "orange", "{n}");
    }
    assert_eq!(hue(c("gamma_front_deg")), "blue");
    assert_ne!(c("load_w5_n"), c("load_w6_n"));
    assert_ne!(c("gamma_whole_deg"), c("gamma_polygon_min_deg"));
    assert_eq!(series::colour("speed_m_s"), None);
}

/// The uphill arrow lies in the slope plane and rises; the tyre warning is not the tyre's colour.
#[test]
fn the_uphill_arrow_points_up_the_slope() {
    for side in [Side::Left, Side::Right] {
        let t = Terrain::plane(30.0, side, 0.8).expect("plane");
        let (tail, v) = uphill_arrow(&t);
        assert!(v.dot(&t.normal()).abs() < 1e-12);
        assert!((v.z / v.norm() - 0.5).abs() < 1e-9, "rises at 30°: {v}");
        let uphill_y = if side == Side::Left { 1.0 } else { -1.0 };
        assert!(v.y * uphill_y > 0.0);
        assert!((tail.coords.dot(&t.normal()) - 0.015).abs() < 1e-9);
    }
    assert_ne!(LIFTED_TYRE_COLOUR, shapes::TYRE_COLOUR);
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
