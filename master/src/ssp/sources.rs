//! The `source` attributes of an SSD that name files (SSP 1.0 sections 5.3.4 and 5.3.6):
//! which elements carry them, their values, and where each value lies in the text, so that
//! a value can be rewritten with every other byte of the document kept.

use super::xml::{line_of, local};
use super::SspError;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;

/// What a `source` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// An FMU, the `source` of a component.
    Fmu,
    /// A parameter file (`.ssv`), the `source` of a parameter binding.
    ParameterSet,
}

impl FileKind {
    /// "FMU" or "parameter file".
    pub fn describe(self) -> &'static str {
        match self {
            FileKind::Fmu => "FMU",
            FileKind::ParameterSet => "parameter file",
        }
    }
}

/// One `source` attribute the master reads, as written in the SSD.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Reference {
    /// FMU (a component) or parameter file (a binding).
    pub(crate) kind: FileKind,
    /// Whose source, for errors: "component `aero`".
    pub(crate) owner: String,
    /// The component (or system) name, for `PackedFile::used_by`.
    pub(crate) user: String,
    /// The value, unescaped.
    pub(crate) value: String,
    /// The bytes of the value as written (escaped) in the SSD text.
    pub(crate) span: Range<usize>,
    /// 1-based line of the element.
    pub(crate) line: usize,
}

/// The `source` attributes of `System/Elements/Component` and of the `ParameterBinding`s of
/// the system and of its components, in document order: the elements [`super::load_ssd`] reads
/// files from. Any other `source` (in an annotation, say) is not a reference.
pub(crate) fn references(text: &str, file: &Path) -> Result<Vec<Reference>, SspError> {
    let xml_error = |offset: usize, why: String| SspError::Xml {
        file: file.into(),
        line: line_of(text, offset),
        why,
    };
    let mut reader = Reader::from_str(text);
    let mut path: Vec<String> = Vec::new();
    let (mut system, mut component) = (String::new(), String::new());
    let mut out = Vec::new();
    loop {
        let at = reader.buffer_position() as usize;
        let ev = reader
            .read_event()
            .map_err(|e| xml_error(reader.buffer_position() as usize, e.to_string()))?;
        let (e, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                path.pop();
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        path.push(local(e.name().as_ref()));
        let name = || attribute(e, "name").map(|(v, _)| v).unwrap_or_default();
        let here: Vec<&str> = path.iter().map(String::as_str).collect();
        let found = match here.strip_prefix(&["SystemStructureDescription", "System"][..]) {
            Some([]) => {
                system = name();
                None
            }
            Some(["Elements", "Component"]) => {
                component = name();
                let owner = format!("component `{component}`");
                Some((FileKind::Fmu, owner, &component))
            }
            Some(["Elements", "Component", "ParameterBindings", "ParameterBinding"]) => {
                let owner = format!("parameter binding of component `{component}`");
                Some((FileKind::ParameterSet, owner, &component))
            }
            Some(["ParameterBindings", "ParameterBinding"]) => {
                let owner = format!("parameter binding of system `{system}`");
                Some((FileKind::ParameterSet, owner, &system))
            }
            _ => None,
        };
        if let Some((kind, owner, user)) = found {
            if let Some((value, raw)) = attribute(e, "source") {
                let span = span_in(text, raw).ok_or_else(|| {
                    xml_error(at, "the source attribute is not a slice of the text".into())
                })?;
                out.push(Reference {
                    kind,
                    owner,
                    user: user.clone(),
                    value,
                    span,
                    line: line_of(text, at),
                });
            }
        }
        if empty {
            path.pop();
        }
    }
    Ok(out)
}

/// The attribute of local name `name`: its unescaped value and its bytes as written.
fn attribute<'e>(e: &'e BytesStart<'_>, name: &str) -> Option<(String, &'e [u8])> {
    e.attributes().flatten().find_map(|a| {
        if local(a.key.as_ref()) != name {
            return None;
        }
        let value = a.unescape_value().ok()?.into_owned();
        match a.value {
            Cow::Borrowed(raw) => Some((value, raw)),
            Cow::Owned(_) => None,
        }
    })
}

/// Where `raw`, a slice of `text`, lies in it.
fn span_in(text: &str, raw: &[u8]) -> Option<Range<usize>> {
    let start = (raw.as_ptr() as usize).checked_sub(text.as_ptr() as usize)?;
    let span = start..start + raw.len();
    (text.as_bytes().get(span.clone())? == raw).then_some(span)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SSD: &str = r#"<?xml version="1.0"?>
<ssd:SystemStructureDescription xmlns:ssd="x" version="1.0" name="n">
  <ssd:System name="top">
    <ssd:Elements>
      <ssd:Component name="a" type="application/x-fmu-sharedlibrary"
          source="../fmus/one.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding source="p&amp;q.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source='two.fmu'/>
    </ssd:Elements>
    <ssd:ParameterBindings><ssd:ParameterBinding source="sys.ssv"/></ssd:ParameterBindings>
  </ssd:System>
  <ssd:DefaultExperiment><ssd:Annotations><ssc:Annotation type="t">
    <x:Thing source="not-a-reference.txt"/>
  </ssc:Annotation></ssd:Annotations></ssd:DefaultExperiment>
</ssd:SystemStructureDescription>"#;

    #[test]
    fn only_the_sources_the_master_reads_are_references() {
        let refs = references(SSD, Path::new("x.ssd")).unwrap();
        let got: Vec<_> = refs
            .iter()
            .map(|r| (r.kind, r.user.as_str(), r.value.as_str(), r.line))
            .collect();
        assert_eq!(
            got,
            [
                (FileKind::Fmu, "a", "../fmus/one.fmu", 5),
                (FileKind::ParameterSet, "a", "p&q.ssv", 7),
                (FileKind::Fmu, "b", "two.fmu", 9),
                (FileKind::ParameterSet, "top", "sys.ssv", 11),
            ]
        );
        // The spans are the values as written (escaped), whatever the quotes.
        assert_eq!(&SSD[refs[1].span.clone()], "p&amp;q.ssv");
        assert_eq!(&SSD[refs[2].span.clone()], "two.fmu");
        assert_eq!(
            refs[0].owner, "component `a`",
            "errors name the element's owner"
        );
        assert_eq!(refs[3].owner, "parameter binding of system `top`");
    }
}
