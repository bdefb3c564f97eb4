//! dshot wire format (work in progress).
