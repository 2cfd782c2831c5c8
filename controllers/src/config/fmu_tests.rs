//! `[controller] type = "fmu"` read, validated and written back through the scenario's
//! `[controller]` table.

#![allow(clippy::unwrap_used)]

use super::tests::{Scenario, parse};
use crate::ControllerConfig;
use crate::fmu::FmuConfig;

const PID_FMU: &str = r#"
    [controller]
    type = "fmu"
    fmu = "pid.fmu"
    inputs = { y = "index_whole", "rear lean" = "rear.downhill_lean_rad" }
    parameters = { kp = 0.3 }
    [[controller.outputs]]
    variable = "u"
    drive = "differential_rate_m_s"
    groups = ["rear", "front"]
    [[controller.outputs]]
    variable = "v"
    drive = "speed_limit_m_s"
"#;

#[test]
fn an_fmu_controller_parses_validates_and_serializes_back() {
    let c = parse(PID_FMU).unwrap();
    assert!(c.validate().is_empty(), "{:?}", c.validate());
    let ControllerConfig::Fmu(f) = &c else {
        panic!("{c:?}")
    };
    assert!(
        f.level_bogies,
        "levelled by default, as the built-in controllers"
    );
    assert_eq!(f.inputs["y"].name(), "index_whole");
    assert_eq!(f.outputs[0].driven().len(), 4);
    let text = toml::to_string(&Scenario {
        controller: c.clone(),
    })
    .unwrap();
    assert_eq!(parse(&text).unwrap(), c, "{text}");
}

#[test]
fn unknown_signals_drives_and_keys_are_refused_at_parse_time() {
    let e = parse(&PID_FMU.replace("\"index_whole\"", "\"index_hole\"")).unwrap_err();
    assert!(e.contains("unknown signal `index_hole`"), "{e}");
    let e = parse(&PID_FMU.replace("speed_limit_m_s", "speed_m_s")).unwrap_err();
    assert!(e.contains("unknown variant `speed_m_s`"), "{e}");
    let e = parse(&PID_FMU.replace("parameters", "params")).unwrap_err();
    assert!(e.contains("unknown field `params`"), "{e}");
}

#[test]
fn validate_reports_every_wiring_problem_with_its_key() {
    let c = parse(
        r#"
        [controller]
        type = "fmu"
        parameters = { kp = inf }
        [[controller.outputs]]
        variable = "a"
        drive = "differential_rate_m_s"
        [[controller.outputs]]
        variable = "b"
        drive = "rate_m_s"
        groups = ["rear"]
        cylinders = ["rear_left", "middle_left"]
        [[controller.outputs]]
        variable = "c"
        drive = "length_m"
        cylinders = ["rear_left", "bogie_right"]
        [[controller.outputs]]
        variable = "d"
        drive = "speed_limit_m_s"
        [[controller.outputs]]
        variable = "e"
        drive = "speed_limit_m_s"
        "#,
    )
    .unwrap();
    let messages: Vec<String> = c.validate().iter().map(|p| p.to_string()).collect();
    for expected in [
        "controller.fmu",
        "controller.parameters.kp",
        "controller.outputs[0].groups: `differential_rate_m_s` needs groups",
        "controller.outputs[1].groups: `rate_m_s` takes no groups",
        "controller.outputs[1].cylinders: unknown cylinder `middle_left`",
        "controller.outputs[2].drive: rear_left is already driven by outputs[1]",
        "controller.outputs[2].drive: bogie_right is levelled",
        "controller.outputs[4].drive: outputs[3] already limits the speed",
    ] {
        assert!(
            messages.iter().any(|m| m.starts_with(expected)),
            "{expected} missing from {messages:#?}"
        );
    }
    let empty = ControllerConfig::Fmu(FmuConfig::default());
    let keys: Vec<String> = empty.validate().into_iter().map(|p| p.key).collect();
    assert_eq!(keys, ["controller.fmu", "controller.outputs"]);
}
