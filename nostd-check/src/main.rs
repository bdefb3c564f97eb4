//! no_std proof for firmware-core: `cargo check` of this crate fails if anything pulls std.
#![no_std]
#![no_main]
#![forbid(unsafe_code)]

use firmware_core as _;

#[panic_handler]
fn panic(_info: &core::panic::PanicInfo) -> ! {
    loop {}
}
