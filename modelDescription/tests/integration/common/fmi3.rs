//! FMI 3.0 test descriptions shared by the rule tests and the FMPy interop test: one valid
//! description and, per rule, a copy that breaks it exactly once.

use model_description::{Causality3, Rule3, Variability};

/// A valid FMI 3.0 description with a structural parameter sizing an array, a fixed-size
/// array, a state and its derivative, units, a declared type and an enumeration, and
/// String and Binary parameters.
pub const BASE: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Base"
  instantiationToken="{0d3c0f5e-8b1e-4c1a-9d62-3f7a2b9c1e00}" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="base" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Position" unit="m" min="-10" max="10"/>
    <EnumerationType name="Mode"><Item name="off" value="0"/><Item name="on" value="1"/></EnumerationType>
  </TypeDefinitions>
  <LogCategories><Category name="logAll"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <UInt64 name="n" valueReference="1" causality="structuralParameter" variability="fixed" start="3"/>
    <Float64 name="gain" valueReference="2" causality="parameter" variability="fixed" start="1.5" min="0" max="10"/>
    <Float64 name="u" valueReference="3" causality="input" unit="m/s" start="0"/>
    <Float64 name="x" valueReference="4" causality="output" initial="exact" declaredType="Position" displayUnit="mm" start="1"/>
    <Float64 name="der(x)" valueReference="5" derivative="4" unit="m/s"/>
    <Float64 name="y" valueReference="6" causality="output">
      <Dimension valueReference="1"/>
    </Float64>
    <Int8 name="k" valueReference="7" causality="parameter" variability="tunable" min="-5" max="5" start="-3 4">
      <Dimension start="2"/>
    </Int8>
    <Enumeration name="mode" valueReference="8" declaredType="Mode" causality="parameter" variability="fixed" start="1"/>
    <String name="label" valueReference="9" causality="parameter" variability="fixed"><Start value="hello"/></String>
    <Binary name="blob" valueReference="10" causality="parameter" variability="fixed" maxSize="4"><Start value="0aff"/></Binary>
    <Boolean name="flag" valueReference="11" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies="" />
    <Output valueReference="6" dependencies="2 3" dependenciesKind="dependent dependent"/>
    <Output valueReference="11"/>
    <ContinuousStateDerivative valueReference="5" dependencies="3"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="11"/>
  </ModelStructure>
</fmiModelDescription>
"#;

/// Every causality of FMI 3.0, in the order of the standard's table.
pub const CAUSALITIES: [Causality3; 7] = [
    Causality3::Parameter,
    Causality3::CalculatedParameter,
    Causality3::StructuralParameter,
    Causality3::Input,
    Causality3::Output,
    Causality3::Local,
    Causality3::Independent,
];

/// Every variability, in the order of the standard's table.
pub const VARIABILITIES: [Variability; 5] = [
    Variability::Constant,
    Variability::Fixed,
    Variability::Tunable,
    Variability::Discrete,
    Variability::Continuous,
];

/// How a case is expected to end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// `from_xml` refuses it (a schema violation).
    ParseError,
    /// `validate` reports exactly one violation, of this rule.
    Violates(Rule3),
}

/// One broken copy of [`BASE`].
pub struct Case {
    /// A file-name-safe name.
    pub name: &'static str,
    /// The description.
    pub xml: String,
    /// What our reader and rules say.
    pub verdict: Verdict,
    /// What FMPy 0.3.32 (`read_model_description(validate=True)` plus
    /// `validate_model_description`) says about it.
    pub fmpy: Fmpy,
}

/// FMPy's verdict on a broken description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmpy {
    /// FMPy checks the rule and refuses the file.
    Refuses,
    /// FMPy does not check the rule and accepts the file.
    Accepts,
    /// FMPy does not check the rule but refuses the file for another reason (named in the
    /// case's comment).
    RefusesOtherwise,
}

/// [`BASE`] with `from` replaced by `to`; `from` must occur exactly once, so that every
/// case really changes what it says it changes.
pub fn edit(from: &str, to: &str) -> String {
    assert_eq!(
        BASE.matches(from).count(),
        1,
        "{from:?} must occur once in BASE"
    );
    BASE.replacen(from, to, 1)
}

/// Every case, in the order of [`Rule3`]; several rules have more than one.
pub fn cases() -> Vec<Case> {
    use Fmpy::{Accepts, Refuses, RefusesOtherwise};
    use Rule3::*;
    use Verdict::{ParseError, Violates};
    let case = |name, (from, to): (&str, &str), verdict, fmpy| Case {
        name,
        xml: edit(from, to),
        verdict,
        fmpy,
    };
    let flag =
        r#"<Boolean name="flag" valueReference="11" causality="output" variability="discrete""#;
    let gain = r#"<Float64 name="gain" valueReference="2" causality="parameter" variability="fixed" start="1.5""#;
    vec![
        case(
            "version",
            (r#"fmiVersion="3.0""#, r#"fmiVersion="4.0""#),
            Violates(FmiVersion),
            Refuses,
        ),
        // FMPy does not check that modelName and instantiationToken are not empty.
        case(
            "empty_name",
            (r#"modelName="Base""#, r#"modelName="""#),
            Violates(Header),
            Accepts,
        ),
        case(
            "empty_token",
            (
                r#"instantiationToken="{0d3c0f5e-8b1e-4c1a-9d62-3f7a2b9c1e00}""#,
                r#"instantiationToken="""#,
            ),
            Violates(Header),
            Accepts,
        ),
        // FMPy checks for a model identifier in FMI 2.0 only.
        case(
            "no_interface",
            (
                r#"<CoSimulation modelIdentifier="base" canHandleVariableCommunicationStepSize="true"/>"#,
                "",
            ),
            Violates(MissingInterface),
            Accepts,
        ),
        // FMPy does not check that modelIdentifier is a C identifier.
        case(
            "identifier",
            (r#"modelIdentifier="base""#, r#"modelIdentifier="1base""#),
            Violates(ModelIdentifier),
            Accepts,
        ),
        // FMPy does not check the default experiment.
        case(
            "experiment",
            (r#"stopTime="2""#, r#"stopTime="-1""#),
            Violates(DefaultExperiment),
            Accepts,
        ),
        // FMPy does not check that unit names are unique.
        case(
            "duplicate_unit",
            (
                r#"<Unit name="m/s">"#,
                r#"<Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit><Unit name="m/s">"#,
            ),
            Violates(DuplicateDefinition),
            Accepts,
        ),
        case(
            "duplicate_name",
            (r#"name="flag""#, r#"name="gain""#),
            Violates(DuplicateName),
            Refuses,
        ),
        case(
            "bad_name",
            (r#"name="flag""#, r#"name="2flag""#),
            Violates(VariableName),
            Refuses,
        ),
        case(
            "duplicate_vr",
            (
                r#"name="blob" valueReference="10""#,
                r#"name="blob" valueReference="9""#,
            ),
            Violates(DuplicateValueReference),
            Refuses,
        ),
        case(
            "no_independent",
            (
                r#"valueReference="0" causality="independent""#,
                r#"valueReference="0""#,
            ),
            Violates(IndependentVariable),
            Refuses,
        ),
        case(
            "independent_start",
            (
                r#"causality="independent" variability="continuous""#,
                r#"causality="independent" variability="continuous" start="0""#,
            ),
            Violates(IndependentVariable),
            Refuses,
        ),
        case(
            "fixed_input",
            (
                r#"causality="input" unit="m/s""#,
                r#"causality="input" variability="fixed" unit="m/s""#,
            ),
            Violates(CausalityVariability),
            Refuses,
        ),
        case(
            "continuous_boolean",
            (flag, &flag.replace("discrete", "continuous")),
            Violates(CausalityVariability),
            Refuses,
        ),
        case(
            "approx_parameter",
            (gain, &gain.replace("start=", r#"initial="approx" start="#)),
            Violates(InitialNotAllowed),
            Refuses,
        ),
        case(
            "input_without_start",
            (r#"unit="m/s" start="0""#, r#"unit="m/s""#),
            Violates(StartRequired),
            Refuses,
        ),
        case(
            "calculated_with_start",
            (flag, &format!(r#"{flag} start="true""#)),
            Violates(StartForbidden),
            Refuses,
        ),
        // FMPy does not check that a structural parameter has no dimensions.
        case(
            "structural_array",
            (
                r#"<Float64 name="gain""#,
                r#"<UInt64 name="m" valueReference="12" causality="structuralParameter" variability="fixed" start="1 2"><Dimension start="2"/></UInt64>
    <Float64 name="gain""#,
            ),
            Violates(StructuralParameter),
            Accepts,
        ),
        // FMPy looks the referenced variable up and fails when it is missing.
        case(
            "dimension_missing",
            (
                r#"<Dimension valueReference="1"/>"#,
                r#"<Dimension valueReference="99"/>"#,
            ),
            Violates(ArrayDimension),
            Refuses,
        ),
        // FMPy does not check the type, causality or start of the size variable.
        case(
            "dimension_not_uint64",
            (
                r#"<UInt64 name="n" valueReference="1" causality="structuralParameter" variability="fixed" start="3"/>"#,
                r#"<UInt32 name="n" valueReference="1" causality="structuralParameter" variability="fixed" start="3"/>"#,
            ),
            Violates(ArrayDimension),
            Accepts,
        ),
        case(
            "dimension_parameter",
            (
                r#"name="n" valueReference="1" causality="structuralParameter""#,
                r#"name="n" valueReference="1" causality="parameter""#,
            ),
            Violates(ArrayDimension),
            Accepts,
        ),
        case(
            "dimension_zero",
            (
                r#"variability="fixed" start="3"/>"#,
                r#"variability="fixed" start="0"/>"#,
            ),
            Violates(ArrayDimension),
            Accepts,
        ),
        case(
            "negative_dimension",
            (r#"<Dimension start="2"/>"#, r#"<Dimension start="-1"/>"#),
            ParseError,
            Refuses,
        ),
        // FMPy does not count start values against the shape.
        case(
            "array_start_count",
            (r#"start="-3 4""#, r#"start="-3 4 5""#),
            Violates(StartCount),
            Accepts,
        ),
        case(
            "scalar_start_count",
            (r#"start="1.5""#, r#"start="1.5 2""#),
            Violates(StartCount),
            Accepts,
        ),
        case(
            "undefined_type",
            (
                r#"declaredType="Mode" causality"#,
                r#"declaredType="Nope" causality"#,
            ),
            Violates(DeclaredType),
            Refuses,
        ),
        // FMPy does not compare the declared type's base type with the variable's.
        case(
            "type_mismatch",
            (
                gain,
                &gain.replace("start=", r#"declaredType="Mode" start="#),
            ),
            Violates(DeclaredType),
            Accepts,
        ),
        case(
            "undefined_unit",
            (
                r#"causality="input" unit="m/s""#,
                r#"causality="input" unit="km/h""#,
            ),
            Violates(Unit),
            Refuses,
        ),
        case(
            "derivative_missing",
            (r#"derivative="4""#, r#"derivative="99""#),
            Violates(Derivative),
            Refuses,
        ),
        // FMPy does not resolve `previous`, nor check the type behind `clocks`; with
        // `clocks` the output is no longer an initial unknown for FMPy, so it refuses the
        // ModelStructure instead.
        case(
            "previous_missing",
            (flag, &format!(r#"{flag} previous="99""#)),
            Violates(Previous),
            Accepts,
        ),
        case(
            "clocks_not_clock",
            (flag, &format!(r#"{flag} clocks="3""#)),
            Violates(Clocks),
            RefusesOtherwise,
        ),
        // FMPy does not compare start with min and max.
        case(
            "start_above_max",
            (
                r#"start="1.5" min="0" max="10""#,
                r#"start="11" min="0" max="10""#,
            ),
            Violates(Bounds),
            Accepts,
        ),
        // FMPy does not compare Binary starts with maxSize.
        case(
            "binary_too_long",
            (r#"<Start value="0aff"/>"#, r#"<Start value="0aff0102ff"/>"#),
            Violates(BinaryStart),
            Accepts,
        ),
        case(
            "output_not_listed",
            (r#"<Output valueReference="11"/>"#, ""),
            Violates(ModelStructure),
            Refuses,
        ),
        case(
            "input_listed_as_output",
            (
                r#"<Output valueReference="11"/>"#,
                r#"<Output valueReference="11"/><Output valueReference="3"/>"#,
            ),
            Violates(ModelStructure),
            Refuses,
        ),
        case(
            "dependency_missing",
            (r#"dependencies="2 3""#, r#"dependencies="2 99""#),
            Violates(Dependencies),
            Refuses,
        ),
        case(
            "dependencies_kind_count",
            (
                r#"dependenciesKind="dependent dependent""#,
                r#"dependenciesKind="dependent""#,
            ),
            Violates(Dependencies),
            Refuses,
        ),
    ]
}
