//! End-to-end tests across the reform crates; the tests themselves are in `tests/tests/`.
//!
//! The module [`snippets`] holds every rust block of the README and of `docs/*.md` (collected by
//! `build.rs`), so that `cargo test --workspace` compiles and runs each of them as a doctest: a
//! snippet that no longer matches the API fails the tests.

#[doc = include_str!(concat!(env!("OUT_DIR"), "/snippets.md"))]
pub mod snippets {}
