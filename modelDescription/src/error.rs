//! Typed errors of reading a model description.

/// A model description that could not be read: where (line, column, byte offset, element,
/// attribute) and what went wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}, column {column}{}: {kind}", context(.element, .attribute))]
pub struct ParseError {
    /// 1-based line of the offending markup.
    pub line: usize,
    /// 1-based column (in characters) of the offending markup.
    pub column: usize,
    /// Byte offset of the offending markup in the input.
    pub offset: usize,
    /// The element being read, when known (e.g. "ScalarVariable").
    pub element: Option<String>,
    /// The attribute being read, when the error is about one (e.g. "causality").
    pub attribute: Option<String>,
    /// What went wrong.
    pub kind: ParseErrorKind,
}

/// What went wrong while reading a model description.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParseErrorKind {
    /// The input is not well-formed XML (message from quick-xml).
    #[error("malformed XML: {0}")]
    Xml(String),
    /// The input is not UTF-8 (FMI 2.0 requires UTF-8).
    #[error("not UTF-8: {0}")]
    Encoding(String),
    /// The document has no root element.
    #[error("the document has no root element")]
    EmptyDocument,
    /// The root element is not `fmiModelDescription`.
    #[error("root element is <{found}>, expected <fmiModelDescription>")]
    WrongRoot {
        /// The root element found.
        found: String,
    },
    /// A required attribute is missing.
    #[error("required attribute is missing")]
    MissingAttribute,
    /// An attribute value is not of the expected type or not one of the allowed values.
    #[error("invalid value {value:?}: expected {expected}")]
    InvalidValue {
        /// The value as written.
        value: String,
        /// What the standard allows there.
        expected: &'static str,
    },
    /// An element the standard does not allow at this place.
    #[error("unexpected element <{found}>")]
    UnexpectedElement {
        /// Name of the element found there, as written.
        found: String,
    },
    /// A required child element is missing.
    #[error("required child element <{child}> is missing")]
    MissingElement {
        /// Name of the required child, e.g. `ModelVariables` ([`ParseError::element`] names the
        /// parent).
        child: &'static str,
    },
    /// A child element that may appear at most once appears again.
    #[error("element <{child}> appears more than once")]
    DuplicateElement {
        /// Name of the child that appears again; the error's position is its second start tag.
        child: String,
    },
    /// Character data where the standard allows only elements.
    #[error("unexpected text {text:?}")]
    UnexpectedText {
        /// The text (shortened).
        text: String,
    },
    /// The element's attributes break a rule of the schema that no single attribute does,
    /// e.g. a `<Dimension>` with both `start` and `valueReference` (the message says which).
    #[error("{0}")]
    Constraint(String),
    /// The input ended before the element was closed.
    #[error("the document ends before the element is closed")]
    UnexpectedEof,
}

fn context(element: &Option<String>, attribute: &Option<String>) -> String {
    match (element, attribute) {
        (Some(e), Some(a)) => format!(", <{e}> attribute `{a}`"),
        (Some(e), None) => format!(", <{e}>"),
        (None, Some(a)) => format!(", attribute `{a}`"),
        (None, None) => String::new(),
    }
}

/// `bytes` as UTF-8 text, or an encoding error at the first invalid byte.
pub(crate) fn utf8(bytes: &[u8]) -> Result<&str, ParseError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let valid = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
        ParseError::at(valid, valid.len(), ParseErrorKind::Encoding(e.to_string()))
    })
}

impl ParseError {
    /// An error at byte `offset` of `source`, with line and column computed from it.
    pub(crate) fn at(source: &str, offset: usize, kind: ParseErrorKind) -> Self {
        let offset = offset.min(source.len());
        let mut start = offset;
        while !source.is_char_boundary(start) {
            start -= 1;
        }
        let before = &source[..start];
        let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |p| p + 1);
        let column = before[line_start..].chars().count() + 1;
        ParseError {
            line,
            column,
            offset,
            element: None,
            attribute: None,
            kind,
        }
    }

    /// The same error, naming the element.
    pub(crate) fn in_element(mut self, element: &str) -> Self {
        self.element = Some(element.to_string());
        self
    }

    /// The same error, naming the attribute.
    pub(crate) fn in_attribute(mut self, attribute: &str) -> Self {
        self.attribute = Some(attribute.to_string());
        self
    }
}
