//! A small element tree read with quick-xml, enough for SSP files: element local names
//! (namespace prefixes such as `ssd:` are dropped), attributes, children and the line of
//! each element for error messages.
//!
//! # Limits
//! Untrusted files are refused before they cost unbounded time or memory: a document of
//! more than [`MAX_DOCUMENT_BYTES`] (64 MiB), more than [`MAX_ELEMENTS`] (1 000 000)
//! elements, elements nested deeper than [`MAX_DEPTH`] (64 levels) or an attribute value
//! longer than [`MAX_ATTRIBUTE_BYTES`] (1 MiB) is an error naming the limit. (SSP files of
//! real systems are a few hundred KiB and nest about 10 levels.) The tree is dropped
//! recursively, so the depth limit also keeps that within the stack.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// Largest document read (bytes).
pub const MAX_DOCUMENT_BYTES: usize = 64 << 20;
/// Most elements read.
pub const MAX_ELEMENTS: usize = 1_000_000;
/// Deepest nesting read (the root is level 1).
pub const MAX_DEPTH: usize = 64;
/// Longest attribute value read (bytes, as written).
pub const MAX_ATTRIBUTE_BYTES: usize = 1 << 20;

/// An element of an SSP file with its attributes and children; [`parse`] returns the root.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Local name (`ssd:Component` -> `Component`).
    pub name: String,
    /// Attributes by local name, unescaped, in document order.
    pub attributes: Vec<(String, String)>,
    /// Child elements in document order (text content is not kept).
    pub children: Vec<Element>,
    /// 1-based line of the start tag.
    pub line: usize,
}

impl Element {
    /// The attribute called `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The first child called `name`.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// The children called `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// Every element below this one (depth first), this one included.
    pub fn descendants(&self) -> Vec<&Element> {
        let mut out = vec![self];
        let mut k = 0;
        while k < out.len() {
            let e = out[k];
            out.extend(e.children.iter());
            k += 1;
        }
        out
    }
}

/// A document that is not well-formed: where and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct XmlError {
    /// 1-based line.
    pub line: usize,
    /// What is wrong.
    pub why: String,
}

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    let offset = offset.min(text.len());
    text.as_bytes()[..offset]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The local part of a qualified name (`ssd:Component` -> `Component`).
pub(crate) fn local(name: &[u8]) -> String {
    let s = String::from_utf8_lossy(name);
    match s.rfind(':') {
        Some(i) => s[i + 1..].to_string(),
        None => s.into_owned(),
    }
}

/// Line numbers of increasing offsets in one pass (counting each newline once, so that
/// numbering every element stays linear in the document).
struct Lines<'t> {
    text: &'t [u8],
    offset: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        if offset < self.offset {
            return line_of(
                std::str::from_utf8(&self.text[..offset]).unwrap_or(""),
                offset,
            );
        }
        self.line += self.text[self.offset..offset]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.offset = offset;
        self.line
    }
}

fn element(e: &BytesStart<'_>, line: usize) -> Result<Element, XmlError> {
    let mut attributes = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| XmlError {
            line,
            why: format!("bad attribute: {err}"),
        })?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        if a.value.len() > MAX_ATTRIBUTE_BYTES {
            return Err(XmlError { line, why: format!("attribute `{key}` has {} bytes, more than the limit of {MAX_ATTRIBUTE_BYTES} bytes (1 MiB)", a.value.len()) });
        }
        if key == "xmlns" || key.starts_with("xmlns:") {
            continue;
        }
        let value = a
            .unescape_value()
            .map_err(|err| XmlError {
                line,
                why: format!("attribute `{key}`: {err}"),
            })?
            .into_owned();
        attributes.push((local(key.as_bytes()), value));
    }
    Ok(Element {
        name: local(e.name().as_ref()),
        attributes,
        children: Vec::new(),
        line,
    })
}

/// Parses `text` and returns its root element.
pub fn parse(text: &str) -> Result<Element, XmlError> {
    if text.len() > MAX_DOCUMENT_BYTES {
        return Err(XmlError { line: 1, why: format!("the document has {} bytes, more than the limit of {MAX_DOCUMENT_BYTES} bytes (64 MiB)", text.len()) });
    }
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let mut count = 0usize;
    let mut lines = Lines {
        text: text.as_bytes(),
        offset: 0,
        line: 1,
    };
    loop {
        // With trimmed text the next event starts at the first non-blank byte.
        let pos = (reader.buffer_position() as usize).min(text.len());
        let offset = pos
            + text.as_bytes()[pos..]
                .iter()
                .take_while(|b| b.is_ascii_whitespace())
                .count();
        let line = lines.at(offset);
        let ev = reader.read_event().map_err(|e| XmlError {
            line: line_of(text, reader.buffer_position() as usize),
            why: e.to_string(),
        })?;
        if let Event::Start(_) | Event::Empty(_) = ev {
            count += 1;
            if count > MAX_ELEMENTS {
                return Err(XmlError {
                    line,
                    why: format!("more than {MAX_ELEMENTS} elements, the limit of this reader"),
                });
            }
            if stack.len() >= MAX_DEPTH {
                return Err(XmlError {
                    line,
                    why: format!(
                        "elements nested deeper than {MAX_DEPTH} levels, the limit of this reader"
                    ),
                });
            }
        }
        match ev {
            Event::Start(e) => stack.push(element(&e, line)?),
            Event::Empty(e) => {
                let el = element(&e, line)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => {
                        return Err(XmlError {
                            line: el.line,
                            why: "more than one root element".into(),
                        })
                    }
                }
            }
            Event::End(_) => {
                let el = stack.pop().ok_or_else(|| XmlError {
                    line,
                    why: "closing tag without an opening one".into(),
                })?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => {
                        return Err(XmlError {
                            line: el.line,
                            why: "more than one root element".into(),
                        })
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(XmlError {
            line: open.line,
            why: format!("<{}> is never closed", open.name),
        });
    }
    root.ok_or(XmlError {
        line: 1,
        why: "the document has no root element".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_are_dropped_and_lines_kept() {
        let doc = "<?xml version=\"1.0\"?>\n<ssd:A xmlns:ssd=\"x\" ssd:b=\"1 &amp; 2\">\n  <ssd:C d=\"e\"/>\n</ssd:A>";
        let r = parse(doc).unwrap();
        assert_eq!(r.name, "A");
        assert_eq!(r.attr("b"), Some("1 & 2"));
        assert_eq!(r.children[0].name, "C");
        assert_eq!(r.children[0].line, 3);
    }

    #[test]
    fn malformed_documents_are_errors() {
        assert!(parse("<a><b></a>").is_err());
        assert!(parse("<a>").is_err());
        assert!(parse("").is_err());
    }
}
