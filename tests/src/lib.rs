//! End-to-end tests across the reform crates; the tests themselves are in `tests/tests/`.
