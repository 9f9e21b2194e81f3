//! FMI 3.0 against FMPy (schema validation against the official FMI 3.0 XSD plus FMPy's
//! rule checks): FMPy accepts the descriptions we accept, and refuses each broken copy of
//! [`BASE`] whose rule it checks. The cases whose rule FMPy does not check are marked in
//! `tests/integration/common/fmi3.rs` (`Fmpy::Accepts` or `Fmpy::RefusesOtherwise`, each
//! with a comment naming the gap), and FMPy's verdict on them is asserted too, so that a
//! change of FMPy shows.

use super::{assert_fmpy_accepts, common, fmpy_verdicts, scratch};
use common::fmi3::{cases, Fmpy, BASE, CAUSALITIES, VARIABILITIES};
use model_description::*;

#[test]
#[ignore = "needs Python with fmpy and lxml; run with --ignored"]
fn fmpy_accepts_our_valid_fmi3_descriptions() {
    let dir = scratch("fmi3-valid");
    // What FMPy 0.3.32 cannot read of the full description, valid as it is:
    let fmpy_cannot_read = [
        // the `start` attribute of a Binary variable, which we read but the XSD lacks
        // (it has `<Start>` children only);
        (
            "    <Binary name=\"bin_attr\" valueReference=\"16\" causality=\"parameter\" variability=\"fixed\"\n      start=\"CAFE\"/>\n",
            "",
        ),
        // the `mimeType` and `maxSize` of a `<BinaryType>` ("SimpleType.__init__() got an
        // unexpected keyword argument");
        (
            r#"<BinaryType name="Bytes" mimeType="application/octet-stream" maxSize="16"/>"#,
            r#"<BinaryType name="Bytes"/>"#,
        ),
        // a `<ClockType>`, which it does not collect, so a Clock's declaredType is unknown.
        (r#" declaredType="Tick""#, ""),
    ];
    let mut full = common::data("fmi3_full.xml");
    for (from, to) in fmpy_cannot_read {
        assert_eq!(full.matches(from).count(), 1, "{from}");
        full = full.replace(from, to);
    }
    let samples = [
        ("base".to_string(), BASE.to_string()),
        ("full".to_string(), full),
    ];
    for (name, xml) in &samples {
        let md = ModelDescription3::from_xml(xml).unwrap();
        assert_eq!(md.validate(), Ok(()), "{name}");
    }
    assert_fmpy_accepts(&dir, &samples);
}

#[test]
#[ignore = "needs Python with fmpy and lxml; run with --ignored"]
fn fmpy_refuses_the_broken_fmi3_descriptions_whose_rule_it_checks() {
    let dir = scratch("fmi3-broken");
    let cases = cases();
    for case in &cases {
        let ours = ModelDescription3::from_xml(&case.xml).map(|md| md.validate());
        assert!(!matches!(ours, Ok(Ok(()))), "{}: we accept it", case.name);
        std::fs::write(dir.join(format!("{}.xml", case.name)), &case.xml).unwrap();
    }
    let verdicts: std::collections::HashMap<String, String> =
        fmpy_verdicts(&dir).into_iter().collect();
    assert_eq!(verdicts.len(), cases.len(), "{verdicts:?}");
    let mut unexpected = Vec::new();
    for case in &cases {
        let verdict = &verdicts[case.name];
        let fmpy = if verdict == "OK" {
            Fmpy::Accepts
        } else if case.fmpy == Fmpy::RefusesOtherwise {
            Fmpy::RefusesOtherwise
        } else {
            Fmpy::Refuses
        };
        if case.fmpy != Fmpy::Refuses {
            eprintln!("not checked by FMPy: {} -> FMPy {verdict}", case.name);
        }
        if fmpy != case.fmpy {
            unexpected.push(format!(
                "{}: expected {:?}, FMPy {verdict}",
                case.name, case.fmpy
            ));
        }
    }
    let checked = cases.iter().filter(|c| c.fmpy == Fmpy::Refuses).count();
    eprintln!(
        "FMPy refuses {checked} of {} broken descriptions, as we do",
        cases.len()
    );
    assert!(
        unexpected.is_empty(),
        "FMPy's verdicts differ: {unexpected:#?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A description whose only variable besides `time` is a Float64 `v` with the given
/// causality, variability and initial, a start value where one is required, and the model
/// structure FMPy expects (outputs, and the initial unknowns of section 2.4.8).
fn cell(causality: Causality3, variability: Variability, initial: Option<Initial>) -> String {
    let mut v = Variable3::new("v", 1, Type3::Float64);
    v.causality = causality;
    v.variability = Some(variability);
    v.initial = initial;
    let in_force = v.effective_initial();
    let start = matches!(in_force, Some(Initial::Exact | Initial::Approx))
        || matches!(
            causality,
            Causality3::Input | Causality3::StructuralParameter
        );
    let mut structure = String::new();
    if causality == Causality3::Output {
        structure.push_str(r#"<Output valueReference="1"/>"#);
    }
    if (causality == Causality3::Output
        && matches!(in_force, Some(Initial::Approx | Initial::Calculated)))
        || causality == Causality3::CalculatedParameter
    {
        structure.push_str(r#"<InitialUnknown valueReference="1"/>"#);
    }
    let time = if causality == Causality3::Independent {
        ""
    } else {
        r#"<Float64 name="time" valueReference="0" causality="independent"/>"#
    };
    format!(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="cell" instantiationToken="t">
  <CoSimulation modelIdentifier="cell"/>
  <ModelVariables>
    {time}
    <Float64 name="v" valueReference="1" causality="{}" variability="{}"{}{}/>
  </ModelVariables>
  <ModelStructure>{structure}</ModelStructure>
</fmiModelDescription>"#,
        causality.as_str(),
        xml_writer::variability_str(variability),
        initial.map_or(String::new(), |i| format!(
            r#" initial="{}""#,
            xml_writer::initial_str(i)
        )),
        if start { r#" start="0.5""# } else { "" },
    )
}

#[test]
#[ignore = "needs Python with fmpy and lxml; run with --ignored"]
fn fmpy_agrees_on_the_fmi3_causality_table() {
    let dir = scratch("fmi3-table");
    let mut ours = std::collections::BTreeMap::new();
    let initials = [
        None,
        Some(Initial::Exact),
        Some(Initial::Approx),
        Some(Initial::Calculated),
    ];
    for (ci, c) in CAUSALITIES.into_iter().enumerate() {
        for (vi, v) in VARIABILITIES.into_iter().enumerate() {
            for (ii, i) in initials.into_iter().enumerate() {
                let name = format!("c{ci}_v{vi}_i{ii}");
                let xml = cell(c, v, i);
                let md = ModelDescription3::from_xml(&xml).unwrap();
                ours.insert(name.clone(), md.validate().is_ok());
                std::fs::write(dir.join(format!("{name}.xml")), xml).unwrap();
            }
        }
    }
    let verdicts = fmpy_verdicts(&dir);
    assert_eq!(verdicts.len(), 140);
    let disagreements: Vec<String> = verdicts
        .iter()
        .filter(|(name, verdict)| (verdict == "OK") != ours[name])
        .map(|(name, verdict)| format!("{name}: ours {} / FMPy {verdict}", ours[name]))
        .collect();
    let legal = ours.values().filter(|ok| **ok).count();
    eprintln!("{legal} of 140 cells legal; disagreements with FMPy: {disagreements:#?}");
    assert!(disagreements.is_empty(), "{disagreements:#?}");
    let _ = std::fs::remove_dir_all(&dir);
}
