//! The firmware side (QEMU mps2-an386, Cortex-M4F): cortex-m-rt entry, semihosting output,
//! stack painting and SysTick counts, and a panic handler that cannot be linked.

use core::arch::asm;
use core::ptr::{addr_of, read_volatile, write_volatile};

use cortex_m::peripheral::{syst::SystClkSource, SYST};
use cortex_m_semihosting::{debug, hio};

use crate::line::{Line, Sink};
use crate::{Measured, Probe};

/// Word written over the free stack before each call.
const PAINT: u32 = 0xC5C5_A5A5;
/// Bytes painted below the caller's stack pointer (more than any call uses).
const PAINT_BYTES: usize = 256 * 1024;
/// Bytes left unpainted just below the caller's stack pointer, for `measure`'s own frame.
const PAINT_GAP: usize = 64;
/// Iterations of the two-instruction calibration loop.
const CALIBRATION_LOOPS: u32 = 1_000_000;

extern "C" {
    /// First byte after `.bss` and `.uninit` (cortex-m-rt's linker script): the stack can
    /// grow down to here.
    static __sheap: u32;
}

#[cfg(not(cfsr_find_panics))]
extern "C" {
    /// Deliberately never defined anywhere: the panic handler calls it, so a firmware in
    /// which any panic is still reachable after optimisation fails to link
    /// (docs/onboard.md#no-panic-path).
    fn cfsr_firmware_panic_path_is_linked() -> !;
}

/// Every reachable panic would end here; the link fails if one is.
#[cfg(not(cfsr_find_panics))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: the symbol is undefined; a call that survives optimisation fails to link, and
    // no firmware containing it can exist.
    unsafe { cfsr_firmware_panic_path_is_linked() }
}

/// With `--cfg cfsr_find_panics` the firmware links with its panics, so that
/// tests/onboard/panic_paths.sh can list the functions that still call into `core::panicking`.
#[cfg(cfsr_find_panics)]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}

/// Semihosting stdout.
struct Semihosting(hio::HostStream);

impl Sink for Semihosting {
    fn line(&mut self, line: &Line) {
        // A failed write shows as a short output, which the comparison refuses.
        let _ = self.0.write_all(line.as_bytes()).and_then(|()| self.0.write_all(b"\n"));
    }
}

/// Stack painting and the SysTick counter (core clock, 24 bits, counting down), which `main`
/// has started.
struct Board;

impl Board {
    /// Ticks since `start` of the down-counting 24-bit SysTick.
    fn ticks_since(start: u32) -> u64 {
        u64::from(start.wrapping_sub(SYST::get_current()) & 0x00FF_FFFF)
    }
}

impl Probe for Board {
    #[inline(never)]
    fn measure(&mut self, f: &mut dyn FnMut() -> cfsr_core::Result<()>) -> (cfsr_core::Result<()>, Measured) {
        let sp = cortex_m::register::msp::read() as usize;
        let floor = addr_of!(__sheap) as usize;
        let top = sp.saturating_sub(PAINT_GAP) & !3;
        let bottom = top.saturating_sub(PAINT_BYTES).max(floor);
        for word in (bottom..top).step_by(4) {
            // SAFETY: [bottom, top) is free stack below this frame, inside RAM, word aligned.
            unsafe { write_volatile(word as *mut u32, PAINT) };
        }
        let start = SYST::get_current();
        let result = f();
        let ticks = Self::ticks_since(start);
        // SAFETY: as above; reading back the words just painted.
        let lowest = (bottom..top).step_by(4).find(|&word| unsafe { read_volatile(word as *const u32) } != PAINT);
        let stack_bytes = sp - lowest.unwrap_or(top);
        (result, Measured { stack_bytes: Some(stack_bytes as u64), ticks: Some(ticks) })
    }
}

/// Ticks of `loops` iterations of a two-instruction loop (`subs`, `bne`): with QEMU's
/// `-icount shift=0` the ratio gives instructions per tick.
#[inline(never)]
fn calibrate(loops: u32) -> u64 {
    let start = SYST::get_current();
    // SAFETY: a register-only countdown loop; touches no memory and no stack.
    unsafe {
        asm!("1:", "subs {n}, {n}, #1", "bne 1b", n = inout(reg) loops => _, options(nomem, nostack));
    }
    Board::ticks_since(start)
}

/// Reset handler: runs everything, then ends QEMU with the exit status.
#[cortex_m_rt::entry]
fn main() -> ! {
    let status = match (hio::hstdout(), cortex_m::Peripherals::take()) {
        (Ok(stdout), Some(peripherals)) => {
            let mut out = Semihosting(stdout);
            let mut syst = peripherals.SYST;
            syst.set_clock_source(SystClkSource::Core);
            syst.set_reload(0x00FF_FFFF);
            syst.clear_current();
            syst.enable_counter();
            let ticks = calibrate(CALIBRATION_LOOPS);
            let mut line = Line::new();
            line.str("calibration instructions ")
                .decimal(2 * u64::from(CALIBRATION_LOOPS))
                .str(" ticks ")
                .decimal(ticks);
            out.line(&line);
            let mut board = Board;
            match crate::run(&mut out, &mut board) {
                Ok(()) => debug::EXIT_SUCCESS,
                Err(_) => debug::EXIT_FAILURE,
            }
        }
        _ => debug::EXIT_FAILURE,
    };
    debug::exit(status);
    #[allow(clippy::empty_loop)]
    loop {}
}
