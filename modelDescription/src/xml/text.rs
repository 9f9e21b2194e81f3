//! Lexical forms of attribute values: XML Schema `xs:double`, `xs:int`, `xs:unsignedInt`,
//! `xs:boolean` (W3C XML Schema 1.0 Part 2, section 3.2), and attribute escaping
//! (XML 1.0, sections 2.4 and 3.3.3).

/// The whitespace XML Schema collapses around a value (space, tab, CR, LF).
fn trim_xml(s: &str) -> &str {
    s.trim_matches(|c| matches!(c, ' ' | '\t' | '\r' | '\n'))
}

/// Parses an `xs:double`: decimal or scientific notation, or `INF`, `-INF`, `NaN`.
/// Rust-only spellings (`inf`, `infinity`, `nan`, `1_0`) are rejected.
pub(crate) fn parse_double(s: &str) -> Option<f64> {
    let s = trim_xml(s);
    match s {
        "INF" | "+INF" => return Some(f64::INFINITY),
        "-INF" => return Some(f64::NEG_INFINITY),
        "NaN" => return Some(f64::NAN),
        _ => {}
    }
    let lexical = !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !lexical {
        return None;
    }
    s.parse::<f64>().ok()
}

/// Writes an `xs:double` that reads back to the same bits (shortest round-trip decimal
/// form, as Rust's `{:?}`), with `INF`, `-INF` and `NaN` for the non-finite values.
pub fn format_double(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { "INF" } else { "-INF" }.to_string()
    } else {
        format!("{x:?}")
    }
}

/// Parses an `xs:int`.
pub(crate) fn parse_i32(s: &str) -> Option<i32> {
    trim_xml(s).parse().ok()
}

/// Parses an `xs:unsignedInt`.
pub(crate) fn parse_u32(s: &str) -> Option<u32> {
    trim_xml(s).parse().ok()
}

/// Parses an `xs:boolean`: `true`, `false`, `1`, `0`.
pub(crate) fn parse_bool(s: &str) -> Option<bool> {
    match trim_xml(s) {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// Parses a whitespace-separated list of `xs:unsignedInt` (the `dependencies` attribute).
pub(crate) fn parse_u32_list(s: &str) -> Option<Vec<u32>> {
    s.split_ascii_whitespace().map(parse_u32).collect()
}

/// Parses an `xs:hexBinary`: an even number of hexadecimal digits, two per byte.
pub(crate) fn parse_hex(s: &str) -> Option<Vec<u8>> {
    let s = trim_xml(s).as_bytes();
    if !s.len().is_multiple_of(2) {
        return None;
    }
    s.chunks(2)
        .map(|pair| {
            let digit = |b: u8| (b as char).to_digit(16);
            Some((digit(pair[0])? * 16 + digit(pair[1])?) as u8)
        })
        .collect()
}

/// Parses an XML Schema integer (`xs:byte` to `xs:unsignedLong`) into `i128`, which holds
/// every value of all of them; the caller checks the range.
pub(crate) fn parse_integer(s: &str) -> Option<i128> {
    let s = trim_xml(s);
    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

/// Whether `c` may appear in an XML 1.0 document (XML 1.0 section 2.2, production `Char`).
fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..='\u{10FFFF}')
}

/// Appends `value` escaped for a double-quoted attribute: `& < > "` as entity references
/// and tab, CR, LF as character references, so that attribute-value normalization
/// (XML 1.0 section 3.3.3) gives the same string back. Characters XML 1.0 cannot carry at
/// all (most C0 controls) are written as U+FFFD.
pub(crate) fn escape_attribute_into(out: &mut String, value: &str) {
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if is_xml_char(c) => out.push(c),
            _ => out.push('\u{FFFD}'),
        }
    }
}

/// Attribute-value normalization of a raw (still escaped) value: each literal tab, CR, LF
/// or CR LF becomes one space (XML 1.0 sections 2.11 and 3.3.3). Character references are
/// expanded afterwards, so `&#10;` survives as a newline.
pub(crate) fn normalize_attribute(raw: &str) -> std::borrow::Cow<'_, str> {
    if !raw.contains(['\t', '\n', '\r']) {
        return std::borrow::Cow::Borrowed(raw);
    }
    let mut out = String::with_capacity(raw.len());
    let mut chars = raw.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\r' => {
                if chars.peek() == Some(&'\n') {
                    chars.next();
                }
                out.push(' ');
            }
            '\t' | '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    std::borrow::Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doubles_follow_xs_double() {
        assert_eq!(parse_double(" 1e-3 "), Some(1e-3));
        assert_eq!(parse_double("+.5"), Some(0.5));
        assert_eq!(parse_double("1."), Some(1.0));
        assert_eq!(parse_double("-INF"), Some(f64::NEG_INFINITY));
        assert!(parse_double("NaN").is_some_and(f64::is_nan));
        for bad in [
            "", "inf", "nan", "infinity", "1,5", "0x10", "1_0", "abc", ".",
        ] {
            assert_eq!(parse_double(bad), None, "{bad:?} must be rejected");
        }
    }

    #[test]
    fn doubles_round_trip_bit_exactly() {
        for x in [
            0.1,
            -0.0,
            1e-320,
            f64::MAX,
            f64::MIN_POSITIVE,
            1.0 / 3.0,
            6.02214076e23,
            -9.81,
        ] {
            let back = parse_double(&format_double(x)).unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x:?}");
        }
    }

    #[test]
    fn booleans_and_lists() {
        assert_eq!(parse_bool("1"), Some(true));
        assert_eq!(parse_bool("false"), Some(false));
        assert_eq!(parse_bool("True"), None);
        assert_eq!(parse_u32_list(" 1  2\n3 "), Some(vec![1, 2, 3]));
        assert_eq!(parse_u32_list(""), Some(vec![]));
        assert_eq!(parse_u32_list("1 -2"), None);
    }

    #[test]
    fn hex_and_integers() {
        assert_eq!(parse_hex("00fFa1"), Some(vec![0, 255, 161]));
        assert_eq!(parse_hex(""), Some(vec![]));
        assert_eq!(parse_hex("abc"), None);
        assert_eq!(parse_hex("0g"), None);
        assert_eq!(
            parse_integer("+18446744073709551615"),
            Some(u64::MAX as i128)
        );
        assert_eq!(
            parse_integer("-9223372036854775808"),
            Some(i64::MIN as i128)
        );
        for bad in ["", "+", "1.0", "1e3", "0x1", " - 1"] {
            assert_eq!(parse_integer(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn escaping_and_normalization() {
        let mut s = String::new();
        escape_attribute_into(&mut s, "a<b & \"c\"\n\u{1}");
        assert_eq!(s, "a&lt;b &amp; &quot;c&quot;&#10;\u{FFFD}");
        assert_eq!(normalize_attribute("a\r\nb\tc"), "a b c");
    }
}
