//! The shipped scenario library's files against the scenario format and the chassis assets:
//! bad expectations are bad input, and the validation scenarios' chassis variant is the shipped
//! one with exactly the changes the validation tests make. Running the library under the
//! regression harness is tested with the harness, in `sim/tools/tests/scenario_library.rs`.

use chassis_tests::{repo, scratch};
use sim::scenario::Scenario;

/// Bad expectations are bad input: every key path named, nothing run.
#[test]
fn bad_expectations_name_the_key() {
    let dir = scratch(&format!("chassis_library_bad_{}", std::process::id()));
    let cases = [
        ("min_indx = { gt = 0.1 }", "expect.min_indx", "unknown key"),
        (
            "min_index = { gtt = 0.1 }",
            "expect.min_index.gtt",
            "unknown key",
        ),
        (
            "min_index = \"never\"",
            "expect.min_index",
            "\"none\", \"some\"",
        ),
        (
            "tilt_tip_deg = { value = 40.0 }",
            "expect.tilt_tip_deg.tol",
            "tolerance",
        ),
        (
            "min_index = { gt = 1.0, lt = 0.5 }",
            "expect.min_index",
            "no value can",
        ),
        (
            "golden = { file = \"g.csv\", channels = [], every_s = 0.013 }",
            "expect.golden.every_s",
            "multiple",
        ),
    ];
    for (i, (expect, key, words)) in cases.iter().enumerate() {
        let path = chassis_tests::tiny_park(&dir, &format!("bad{i}.toml"), expect);
        let err = Scenario::load(&path, &[]).expect_err(expect).to_string();
        assert!(
            err.contains(&format!("{key}: ")) && err.contains(words),
            "{expect}: {err}"
        );
    }
}

/// The validation scenarios' rigid, grippy machine is the shipped one with exactly the changes
/// `validation.rs` makes in code: a forgotten edit to one file must not split the two.
#[test]
fn the_rigid_waist_variant_differs_from_the_shipped_chassis_only_where_it_says() {
    use chassis_model::Chassis;
    use chassis_model::description::WaistAxis;
    let variant = Chassis::load(&repo("assets/chassis/forest_6wl_rigid_waist.toml"))
        .expect("the variant loads");
    let mut expected = Chassis::default_asset()
        .expect("chassis")
        .description()
        .clone();
    expected.name = "forest_6wl_rigid_waist".into();
    expected.waist.pitch = WaistAxis::Locked;
    expected.waist.roll = WaistAxis::Locked;
    expected.wheel.friction = 1.2;
    assert_eq!(variant.description(), &expected);
}

/// The uneven machine kept for comparison is the shipped one with the mass layout it had before
/// the paper's even loads: the two frames' CMs and nothing else.
#[test]
fn the_uneven_variant_differs_from_the_shipped_chassis_only_in_the_frames_cms() {
    use chassis_model::Chassis;
    let variant =
        Chassis::load(&repo("assets/chassis/forest_6wl_uneven.toml")).expect("the variant loads");
    let mut expected = Chassis::default_asset()
        .expect("chassis")
        .description()
        .clone();
    expected.name = "forest_6wl_uneven".into();
    expected.rear_frame.inertial.cm_m = [-0.55, 0.0, 0.05];
    expected.front_frame.inertial.cm_m = [0.60, 0.0, 0.10];
    assert_eq!(variant.description(), &expected);
}

/// A scenario's `chassis_set` lays values over its chassis file: a value changed is the machine
/// changed, a bad one is refused as the chassis file's would be, naming the key, and a key the
/// chassis has not is named as `chassis_set.<table>`.
#[test]
fn chassis_set_changes_one_value_and_its_mistakes_name_the_key() {
    let prepare = |set: &str| {
        let s = sim::scenario::Scenario::from_str_with_base(
            &format!("name = \"set\"\n{set}\n[manoeuvre]\ntype = \"park\"\nduration_s = 1.0\n"),
            "set.toml",
            std::path::Path::new("."),
            &[],
        )
        .expect("the scenario parses");
        sim::run::Prepared::new(s, None)
    };
    let weak = prepare("[chassis_set.drive]\nrelief_pressure_pa = 5.0e6").expect("a valid value");
    assert_eq!(weak.chassis.description().drive.relief_pressure_pa, 5.0e6);
    assert!(weak.chassis.source().contains("chassis_set"));
    let negative = prepare("[chassis_set.drive]\nrelief_pressure_pa = -1.0")
        .err()
        .expect("refused");
    let text = sim::error_chain::ErrorChain(&negative).to_string();
    assert!(text.contains("drive.relief_pressure_pa"), "{text}");
    let typo = prepare("[chassis_set.drive]\nrelif_pressure_pa = 5.0e6")
        .err()
        .expect("refused");
    let text = sim::error_chain::ErrorChain(&typo).to_string();
    assert!(
        text.contains("chassis_set.drive") && text.contains("relif_pressure_pa"),
        "{text}"
    );
}
