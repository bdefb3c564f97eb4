//! fdr streaming framer (work in progress).
