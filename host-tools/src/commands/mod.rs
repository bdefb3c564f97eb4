//! One module per subcommand (mcap CLI style). Each has `Args` (clap) and `run`.
pub mod aero;
pub mod calib;
pub mod calib_rig;
pub mod decode;
pub mod hydro;
pub mod ingest;
pub mod ports;
pub mod replay;
pub mod stability;
pub mod validate;
