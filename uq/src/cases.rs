//! The studies of the repository's cases, read from the case folders so there is one
//! source for each (docs/design.md, "Architecture"): the paper's study on the paper case,
//! `examples/lpc_gust/paper/study.toml`, and the same study on the baseline case,
//! `examples/lpc_gust/study.toml`. [`crate::study::Study::paper`] and
//! [`crate::study::Study::baseline`] parse these; `gust-uq example-study` prints them.

/// `examples/lpc_gust/paper/study.toml`: the paper's study (its sections 2.3 and 3) on the
/// paper case.
pub const PAPER_STUDY: &str = include_str!("../../examples/lpc_gust/paper/study.toml");

/// `examples/lpc_gust/study.toml`: the same study on this project's baseline case.
pub const BASELINE_STUDY: &str = include_str!("../../examples/lpc_gust/study.toml");
