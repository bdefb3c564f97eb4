//! vector wire format (work in progress).
