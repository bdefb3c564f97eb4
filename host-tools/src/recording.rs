//! recording (work in progress).
