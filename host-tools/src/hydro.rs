//! hydro (work in progress).
