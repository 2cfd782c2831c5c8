//! `chassis-sim export mjcf` as a user meets it: the MuJoCo model of the shipped machine read
//! back as XML with the machine's bodies, joints, tendons and actuators, its masses adding up
//! to the chassis' mass, the same bytes every time, and bad input refused with exit code 2.
//! (MuJoCo itself compiles and runs the model in `mujoco_twin`, which needs MuJoCo.)

mod common;

use common::{chassis_sim, repo, stderr, stdout};

/// An element of the document: its name, its attributes in order, its children.
#[derive(Debug)]
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Element>,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Every element of the tree (this one first), depth first.
    fn all(&self) -> Vec<&Element> {
        let mut v = vec![self];
        for c in &self.children {
            v.extend(c.all());
        }
        v
    }

    fn count(&self, name: &str) -> usize {
        self.all().iter().filter(|e| e.name == name).count()
    }

    fn child(&self, name: &str) -> &Element {
        self.children
            .iter()
            .find(|e| e.name == name)
            .unwrap_or_else(|| panic!("no <{name}> in <{}>", self.name))
    }
}

/// The document read by a conforming XML parser into elements (comments and the declaration
/// skipped; text between elements refused, as an export writes none).
fn parse(text: &str) -> Result<Element, String> {
    use xmlparser::{ElementEnd, Token, Tokenizer};
    let mut stack: Vec<Element> = Vec::new();
    let mut root = None;
    let close = |stack: &mut Vec<Element>, root: &mut Option<Element>| -> Result<(), String> {
        let e = stack.pop().ok_or("a close without an open")?;
        match stack.last_mut() {
            Some(parent) => parent.children.push(e),
            None if root.is_none() => *root = Some(e),
            None => return Err("two roots".into()),
        }
        Ok(())
    };
    for token in Tokenizer::from(text) {
        match token.map_err(|e| e.to_string())? {
            Token::ElementStart { local, .. } => stack.push(Element {
                name: local.to_string(),
                attrs: Vec::new(),
                children: Vec::new(),
            }),
            Token::Attribute { local, value, .. } => {
                let e = stack.last_mut().ok_or("an attribute outside an element")?;
                let value = value
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&quot;", "\"")
                    .replace("&apos;", "'")
                    .replace("&amp;", "&");
                e.attrs.push((local.to_string(), value));
            }
            Token::ElementEnd {
                end: ElementEnd::Open,
                ..
            } => {}
            Token::ElementEnd {
                end: ElementEnd::Close(_, local),
                ..
            } => {
                let open = stack.last().map(|e| e.name.clone()).unwrap_or_default();
                if open != local.as_str() {
                    return Err(format!("</{local}> closes <{open}>"));
                }
                close(&mut stack, &mut root)?;
            }
            Token::ElementEnd {
                end: ElementEnd::Empty,
                ..
            } => close(&mut stack, &mut root)?,
            Token::Text { text } if text.as_str().trim().is_empty() => {}
            Token::Text { text } => {
                return Err(format!("text outside a tag: {:.40}", text.as_str()));
            }
            _ => {}
        }
    }
    if let Some(e) = stack.last() {
        return Err(format!("<{}> left open", e.name));
    }
    root.ok_or_else(|| "no root element".into())
}

fn export(args: &[&str]) -> Element {
    let mut all = vec!["export", "mjcf"];
    all.extend(args);
    let o = chassis_sim(&all);
    assert!(o.status.success(), "{all:?}: {}", stderr(&o));
    parse(&stdout(&o)).unwrap_or_else(|e| panic!("{all:?}: not XML: {e}"))
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|v| v.parse().unwrap_or_else(|_| panic!("{v:?} is no number")))
        .collect()
}

#[test]
fn the_shipped_machine_has_its_bodies_joints_and_actuators() {
    let doc = export(&[]);
    assert_eq!(doc.name, "mujoco");
    assert_eq!(doc.attr("model"), Some("forest_6wl"));
    assert_eq!(doc.count("body"), 14);
    assert_eq!(doc.count("freejoint"), 1);
    // The waist's yaw, pitch and roll (all three free in the shipped machine), six swings, and
    // each tyre's radial travel and spin.
    assert_eq!(doc.count("joint"), 3 + 6 + 12);
    let tendons = doc.child("tendon");
    assert_eq!(tendons.count("spatial"), 6);
    let act = doc.child("actuator");
    assert_eq!(act.count("general"), 6, "the cylinders");
    assert_eq!(act.count("position"), 1, "the steering");
    assert_eq!(act.count("motor"), 6, "the wheel motors");
    assert_eq!(act.count("velocity"), 6, "the brakes");
    // Every joint an actuator or tendon names is there.
    let joints: Vec<&str> = doc
        .all()
        .into_iter()
        .filter(|e| e.name == "joint")
        .filter_map(|e| e.attr("name"))
        .collect();
    for a in &act.children {
        if let Some(j) = a.attr("joint") {
            assert!(joints.contains(&j), "{j}");
        }
    }
    let option = doc.child("option");
    assert_eq!(option.attr("timestep"), Some("0.0025"));
}

#[test]
fn the_masses_add_up_to_the_chassis_mass() {
    for (file, mass_kg) in [
        (None, 960.0),
        (Some("assets/chassis/forest_6wl_uneven.toml"), 960.0),
    ] {
        let path = file.map(repo);
        let args: Vec<&str> = path.iter().map(String::as_str).collect();
        let doc = export(&args);
        let inertials: Vec<&Element> = doc
            .all()
            .into_iter()
            .filter(|e| e.name == "inertial")
            .collect();
        assert_eq!(inertials.len(), 14);
        let sum: f64 = inertials
            .iter()
            .map(|e| numbers(e.attr("mass").expect("a mass"))[0])
            .sum();
        assert!((sum - mass_kg).abs() < 1e-3, "{file:?}: {sum} kg");
        for e in inertials {
            let i = numbers(e.attr("fullinertia").expect("an inertia"));
            // A rigid body's: positive moments, each no more than the other two together.
            assert!(i.len() == 6 && i[..3].iter().all(|&v| v > 0.0), "{i:?}");
            assert!(
                i[0] + i[1] >= i[2] && i[1] + i[2] >= i[0] && i[0] + i[2] >= i[1],
                "{i:?}"
            );
        }
    }
}

#[test]
fn a_locked_waist_has_no_joint_and_the_slope_turns_the_ground() {
    let rigid = repo("assets/chassis/forest_6wl_rigid_waist.toml");
    let doc = export(&[&rigid, "--slope-deg", "30"]);
    let waist: Vec<&str> = doc
        .all()
        .into_iter()
        .filter(|e| e.name == "joint")
        .filter_map(|e| e.attr("name"))
        .filter(|n| n.starts_with("waist_"))
        .collect();
    assert_eq!(waist, ["waist_yaw"]);
    let ground = doc
        .child("worldbody")
        .children
        .iter()
        .find(|e| e.attr("name") == Some("ground"))
        .expect("the ground");
    // 30° about world x, rising to the left: cos 15°, sin 15°.
    let q = numbers(ground.attr("quat").expect("a quat"));
    let half = 15.0_f64.to_radians();
    assert!(
        (q[0] - half.cos()).abs() < 1e-9 && (q[1] - half.sin()).abs() < 1e-9,
        "{q:?}"
    );
    // The tyres' friction is the chassis' (1.2 in this variant).
    let tyre = doc
        .all()
        .into_iter()
        .find(|e| e.name == "geom" && e.attr("type") == Some("sphere"))
        .expect("a tyre");
    assert_eq!(numbers(tyre.attr("friction").expect("friction"))[0], 1.2);
}

#[test]
fn the_export_is_the_same_bytes_every_time_and_in_its_file() {
    let a = chassis_sim(&["export", "mjcf", "--slope-deg", "30"]);
    let b = chassis_sim(&["export", "mjcf", "--slope-deg", "30"]);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout);
    let dir = chassis_tests::scratch("chassis_sim_export_file");
    let file = dir.join("forest_6wl.xml");
    let o = chassis_sim(&[
        "export",
        "mjcf",
        "--slope-deg",
        "30",
        "--out",
        file.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
    assert_eq!(std::fs::read(&file).expect("the file"), a.stdout);
    // Only the file: no temporary file left beside it.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .expect("the folder")
        .map(|e| e.expect("an entry").file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn bad_input_is_refused_with_exit_code_2() {
    let text =
        chassis_model::model::DEFAULT_CHASSIS_TOML.replace("radius_m = 0.26", "radius_m = -0.26");
    let bad = std::env::temp_dir().join("chassis_sim_export_bad_radius.toml");
    std::fs::write(&bad, text).expect("write");
    let missing = std::env::temp_dir().join("chassis_sim_export_no_such_folder/model.xml");
    let _ = std::fs::remove_dir_all(missing.parent().expect("a parent"));
    let bad = bad.to_str().expect("utf-8");
    let missing = missing.to_str().expect("utf-8");
    for (args, needles) in [
        (
            vec!["export", "mjcf", bad],
            vec!["chassis_sim_export_bad_radius.toml", "wheel.radius_m"],
        ),
        (
            vec!["export", "mjcf", "--out", missing],
            vec!["writing", "chassis_sim_export_no_such_folder"],
        ),
        (
            vec!["export", "mjcf", "--slope-deg", "50"],
            vec!["slope", "50"],
        ),
        (
            vec!["export", "mjcf", "no_such_chassis.toml"],
            vec!["no_such_chassis.toml"],
        ),
    ] {
        let o = chassis_sim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for n in needles {
            assert!(e.contains(n), "{args:?}: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
        assert!(stdout(&o).is_empty(), "{args:?}");
    }
}
