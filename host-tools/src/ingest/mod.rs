//! Live ingest from serial ports on the bench (`wigbench ingest`, `wigbench ports`).
//!
//! * [`port`]: one reader thread per port. It timestamps every chunk on arrival, reports
//!   when a port disappears, and reopens it with exponential backoff, so an unplugged ESC
//!   lead costs a recorded gap, not the session.
//! * [`session`]: the loop that receives those chunks, records the raw bytes, decodes them
//!   and keeps the per-channel statistics of the live view.
//!
//! Time base: seconds since the start of the session, from a monotonic clock
//! ([`std::time::Instant`]). Bytes inside one chunk are spread back from the chunk's arrival
//! time at one byte time (10 bit times at the configured baud, 8N1) each, so the framers see
//! realistic inter-byte gaps.
//!
//! Errors never panic: a port that cannot be opened at start is an error naming the port; a
//! port lost later is a recorded gap.

pub mod port;
pub mod session;

/// A serial port found on this machine.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct PortInfo {
    /// Device path (`/dev/ttyUSB0`).
    pub name: String,
    /// `usb`, `pci`, `bluetooth` or `unknown`.
    pub kind: String,
    /// USB vendor id, when known.
    pub vid: Option<u16>,
    /// USB product id, when known.
    pub pid: Option<u16>,
    /// USB product string, when known.
    pub product: Option<String>,
}

impl PortInfo {
    /// One-line human description.
    pub fn description(&self) -> String {
        match (self.vid, self.pid) {
            (Some(v), Some(p)) => format!(
                "{} {v:04x}:{p:04x} {}",
                self.kind,
                self.product.as_deref().unwrap_or("")
            ),
            _ => self.kind.clone(),
        }
    }
}

/// List serial ports (sysfs scan on Linux; no libudev needed).
pub fn list_ports() -> Result<Vec<PortInfo>, serialport::Error> {
    let mut out: Vec<PortInfo> = serialport::available_ports()?
        .into_iter()
        .map(|p| {
            let (kind, vid, pid, product) = match p.port_type {
                serialport::SerialPortType::UsbPort(u) => {
                    ("usb", Some(u.vid), Some(u.pid), u.product)
                }
                serialport::SerialPortType::PciPort => ("pci", None, None, None),
                serialport::SerialPortType::BluetoothPort => ("bluetooth", None, None, None),
                serialport::SerialPortType::Unknown => ("unknown", None, None, None),
            };
            PortInfo {
                name: p.port_name,
                kind: kind.into(),
                vid,
                pid,
                product,
            }
        })
        .collect();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
}
