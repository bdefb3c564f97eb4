//! input (work in progress).
