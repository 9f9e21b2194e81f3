//! An indenting XML writer into a `String`: two-space indentation, attributes escaped
//! (XML 1.0 section 3.3.3), reals in their shortest round-trip form. Used for the FMI 2.0
//! `modelDescription.xml` here and by exporters that write other FMI versions' descriptions.

use crate::model::UnitDefinition;
use crate::variable::{Causality, Initial, Variability};
use crate::xml::text::escape_attribute_into;
pub use crate::xml::text::format_double;

/// An indenting XML writer into a `String` (infallible).
pub struct Writer {
    out: String,
    depth: usize,
}

impl Writer {
    /// A writer holding the XML declaration, with room for about `capacity` bytes.
    pub fn new(capacity: usize) -> Self {
        let mut out = String::with_capacity(capacity);
        out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        Writer { out, depth: 0 }
    }

    /// The text written so far.
    pub fn finish(self) -> String {
        self.out
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    /// Begins a start tag `<name`; finish it with [`Tag::empty`] or [`Tag::start`].
    pub fn open(&mut self, name: &'static str) -> Tag<'_> {
        self.indent();
        self.out.push('<');
        self.out.push_str(name);
        Tag { w: self }
    }

    /// Writes the end tag `</name>` of the element opened last.
    pub fn close(&mut self, name: &str) {
        self.depth = self.depth.saturating_sub(1);
        self.indent();
        self.out.push_str("</");
        self.out.push_str(name);
        self.out.push_str(">\n");
    }

    /// A comment; `text` must not contain "--" (only used with generated text).
    pub fn comment(&mut self, text: &str) {
        self.indent();
        self.out.push_str("<!-- ");
        self.out.push_str(text);
        self.out.push_str(" -->\n");
    }
}

/// A start tag being written.
pub struct Tag<'w> {
    w: &'w mut Writer,
}

impl<'w> Tag<'w> {
    /// The writer, for the children of an element whose start tag was ended by [`Tag::start`].
    pub fn writer(self) -> &'w mut Writer {
        self.w
    }

    /// Writes the attribute `key="value"`, escaped.
    pub fn str(&mut self, key: &str, value: &str) -> &mut Self {
        let out = &mut self.w.out;
        out.push(' ');
        out.push_str(key);
        out.push_str("=\"");
        escape_attribute_into(out, value);
        out.push('"');
        self
    }

    /// Writes the attribute when `value` is set.
    pub fn opt_str(&mut self, key: &str, value: &Option<String>) -> &mut Self {
        if let Some(v) = value {
            self.str(key, v);
        }
        self
    }

    /// Writes a real attribute in its shortest round-trip form (`INF`, `-INF`, `NaN`).
    pub fn f64(&mut self, key: &str, value: f64) -> &mut Self {
        self.str(key, &format_double(value))
    }

    /// Writes a real attribute when `value` is set.
    pub fn opt_f64(&mut self, key: &str, value: Option<f64>) -> &mut Self {
        if let Some(v) = value {
            self.f64(key, v);
        }
        self
    }

    /// Writes an integer attribute.
    pub fn i32(&mut self, key: &str, value: i32) -> &mut Self {
        self.str(key, &value.to_string())
    }

    /// Writes an integer attribute when `value` is set.
    pub fn opt_i32(&mut self, key: &str, value: Option<i32>) -> &mut Self {
        if let Some(v) = value {
            self.i32(key, v);
        }
        self
    }

    /// Writes an unsigned integer attribute.
    pub fn u32(&mut self, key: &str, value: u32) -> &mut Self {
        self.str(key, &value.to_string())
    }

    /// Writes an unsigned integer attribute when `value` is set.
    pub fn opt_u32(&mut self, key: &str, value: Option<u32>) -> &mut Self {
        if let Some(v) = value {
            self.u32(key, v);
        }
        self
    }

    /// Writes a boolean attribute (`true` or `false`).
    pub fn bool(&mut self, key: &str, value: bool) -> &mut Self {
        self.str(key, if value { "true" } else { "false" })
    }

    /// A boolean attribute whose default is false: written only when true.
    pub fn flag(&mut self, key: &str, value: bool) -> &mut Self {
        if value {
            self.bool(key, true);
        }
        self
    }

    /// Ends the tag as an empty element `<name .../>`.
    pub fn empty(&mut self) {
        self.w.out.push_str("/>\n");
    }

    /// Ends the start tag `<name ...>`; children follow, then [`Writer::close`].
    pub fn start(&mut self) {
        self.w.out.push_str(">\n");
        self.w.depth += 1;
    }
}

/// Writes one `<Unit>` of `<UnitDefinitions>` with its `<BaseUnit>` and `<DisplayUnit>`s
/// (the same element in FMI 2.0.2 section 2.2.2 and FMI 3.0 section 2.4.3).
pub fn write_unit_definition(w: &mut Writer, unit: &UnitDefinition) {
    let mut t = w.open("Unit");
    t.str("name", &unit.name);
    if unit.base_unit.is_none() && unit.display_units.is_empty() {
        t.empty();
        return;
    }
    t.start();
    if let Some(b) = &unit.base_unit {
        let mut t = w.open("BaseUnit");
        for (k, v) in [
            ("kg", b.kg),
            ("m", b.m),
            ("s", b.s),
            ("A", b.a),
            ("K", b.k),
            ("mol", b.mol),
            ("cd", b.cd),
            ("rad", b.rad),
        ] {
            if v != 0 {
                t.i32(k, v);
            }
        }
        if b.factor != 1.0 {
            t.f64("factor", b.factor);
        }
        if b.offset != 0.0 {
            t.f64("offset", b.offset);
        }
        t.empty();
    }
    for d in &unit.display_units {
        let mut t = w.open("DisplayUnit");
        t.str("name", &d.name);
        if d.factor != 1.0 {
            t.f64("factor", d.factor);
        }
        if d.offset != 0.0 {
            t.f64("offset", d.offset);
        }
        t.empty();
    }
    w.close("Unit");
}

/// The FMI spelling of a causality (the same words in FMI 2.0 and 3.0).
pub fn causality_str(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// The FMI spelling of a variability (the same words in FMI 2.0 and 3.0).
pub fn variability_str(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The FMI spelling of an initial (the same words in FMI 2.0 and 3.0).
pub fn initial_str(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}
