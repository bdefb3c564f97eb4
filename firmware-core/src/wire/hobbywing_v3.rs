//! hobbywing_v3 wire format (work in progress).
