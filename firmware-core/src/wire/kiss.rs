//! kiss wire format (work in progress).
