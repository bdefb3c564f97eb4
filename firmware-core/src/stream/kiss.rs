//! kiss streaming framer (work in progress).
