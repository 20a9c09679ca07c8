//! Workspace-level integration tests that cross crate boundaries live in `tests/tests/`.
#![deny(missing_docs)]
