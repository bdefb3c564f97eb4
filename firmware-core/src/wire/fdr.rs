//! fdr wire format (work in progress).
