//! nmea streaming framer (work in progress).
