//! xrotor streaming framer (work in progress).
