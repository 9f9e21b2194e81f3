//! Malformed input gives typed errors that name the place (line, column, element,
//! attribute) and never panics: truncation at every byte, wrong roots, bad numbers,
//! unknown enumeration values, missing or unexpected parts, random corruption.

use crate::common;

use common::{data, Rng};
use model_description::*;

/// A minimal valid document with `vars` inside ModelVariables.
fn doc(vars: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n<CoSimulation modelIdentifier=\"m\"/>\n<ModelVariables>\n{vars}\n</ModelVariables>\n<ModelStructure/>\n</fmiModelDescription>\n"
    )
}

fn err(xml: &str) -> ParseError {
    match ModelDescription::from_xml(xml) {
        Ok(md) => panic!("must be rejected, parsed {md:?}"),
        Err(e) => e,
    }
}

#[test]
fn the_minimal_document_parses() {
    let md = ModelDescription::from_xml(&doc("")).unwrap();
    assert!(md.model_variables.is_empty());
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn truncation_at_every_byte_is_an_error() {
    let full = data("full.xml");
    let end = full.find("</fmiModelDescription>").unwrap() + "</fmiModelDescription>".len();
    let mut cut = 0;
    while cut < end {
        if full.is_char_boundary(cut) {
            let e = ModelDescription::from_xml(&full[..cut])
                .expect_err(&format!("prefix of {cut} bytes must be rejected"));
            assert!(e.line >= 1 && e.offset <= cut, "cut {cut}: {e}");
        }
        cut += 1;
    }
    assert!(ModelDescription::from_xml(&full[..end]).is_ok());
}

#[test]
fn truncation_inside_a_variable_names_the_element() {
    let full = data("bouncing_ball.xml");
    let cut = full.find("<Real start=\"-9.81\"").unwrap();
    let e = err(&full[..cut]);
    assert_eq!(e.kind, ParseErrorKind::UnexpectedEof);
    assert_eq!(
        e.element.as_deref(),
        Some("ScalarVariable name=\"g\""),
        "{e}"
    );
}

#[test]
fn wrong_root_and_empty_documents() {
    let e = err("<?xml version=\"1.0\"?>\n<fmiModelDescriptions fmiVersion=\"2.0\"/>");
    assert_eq!(
        e.kind,
        ParseErrorKind::WrongRoot {
            found: "fmiModelDescriptions".into()
        }
    );
    assert_eq!(e.line, 2);
    assert!(e.to_string().contains("line 2, column 1"), "{e}");

    let e = err("<html><body/></html>");
    assert!(matches!(e.kind, ParseErrorKind::WrongRoot { .. }), "{e}");

    for empty in ["", "   \n", "<?xml version=\"1.0\"?>", "<!-- nothing -->"] {
        assert_eq!(err(empty).kind, ParseErrorKind::EmptyDocument, "{empty:?}");
    }

    let two_roots = format!("{}<fmiModelDescription/>", doc(""));
    assert!(matches!(
        err(&two_roots).kind,
        ParseErrorKind::UnexpectedElement { .. }
    ));
}

#[test]
fn bad_numbers_name_element_attribute_and_line() {
    let cases = [
        (
            r#"<ScalarVariable name="a" valueReference="-1"><Real/></ScalarVariable>"#,
            "valueReference",
            "-1",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1.5"><Real/></ScalarVariable>"#,
            "valueReference",
            "1.5",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="4294967296"><Real/></ScalarVariable>"#,
            "valueReference",
            "4294967296",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Real start="1,5"/></ScalarVariable>"#,
            "start",
            "1,5",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Real start="inf"/></ScalarVariable>"#,
            "start",
            "inf",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Real start=""/></ScalarVariable>"#,
            "start",
            "",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Real derivative="two"/></ScalarVariable>"#,
            "derivative",
            "two",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Integer min="1e3"/></ScalarVariable>"#,
            "min",
            "1e3",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Integer start="2147483648"/></ScalarVariable>"#,
            "start",
            "2147483648",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Boolean start="yes"/></ScalarVariable>"#,
            "start",
            "yes",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1"><Real relativeQuantity="TRUE"/></ScalarVariable>"#,
            "relativeQuantity",
            "TRUE",
        ),
    ];
    for (var, attribute, value) in cases {
        let e = err(&doc(var));
        assert_eq!(e.attribute.as_deref(), Some(attribute), "{e}");
        assert!(
            matches!(&e.kind, ParseErrorKind::InvalidValue { value: v, .. } if v == value),
            "{e}"
        );
        assert!(
            e.element
                .as_deref()
                .is_some_and(|el| el.starts_with("ScalarVariable name=\"a\"")),
            "{e}"
        );
        assert_eq!(e.line, 5, "{e}");
        let shown = e.to_string();
        assert!(
            shown.contains("line 5") && shown.contains(attribute),
            "{shown}"
        );
    }
    // Root and other elements too.
    let e = err(&doc("").replace("guid=\"g\"", "guid=\"g\" numberOfEventIndicators=\"many\""));
    assert_eq!(
        (e.element.as_deref(), e.attribute.as_deref()),
        (Some("fmiModelDescription"), Some("numberOfEventIndicators"))
    );
    let e = err(&doc("").replace(
        "<CoSimulation modelIdentifier=\"m\"/>",
        "<DefaultExperiment stopTime=\"soon\"/>",
    ));
    assert_eq!(
        (e.element.as_deref(), e.attribute.as_deref()),
        (Some("DefaultExperiment"), Some("stopTime"))
    );
    let e = err(&doc("").replace("<ModelStructure/>", "<ModelStructure><Outputs><Unknown index=\"1\" dependencies=\"1 x\"/></Outputs></ModelStructure>"));
    assert_eq!(
        (e.element.as_deref(), e.attribute.as_deref()),
        (Some("Unknown"), Some("dependencies"))
    );
    let e = err(&doc("").replace(
        "<CoSimulation modelIdentifier=\"m\"/>",
        "<CoSimulation modelIdentifier=\"m\"/><UnitDefinitions><Unit name=\"u\"><BaseUnit kg=\"x\"/></Unit></UnitDefinitions>",
    ));
    assert_eq!(
        (e.element.as_deref(), e.attribute.as_deref()),
        (Some("BaseUnit"), Some("kg"))
    );
}

#[test]
fn unknown_enumeration_values_are_errors() {
    let cases = [
        (
            r#"<ScalarVariable name="a" valueReference="1" causality="sideways"><Real/></ScalarVariable>"#,
            "causality",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1" variability="sometimes"><Real/></ScalarVariable>"#,
            "variability",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1" initial="maybe"><Real/></ScalarVariable>"#,
            "initial",
        ),
        (
            r#"<ScalarVariable name="a" valueReference="1" causality="Output"><Real/></ScalarVariable>"#,
            "causality",
        ),
    ];
    for (var, attribute) in cases {
        let e = err(&doc(var));
        assert_eq!(e.attribute.as_deref(), Some(attribute), "{e}");
        let ParseErrorKind::InvalidValue { expected, .. } = &e.kind else {
            panic!("{e}")
        };
        assert!(!expected.is_empty());
    }
    let e = err(&doc("").replace(
        "guid=\"g\"",
        "guid=\"g\" variableNamingConvention=\"curly\"",
    ));
    assert_eq!(e.attribute.as_deref(), Some("variableNamingConvention"));
    let e = err(&doc("").replace(
        "<ModelStructure/>",
        "<ModelStructure><Outputs><Unknown index=\"1\" dependencies=\"1\" dependenciesKind=\"depends\"/></Outputs></ModelStructure>",
    ));
    assert_eq!(e.attribute.as_deref(), Some("dependenciesKind"));
}

#[test]
fn missing_and_unexpected_parts() {
    let e = err(&doc("").replace(" guid=\"g\"", ""));
    assert_eq!(
        (e.kind.clone(), e.attribute.as_deref()),
        (ParseErrorKind::MissingAttribute, Some("guid"))
    );
    let e = err(&doc(r#"<ScalarVariable name="a"><Real/></ScalarVariable>"#));
    assert_eq!(
        (e.kind.clone(), e.attribute.as_deref()),
        (ParseErrorKind::MissingAttribute, Some("valueReference"))
    );
    let e = err(&doc(
        r#"<ScalarVariable valueReference="1"><Real/></ScalarVariable>"#,
    ));
    assert_eq!(e.attribute.as_deref(), Some("name"));
    let e = err(&doc(
        r#"<ScalarVariable name="e" valueReference="1"><Enumeration start="1"/></ScalarVariable>"#,
    ));
    assert_eq!(e.attribute.as_deref(), Some("declaredType"));
    let e = err(&doc(r#"<ScalarVariable name="a" valueReference="1"/>"#));
    assert!(
        matches!(e.kind, ParseErrorKind::MissingElement { .. }),
        "{e}"
    );
    assert_eq!(e.element.as_deref(), Some("ScalarVariable name=\"a\""));
    let e = err(&doc(
        r#"<ScalarVariable name="a" valueReference="1"><Real/><Integer/></ScalarVariable>"#,
    ));
    assert_eq!(
        e.kind,
        ParseErrorKind::UnexpectedElement {
            found: "Integer".into()
        }
    );
    assert_eq!(e.element.as_deref(), Some("ScalarVariable name=\"a\""));
    let e = err(&doc(
        r#"<Variable name="a" valueReference="1"><Real/></Variable>"#,
    ));
    assert_eq!(
        e.kind,
        ParseErrorKind::UnexpectedElement {
            found: "Variable".into()
        }
    );
    assert_eq!(e.line, 5);
    let e = err(&doc(
        r#"<ScalarVariable name="a" valueReference="1"><Real><Extra/></Real></ScalarVariable>"#,
    ));
    assert_eq!(
        e.kind,
        ParseErrorKind::UnexpectedElement {
            found: "Extra".into()
        }
    );

    let e = err(&doc("").replace("<ModelStructure/>", ""));
    assert_eq!(
        e.kind,
        ParseErrorKind::MissingElement {
            child: "ModelStructure"
        }
    );
    let e = err(&doc("").replace("<ModelVariables>\n\n</ModelVariables>", ""));
    assert_eq!(
        e.kind,
        ParseErrorKind::MissingElement {
            child: "ModelVariables"
        }
    );
    let e = err(&doc("").replace(
        "<CoSimulation modelIdentifier=\"m\"/>",
        "<CoSimulation modelIdentifier=\"m\"/><CoSimulation modelIdentifier=\"n\"/>",
    ));
    assert_eq!(
        e.kind,
        ParseErrorKind::DuplicateElement {
            child: "CoSimulation".into()
        }
    );
    let e = err(&doc("").replace(
        "<CoSimulation modelIdentifier=\"m\"/>",
        "<CoSimulation modelIdentifier=\"m\"/><TypeDefinitions><SimpleType name=\"E\"><Enumeration/></SimpleType></TypeDefinitions>",
    ));
    assert_eq!(e.kind, ParseErrorKind::MissingElement { child: "Item" });
    let e = err(&doc("plain text"));
    assert!(
        matches!(e.kind, ParseErrorKind::UnexpectedText { .. }),
        "{e}"
    );
    assert_eq!(e.element.as_deref(), Some("ModelVariables"));
}

#[test]
fn ill_formed_xml() {
    let cases = [
        doc(r#"<ScalarVariable name="a" valueReference="1"><Real/></ScalarVariabl>"#),
        doc(
            r#"<ScalarVariable name="a" valueReference="1" valueReference="2"><Real/></ScalarVariable>"#,
        ),
        doc(r#"<ScalarVariable name="a&foo;" valueReference="1"><Real/></ScalarVariable>"#),
        doc(r#"<ScalarVariable name="a" valueReference="1><Real/></ScalarVariable>"#),
        doc(r#"<ScalarVariable name="a" valueReference="1"><Real/></ScalarVariable></Extra>"#),
        doc("<!-- unclosed comment"),
        "<fmiModelDescription fmiVersion=\"2.0\"".to_string(),
    ];
    for xml in &cases {
        let e = err(xml);
        assert!(e.line >= 1 && e.column >= 1, "{e}");
        assert!(!e.to_string().is_empty());
    }
    let e = err(&cases[0]);
    assert_eq!(e.line, 5, "{e}");
}

#[test]
fn invalid_utf8_is_an_encoding_error() {
    let mut bytes =
        doc(r#"<ScalarVariable name="a" valueReference="1"><Real/></ScalarVariable>"#).into_bytes();
    let at = bytes.iter().position(|&b| b == b'a').unwrap();
    bytes[at] = 0xFF;
    let e = ModelDescription::from_bytes(&bytes).unwrap_err();
    assert!(matches!(e.kind, ParseErrorKind::Encoding(_)), "{e}");
    assert_eq!(e.offset, at);
}

#[test]
fn random_corruption_never_panics() {
    let full = data("full.xml").into_bytes();
    let mut rng = Rng(42);
    let (mut ok, mut rejected) = (0, 0);
    for _ in 0..3000 {
        let mut bytes = full.clone();
        for _ in 0..1 + rng.below(4) {
            let at = rng.below(bytes.len() as u64) as usize;
            match rng.below(3) {
                0 => bytes[at] = b"<>\"'&=/ 0-.x;#"[rng.below(14) as usize],
                1 => {
                    bytes.remove(at);
                }
                _ => bytes.insert(at, b"<>\"&/"[rng.below(5) as usize]),
            }
        }
        match ModelDescription::from_bytes(&bytes) {
            Ok(md) => {
                ok += 1;
                let _ = md.validate();
                let _ = md.to_xml();
            }
            Err(e) => {
                rejected += 1;
                assert!(e.line >= 1 && e.offset <= bytes.len(), "{e}");
            }
        }
    }
    assert!(
        rejected > 1000,
        "most corruptions must be caught: {rejected} rejected, {ok} parsed"
    );
}
