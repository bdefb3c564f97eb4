//! hobbywing_v4 streaming framer (work in progress).
