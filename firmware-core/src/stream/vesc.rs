//! vesc streaming framer (work in progress).
