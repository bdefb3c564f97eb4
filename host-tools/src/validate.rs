//! validate (work in progress).
