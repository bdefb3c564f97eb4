//! xrotor wire format (work in progress).
