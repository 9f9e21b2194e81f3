//! Hexadecimal text of bytes: how the master carries an FMI 3.0 Binary value as one of its
//! four value kinds (a String; docs/design.md section 7.1, the table of [`crate::fmi3::view`])
//! and how `master inspect` prints a Binary start.

/// Lowercase hexadecimal text of `bytes`.
pub fn hex(bytes: &[u8]) -> String {
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// The bytes of hexadecimal text (either case, even length, optional `0x` prefix).
pub fn unhex(text: &str) -> Result<Vec<u8>, String> {
    let t = text.trim();
    let t = t.strip_prefix("0x").unwrap_or(t);
    if !t.len().is_multiple_of(2) || !t.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(format!(
            "{text:?} is not hexadecimal text with two digits per byte"
        ));
    }
    (0..t.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&t[i..i + 2], 16).map_err(|e| e.to_string()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_round_trips_and_refuses_odd_text() {
        assert_eq!(hex(&[0, 15, 255]), "000fff");
        assert_eq!(unhex("000FfF").unwrap(), vec![0, 15, 255]);
        assert_eq!(unhex("0x01").unwrap(), vec![1]);
        assert!(unhex("abc").is_err());
        assert!(unhex("zz").is_err());
    }
}
