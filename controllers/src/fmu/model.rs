//! The FMU's variables as the mapping needs them (name, value reference, causality, type, unit),
//! read from its model description, and the check of the scenario's mapping against them.

use super::FmuConfig;
use super::error::FmuError;
use super::signal::{Signal, Unit};
use std::collections::BTreeMap;
use std::path::Path;

/// One variable of the model description.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Variable {
    pub name: String,
    pub value_reference: u32,
    /// As the standard spells it: `input`, `output`, `parameter`, `local`, ...
    pub causality: String,
    /// `constant`, `fixed`, `tunable`, `discrete` or `continuous`.
    pub variability: String,
    /// The type's element name if it is not a 64-bit real (`Integer`, `Boolean`, ...).
    pub non_real: Option<String>,
    /// The declared unit, from the variable or its declared type.
    pub unit: Option<String>,
}

/// A unit definition: its name and, if given, its SI base unit.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct UnitDefinition {
    pub name: String,
    /// Exponents of m, s and rad, whether any other base unit appears, factor and offset.
    pub base: Option<([i32; 3], bool, f64, f64)>,
}

/// What the mapping needs from a model description, whatever its FMI version.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Description {
    pub variables: Vec<Variable>,
    pub units: Vec<UnitDefinition>,
}

/// The scenario's mapping resolved to value references, in the order the controller sets and
/// reads them.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Plan {
    pub parameters: Vec<(u32, f64)>,
    pub inputs: Vec<(u32, Signal)>,
    /// One per `outputs` entry of the configuration, in its order.
    pub outputs: Vec<u32>,
}

impl Description {
    /// Checks every mapped variable (it exists, is a real, has the causality its key needs and,
    /// if it declares a unit, the unit of what it is mapped to) and resolves the mapping.
    pub fn plan(&self, config: &FmuConfig, fmu: &Path) -> Result<Plan, FmuError> {
        let mut plan = Plan::default();
        for (name, &value) in &config.parameters {
            let v = self.check(
                fmu,
                &format!("parameters.{name}"),
                name,
                &["parameter"],
                None,
            )?;
            if v.variability == "constant" {
                return Err(variable_error(
                    fmu,
                    &format!("parameters.{name}"),
                    name,
                    "is a constant: it cannot be set".into(),
                ));
            }
            plan.parameters.push((v.value_reference, value));
        }
        for (name, &signal) in &config.inputs {
            let key = format!("inputs.{name}");
            let v = self.check(
                fmu,
                &key,
                name,
                &["input"],
                Some((signal.unit(), signal.name())),
            )?;
            plan.inputs.push((v.value_reference, signal));
        }
        for (i, o) in config.outputs.iter().enumerate() {
            let key = format!("outputs[{i}].variable");
            let what = format!("the drive {}", o.drive.name());
            let v = self.check(
                fmu,
                &key,
                &o.variable,
                &["output"],
                Some((o.drive.unit(), what)),
            )?;
            plan.outputs.push(v.value_reference);
        }
        Ok(plan)
    }

    fn check(
        &self,
        fmu: &Path,
        key: &str,
        name: &str,
        causalities: &[&str],
        unit: Option<(Unit, String)>,
    ) -> Result<&Variable, FmuError> {
        let err = |problem: String| variable_error(fmu, key, name, problem);
        let v = self
            .variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| err("the FMU has no variable of that name".into()))?;
        if !causalities.contains(&v.causality.as_str()) {
            return Err(err(format!(
                "its causality is `{}`, it must be `{}` to be mapped here",
                v.causality,
                causalities.join("` or `")
            )));
        }
        if let Some(t) = &v.non_real {
            return Err(err(format!(
                "it is of type {t}; only real variables can be mapped"
            )));
        }
        if let (Some(declared), Some((expected, what))) = (&v.unit, unit)
            && !self.unit_matches(declared, expected)
        {
            return Err(err(format!(
                "its unit is `{declared}`, but {what} is in `{}`",
                expected.name()
            )));
        }
        Ok(v)
    }

    /// The same name, or a definition with the same SI base unit, factor 1 and offset 0.
    fn unit_matches(&self, declared: &str, expected: Unit) -> bool {
        if declared == expected.name() || (expected == Unit::One && declared.is_empty()) {
            return true;
        }
        self.units.iter().any(|u| {
            u.name == declared
                && u.base.is_some_and(|(exponents, others, factor, offset)| {
                    exponents == expected.exponents() && !others && factor == 1.0 && offset == 0.0
                })
        })
    }
}

fn variable_error(fmu: &Path, key: &str, variable: &str, problem: String) -> FmuError {
    FmuError::Variable {
        fmu: fmu.to_path_buf(),
        key: format!("controller.{key}"),
        variable: variable.to_string(),
        problem,
    }
}

/// The `unit` attribute of each FMI 2.0 variable's `<Real>` element, by variable name.
pub(crate) fn fmi2_variable_units(xml: &str) -> BTreeMap<String, String> {
    use xmlparser::{ElementEnd, Token, Tokenizer};
    let mut out = BTreeMap::new();
    let mut element = String::new();
    let mut variable: Option<String> = None;
    for token in Tokenizer::from(xml) {
        let Ok(token) = token else { break };
        match token {
            Token::ElementStart { local, .. } => element = local.as_str().to_string(),
            Token::Attribute { local, value, .. } => match (element.as_str(), local.as_str()) {
                ("ScalarVariable", "name") => variable = Some(value.as_str().to_string()),
                ("Real", "unit") => {
                    if let Some(v) = &variable {
                        out.insert(v.clone(), value.as_str().to_string());
                    }
                }
                _ => {}
            },
            Token::ElementEnd {
                end: ElementEnd::Close(_, local),
                ..
            } if local.as_str() == "ScalarVariable" => variable = None,
            _ => {}
        }
    }
    out
}

/// The unit definitions of an FMI 2.0 or 3.0 model description (the same fields in types of
/// their own), as [`UnitDefinition`]s.
macro_rules! unit_definitions {
    ($md:expr) => {
        $md.unit_definitions
            .iter()
            .flat_map(|d| &d.units)
            .map(|u| {
                let base = u.base_unit.as_ref().map(|b| {
                    let others = [b.kg, b.a, b.k, b.mol, b.cd];
                    ([b.m, b.s, b.rad], others, b.factor, b.offset)
                });
                $crate::fmu::model::unit_definition(&u.name, base)
            })
            .collect::<Vec<_>>()
    };
}
pub(crate) use unit_definitions;

/// A unit definition from its base unit's exponents of m, s and rad, the other exponents,
/// factor and offset, each as the model description gives it (absent: 0, or 1 for the factor).
pub(crate) type BaseUnit = ([Option<i32>; 3], [Option<i32>; 5], Option<f64>, Option<f64>);

pub(crate) fn unit_definition(name: &str, base: Option<BaseUnit>) -> UnitDefinition {
    UnitDefinition {
        name: name.to_string(),
        base: base.map(|(msr, others, factor, offset)| {
            (
                msr.map(|e| e.unwrap_or(0)),
                others.iter().any(|e| e.unwrap_or(0) != 0),
                factor.unwrap_or(1.0),
                offset.unwrap_or(0.0),
            )
        }),
    }
}

/// The FMI 2.0 model description as the mapping needs it; `xml` is its text, for the units.
pub(crate) fn from_fmi2(md: &fmi::fmi2::schema::Fmi2ModelDescription, xml: &str) -> Description {
    use fmi::fmi2::schema::{ScalarVariableElement, SimpleTypeElement};
    let own_units = fmi2_variable_units(xml);
    let type_unit = |declared: &Option<String>| {
        let name = declared.as_ref()?;
        let types = md.type_definitions.as_ref()?;
        types
            .types
            .iter()
            .find(|t| &t.name == name)
            .and_then(|t| match &t.elem {
                SimpleTypeElement::Real(r) => r.unit.clone(),
                _ => None,
            })
    };
    let variables = md
        .model_variables
        .variables
        .iter()
        .map(|v| {
            let (non_real, unit) = match &v.elem {
                ScalarVariableElement::Real(r) => (
                    None,
                    own_units
                        .get(&v.name)
                        .cloned()
                        .or_else(|| type_unit(&r.declared_type)),
                ),
                ScalarVariableElement::Integer(_) => (Some("Integer".into()), None),
                ScalarVariableElement::Boolean(_) => (Some("Boolean".into()), None),
                ScalarVariableElement::String => (Some("String".into()), None),
                ScalarVariableElement::Enumeration => (Some("Enumeration".into()), None),
            };
            Variable {
                name: v.name.clone(),
                value_reference: v.value_reference,
                causality: v.causality.to_string(),
                variability: v
                    .variability
                    .map_or_else(|| "continuous".to_string(), |x| x.to_string()),
                non_real,
                unit,
            }
        })
        .collect();
    let units = unit_definitions!(md);
    Description { variables, units }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::FmuDrive;

    fn description() -> Description {
        let variable = |name: &str, vr, causality: &str, unit: Option<&str>| Variable {
            name: name.into(),
            value_reference: vr,
            causality: causality.into(),
            variability: "discrete".into(),
            non_real: None,
            unit: unit.map(String::from),
        };
        Description {
            variables: vec![
                variable("lean", 0, "input", Some("deg")),
                variable("u", 1, "output", Some("metre_per_second")),
                variable("v", 2, "output", Some("km/h")),
            ],
            units: vec![
                unit_definition(
                    "metre_per_second",
                    Some(([Some(1), Some(-1), None], [None; 5], None, None)),
                ),
                unit_definition(
                    "km/h",
                    Some(([Some(1), Some(-1), None], [None; 5], Some(1.0 / 3.6), None)),
                ),
                unit_definition(
                    "deg",
                    Some(([None, None, Some(1)], [None; 5], Some(0.0174), None)),
                ),
            ],
        }
    }

    /// A unit matches by name, or by a definition with the same base unit and no scaling.
    #[test]
    fn units_match_by_name_or_by_an_unscaled_definition() {
        let d = description();
        assert!(d.unit_matches("m/s", Unit::MetrePerSecond));
        assert!(d.unit_matches("metre_per_second", Unit::MetrePerSecond));
        assert!(!d.unit_matches("metre_per_second", Unit::Metre));
        assert!(!d.unit_matches("km/h", Unit::MetrePerSecond), "scaled");
        assert!(!d.unit_matches("deg", Unit::Radian), "scaled");
        assert!(d.unit_matches("", Unit::One));
        assert!(!d.unit_matches("furlong", Unit::Metre), "undefined");
    }

    #[test]
    fn the_plan_resolves_value_references_in_the_configuration_order() {
        let config = FmuConfig {
            fmu: "x.fmu".into(),
            outputs: vec![super::super::FmuOutput {
                variable: "u".into(),
                drive: FmuDrive::SpeedLimitMS,
                groups: vec![],
                cylinders: vec![],
            }],
            ..FmuConfig::default()
        };
        let plan = description()
            .plan(&config, Path::new("x.fmu"))
            .expect("plan");
        assert_eq!(plan.outputs, vec![1]);
        let mut lean = config.clone();
        lean.inputs.insert(
            "lean".into(),
            Signal::try_from("front.roll_rad".to_string()).expect("signal"),
        );
        let e = description()
            .plan(&lean, Path::new("x.fmu"))
            .expect_err("degrees")
            .to_string();
        assert!(
            e.contains("controller.inputs.lean") && e.contains("unit is `deg`"),
            "{e}"
        );
    }

    /// The variable's own `unit` attribute, which the FMI crate's FMI 2.0 schema drops.
    #[test]
    fn fmi2_units_are_read_from_the_variables_real_element() {
        let xml = r#"<fmiModelDescription><TypeDefinitions><SimpleType name="T"><Real unit="N"/>
            </SimpleType></TypeDefinitions><ModelVariables>
            <ScalarVariable name="a" valueReference="0"><Real unit="m/s"/></ScalarVariable>
            <ScalarVariable name="b" valueReference="1"><Real declaredType="T"/></ScalarVariable>
            </ModelVariables></fmiModelDescription>"#;
        let units = fmi2_variable_units(xml);
        assert_eq!(units.get("a").map(String::as_str), Some("m/s"));
        assert_eq!(units.get("b"), None);
    }

    /// The FMI crate's FMI 3.0 reader refuses a `unit` attribute on a variable: FMI 3.0 units
    /// are read from declared types only (scenarios/README.md says so). If this starts to
    /// parse, the crate has learned the attribute and `fmi3::description` should read it.
    #[test]
    fn the_fmi3_reader_refuses_a_unit_on_the_variable() {
        use fmi::schema::traits::FmiModelDescription;
        let xml = |attr: &str| {
            format!(
                r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
                <ModelVariables><Float64 name="x" valueReference="0" causality="input" {attr}
                start="0"/></ModelVariables></fmiModelDescription>"#
            )
        };
        let parse = |attr: &str| fmi::fmi3::schema::Fmi3ModelDescription::deserialize(&xml(attr));
        assert!(parse("").is_ok());
        assert!(parse("unit=\"m\"").is_err());
    }
}
