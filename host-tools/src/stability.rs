//! stability (work in progress).
