//! The pull-parser machinery shared by the FMI 2.0 and FMI 3.0 readers: quick-xml events
//! turned into elements with normalized, unescaped attributes, typed attribute access with
//! errors that carry line, column, element and attribute, and the sections whose structure
//! both versions share (`UnitDefinitions`, `LogCategories`, `DefaultExperiment`).
//!
//! Conventions: unknown attributes are ignored (vendor extensions); elements the schema does
//! not allow are errors; children may come in any order, but the singletons at most once.
//!
//! # Limits
//! Hostile or broken files are refused before they cost unbounded time or memory:
//! a document larger than [`MAX_DESCRIPTION_BYTES`] (64 MiB), more than [`MAX_VARIABLES`]
//! (1 000 000) variables, elements nested deeper than [`MAX_DEPTH`] (64 levels,
//! annotations included) and attribute values longer than [`MAX_ATTRIBUTE_BYTES`] (1 MiB)
//! are errors naming the limit (the largest FMUs known have about 10^5 variables and
//! descriptions of a few MiB; the schema itself nests 5 levels).

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use serde::de::value::{Error as ValueError, StrDeserializer};
use serde::de::DeserializeOwned;

use crate::error::{ParseError, ParseErrorKind};
use crate::model::{BaseUnit, Category, DefaultExperiment, DisplayUnit, UnitDefinition};
use crate::xml::text::*;

/// Largest `modelDescription.xml` read (bytes).
pub(crate) const MAX_DESCRIPTION_BYTES: usize = 64 << 20;
/// Most `ScalarVariable` elements read.
pub(crate) const MAX_VARIABLES: usize = 1_000_000;
/// Deepest element nesting read (the root is level 1).
pub(crate) const MAX_DEPTH: usize = 64;
/// Longest attribute value read (bytes, as written).
pub(crate) const MAX_ATTRIBUTE_BYTES: usize = 1 << 20;

/// How one version's reader differs in the shared machinery.
pub(crate) struct Dialect {
    /// The start tag counted (before anything is built) against [`MAX_VARIABLES`], if any.
    pub(crate) variable_tag: Option<&'static str>,
    /// Whether an `<Annotations>` child is skipped wherever it appears (FMI 3.0 allows one
    /// in most elements); when false, each reader decides where annotations may appear.
    pub(crate) annotations_anywhere: bool,
}

/// Reads a complete document whose root element is read by `root`.
pub(crate) fn document<'a, T>(
    source: &'a str,
    dialect: Dialect,
    root: impl FnOnce(&mut Parser<'a>, Element<'a>, bool) -> Result<T, ParseError>,
) -> Result<T, ParseError> {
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
    if let Some(tag) = dialect.variable_tag {
        if let Some((offset, _)) = source.match_indices(tag).nth(MAX_VARIABLES) {
            let kind = ParseErrorKind::Xml(format!(
                "more than {MAX_VARIABLES} {} elements, this reader's limit",
                tag.trim_start_matches('<')
            ));
            return Err(ParseError::at(source, offset, kind).in_element("ModelVariables"));
        }
    }
    let source = source.strip_prefix('\u{FEFF}').unwrap_or(source);
    let mut p = Parser::new(source, dialect.annotations_anywhere);
    let mut root = Some(root);
    let mut model = None;
    loop {
        match p.next("document")? {
            Node::Start(e) | Node::Empty(e) if model.is_some() => {
                return Err(p.error(
                    e.offset,
                    ParseErrorKind::UnexpectedElement { found: e.name },
                ));
            }
            Node::Start(e) | Node::Empty(e) if e.name != "fmiModelDescription" => {
                return Err(e.error(ParseErrorKind::WrongRoot {
                    found: e.name.clone(),
                }));
            }
            Node::Start(e) => model = Some((root.take().expect("one root"))(&mut p, e, false)?),
            Node::Empty(e) => model = Some((root.take().expect("one root"))(&mut p, e, true)?),
            Node::End(offset) => {
                return Err(p.error(offset, ParseErrorKind::Xml("unmatched end tag".into())))
            }
            Node::Eof => break,
        }
    }
    model.ok_or_else(|| p.error(source.len(), ParseErrorKind::EmptyDocument))
}

/// The `fmiVersion` attribute of the root element, reading nothing after the root's start
/// tag. The root must be `fmiModelDescription`.
pub(crate) fn root_version(source: &str) -> Result<String, ParseError> {
    let source = source.strip_prefix('\u{FEFF}').unwrap_or(source);
    let mut p = Parser::new(source, false);
    match p.next("document")? {
        Node::Start(e) | Node::Empty(e) => {
            if e.name != "fmiModelDescription" {
                return Err(e.error(ParseErrorKind::WrongRoot {
                    found: e.name.clone(),
                }));
            }
            e.req_string("fmiVersion")
        }
        Node::End(offset) => Err(p.error(offset, ParseErrorKind::Xml("unmatched end tag".into()))),
        Node::Eof => Err(p.error(source.len(), ParseErrorKind::EmptyDocument)),
    }
}

/// An element's name, position and (normalized, unescaped) attributes.
pub(crate) struct Element<'a> {
    /// The whole document (for line and column of errors).
    pub(crate) src: &'a str,
    /// The element name as written.
    pub(crate) name: String,
    /// Byte offset of the start tag.
    pub(crate) offset: usize,
    /// The attributes in document order.
    pub(crate) attrs: Vec<(String, String)>,
}

pub(crate) enum Node<'a> {
    Start(Element<'a>),
    Empty(Element<'a>),
    End(usize),
    Eof,
}

/// Deserializes an attribute value into one of the FMI enumerations (serde's camelCase
/// variant names are exactly the FMI spellings).
pub(crate) fn enum_value<T: DeserializeOwned>(s: &str) -> Option<T> {
    T::deserialize(StrDeserializer::<ValueError>::new(s)).ok()
}

impl<'a> Element<'a> {
    pub(crate) fn error(&self, kind: ParseErrorKind) -> ParseError {
        ParseError::at(self.src, self.offset, kind).in_element(&self.name)
    }

    pub(crate) fn get(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    pub(crate) fn opt_string(&self, key: &str) -> Option<String> {
        self.get(key).map(str::to_string)
    }

    pub(crate) fn req_string(&self, key: &str) -> Result<String, ParseError> {
        self.opt_string(key).ok_or_else(|| {
            self.error(ParseErrorKind::MissingAttribute)
                .in_attribute(key)
        })
    }

    pub(crate) fn typed<T>(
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

    pub(crate) fn opt_f64(&self, key: &str) -> Result<Option<f64>, ParseError> {
        self.typed(key, "a real number (xs:double)", parse_double)
    }

    pub(crate) fn opt_i32(&self, key: &str) -> Result<Option<i32>, ParseError> {
        self.typed(key, "a 32-bit integer (xs:int)", parse_i32)
    }

    pub(crate) fn opt_u32(&self, key: &str) -> Result<Option<u32>, ParseError> {
        self.typed(
            key,
            "a non-negative 32-bit integer (xs:unsignedInt)",
            parse_u32,
        )
    }

    pub(crate) fn req_u32(&self, key: &str) -> Result<u32, ParseError> {
        self.opt_u32(key)?.ok_or_else(|| {
            self.error(ParseErrorKind::MissingAttribute)
                .in_attribute(key)
        })
    }

    pub(crate) fn opt_bool(&self, key: &str) -> Result<Option<bool>, ParseError> {
        self.typed(key, "a boolean (true, false, 1 or 0)", parse_bool)
    }

    pub(crate) fn flag(&self, key: &str) -> Result<bool, ParseError> {
        Ok(self.opt_bool(key)?.unwrap_or(false))
    }

    pub(crate) fn opt_enum<T: DeserializeOwned>(
        &self,
        key: &str,
        expected: &'static str,
    ) -> Result<Option<T>, ParseError> {
        self.typed(key, expected, |v| enum_value(v.trim()))
    }
}

pub(crate) struct Parser<'a> {
    src: &'a str,
    reader: Reader<&'a [u8]>,
    /// Nesting level of the element whose children are being read (root = 1).
    depth: usize,
    /// Skip `<Annotations>` children wherever they appear ([`Dialect::annotations_anywhere`]).
    annotations_anywhere: bool,
}

impl<'a> Parser<'a> {
    fn new(src: &'a str, annotations_anywhere: bool) -> Self {
        Parser {
            src,
            reader: Reader::from_str(src),
            depth: 0,
            annotations_anywhere,
        }
    }

    pub(crate) fn error(&self, offset: usize, kind: ParseErrorKind) -> ParseError {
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
    pub(crate) fn children(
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
                Node::Start(e) if self.annotations_anywhere && e.name == "Annotations" => {
                    self.skip(&e, false)?
                }
                Node::Empty(e) if self.annotations_anywhere && e.name == "Annotations" => {}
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
    pub(crate) fn leaf(&mut self, e: &Element<'a>, empty: bool) -> Result<(), ParseError> {
        self.children(e, empty, |_, c, _| Err(unexpected(c)))
    }

    /// Skips an element and everything in it (any content, nested at most to [`MAX_DEPTH`]).
    pub(crate) fn skip(&mut self, e: &Element<'a>, empty: bool) -> Result<(), ParseError> {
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

    /// Calls `child` for every child element of the root `e`, refusing a second element of
    /// one name and requiring `ModelVariables` and `ModelStructure`.
    pub(crate) fn root_children(
        &mut self,
        e: &Element<'a>,
        empty: bool,
        mut child: impl FnMut(&mut Self, Element<'a>, bool) -> Result<(), ParseError>,
    ) -> Result<(), ParseError> {
        let mut seen: Vec<String> = Vec::new();
        self.children(e, empty, |p, c, empty| {
            if seen.contains(&c.name) {
                return Err(c.error(ParseErrorKind::DuplicateElement {
                    child: c.name.clone(),
                }));
            }
            seen.push(c.name.clone());
            child(p, c, empty)
        })?;
        for required in ["ModelVariables", "ModelStructure"] {
            if !seen.iter().any(|s| s == required) {
                return Err(e.error(ParseErrorKind::MissingElement { child: required }));
            }
        }
        Ok(())
    }

    /// `UnitDefinitions` (the same in FMI 2.0 section 2.2.2 and FMI 3.0 section 2.4.2).
    pub(crate) fn unit_definitions(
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

    /// `LogCategories` (FMI 2.0 section 2.2.4, FMI 3.0 section 2.4.4).
    pub(crate) fn log_categories(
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

    /// `DefaultExperiment` (FMI 2.0 section 2.2.5, FMI 3.0 section 2.4.5).
    pub(crate) fn default_experiment(
        &mut self,
        c: &Element<'a>,
        empty: bool,
    ) -> Result<DefaultExperiment, ParseError> {
        let d = DefaultExperiment {
            start_time: c.opt_f64("startTime")?,
            stop_time: c.opt_f64("stopTime")?,
            tolerance: c.opt_f64("tolerance")?,
            step_size: c.opt_f64("stepSize")?,
        };
        self.leaf(c, empty)?;
        Ok(d)
    }
}

/// The error for an element the schema does not allow where it is.
pub(crate) fn unexpected(e: Element<'_>) -> ParseError {
    let found = e.name.clone();
    ParseError::at(e.src, e.offset, ParseErrorKind::UnexpectedElement { found })
}
