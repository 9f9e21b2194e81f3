//! Reading `modelDescription.xml` with quick-xml's pull parser, one pass, linear in the
//! input. Element and attribute names are those of the FMI 2.0 schema
//! (`fmi2ModelDescription.xsd` and the files it includes).
//!
//! Conventions: unknown attributes are ignored (vendor extensions); elements the schema does
//! not allow are errors; `VendorAnnotations` and `ScalarVariable/Annotations` are skipped;
//! children may come in any order, but the singletons at most once.
//!
//! # Limits
//! Hostile or broken files are refused before they cost unbounded time or memory:
//! a document larger than [`MAX_DESCRIPTION_BYTES`] (64 MiB), more than [`MAX_VARIABLES`]
//! (1 000 000) `ScalarVariable`s, elements nested deeper than [`MAX_DEPTH`] (64 levels,
//! annotations included) and attribute values longer than [`MAX_ATTRIBUTE_BYTES`] (1 MiB)
//! are errors naming the limit (the largest FMUs known have about 10^5 variables and
//! descriptions of a few MiB; the schema itself nests 5 levels).

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use serde::de::value::{Error as ValueError, StrDeserializer};
use serde::de::DeserializeOwned;

use crate::error::{ParseError, ParseErrorKind};
use crate::model::*;
use crate::structure::{DependencyKind, ModelStructure, Unknown};
use crate::variable::*;
use crate::xml::text::*;

/// Largest `modelDescription.xml` read (bytes).
pub(crate) const MAX_DESCRIPTION_BYTES: usize = 64 << 20;
/// Most `ScalarVariable` elements read.
pub(crate) const MAX_VARIABLES: usize = 1_000_000;
/// Deepest element nesting read (the root is level 1).
pub(crate) const MAX_DEPTH: usize = 64;
/// Longest attribute value read (bytes, as written).
pub(crate) const MAX_ATTRIBUTE_BYTES: usize = 1 << 20;

/// Reads a complete model description.
pub(crate) fn read(source: &str) -> Result<ModelDescription, ParseError> {
    if source.len() > MAX_DESCRIPTION_BYTES {
        let kind = ParseErrorKind::Xml(format!(
            "the document has {} bytes, more than the limit of {} bytes (64 MiB) this reader accepts",
            source.len(),
            MAX_DESCRIPTION_BYTES
        ));
        return Err(ParseError::at("", 0, kind));
    }
    // Count the variables before building any: a cheap upper bound (tags in comments count
    // too), so a description with too many is refused in one linear scan.
    if let Some((offset, _)) = source.match_indices("<ScalarVariable").nth(MAX_VARIABLES) {
        let kind = ParseErrorKind::Xml(format!(
            "more than {MAX_VARIABLES} ScalarVariable elements, this reader's limit"
        ));
        return Err(ParseError::at(source, offset, kind).in_element("ModelVariables"));
    }
    let source = source.strip_prefix('\u{FEFF}').unwrap_or(source);
    let mut p = Parser {
        src: source,
        reader: Reader::from_str(source),
        depth: 0,
    };
    let mut model = None;
    loop {
        match p.next("document")? {
            Node::Start(e) | Node::Empty(e) if model.is_some() => {
                return Err(p.error(
                    e.offset,
                    ParseErrorKind::UnexpectedElement { found: e.name },
                ));
            }
            Node::Start(e) => model = Some(p.root(e, false)?),
            Node::Empty(e) => model = Some(p.root(e, true)?),
            Node::End(offset) => {
                return Err(p.error(offset, ParseErrorKind::Xml("unmatched end tag".into())))
            }
            Node::Eof => break,
        }
    }
    model.ok_or_else(|| p.error(source.len(), ParseErrorKind::EmptyDocument))
}

/// An element's name, position and (normalized, unescaped) attributes.
struct Element<'a> {
    src: &'a str,
    name: String,
    offset: usize,
    attrs: Vec<(String, String)>,
}

enum Node<'a> {
    Start(Element<'a>),
    Empty(Element<'a>),
    End(usize),
    Eof,
}

/// Deserializes an attribute value into one of the FMI enumerations (serde's camelCase
/// variant names are exactly the FMI spellings).
fn enum_value<T: DeserializeOwned>(s: &str) -> Option<T> {
    T::deserialize(StrDeserializer::<ValueError>::new(s)).ok()
}

impl<'a> Element<'a> {
    fn error(&self, kind: ParseErrorKind) -> ParseError {
        ParseError::at(self.src, self.offset, kind).in_element(&self.name)
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn opt_string(&self, key: &str) -> Option<String> {
        self.get(key).map(str::to_string)
    }

    fn req_string(&self, key: &str) -> Result<String, ParseError> {
        self.opt_string(key).ok_or_else(|| {
            self.error(ParseErrorKind::MissingAttribute)
                .in_attribute(key)
        })
    }

    fn typed<T>(
        &self,
        key: &str,
        expected: &'static str,
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<Option<T>, ParseError> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => parse(v).map(Some).ok_or_else(|| {
                self.error(ParseErrorKind::InvalidValue {
                    value: v.to_string(),
                    expected,
                })
                .in_attribute(key)
            }),
        }
    }

    fn opt_f64(&self, key: &str) -> Result<Option<f64>, ParseError> {
        self.typed(key, "a real number (xs:double)", parse_double)
    }

    fn opt_i32(&self, key: &str) -> Result<Option<i32>, ParseError> {
        self.typed(key, "a 32-bit integer (xs:int)", parse_i32)
    }

    fn opt_u32(&self, key: &str) -> Result<Option<u32>, ParseError> {
        self.typed(
            key,
            "a non-negative 32-bit integer (xs:unsignedInt)",
            parse_u32,
        )
    }

    fn req_u32(&self, key: &str) -> Result<u32, ParseError> {
        self.opt_u32(key)?.ok_or_else(|| {
            self.error(ParseErrorKind::MissingAttribute)
                .in_attribute(key)
        })
    }

    fn opt_bool(&self, key: &str) -> Result<Option<bool>, ParseError> {
        self.typed(key, "a boolean (true, false, 1 or 0)", parse_bool)
    }

    fn flag(&self, key: &str) -> Result<bool, ParseError> {
        Ok(self.opt_bool(key)?.unwrap_or(false))
    }

    fn opt_enum<T: DeserializeOwned>(
        &self,
        key: &str,
        expected: &'static str,
    ) -> Result<Option<T>, ParseError> {
        self.typed(key, expected, |v| enum_value(v.trim()))
    }
}

struct Parser<'a> {
    src: &'a str,
    reader: Reader<&'a [u8]>,
    /// Nesting level of the element whose children are being read (root = 1).
    depth: usize,
}

impl<'a> Parser<'a> {
    fn error(&self, offset: usize, kind: ParseErrorKind) -> ParseError {
        ParseError::at(self.src, offset, kind)
    }

    fn xml_error(&self, e: quick_xml::Error, parent: &str) -> ParseError {
        let offset = self.reader.error_position() as usize;
        let kind = match e {
            quick_xml::Error::Encoding(e) => ParseErrorKind::Encoding(e.to_string()),
            quick_xml::Error::IllFormed(quick_xml::errors::IllFormedError::MissingEndTag(_)) => {
                ParseErrorKind::UnexpectedEof
            }
            e => ParseErrorKind::Xml(e.to_string()),
        };
        self.error(offset, kind).in_element(parent)
    }

    fn element(&self, e: &BytesStart<'_>, offset: usize) -> Result<Element<'a>, ParseError> {
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let mut attrs = Vec::new();
        for attr in e.attributes() {
            let attr = attr.map_err(|err| {
                self.error(offset, ParseErrorKind::Xml(err.to_string()))
                    .in_element(&name)
            })?;
            let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
            if attr.value.len() > MAX_ATTRIBUTE_BYTES {
                let shown: String = String::from_utf8_lossy(&attr.value[..64]).into_owned();
                let kind = ParseErrorKind::InvalidValue {
                    value: format!("{shown}... ({} bytes)", attr.value.len()),
                    expected: "at most 1 MiB (1048576 bytes), this reader's limit",
                };
                return Err(self
                    .error(offset, kind)
                    .in_element(&name)
                    .in_attribute(&key));
            }
            let raw = std::str::from_utf8(&attr.value).map_err(|err| {
                self.error(offset, ParseErrorKind::Encoding(err.to_string()))
                    .in_element(&name)
                    .in_attribute(&key)
            })?;
            let value = quick_xml::escape::unescape(&normalize_attribute(raw))
                .map_err(|err| {
                    self.error(offset, ParseErrorKind::Xml(err.to_string()))
                        .in_element(&name)
                        .in_attribute(&key)
                })?
                .into_owned();
            attrs.push((key, value));
        }
        Ok(Element {
            src: self.src,
            name,
            offset,
            attrs,
        })
    }

    /// The next element start, element end or end of input, skipping declarations,
    /// comments, processing instructions and whitespace; other text is an error.
    fn next(&mut self, parent: &str) -> Result<Node<'a>, ParseError> {
        loop {
            let offset = self.reader.buffer_position() as usize;
            let event = self
                .reader
                .read_event()
                .map_err(|e| self.xml_error(e, parent))?;
            match event {
                Event::Start(e) => return Ok(Node::Start(self.element(&e, offset)?)),
                Event::Empty(e) => return Ok(Node::Empty(self.element(&e, offset)?)),
                Event::End(_) => return Ok(Node::End(offset)),
                Event::Eof => return Ok(Node::Eof),
                Event::Text(t) if t.iter().all(u8::is_ascii_whitespace) => {}
                Event::Text(t) => {
                    let text: String = String::from_utf8_lossy(&t)
                        .trim()
                        .chars()
                        .take(40)
                        .collect();
                    return Err(self
                        .error(offset, ParseErrorKind::UnexpectedText { text })
                        .in_element(parent));
                }
                Event::CData(_) | Event::GeneralRef(_) => {
                    let text: String = self.src[offset..].chars().take(40).collect();
                    return Err(self
                        .error(offset, ParseErrorKind::UnexpectedText { text })
                        .in_element(parent));
                }
                Event::Decl(_) | Event::Comment(_) | Event::PI(_) | Event::DocType(_) => {}
            }
        }
    }

    /// Calls `child` for every child element of `parent` until its end tag.
    fn children(
        &mut self,
        parent: &Element<'a>,
        empty: bool,
        mut child: impl FnMut(&mut Self, Element<'a>, bool) -> Result<(), ParseError>,
    ) -> Result<(), ParseError> {
        if empty {
            return Ok(());
        }
        self.depth += 1;
        loop {
            let node = self.next(&parent.name)?;
            if matches!(node, Node::Start(_) | Node::Empty(_)) && self.depth >= MAX_DEPTH {
                return Err(self.too_deep(&node, &parent.name));
            }
            match node {
                Node::Start(e) => child(self, e, false)?,
                Node::Empty(e) => child(self, e, true)?,
                Node::End(_) => {
                    self.depth -= 1;
                    return Ok(());
                }
                Node::Eof => return Err(parent.error(ParseErrorKind::UnexpectedEof)),
            }
        }
    }

    fn too_deep(&self, node: &Node<'a>, parent: &str) -> ParseError {
        let offset = match node {
            Node::Start(e) | Node::Empty(e) => e.offset,
            Node::End(o) => *o,
            Node::Eof => self.src.len(),
        };
        self.error(
            offset,
            ParseErrorKind::Xml(format!(
                "elements nested deeper than {MAX_DEPTH} levels, this reader's limit"
            )),
        )
        .in_element(parent)
    }

    /// An element that may have no children.
    fn leaf(&mut self, e: &Element<'a>, empty: bool) -> Result<(), ParseError> {
        self.children(e, empty, |_, c, _| Err(unexpected(c)))
    }

    /// Skips an element and everything in it (any content, nested at most to [`MAX_DEPTH`]).
    fn skip(&mut self, e: &Element<'a>, empty: bool) -> Result<(), ParseError> {
        if empty {
            return Ok(());
        }
        // `e` is a child of the element at `self.depth`.
        let base = self.depth + 1;
        let mut depth = base;
        loop {
            let offset = self.reader.buffer_position() as usize;
            match self
                .reader
                .read_event()
                .map_err(|err| self.xml_error(err, &e.name))?
            {
                Event::Start(_) => {
                    depth += 1;
                    if depth > MAX_DEPTH {
                        return Err(self.too_deep(&Node::End(offset), &e.name));
                    }
                }
                Event::End(_) => {
                    if depth == base {
                        return Ok(());
                    }
                    depth -= 1;
                }
                Event::Eof => return Err(e.error(ParseErrorKind::UnexpectedEof)),
                _ => {}
            }
        }
    }

    fn root(&mut self, e: Element<'a>, empty: bool) -> Result<ModelDescription, ParseError> {
        if e.name != "fmiModelDescription" {
            return Err(e.error(ParseErrorKind::WrongRoot {
                found: e.name.clone(),
            }));
        }
        let mut md = ModelDescription {
            fmi_version: e.req_string("fmiVersion")?,
            model_name: e.req_string("modelName")?,
            guid: e.req_string("guid")?,
            description: e.opt_string("description"),
            author: e.opt_string("author"),
            version: e.opt_string("version"),
            copyright: e.opt_string("copyright"),
            license: e.opt_string("license"),
            generation_tool: e.opt_string("generationTool"),
            generation_date_and_time: e.opt_string("generationDateAndTime"),
            variable_naming_convention: e
                .opt_enum("variableNamingConvention", "\"flat\" or \"structured\"")?,
            number_of_event_indicators: e.opt_u32("numberOfEventIndicators")?,
            ..ModelDescription::default()
        };
        let mut seen: Vec<String> = Vec::new();
        let (mut has_variables, mut has_structure) = (false, false);
        self.children(&e, empty, |p, c, empty| {
            if seen.contains(&c.name) {
                return Err(c.error(ParseErrorKind::DuplicateElement {
                    child: c.name.clone(),
                }));
            }
            seen.push(c.name.clone());
            match c.name.as_str() {
                "ModelExchange" => md.model_exchange = Some(p.model_exchange(&c, empty)?),
                "CoSimulation" => md.co_simulation = Some(p.co_simulation(&c, empty)?),
                "UnitDefinitions" => md.unit_definitions = p.unit_definitions(&c, empty)?,
                "TypeDefinitions" => md.type_definitions = p.type_definitions(&c, empty)?,
                "LogCategories" => md.log_categories = p.log_categories(&c, empty)?,
                "DefaultExperiment" => {
                    md.default_experiment = Some(DefaultExperiment {
                        start_time: c.opt_f64("startTime")?,
                        stop_time: c.opt_f64("stopTime")?,
                        tolerance: c.opt_f64("tolerance")?,
                        step_size: c.opt_f64("stepSize")?,
                    });
                    p.leaf(&c, empty)?;
                }
                "VendorAnnotations" => p.skip(&c, empty)?,
                "ModelVariables" => {
                    md.model_variables = p.model_variables(&c, empty)?;
                    has_variables = true;
                }
                "ModelStructure" => {
                    md.model_structure = p.model_structure(&c, empty)?;
                    has_structure = true;
                }
                _ => return Err(unexpected(c)),
            }
            Ok(())
        })?;
        if !has_variables {
            return Err(e.error(ParseErrorKind::MissingElement {
                child: "ModelVariables",
            }));
        }
        if !has_structure {
            return Err(e.error(ParseErrorKind::MissingElement {
                child: "ModelStructure",
            }));
        }
        Ok(md)
    }

    fn source_files(
        &mut self,
        e: &Element<'a>,
        empty: bool,
        files: &mut Vec<String>,
    ) -> Result<(), ParseError> {
        let mut seen = false;
        self.children(e, empty, |p, c, empty| {
            if c.name != "SourceFiles" {
                return Err(unexpected(c));
            }
            if std::mem::replace(&mut seen, true) {
                return Err(c.error(ParseErrorKind::DuplicateElement {
                    child: c.name.clone(),
                }));
            }
            p.children(&c, empty, |p, f, empty| {
                if f.name != "File" {
                    return Err(unexpected(f));
                }
                files.push(f.req_string("name")?);
                p.leaf(&f, empty)
            })
        })
    }

    fn co_simulation(&mut self, e: &Element<'a>, empty: bool) -> Result<CoSimulation, ParseError> {
        let mut cs = CoSimulation {
            model_identifier: e.req_string("modelIdentifier")?,
            needs_execution_tool: e.flag("needsExecutionTool")?,
            can_handle_variable_communication_step_size: e
                .flag("canHandleVariableCommunicationStepSize")?,
            can_interpolate_inputs: e.flag("canInterpolateInputs")?,
            max_output_derivative_order: e.opt_u32("maxOutputDerivativeOrder")?.unwrap_or(0),
            can_run_asynchronuously: e.flag("canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: e
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: e
                .flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: e.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: e.flag("canSerializeFMUstate")?,
            provides_directional_derivative: e.flag("providesDirectionalDerivative")?,
            source_files: Vec::new(),
        };
        self.source_files(e, empty, &mut cs.source_files)?;
        Ok(cs)
    }

    fn model_exchange(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<ModelExchange, ParseError> {
        let mut me = ModelExchange {
            model_identifier: e.req_string("modelIdentifier")?,
            needs_execution_tool: e.flag("needsExecutionTool")?,
            completed_integrator_step_not_needed: e.flag("completedIntegratorStepNotNeeded")?,
            can_be_instantiated_only_once_per_process: e
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: e
                .flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: e.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: e.flag("canSerializeFMUstate")?,
            provides_directional_derivative: e.flag("providesDirectionalDerivative")?,
            source_files: Vec::new(),
        };
        self.source_files(e, empty, &mut me.source_files)?;
        Ok(me)
    }

    fn unit_definitions(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<UnitDefinition>, ParseError> {
        let mut units = Vec::new();
        self.children(e, empty, |p, u, empty| {
            if u.name != "Unit" {
                return Err(unexpected(u));
            }
            let mut unit = UnitDefinition {
                name: u.req_string("name")?,
                base_unit: None,
                display_units: Vec::new(),
            };
            p.children(&u, empty, |p, c, empty| {
                match c.name.as_str() {
                    "BaseUnit" if unit.base_unit.is_some() => {
                        return Err(c.error(ParseErrorKind::DuplicateElement {
                            child: c.name.clone(),
                        }))
                    }
                    "BaseUnit" => {
                        let exp = |k: &str| c.opt_i32(k).map(|v| v.unwrap_or(0));
                        unit.base_unit = Some(BaseUnit {
                            kg: exp("kg")?,
                            m: exp("m")?,
                            s: exp("s")?,
                            a: exp("A")?,
                            k: exp("K")?,
                            mol: exp("mol")?,
                            cd: exp("cd")?,
                            rad: exp("rad")?,
                            factor: c.opt_f64("factor")?.unwrap_or(1.0),
                            offset: c.opt_f64("offset")?.unwrap_or(0.0),
                        });
                    }
                    "DisplayUnit" => unit.display_units.push(DisplayUnit {
                        name: c.req_string("name")?,
                        factor: c.opt_f64("factor")?.unwrap_or(1.0),
                        offset: c.opt_f64("offset")?.unwrap_or(0.0),
                    }),
                    _ => return Err(unexpected(c)),
                }
                p.leaf(&c, empty)
            })?;
            units.push(unit);
            Ok(())
        })?;
        Ok(units)
    }

    fn type_definitions(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<SimpleType>, ParseError> {
        let mut types = Vec::new();
        self.children(e, empty, |p, t, empty| {
            if t.name != "SimpleType" {
                return Err(unexpected(t));
            }
            let mut kind = None;
            p.children(&t, empty, |p, c, empty| {
                if kind.is_some() {
                    return Err(unexpected(c));
                }
                kind = Some(p.simple_type_kind(c, empty)?);
                Ok(())
            })?;
            let kind = kind.ok_or_else(|| {
                t.error(ParseErrorKind::MissingElement {
                    child: "Real|Integer|Boolean|String|Enumeration",
                })
            })?;
            types.push(SimpleType {
                name: t.req_string("name")?,
                description: t.opt_string("description"),
                kind,
            });
            Ok(())
        })?;
        Ok(types)
    }

    fn simple_type_kind(
        &mut self,
        c: Element<'a>,
        empty: bool,
    ) -> Result<SimpleTypeKind, ParseError> {
        let kind = match c.name.as_str() {
            "Real" => SimpleTypeKind::Real {
                quantity: c.opt_string("quantity"),
                unit: c.opt_string("unit"),
                display_unit: c.opt_string("displayUnit"),
                relative_quantity: c.flag("relativeQuantity")?,
                min: c.opt_f64("min")?,
                max: c.opt_f64("max")?,
                nominal: c.opt_f64("nominal")?,
                unbounded: c.flag("unbounded")?,
            },
            "Integer" => SimpleTypeKind::Integer {
                quantity: c.opt_string("quantity"),
                min: c.opt_i32("min")?,
                max: c.opt_i32("max")?,
            },
            "Boolean" => SimpleTypeKind::Boolean,
            "String" => SimpleTypeKind::String,
            "Enumeration" => {
                let mut items = Vec::new();
                self.children(&c, empty, |p, i, empty| {
                    if i.name != "Item" {
                        return Err(unexpected(i));
                    }
                    let value = i.opt_i32("value")?.ok_or_else(|| {
                        i.error(ParseErrorKind::MissingAttribute)
                            .in_attribute("value")
                    })?;
                    items.push(EnumItem {
                        name: i.req_string("name")?,
                        value,
                        description: i.opt_string("description"),
                    });
                    p.leaf(&i, empty)
                })?;
                if items.is_empty() {
                    return Err(c.error(ParseErrorKind::MissingElement { child: "Item" }));
                }
                return Ok(SimpleTypeKind::Enumeration {
                    quantity: c.opt_string("quantity"),
                    items,
                });
            }
            _ => return Err(unexpected(c)),
        };
        self.leaf(&c, empty)?;
        Ok(kind)
    }

    fn log_categories(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<Category>, ParseError> {
        let mut categories = Vec::new();
        self.children(e, empty, |p, c, empty| {
            if c.name != "Category" {
                return Err(unexpected(c));
            }
            categories.push(Category {
                name: c.req_string("name")?,
                description: c.opt_string("description"),
            });
            p.leaf(&c, empty)
        })?;
        Ok(categories)
    }

    fn model_variables(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<ScalarVariable>, ParseError> {
        let mut vars = Vec::new();
        self.children(e, empty, |p, v, empty| {
            if v.name != "ScalarVariable" {
                return Err(unexpected(v));
            }
            if vars.len() == MAX_VARIABLES {
                return Err(v.error(ParseErrorKind::Xml(format!(
                    "more than {MAX_VARIABLES} ScalarVariable elements, this reader's limit"
                ))));
            }
            vars.push(p.scalar_variable(v, empty)?);
            Ok(())
        })?;
        Ok(vars)
    }

    fn scalar_variable(
        &mut self,
        v: Element<'a>,
        empty: bool,
    ) -> Result<ScalarVariable, ParseError> {
        let name = v.req_string("name")?;
        // Errors inside the variable name it (built only on the error path).
        let named = |mut err: ParseError| {
            let context = format!("ScalarVariable name=\"{name}\"");
            err.element = Some(match err.element.take() {
                Some(e) if e != "ScalarVariable" => format!("{context}/{e}"),
                _ => context,
            });
            err
        };
        let value_reference = v.req_u32("valueReference").map_err(named)?;
        let causality = v
            .opt_enum(
                "causality",
                "parameter, calculatedParameter, input, output, local or independent",
            )
            .map_err(named)?
            .unwrap_or_default();
        let variability = v
            .opt_enum(
                "variability",
                "constant, fixed, tunable, discrete or continuous",
            )
            .map_err(named)?
            .unwrap_or_default();
        let initial = v
            .opt_enum("initial", "exact, approx or calculated")
            .map_err(named)?;
        let multiple_set = v
            .opt_bool("canHandleMultipleSetPerTimeInstant")
            .map_err(named)?;
        let mut kind = None;
        let mut annotations = false;
        self.children(&v, empty, |p, c, empty| {
            if c.name == "Annotations" && !annotations {
                annotations = true;
                return p.skip(&c, empty);
            }
            if kind.is_some() {
                return Err(unexpected(c));
            }
            kind = Some(p.variable_kind(c, empty)?);
            Ok(())
        })
        .map_err(named)?;
        let kind = kind.ok_or_else(|| {
            named(v.error(ParseErrorKind::MissingElement {
                child: "Real|Integer|Boolean|String|Enumeration",
            }))
        })?;
        Ok(ScalarVariable {
            name,
            value_reference,
            description: v.opt_string("description"),
            causality,
            variability,
            initial,
            can_handle_multiple_set_per_time_instant: multiple_set,
            kind,
        })
    }

    fn variable_kind(&mut self, c: Element<'a>, empty: bool) -> Result<VariableKind, ParseError> {
        let kind = match c.name.as_str() {
            "Real" => VariableKind::Real(RealAttributes {
                declared_type: c.opt_string("declaredType"),
                quantity: c.opt_string("quantity"),
                unit: c.opt_string("unit"),
                display_unit: c.opt_string("displayUnit"),
                relative_quantity: c.flag("relativeQuantity")?,
                min: c.opt_f64("min")?,
                max: c.opt_f64("max")?,
                nominal: c.opt_f64("nominal")?,
                unbounded: c.flag("unbounded")?,
                start: c.opt_f64("start")?,
                derivative: c.opt_u32("derivative")?,
                reinit: c.flag("reinit")?,
            }),
            "Integer" => VariableKind::Integer(IntegerAttributes {
                declared_type: c.opt_string("declaredType"),
                quantity: c.opt_string("quantity"),
                min: c.opt_i32("min")?,
                max: c.opt_i32("max")?,
                start: c.opt_i32("start")?,
            }),
            "Boolean" => VariableKind::Boolean {
                declared_type: c.opt_string("declaredType"),
                start: c.opt_bool("start")?,
            },
            "String" => VariableKind::String {
                declared_type: c.opt_string("declaredType"),
                start: c.opt_string("start"),
            },
            "Enumeration" => VariableKind::Enumeration(EnumerationAttributes {
                declared_type: c.req_string("declaredType")?,
                quantity: c.opt_string("quantity"),
                min: c.opt_i32("min")?,
                max: c.opt_i32("max")?,
                start: c.opt_i32("start")?,
            }),
            _ => return Err(unexpected(c)),
        };
        self.leaf(&c, empty)?;
        Ok(kind)
    }

    fn model_structure(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<ModelStructure, ParseError> {
        let mut ms = ModelStructure::default();
        let mut seen: Vec<String> = Vec::new();
        self.children(e, empty, |p, list, empty| {
            if seen.contains(&list.name) {
                return Err(list.error(ParseErrorKind::DuplicateElement {
                    child: list.name.clone(),
                }));
            }
            seen.push(list.name.clone());
            let target = match list.name.as_str() {
                "Outputs" => &mut ms.outputs,
                "Derivatives" => &mut ms.derivatives,
                "InitialUnknowns" => &mut ms.initial_unknowns,
                _ => return Err(unexpected(list)),
            };
            p.children(&list, empty, |p, u, empty| {
                if u.name != "Unknown" {
                    return Err(unexpected(u));
                }
                target.push(Unknown {
                    index: u.req_u32("index")?,
                    dependencies: u.typed(
                        "dependencies",
                        "a space-separated list of variable indices",
                        parse_u32_list,
                    )?,
                    dependencies_kind: u.typed(
                        "dependenciesKind",
                        "a space-separated list of dependent, constant, fixed, tunable, discrete",
                        |s| {
                            s.split_ascii_whitespace()
                                .map(enum_value::<DependencyKind>)
                                .collect()
                        },
                    )?,
                });
                p.leaf(&u, empty)
            })
        })?;
        Ok(ms)
    }
}

fn unexpected(e: Element<'_>) -> ParseError {
    let found = e.name.clone();
    ParseError::at(e.src, e.offset, ParseErrorKind::UnexpectedElement { found })
}
