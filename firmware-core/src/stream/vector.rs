//! vector streaming framer (work in progress).
