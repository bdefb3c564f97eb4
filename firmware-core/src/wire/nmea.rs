//! nmea wire format (work in progress).
