//! hobbywing_v5 streaming framer (work in progress).
