//! hobbywing_v5 wire format (work in progress).
