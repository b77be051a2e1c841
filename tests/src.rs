//! Workspace-level integration and golden tests live in `tests/tests/`.
