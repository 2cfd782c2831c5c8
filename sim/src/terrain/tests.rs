use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use rapier3d::math::Vector;
use rapier3d::prelude::*;

use super::*;
use crate::scenario::{HeightfieldTerrain, PlaneTerrain, RoughnessGenerator};
use crate::stable::SplitMix64;

const SIDES: [Side; 2] = [Side::Left, Side::Right];

fn plane(side: Side) -> Terrain {
    Terrain::plane(30.0, side, 0.8).expect("valid plane")
}

fn rough(side: Side, seed: u64) -> Terrain {
    let grid = generate_roughness(seed, 0.08, 1.0, [41, 31], [20.0, 15.0]).expect("valid grid");
    Terrain::heightfield(30.0, side, 0.8, grid).expect("valid heightfield")
}

/// Deterministic sample points in a box around the origin.
fn points(n: usize, half_x: f64, half_y: f64) -> Vec<(f64, f64)> {
    let mut rng = SplitMix64(99);
    let mut u = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    (0..n).map(|_| (u() * half_x, u() * half_y)).collect()
}

// ---------------------------------------------------------------------------------------------
// Frames and the plane.

#[test]
fn plane_normal_and_ground_frame_for_both_sides() {
    let (s, c) = 30f64.to_radians().sin_cos();
    for side in SIDES {
        let t = plane(side);
        let sign = side.sign();
        let n = t.normal();
        assert!(
            (n - Vector3::new(0.0, -sign * s, c)).norm() < 1e-15,
            "{side:?}: {n}"
        );
        assert!((n.norm() - 1.0).abs() < 1e-15);
        let q = t.ground_frame();
        assert!(
            (q * Vector3::x() - Vector3::x()).norm() < 1e-15,
            "x stays the contour"
        );
        assert!(
            (q * Vector3::z() - n).norm() < 1e-15,
            "slope z is the normal"
        );
        // The slope's in-plane y axis climbs toward the uphill side.
        let across = q * Vector3::y();
        assert!((across - Vector3::new(0.0, c, sign * s)).norm() < 1e-15);
        assert!((t.tilt_rad() - sign * 30f64.to_radians()).abs() < 1e-15);
    }
    // Left: the ground rises toward +y.
    let left = plane(Side::Left);
    assert!(left.height_at(0.0, 1.0) > 0.0 && left.height_at(0.0, -1.0) < 0.0);
    let right = plane(Side::Right);
    assert!(right.height_at(0.0, -1.0) > 0.0 && right.height_at(0.0, 1.0) < 0.0);
}

#[test]
fn plane_height_is_plus_tan_y_for_left_and_minus_tan_y_for_right() {
    let tan = 30f64.to_radians().tan();
    for (x, y) in points(20, 50.0, 50.0) {
        let left = plane(Side::Left).height_at(x, y);
        let right = plane(Side::Right).height_at(x, y);
        assert!((left - tan * y).abs() < 1e-12, "left at {y}: {left}");
        assert!((right + tan * y).abs() < 1e-12, "right at {y}: {right}");
        let p = plane(Side::Left).surface_point_below(&Point3::new(x, y, 7.0));
        assert_eq!((p.x, p.y), (x, y));
        // The surface point lies on the plane through the origin.
        assert!(plane(Side::Left).normal().dot(&p.coords).abs() < 1e-12);
    }
}

#[test]
fn constructors_reject_bad_values() {
    for bad in [f64::NAN, -1.0, 90.0] {
        assert!(Terrain::plane(bad, Side::Left, 0.8).is_err(), "{bad}");
    }
    assert!(Terrain::plane(30.0, Side::Left, f64::INFINITY).is_err());
    assert!(Terrain::plane(30.0, Side::Left, -0.1).is_err());
}

// ---------------------------------------------------------------------------------------------
// The collider agrees with the queries (proves the rotation into the z-up world).

/// World z where a vertical ray meets the ground collider at `(x, y)`.
fn ray_height(colliders: &ColliderSet, h: ColliderHandle, x: f64, y: f64, from_z: f64) -> f64 {
    let c = &colliders[h];
    let ray = Ray::new(
        Vector::new(x as f32, y as f32, from_z as f32),
        Vector::new(0.0, 0.0, -1.0),
    );
    let toi = c
        .shape()
        .cast_ray(c.position(), &ray, 100.0, true)
        .unwrap_or_else(|| panic!("the ray at ({x}, {y}) missed the ground"));
    from_z - f64::from(toi)
}

fn assert_collider_agrees(t: &Terrain, pts: &[(f64, f64)]) {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let h = insert_ground(t, &mut bodies, &mut colliders);
    for &(x, y) in pts {
        assert!(t.covers(x, y), "({x}, {y}) is off the ground");
        let z = t.height_at(x, y);
        let hit = ray_height(&colliders, h, x, y, z + 5.0);
        assert!(
            (hit - z).abs() < 1e-4,
            "{:?} at ({x}, {y}): collider {hit}, height_at {z}",
            t.uphill_side()
        );
    }
}

#[test]
fn plane_collider_agrees_with_height_at() {
    for side in SIDES {
        assert_collider_agrees(&plane(side), &points(25, 150.0, 150.0));
    }
}

#[test]
fn heightfield_collider_agrees_with_height_at() {
    // x within the 20 m extent, y within the 15 m in-plane extent projected (cos 30° · 7.5 m).
    let mut pts = points(200, 9.9, 6.3);
    pts.extend([
        (0.0, 0.0),
        (9.99, 0.0),
        (-9.99, 0.0),
        (0.0, 6.4),
        (0.0, -6.4),
    ]);
    for side in SIDES {
        let t = rough(side, 3);
        assert_collider_agrees(&t, &pts);
        assert!(t.relief().is_some());
    }
}

#[test]
fn heightfield_surface_passes_through_the_origin() {
    for side in SIDES {
        for seed in [1, 2, 3] {
            let t = rough(side, seed);
            assert!(t.height_at(0.0, 0.0).abs() < 1e-12);
            assert!(
                t.relief_offset_m() != 0.0,
                "the raw field is not zero at the origin"
            );
        }
    }
}

#[test]
fn heightfield_height_follows_the_relief_along_the_normal() {
    // A point whose slope-frame position is known: p = R·(u, v, r(u, v)).
    let t = rough(Side::Left, 5);
    let grid = t.relief().expect("heightfield");
    for (u, v) in points(30, 9.0, 7.0) {
        let r = grid.height_at(u, v).expect("inside");
        let p = t.ground_frame() * Vector3::new(u, v, r);
        assert!(
            (t.height_at(p.x, p.y) - p.z).abs() < 1e-9,
            "({u}, {v}): {} vs {}",
            t.height_at(p.x, p.y),
            p.z
        );
    }
    // Off the field: the plane, and no collider there.
    let far_y = 20.0;
    assert!((t.height_at(0.0, far_y) - far_y * 30f64.to_radians().tan()).abs() < 1e-12);
    assert!(!t.covers(0.0, far_y) && !t.covers(10.5, 0.0));
}

// ---------------------------------------------------------------------------------------------
// The generator.

#[test]
fn generator_is_deterministic_and_seed_dependent() {
    let gen_ = |seed| generate_roughness(seed, 0.05, 2.0, [81, 41], [40.0, 20.0]).expect("valid");
    let a = gen_(7);
    let b = gen_(7);
    let bits = |g: &HeightGrid| g.heights().iter().map(|h| h.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b), "same seed, same bits");
    let c = gen_(8);
    let differing = a
        .heights()
        .iter()
        .zip(c.heights())
        .filter(|(x, y)| x != y)
        .count();
    assert_eq!(
        differing,
        a.heights().len(),
        "another seed changes every height"
    );
}

#[test]
fn generator_rms_is_exact_and_mean_zero() {
    for (rms, corr) in [(0.05, 2.0), (0.3, 0.5), (0.01, 0.1)] {
        let g = generate_roughness(11, rms, corr, [61, 45], [30.0, 22.0]).expect("valid");
        let n = g.heights().len() as f64;
        let mean = g.heights().iter().sum::<f64>() / n;
        let got = (g.heights().iter().map(|h| h * h).sum::<f64>() / n).sqrt();
        assert!(mean.abs() < 1e-15, "mean {mean}");
        assert!((got - rms).abs() <= 1e-14 * rms, "rms {got} for {rms}");
    }
    let flat = generate_roughness(1, 0.0, 1.0, [5, 5], [4.0, 4.0]).expect("valid");
    assert!(flat.heights().iter().all(|h| *h == 0.0));
}

#[test]
fn generator_correlation_falls_to_one_over_e_at_the_correlation_length() {
    // 0.1 m spacing, ℓ = 1 m = 10 samples; ~400 correlation areas, so the estimate is ±0.05-ish.
    let g = generate_roughness(21, 0.1, 1.0, [201, 201], [20.0, 20.0]).expect("valid");
    let corr = |lag: usize| {
        let (mut sum, mut n) = (0.0, 0.0);
        for k in 0..201 {
            for i in 0..201 - lag {
                sum +=
                    g.height(i, k) * g.height(i + lag, k) + g.height(k, i) * g.height(k, i + lag);
                n += 2.0;
            }
        }
        sum / n / (0.1 * 0.1)
    };
    let at_l = corr(10);
    assert!(
        (0.22..0.52).contains(&at_l),
        "C(ℓ)/σ² = {at_l}, expected about 1/e"
    );
    assert!(corr(5) > at_l && corr(5) < 0.9, "C(ℓ/2)/σ² = {}", corr(5));
    assert!(corr(30).abs() < 0.15, "C(3ℓ)/σ² = {}", corr(30));
}

#[test]
fn generator_rejects_bad_parameters() {
    let gen_ = |rms, corr, samples| generate_roughness(0, rms, corr, samples, [10.0, 10.0]);
    assert!(gen_(-0.1, 1.0, [11, 11]).is_err());
    assert!(gen_(f64::NAN, 1.0, [11, 11]).is_err());
    assert!(gen_(0.1, 0.0, [11, 11]).is_err());
    assert!(gen_(0.1, 1.0, [1, 11]).is_err());
    let e = gen_(0.1, 1e6, [11, 11]).expect_err("too much work");
    assert!(e.to_string().contains("coarser grid"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// The height file.

#[test]
fn height_file_round_trip() {
    let g = generate_roughness(4, 0.05, 1.0, [7, 4], [3.0, 1.5]).expect("valid");
    let text = to_height_text(&g, "a test grid\nsecond comment line");
    let back = parse_height_text(&text, "round_trip.txt").expect("parses");
    assert_eq!(back, g, "identical after the round trip");

    let csv = "# csv style\n3, 2\n2.0, 1.0\n0.0, 0.1, 0.2\n-0.1, 0.0, 1e-3\n";
    let g = parse_height_text(csv, "x.csv").expect("csv parses");
    assert_eq!(g.samples(), [3, 2]);
    assert_eq!(g.size_m(), [2.0, 1.0]);
    assert_eq!(g.spacing_m(), [1.0, 1.0]);
    assert_eq!(g.height(2, 0), 0.2);
    assert_eq!(g.height(2, 1), 1e-3);
}

/// Parse `text` and return the error message, which must name the file.
fn bad(text: &str) -> String {
    let e = parse_height_text(text, "plot.txt").expect_err("must fail");
    let m = e.to_string();
    assert!(m.starts_with("plot.txt:"), "{m}");
    m
}

#[test]
fn bad_height_files_give_clear_errors() {
    let cases: &[(&str, &str, &str)] = &[
        ("", "plot.txt:0:", "empty file"),
        ("# only a comment\n\n", "plot.txt:0:", "empty file"),
        (
            "3 2 1\n",
            "plot.txt:1:",
            "expected the sample counts `nx ny`, found `3 2 1`",
        ),
        ("3 x\n", "plot.txt:1:", "integers ≥ 2"),
        ("1 2\n", "plot.txt:1:", "integers ≥ 2"),
        ("2.5 2\n", "plot.txt:1:", "integers ≥ 2"),
        ("2 2\n", "plot.txt:1:", "no `size_x_m size_y_m` line"),
        ("2 2\n1.0\n", "plot.txt:2:", "expected the size"),
        ("2 2\n1.0 -1.0\n", "plot.txt:2:", "metres, > 0"),
        ("2 2\n1.0 inf\n", "plot.txt:2:", "metres, > 0"),
        (
            "2 2\n1 1\n0 0\n0 0 0\n",
            "plot.txt:4:",
            "row 1 has 3 heights, the header gives 2",
        ),
        (
            "2 2\n1 1\n0 0\n0 abc\n",
            "plot.txt:4:",
            "`abc` (row 1, column 1) is not a number",
        ),
        (
            "2 2\n1 1\n0 NaN\n0 0\n",
            "plot.txt:3:",
            "`NaN` (row 0, column 1) is not a finite",
        ),
        (
            "2 2\n1 1\n0 0\n0 -inf\n",
            "plot.txt:4:",
            "not a finite height",
        ),
        (
            "2 2\n1 1\n0 0\n",
            "plot.txt:3:",
            "the file ends after 1 rows, the header gives 2",
        ),
        (
            "2 2\n1 1\n0 0\n0 0\n0 0\n",
            "plot.txt:5:",
            "more than the 2 rows",
        ),
        ("5000 5000\n1 1\n", "plot.txt:2:", "exceed the limit"),
    ];
    for (text, at, what) in cases {
        let m = bad(text);
        assert!(m.starts_with(at) && m.contains(what), "{text:?}: {m}");
    }
}

#[test]
fn missing_height_file_names_it() {
    let e = read_height_file(Path::new("/no/such/dir/plot.txt")).expect_err("missing");
    let m = e.to_string();
    assert!(
        m.contains("/no/such/dir/plot.txt") && m.contains("cannot read"),
        "{m}"
    );
}

// ---------------------------------------------------------------------------------------------
// From the scenario section; the shipped example file.

fn example_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/terrain/rough_example.txt")
}

/// How `assets/terrain/rough_example.txt` was made: keep in step with the README.
const EXAMPLE_SEED: u64 = 7;
const EXAMPLE_RMS_M: f64 = 0.05;
const EXAMPLE_CORRELATION_M: f64 = 1.0;
const EXAMPLE_SAMPLES: [usize; 2] = [41, 25];
const EXAMPLE_SIZE_M: [f64; 2] = [10.0, 6.0];

fn example_grid() -> HeightGrid {
    let g = generate_roughness(
        EXAMPLE_SEED,
        EXAMPLE_RMS_M,
        EXAMPLE_CORRELATION_M,
        EXAMPLE_SAMPLES,
        EXAMPLE_SIZE_M,
    )
    .expect("valid");
    // Rounded to the micrometre: short lines, far below any effect on the machine.
    let rounded = g
        .heights()
        .iter()
        .map(|h| (h * 1e6).round() / 1e6)
        .collect();
    HeightGrid::new(g.samples(), g.size_m(), rounded).expect("valid")
}

/// Rewrites the example: `cargo test -p sim --lib terrain::tests::write_example_file -- --ignored`.
#[test]
#[ignore = "writes assets/terrain/rough_example.txt; run on purpose only"]
fn write_example_file() {
    let comment = format!(
        "Example rough ground, made by sim::terrain::generate_roughness:\n\
         seed {EXAMPLE_SEED}, rms_height_m {EXAMPLE_RMS_M}, correlation_length_m \
         {EXAMPLE_CORRELATION_M}, heights rounded to 1 µm.\n\
         Regenerate: cargo test -p sim --lib terrain::tests::write_example_file -- --ignored\n\
         samples along x and y; size along x and y (m); then one row per y, from -y to +y."
    );
    std::fs::write(example_path(), to_height_text(&example_grid(), &comment))
        .expect("write the example");
}

/// The shipped example is exactly what the generator makes: a change to the generator's stream
/// (rng, filter, normalisation) shows up here, and must be a deliberate one.
#[test]
fn shipped_example_file_matches_the_generator() {
    let g = read_height_file(&example_path()).expect("the example parses");
    assert_eq!(g, example_grid());
}

fn heightfield_section(source: HeightfieldSource) -> scenario::TerrainConfig {
    scenario::TerrainConfig::Heightfield(HeightfieldTerrain {
        slope_deg: 25.0,
        friction: 0.7,
        uphill_side: Side::Right,
        source,
        size_m: EXAMPLE_SIZE_M,
        cells: EXAMPLE_SAMPLES.map(|n| n as u32),
    })
}

#[test]
fn from_section_builds_each_kind() {
    let p = Terrain::from_section(&scenario::TerrainConfig::Plane(PlaneTerrain::default()), 0)
        .expect("plane");
    assert_eq!(p, Terrain::plane(30.0, Side::Left, 0.8).expect("plane"));

    let file = Terrain::from_section(
        &heightfield_section(HeightfieldSource::File(example_path())),
        0,
    )
    .expect("file");
    assert_eq!(file.uphill_side(), Side::Right);
    assert_eq!(file.friction(), 0.7);
    assert!((file.slope_rad() - 25f64.to_radians()).abs() < 1e-15);

    let generated = |seed| {
        heightfield_section(HeightfieldSource::Generator(RoughnessGenerator {
            seed,
            rms_height_m: EXAMPLE_RMS_M,
            correlation_length_m: EXAMPLE_CORRELATION_M,
        }))
    };
    let own = Terrain::from_section(&generated(Some(EXAMPLE_SEED)), 99).expect("generated");
    let inherited = Terrain::from_section(&generated(None), EXAMPLE_SEED).expect("generated");
    assert_eq!(own, inherited, "no seed of its own: the scenario's");
    // The file holds the same field rounded to 1 µm.
    let (f, o) = (file.relief().expect("hf"), own.relief().expect("hf"));
    let worst = f
        .heights()
        .iter()
        .zip(o.heights())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
}

/// The snippet in scenarios/README.md, as a scenario in scenarios/examples/ would hold it.
#[test]
fn readme_example_scenario_loads_the_example_file() {
    let text = r#"
        name = "readme heightfield example"
        [terrain]
        type = "heightfield"
        size_m = [10.0, 6.0]
        cells = [41, 25]
        source = { file = "../../assets/terrain/rough_example.txt" }
        [manoeuvre]
        type = "park"
        duration_s = 1.0
    "#;
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/examples");
    let s = scenario::Scenario::from_str_with_base(text, "readme.toml", &base, &[])
        .expect("the README example loads");
    let t = Terrain::from_section(&s.terrain, s.seed).expect("builds");
    assert_eq!(t.relief().map(HeightGrid::samples), Some([41, 25]));
}

#[test]
fn from_section_rejects_a_file_that_disagrees_with_the_scenario() {
    let mut section = heightfield_section(HeightfieldSource::File(example_path()));
    if let scenario::TerrainConfig::Heightfield(h) = &mut section {
        h.cells = [41, 26];
    }
    let m = Terrain::from_section(&section, 0)
        .expect_err("mismatch")
        .to_string();
    assert!(
        m.contains("rough_example.txt") && m.contains("terrain.cells"),
        "{m}"
    );
    if let scenario::TerrainConfig::Heightfield(h) = &mut section {
        h.cells = [41, 25];
        h.size_m = [10.0, 6.5];
    }
    let m = Terrain::from_section(&section, 0)
        .expect_err("mismatch")
        .to_string();
    assert!(m.contains("terrain.size_m"), "{m}");
}

// ---------------------------------------------------------------------------------------------
// Physics: a ball settles on the ground, one radius from the surface along the normal.

/// Drop a ball (rotations locked, so it cannot roll: friction 0.8 > tan 30° holds it) from
/// 1 cm above the ground at the origin and return its centre and velocity after 2 s.
fn settle_ball(t: &Terrain, radius: f32) -> (Vector3<f64>, Vector3<f64>) {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    insert_ground(t, &mut bodies, &mut colliders);
    let n = t.normal();
    let start = n * (f64::from(radius) + 0.01);
    let ball = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(start.x as f32, start.y as f32, start.z as f32))
            .lock_rotations()
            .can_sleep(false),
    );
    colliders.insert_with_parent(
        ColliderBuilder::ball(radius).density(1000.0).friction(2.0),
        ball,
        &mut bodies,
    );
    let params = IntegrationParameters {
        dt: 1.0 / 240.0,
        ..Default::default()
    };
    let mut pipeline = PhysicsPipeline::new();
    let (mut islands, mut broad, mut narrow) = (
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut ij, mut mj, mut soft, mut ccd) = (
        ImpulseJointSet::new(),
        MultibodyJointSet::new(),
        SoftBodySet::new(),
        CCDSolver::new(),
    );
    for _ in 0..480 {
        pipeline.step(
            Vector::new(0.0, 0.0, -9.81),
            &params,
            &mut islands,
            &mut broad,
            &mut narrow,
            &mut bodies,
            &mut colliders,
            &mut ij,
            &mut mj,
            &mut soft,
            &mut ccd,
            &(),
            &(),
        );
    }
    assert!(pipeline.quarantine().is_empty(), "a body went non-finite");
    let b = &bodies[ball];
    let (p, v) = (b.translation(), b.linvel());
    (
        Vector3::new(p.x, p.y, p.z).cast(),
        Vector3::new(v.x, v.y, v.z).cast(),
    )
}

#[test]
fn ball_comes_to_rest_one_radius_above_the_ground() {
    let flat = |side| {
        let grid = generate_roughness(0, 0.0, 1.0, [21, 21], [10.0, 10.0]).expect("valid");
        Terrain::heightfield(30.0, side, 0.8, grid).expect("valid")
    };
    for side in SIDES {
        for (kind, t) in [("plane", plane(side)), ("flat heightfield", flat(side))] {
            let (c, v) = settle_ball(&t, 0.5);
            let gap = t.normal().dot(&c);
            println!(
                "{kind} {side:?}: gap {gap:.6} m, speed {:.2e} m/s",
                v.norm()
            );
            assert!(
                (gap - 0.5).abs() < 1e-3,
                "{kind} {side:?}: centre {gap} m from the plane"
            );
            assert!(v.norm() < 1e-2, "{kind} {side:?}: still moving at {v}");
            // It stayed near where it landed (held by friction, not sliding downhill).
            assert!(
                (c - t.normal() * gap).norm() < 0.02,
                "{kind} {side:?}: slid to {c}"
            );
        }
    }
}
