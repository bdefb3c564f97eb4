//! vesc wire format (work in progress).
