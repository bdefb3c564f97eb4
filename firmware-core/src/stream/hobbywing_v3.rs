//! hobbywing_v3 streaming framer (work in progress).
