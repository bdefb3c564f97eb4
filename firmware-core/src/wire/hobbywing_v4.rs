//! hobbywing_v4 wire format (work in progress).
