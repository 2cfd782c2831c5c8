//! The machine at one pose, as `chassis-sim kinematics` prints it and the Python package returns
//! it: the product-of-exponentials model and the machine standing there
//! (`chassis_model::standing`), on level ground or a side slope, with each tyre's load on level
//! ground: rolling freely (`chassis_model::statics`) and parked on the brakes (the physics, at
//! the nominal pose).

use anyhow::{Context, bail};
use chassis_model::standing::{self, Standing};
use chassis_model::steering::SideSlope;
use chassis_model::{Chassis, CylinderId, LegKind, Pose, Side, Tyre};
use nalgebra::Point3;
use serde_json::json;

/// The analysis of one pose: what the command prints as tables or JSON.
#[derive(Debug, Clone)]
pub struct Kinematics {
    pub chassis: Chassis,
    pub pose: Pose,
    pub slope: SideSlope,
    pub standing: Standing,
    pub loads: Loads,
}

/// The machine at the pose `settings` give (`KEY=DEGREES` each, the rest nominal) on a side
/// slope of `slope_deg` rising to `uphill`, with its level-ground loads (the parked ones from
/// a short run of the physics).
pub fn analyse(
    chassis: Chassis,
    settings: &[String],
    slope_deg: f64,
    uphill: Side,
) -> anyhow::Result<Kinematics> {
    if !(0.0..=45.0).contains(&slope_deg) {
        bail!("--slope-deg: {slope_deg} must lie within 0..45°");
    }
    let pose = pose_from_args(&chassis, settings)?;
    let slope = SideSlope {
        slope_rad: slope_deg.to_radians(),
        uphill,
        gravity_m_s2: chassis_model::GRAVITY_M_S2,
    };
    let standing = standing::analyse_on_slope(&chassis, &pose, &slope);
    let loads = Loads {
        free_rolling_n: chassis_model::statics::free_rolling_loads(&chassis, &pose),
        parked_n: parked_loads_n(&chassis)?,
        even_n: chassis.total_mass() * chassis_model::GRAVITY_M_S2 / 6.0,
    };
    Ok(Kinematics {
        chassis,
        pose,
        slope,
        standing,
        loads,
    })
}

impl Kinematics {
    /// A warning when the pose cannot stand: fewer than three tyres touch the ground.
    pub fn warning(&self) -> Option<String> {
        let touching = &self.standing.touching;
        if touching.len() >= 3 {
            return None;
        }
        let tyres: Vec<String> = touching
            .iter()
            .map(|&i| Tyre::ALL[i].number.to_string())
            .collect();
        Some(format!(
            "at this pose only {} touching the ground ({}): the machine cannot stand like \
             this, and the polygon and index below describe no stance",
            match touching.len() {
                1 => "1 tyre is".to_string(),
                n => format!("{n} tyres are"),
            },
            tyres.join(", ")
        ))
    }

    /// The analysis as JSON, the level-ground loads under `level_ground_loads`.
    pub fn json(&self) -> serde_json::Value {
        let mut json = pose_json(
            &self.chassis,
            &self.pose,
            &self.slope,
            self.standing.clone(),
        );
        json["level_ground_loads"] = self.loads.json();
        json
    }

    /// The analysis as tables.
    pub fn table(&self) -> String {
        pose_table(&self.chassis, &self.pose, &self.slope, &self.standing) + &self.loads.table()
    }
}

/// Apply `--pose key=value` settings, checking every angle against the chassis's limits.
pub fn pose_from_args(chassis: &Chassis, settings: &[String]) -> anyhow::Result<Pose> {
    let mut pose = Pose::nominal(chassis);
    for s in settings {
        let (key, value) = s
            .split_once('=')
            .with_context(|| format!("--pose {s}: expected KEY=DEGREES"))?;
        let deg: f64 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .with_context(|| format!("--pose {key}: {value:?} is not a number of degrees"))?;
        set_angle(chassis, &mut pose, key.trim(), deg)?;
    }
    Ok(pose)
}

fn set_angle(chassis: &Chassis, pose: &mut Pose, key: &str, deg: f64) -> anyhow::Result<()> {
    let waist = chassis.waist_axes();
    let check_waist = |i: usize, name: &str| -> anyhow::Result<f64> {
        let (lo, hi) = waist[i].range_deg();
        if !(lo..=hi).contains(&deg) {
            bail!("--pose {name}: {deg}° lies outside the waist's limits {lo}..{hi}°");
        }
        Ok(deg.to_radians())
    };
    match key {
        "articulation_deg" => pose.articulation_rad = check_waist(0, key)?,
        "waist_pitch_deg" => pose.waist_pitch_rad = check_waist(1, key)?,
        "waist_roll_deg" => pose.waist_roll_rad = check_waist(2, key)?,
        _ => {
            let kinds = [
                ("rear_deg", LegKind::Rear),
                ("front_deg", LegKind::Front),
                ("bogie_deg", LegKind::Bogie),
            ];
            let targets: Vec<CylinderId> = match kinds.iter().find(|(k, _)| *k == key) {
                Some((_, kind)) => Side::BOTH
                    .iter()
                    .map(|s| CylinderId::new(*kind, *s))
                    .collect(),
                None => CylinderId::ALL
                    .into_iter()
                    .filter(|c| key.strip_suffix("_deg") == Some(c.name()))
                    .collect(),
            };
            if targets.is_empty() {
                bail!(
                    "--pose {key}: unknown angle; expected one of articulation_deg, waist_pitch_deg, \
                     waist_roll_deg, rear_deg, front_deg, bogie_deg, or <leg>_deg for a leg in {}",
                    CylinderId::ALL.map(|c| c.name()).join(", ")
                );
            }
            for id in targets {
                let m = chassis.mechanism(id.kind);
                let (lo, hi) = (m.swing_min_rad.to_degrees(), m.swing_max_rad.to_degrees());
                if !(lo - 1e-9..=hi + 1e-9).contains(&deg) {
                    bail!(
                        "--pose {key}: {deg}° lies outside the {} leg's swing range {lo}..{hi}°",
                        id.name()
                    );
                }
                pose.set_swing(id, deg.to_radians());
            }
        }
    }
    Ok(())
}

fn round(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

fn pt(p: &Point3<f64>) -> [f64; 3] {
    [round(p.x), round(p.y), round(p.z)]
}

/// Each tyre's vertical load on level ground, N, in tyre order.
#[derive(Debug, Clone, Copy)]
pub struct Loads {
    /// Rolling freely at the pose asked for: the statics of the two groups joined at the waist.
    pub free_rolling_n: [f64; 6],
    /// Parked on the brakes at the nominal pose, from the physics.
    pub parked_n: [f64; 6],
    /// An even share, m·g/6.
    pub even_n: f64,
}

/// How long the parked machine stands before its loads are read, and over how long the last
/// part of that they are averaged, s.
pub const PARKED_S: f64 = 4.0;
pub const PARKED_MEAN_S: f64 = 1.0;

impl Loads {
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut t = format!(
            "\ntyre loads on level ground (an even share m·g/6 = {:.0} N): rolling freely at this \
             pose (statics), parked on the brakes at the nominal pose (the physics, the mean of \
             the last {PARKED_MEAN_S} s of {PARKED_S} s)\n{:>4}  {:>17}  {:>7}  {:>10}  {:>7}\n",
            self.even_n, "tyre", "free rolling (N)", "share", "parked (N)", "share"
        );
        for tyre in Tyre::ALL {
            let i = tyre.index();
            let _ = writeln!(
                t,
                "{:>4}  {:>17.0}  {:>7.3}  {:>10.0}  {:>7.3}",
                tyre.number,
                self.free_rolling_n[i],
                self.free_rolling_n[i] / self.even_n,
                self.parked_n[i],
                self.parked_n[i] / self.even_n
            );
        }
        t
    }

    pub fn json(&self) -> serde_json::Value {
        json!({
            "even_share_n": round(self.even_n),
            "free_rolling_n": self.free_rolling_n.map(round),
            "parked_n": self.parked_n.map(round),
            "parked": format!("the physics at the nominal pose on the brakes, the mean of the last {PARKED_MEAN_S} s of {PARKED_S} s"),
        })
    }
}

/// The tyres' loads of the machine parked on its brakes on level ground, from a short run of
/// the physics in a scratch folder (removed afterwards).
fn parked_loads_n(chassis: &Chassis) -> anyhow::Result<[f64; 6]> {
    struct Mean {
        from_s: f64,
        sum_n: [f64; 6],
        count: usize,
    }
    impl sim::run::RunObserver for Mean {
        fn on_start(&mut self, _: &sim::run::RunStart<'_>) -> Result<(), sim::run::ObserverError> {
            Ok(())
        }
        fn on_log_tick(
            &mut self,
            tick: &sim::run::LogTick<'_>,
        ) -> Result<(), sim::run::ObserverError> {
            if tick.time_s > self.from_s {
                for (sum, tyre) in self.sum_n.iter_mut().zip(&tick.sample.tyres) {
                    *sum += tyre.load_n;
                }
                self.count += 1;
            }
            Ok(())
        }
        fn on_finish(&mut self, _: &sim::metrics::Summary) -> Result<(), sim::run::ObserverError> {
            Ok(())
        }
    }
    let text = format!(
        "name = \"parked on level ground\"\n[terrain]\ntype = \"plane\"\nslope_deg = 0.0\n\
         [manoeuvre]\ntype = \"park\"\nduration_s = {PARKED_S}\nbrakes = true\n"
    );
    let here = std::path::Path::new(".");
    let scenario = sim::scenario::Scenario::from_str_with_base(&text, "parked", here, &[])?;
    let controller = scenario.controller.build(here)?;
    let dir = std::env::temp_dir().join(format!("chassis-sim-parked-{}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("creating the scratch folder {}", dir.display()))?;
    let mut mean = Mean {
        from_s: PARKED_S - PARKED_MEAN_S,
        sum_n: [0.0; 6],
        count: 0,
    };
    let ran = sim::run::run_observed(&scenario, chassis, controller, &dir, &mut mean);
    let _ = std::fs::remove_dir_all(&dir);
    ran.context("the parked machine's physics")?;
    anyhow::ensure!(mean.count > 0, "the parked run logged no step");
    Ok(mean.sum_n.map(|s| s / mean.count as f64))
}

/// The analysis as tables, in the units of the JSON (m, kg, degrees).
pub fn pose_table(chassis: &Chassis, pose: &Pose, slope: &SideSlope, s: &Standing) -> String {
    use std::fmt::Write as _;
    let mut t = String::new();
    let deg = f64::to_degrees;
    let _ = writeln!(t, "chassis: {}", chassis.source());
    let _ = writeln!(
        t,
        "pose: articulation {:.1}°, waist pitch {:.1}°, waist roll {:.1}°; {}",
        deg(pose.articulation_rad),
        deg(pose.waist_pitch_rad),
        deg(pose.waist_roll_rad),
        if slope.slope_rad == 0.0 {
            "level ground".to_string()
        } else {
            format!(
                "side slope {:.1}° rising to the {}",
                deg(slope.slope_rad),
                slope.uphill.name()
            )
        }
    );
    let _ = writeln!(
        t,
        "rear frame coordinates: origin at the waist centre, x forward, y left, z up; ground z = \
         {:.3} m\n",
        s.ground_z_m
    );
    let _ = writeln!(
        t,
        "{:>4}  {:<16}  {:<23}     {:<23}  {:>14}  ground",
        "tyre", "name", "wheel centre x, y, z (m)", "contact x, y, z (m)", "clearance (mm)"
    );
    let xyz = |p: &Point3<f64>| format!("{:>7.3} {:>7.3} {:>7.3}", p.x, p.y, p.z);
    for tyre in Tyre::ALL {
        let i = tyre.index();
        let _ = writeln!(
            t,
            "{:>4}  {:<16}  {}     {}  {:>14.1}  {}",
            tyre.number,
            tyre.name(),
            xyz(&s.configuration.wheel_centres[i]),
            xyz(&s.contacts[i]),
            1e3 * (s.contacts[i].z - s.ground_z_m),
            if s.touching.contains(&i) { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        t,
        "\n{:<12}  {:>9}  {:>10}  {:^18}  {:>13}",
        "cylinder", "swing (°)", "length (m)", "stroke limits (m)", "lever arm (m)"
    );
    for c in CylinderId::ALL {
        let m = chassis.mechanism(c.kind);
        let (lo, hi) = m.stroke_limits();
        let _ = writeln!(
            t,
            "{:<12}  {:>9.1}  {:>10.3}  {:>7.3} .. {:<7.3}  {:>13.3}",
            c.name(),
            deg(pose.swing(c)),
            s.configuration.cylinder_length_m[c.index()],
            lo,
            hi,
            m.lever_arm(pose.swing(c))
        );
    }
    let _ = writeln!(
        t,
        "\n{:<6}  {:>9}  {:<23}  {:>23}",
        "CM", "mass (kg)", "x, y, z (m)", "height above ground (m)"
    );
    let c = &s.configuration;
    for (name, m) in [("whole", &c.whole), ("front", &c.front), ("rear", &c.rear)] {
        let _ = writeln!(
            t,
            "{name:<6}  {:>9.1}  {}  {:>23.3}",
            m.mass_kg,
            xyz(&m.cm()),
            m.cm_m[2] - s.ground_z_m
        );
    }
    let numbers = |v: &[usize]| {
        v.iter()
            .map(|&i| Tyre::ALL[i].number.to_string())
            .collect::<Vec<_>>()
            .join("-")
    };
    let [a, b] = s.tilt_axis;
    let p = &s.paper_axis;
    let _ = writeln!(
        t,
        "\nsupport polygon: tyres {}",
        numbers(&s.support_polygon)
    );
    let _ = writeln!(
        t,
        "index at rest about the {}-{} axis: {:.3} (d = {:.3} m, h = {:.3} m, tip angle γ = {:.1}°), \
         energy margin {:.3} m",
        a.number,
        b.number,
        p.index,
        p.d_m,
        p.h_m,
        deg(p.angle_rad),
        s.energy_margin_m
    );
    if let Some((i, j, e)) = &s.polygon_min {
        let _ = writeln!(
            t,
            "least stable polygon edge: {}-{}, index {:.3} (d = {:.3} m, h = {:.3} m)",
            Tyre::ALL[*i].number,
            Tyre::ALL[*j].number,
            e.index,
            e.d_m,
            e.h_m
        );
    }
    t
}

/// The analysis as JSON: everything in the rear frame's coordinates, ground normal along its z.
pub fn pose_json(
    chassis: &Chassis,
    pose: &Pose,
    slope: &SideSlope,
    standing: Standing,
) -> serde_json::Value {
    let Standing {
        configuration: config,
        contacts,
        ground_z_m: ground_z,
        touching,
        support_polygon: hull,
        tilt_axis: [a, b],
        paper_axis: paper,
        energy_margin_m: esm,
        polygon_min: min,
    } = standing;
    let tyre_no = |i: usize| Tyre::ALL[i].number;
    let mass = |m: &chassis_model::MassPoint| json!({ "mass_kg": round(m.mass_kg), "cm_m": pt(&m.cm()), "height_above_ground_m": round(m.cm_m[2] - ground_z) });
    json!({
        "chassis": chassis.source(),
        "coordinates": "rear frame: origin at the waist centre W, x forward, y left, z up; the ground is the plane z = ground_z_m under the lowest tyre, normal +z",
        "ground_z_m": round(ground_z),
        "slope_deg": round(slope.slope_rad.to_degrees()),
        "uphill": slope.uphill.name(),
        "pose": {
            "articulation_deg": round(pose.articulation_rad.to_degrees()),
            "waist_pitch_deg": round(pose.waist_pitch_rad.to_degrees()),
            "waist_roll_deg": round(pose.waist_roll_rad.to_degrees()),
            "swing_deg": CylinderId::ALL.iter().map(|c| (c.name().to_string(), json!(round(pose.swing(*c).to_degrees())))).collect::<serde_json::Map<_, _>>(),
        },
        "tyres": Tyre::ALL.iter().map(|t| json!({
            "number": t.number,
            "name": t.name(),
            "side": t.side.name(),
            "wheel_centre_m": pt(&config.wheel_centres[t.index()]),
            "contact_m": pt(&contacts[t.index()]),
            "clearance_m": round(contacts[t.index()].z - ground_z),
            "on_ground": touching.contains(&t.index()),
        })).collect::<Vec<_>>(),
        "cm": { "whole": mass(&config.whole), "front": mass(&config.front), "rear": mass(&config.rear) },
        "cylinders": CylinderId::ALL.iter().map(|c| {
            let m = chassis.mechanism(c.kind);
            let (lo, hi) = m.stroke_limits();
            json!({
                "name": c.name(),
                "length_m": round(config.cylinder_length_m[c.index()]),
                "stroke_limits_m": [round(lo), round(hi)],
                "lever_arm_m": round(m.lever_arm(pose.swing(*c))),
            })
        }).collect::<Vec<_>>(),
        "support_polygon_tyres": hull.iter().map(|&i| tyre_no(i)).collect::<Vec<_>>(),
        "index_at_rest": {
            "paper_axis": {
                "tyres": [a.number, b.number],
                "index": round(paper.index),
                "d_m": round(paper.d_m),
                "h_m": round(paper.h_m),
                "tip_angle_deg": round(paper.angle_rad.to_degrees()),
                "energy_margin_m": round(esm),
            },
            "polygon_min": min.map(|(i, j, e)| json!({
                "tyres": [tyre_no(i), tyre_no(j)],
                "index": round(e.index),
                "d_m": round(e.d_m),
                "h_m": round(e.h_m),
            })),
        },
    })
}
