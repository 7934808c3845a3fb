//! Placeholder: the scheduler crate is being written (issue 3).
