//! The mutation engine of the fuzz targets (`fuzz_ssp.rs` and `fuzz_zip.rs` here, as the
//! module `crate::fuzz_mutations`, and
//! `modelDescription/tests/integration/fuzz_model_description.rs`, which includes this file
//! with `#[path]`): proptest strategies for byte-level damage (bit flips, byte overwrites,
//! truncation, deleted and duplicated ranges, invalid UTF-8) and markup-level damage
//! (deleted and duplicated elements, huge numbers, deep nesting, hostile tokens) applied
//! to a valid seed file. All runs use a fixed seed and a fixed number of cases, so a CI run
//! is bounded and a failure reproduces. Its own test (filter `fuzz_mutations::`) checks the
//! engine itself.

#![allow(dead_code)]

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Cases per fuzz target (a few seconds each in release).
pub const CASES: u32 = 2000;

/// A test runner with a fixed seed (`seed` names the target) and [`CASES`] cases, no
/// failure-persistence file, bounded shrinking.
pub fn runner(seed: u8) -> TestRunner {
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// Text that hostile files put into markup.
pub const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "</",
    "\"",
    "'",
    "=",
    "&",
    "&amp;",
    "&#0;",
    "&#xFFFFFFFF;",
    "&#x110000;",
    "&undefined;",
    "<![CDATA[x]]>",
    "<!-- c -->",
    "<?pi x?>",
    "<!DOCTYPE d [<!ENTITY e \"eeeeeeee\">]>",
    "&e;",
    "\u{0}",
    "\u{FEFF}",
    "\r\n",
    " xmlns:x=\"urn:x\"",
    " name=\"\"",
    " valueReference=\"4294967296\"",
    " valueReference=\"-1\"",
    " start=\"NaN\"",
    " start=\"inf\"",
    " causality=\"output\"",
    " variability=\"constant\"",
    "<Real/>",
    "<Integer start=\"1\"/>",
    "<ScalarVariable name=\"dup\" valueReference=\"1\"><Real/></ScalarVariable>",
    "<ssd:Component name=\"c\" source=\"../../etc/passwd\"/>",
    "<ssd:Connection startElement=\"a\" startConnector=\"b\" endElement=\"a\" endConnector=\"b\"/>",
    " source=\"file:///etc/passwd\"",
    " source=\"/abs.fmu\"",
    "é",
    "\u{10FFFF}",
];

/// Numbers no sane reader should choke on.
pub const HUGE_NUMBERS: &[&str] = &[
    "99999999999999999999999999999999999999999999999999",
    "-99999999999999999999999999",
    "1e400",
    "-1e400",
    "1e-400",
    "4294967296",
    "18446744073709551616",
    "-2147483649",
    "0x10",
    "1_000",
    "+-1",
    "NaN",
    "-inf",
    "1.7976931348623157e308",
];

/// One change to a file.
#[derive(Clone, Debug)]
pub enum Mutation {
    /// Flip bit `bit` of the byte at `at` (positions are taken modulo the length).
    FlipBit {
        /// Byte position, taken modulo the length.
        at: usize,
        /// Bit index in the byte, 0 (least significant) to 7.
        bit: u8,
    },
    /// Overwrite the byte at `at`.
    SetByte {
        /// Byte position, taken modulo the length.
        at: usize,
        /// The value written there.
        byte: u8,
    },
    /// Cut the file at `at`.
    Truncate {
        /// New length, taken modulo (length + 1).
        at: usize,
    },
    /// Delete `len` bytes from `at`.
    Delete {
        /// Start, taken modulo (length + 1).
        at: usize,
        /// Number of bytes, cut at the end of the file.
        len: usize,
    },
    /// Copy `len` bytes from `at` to `to`.
    Duplicate {
        /// Start of the copied range, taken modulo (length + 1).
        at: usize,
        /// Length of the copied range, cut at the end of the file.
        len: usize,
        /// Insertion point, taken modulo (length + 1).
        to: usize,
    },
    /// Insert bytes that are not UTF-8.
    InvalidUtf8 {
        /// Insertion point, taken modulo (length + 1).
        at: usize,
        /// Which of the five ill-formed sequences (modulo 5): a lone 0xFF, an overlong
        /// NUL, a UTF-16 surrogate, a truncated sequence, a code point above U+10FFFF.
        which: u8,
    },
    /// Delete the `which`-th element (start tag to its end tag).
    DeleteElement {
        /// Element index in start-tag order, taken modulo the number of elements.
        which: usize,
    },
    /// Repeat the `which`-th element in place.
    DuplicateElement {
        /// Element index in start-tag order, taken modulo the number of elements.
        which: usize,
        /// Number of extra copies.
        times: u8,
    },
    /// Put a hostile token at `at`.
    Token {
        /// Insertion point, taken modulo (length + 1).
        at: usize,
        /// Index into [`TOKENS`].
        which: usize,
    },
    /// Replace the `which`-th attribute value with a huge or odd number.
    HugeNumber {
        /// Attribute-value index in file order, taken modulo the number of values.
        which: usize,
        /// Index into [`HUGE_NUMBERS`].
        number: usize,
    },
    /// Insert `depth` nested elements at `at`.
    DeepNesting {
        /// Insertion point, taken modulo (length + 1).
        at: usize,
        /// Nesting depth (`<d>` repeated, then as many `</d>`).
        depth: usize,
    },
    /// Replace the `which`-th attribute value by `len` copies of `x`.
    LongValue {
        /// Attribute-value index in file order, taken modulo the number of values.
        which: usize,
        /// Length of the new value [bytes].
        len: usize,
    },
}

/// Byte-level mutations only (for binary files such as zip archives).
pub fn byte_mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::FlipBit { at, bit }),
        (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::SetByte { at, byte }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        (any::<usize>(), 1usize..64).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), 1usize..256, any::<usize>())
            .prop_map(|(at, len, to)| Mutation::Duplicate { at, len, to }),
    ]
}

/// Byte- and markup-level mutations (for XML files).
pub fn xml_mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => byte_mutation(),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, which)| Mutation::InvalidUtf8 { at, which }),
        2 => any::<usize>().prop_map(|which| Mutation::DeleteElement { which }),
        2 => (any::<usize>(), 1u8..4).prop_map(|(which, times)| Mutation::DuplicateElement { which, times }),
        3 => (any::<usize>(), 0..TOKENS.len()).prop_map(|(at, which)| Mutation::Token { at, which }),
        2 => (any::<usize>(), 0..HUGE_NUMBERS.len()).prop_map(|(which, number)| Mutation::HugeNumber { which, number }),
        1 => (any::<usize>(), prop_oneof![60usize..70, 1000usize..20000]).prop_map(|(at, depth)| Mutation::DeepNesting { at, depth }),
        1 => (any::<usize>(), prop_oneof![1usize..100, 100_000usize..300_000]).prop_map(|(which, len)| Mutation::LongValue { which, len }),
    ]
}

fn pos(at: usize, len: usize) -> usize {
    at % (len + 1)
}

/// Byte ranges `(start, end)` of the elements of `b`, in order of their start tags (one
/// pass with a stack of open tags; unmatched tags are left out).
fn elements(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut open: Vec<(&[u8], usize)> = Vec::new();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let closing = b[i + 1] == b'/';
        let name_start = if closing { i + 2 } else { i + 1 };
        if name_start >= b.len() || !b[name_start].is_ascii_alphabetic() {
            i += 1;
            continue;
        }
        let name_end = (name_start..b.len())
            .find(|&k| !(b[k].is_ascii_alphanumeric() || b[k] == b':' || b[k] == b'_'))
            .unwrap_or(b.len());
        let Some(gt) = (name_end..b.len()).find(|&k| b[k] == b'>') else {
            break;
        };
        let name = &b[name_start..name_end];
        if closing {
            if let Some(k) = open.iter().rposition(|(n, _)| *n == name) {
                let (_, s) = open[k];
                open.truncate(k);
                out.push((s, gt + 1));
            }
        } else if b[gt - 1] == b'/' {
            out.push((i, gt + 1));
        } else {
            open.push((name, i));
        }
        i = gt + 1;
    }
    out.sort();
    out
}

/// Byte ranges of attribute values (inside the quotes).
fn attribute_values(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b'=' && b[i + 1] == b'"' {
            if let Some(end) = (i + 2..b.len()).find(|&k| b[k] == b'"') {
                out.push((i + 2, end));
                i = end;
            }
        }
        i += 1;
    }
    out
}

/// Applies `m` to `b`.
pub fn apply(b: &mut Vec<u8>, m: &Mutation) {
    let n = b.len();
    match *m {
        Mutation::FlipBit { at, bit } if n > 0 => b[at % n] ^= 1 << bit,
        Mutation::SetByte { at, byte } if n > 0 => b[at % n] = byte,
        Mutation::Truncate { at } => b.truncate(pos(at, n)),
        Mutation::Delete { at, len } => {
            let s = pos(at, n);
            b.drain(s..(s + len).min(n));
        }
        Mutation::Duplicate { at, len, to } => {
            let s = pos(at, n);
            let piece = b[s..(s + len).min(n)].to_vec();
            let t = pos(to, n);
            b.splice(t..t, piece);
        }
        Mutation::InvalidUtf8 { at, which } => {
            let bad: &[u8] = match which % 5 {
                0 => &[0xFF],
                1 => &[0xC0, 0x80],
                2 => &[0xED, 0xA0, 0x80],
                3 => &[0xE2, 0x82],
                _ => &[0xF4, 0x90, 0x80, 0x80],
            };
            let t = pos(at, n);
            b.splice(t..t, bad.iter().copied());
        }
        Mutation::DeleteElement { which } => {
            let e = elements(b);
            if !e.is_empty() {
                let (s, t) = e[which % e.len()];
                b.drain(s..t);
            }
        }
        Mutation::DuplicateElement { which, times } => {
            let e = elements(b);
            if !e.is_empty() {
                let (s, t) = e[which % e.len()];
                let piece = b[s..t].to_vec();
                for _ in 0..times {
                    b.splice(t..t, piece.iter().copied());
                }
            }
        }
        Mutation::Token { at, which } => {
            let t = pos(at, n);
            b.splice(t..t, TOKENS[which].bytes());
        }
        Mutation::HugeNumber { which, number } => {
            let a = attribute_values(b);
            if !a.is_empty() {
                let (s, t) = a[which % a.len()];
                b.splice(s..t, HUGE_NUMBERS[number].bytes());
            }
        }
        Mutation::DeepNesting { at, depth } => {
            let t = pos(at, n);
            let mut piece = b"<d>".repeat(depth);
            piece.extend(b"</d>".repeat(depth));
            b.splice(t..t, piece);
        }
        Mutation::LongValue { which, len } => {
            let a = attribute_values(b);
            if !a.is_empty() {
                let (s, t) = a[which % a.len()];
                b.splice(s..t, std::iter::repeat_n(b'x', len));
            }
        }
        _ => {}
    }
}

/// `seed` with every mutation of `ms` applied in order.
pub fn mutate(seed: &[u8], ms: &[Mutation]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for m in ms {
        apply(&mut b, m);
    }
    b
}

/// Every file of `tests/fuzz/corpus/<kind>/` (sorted by name), with its name.
pub fn corpus(kind: &str) -> Vec<(String, Vec<u8>)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fuzz/corpus")
        .join(kind);
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("corpus folder {}: {e}", dir.display()))
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn mutations_are_deterministic_and_change_the_input() {
    let seed = br#"<a x="1"><b y="2"/><c>  </c></a>"#;
    assert_eq!(elements(seed), vec![(0, seed.len()), (9, 19), (19, 28)]);
    assert_eq!(attribute_values(seed), vec![(6, 7), (15, 16)]);
    let strategy = proptest::collection::vec(xml_mutation(), 1..6);
    let draw = |s: u8| {
        let mut r = runner(s);
        (0..50)
            .map(|_| mutate(seed, &strategy.new_tree(&mut r).unwrap().current()))
            .collect::<Vec<_>>()
    };
    let (a, b) = (draw(1), draw(1));
    assert_eq!(a, b, "same seed, same cases");
    assert!(a.iter().filter(|m| m.as_slice() != seed).count() > 40);
    let deep = mutate(seed, &[Mutation::DeepNesting { at: 0, depth: 100 }]);
    assert!(deep.starts_with(&b"<d>".repeat(100)));
}
