//! The turning Utah teapot, Gouraud shaded, on a 240 × 240 ST7789 over SPI, from a Raspberry Pi
//! Pico (RP2040, Cortex-M0+ at 125 MHz).
//!
//! The frame is rendered in four bands of 60 rows into one band framebuffer and depth buffer.
//! Each finished band is converted to big-endian bytes into one of two transmit buffers and
//! sent by DMA; the next band renders while it goes out, and the next frame's vertex stage runs
//! while the last band goes out. `mipidsi` initialises the panel; the frame itself is one
//! memory write (`RAMWR`) streamed by DMA, which `mipidsi`'s blocking interface cannot do.
//!
//! Frame times go to the defmt log over RTT.

#![no_std]
#![no_main]

use defmt_rtt as _;
use panic_probe as _;

use embedded_hal::digital::OutputPin;
use embedded_hal::spi::{ErrorType, Operation, SpiBus, SpiDevice};
use microshade::prelude::*;
use mipidsi::{interface::SpiInterface, models::ST7789, options::ColorInversion, Builder};
use rp2040_hal::{
    self as hal,
    dma::{single_buffer, Channel, DMAExt, CH0},
    fugit::RateExtU32,
    gpio::{bank0, FunctionSpi, Pin, PullDown},
    pac,
    spi::Enabled,
    Clock,
};

/// The second-stage boot loader for the Pico's W25Q080 flash.
#[link_section = ".boot2"]
#[used]
pub static BOOT2: [u8; 256] = rp2040_boot2::BOOT_LOADER_W25Q080;

const XTAL_HZ: u32 = 12_000_000;
/// clk_peri / 2, the PL022's fastest master clock; the ST7789's write cycle (16 ns) allows it.
const SPI_HZ: u32 = 62_500_000;

const W: u16 = 240;
const H: u16 = 240;
const BAND_ROWS: u16 = 60;
const BANDS: u16 = H / BAND_ROWS;
const BAND_PIXELS: usize = W as usize * BAND_ROWS as usize;
const BAND_BYTES: usize = 2 * BAND_PIXELS;

/// The teapot as `microshade bake` writes it (crease 60°), the same file the CLI's tests keep
/// fresh.
#[allow(clippy::large_const_arrays)]
mod teapot {
    include!("../../../cli/tests/baked/teapot.rs");
}
const VERTICES: usize = teapot::TEAPOT_POSITIONS.len();
const TEAPOT: Mesh<'static> = match Mesh::new(
    &teapot::TEAPOT_POSITIONS,
    &teapot::TEAPOT_NORMALS,
    &teapot::TEAPOT_TRIANGLES,
) {
    Ok(m) => m,
    Err(_) => panic!("invalid mesh"),
};

type SpiPins = (
    Pin<bank0::Gpio11, FunctionSpi, PullDown>,
    Pin<bank0::Gpio10, FunctionSpi, PullDown>,
);
type Bus = hal::Spi<Enabled, pac::SPI1, SpiPins, 8>;
type Buf = &'static mut [u8; BAND_BYTES];

/// An `SpiDevice` over a borrowed bus with chip select held low by the caller: the panel is
/// alone on the bus, and the bus must stay ours (by value) for DMA once `mipidsi` is done.
struct Borrowed<'a>(&'a mut Bus);

impl ErrorType for Borrowed<'_> {
    type Error = <Bus as ErrorType>::Error;
}

impl SpiDevice for Borrowed<'_> {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), Self::Error> {
        for op in ops {
            match op {
                Operation::Write(w) => self.0.write(w)?,
                Operation::Read(r) => self.0.read(r)?,
                Operation::Transfer(r, w) => self.0.transfer(r, w)?,
                Operation::TransferInPlace(b) => self.0.transfer_in_place(b)?,
                // mipidsi puts no delays inside transactions.
                Operation::DelayNs(_) => {}
            }
        }
        self.0.flush()
    }
}

/// The SPI bus and its DMA channel: idle, or busy sending one band buffer.
struct Link {
    idle: Option<(Channel<CH0>, Bus)>,
    busy: Option<single_buffer::Transfer<Channel<CH0>, Buf, Bus>>,
}

impl Link {
    /// Waits for the transfer in flight, if any, and returns its buffer.
    fn finish(&mut self) -> Option<Buf> {
        let (ch, buf, bus) = self.busy.take()?.wait();
        self.idle = Some((ch, bus));
        Some(buf)
    }

    /// The bus, after [`Link::finish`].
    fn bus(&mut self) -> Option<&mut Bus> {
        self.idle.as_mut().map(|(_, bus)| bus)
    }

    /// Starts sending `buf`; the bus must be idle.
    fn send(&mut self, buf: Buf) {
        if let Some((ch, bus)) = self.idle.take() {
            self.busy = Some(single_buffer::Config::new(ch, buf, bus).start());
        }
    }
}

/// A panel command: DC low for the command byte, high for its parameters (and for the pixel
/// data that follows `RAMWR`). The bus is drained before DC changes.
fn command(bus: &mut Bus, dc: &mut impl OutputPin, cmd: u8, args: &[u8]) {
    let _ = SpiBus::flush(bus);
    let _ = dc.set_low();
    let _ = SpiBus::write(bus, &[cmd]);
    let _ = SpiBus::flush(bus);
    let _ = dc.set_high();
    let _ = SpiBus::write(bus, args);
    let _ = SpiBus::flush(bus);
}

/// Opens the whole screen as one memory write: the bands then stream in order.
fn begin_frame(bus: &mut Bus, dc: &mut impl OutputPin) {
    let [xh, xl] = (W - 1).to_be_bytes();
    let [yh, yl] = (H - 1).to_be_bytes();
    command(bus, dc, 0x2a, &[0, 0, xh, xl]); // CASET
    command(bus, dc, 0x2b, &[0, 0, yh, yl]); // RASET
    command(bus, dc, 0x2c, &[]); // RAMWR
}

/// The model-view that centres the teapot at (0, 0, −3) with a largest extent of 2, tilted
/// towards the viewer and turned by `yaw` degrees.
fn modelview(yaw: f32, centre: Vec3, scale: f32) -> Mat4 {
    let s =
        Vec3::from_f32(scale, scale, scale).unwrap_or(Vec3::from_bits(1 << 16, 1 << 16, 1 << 16));
    Mat4::translate(Vec3::from_bits(0, 0, -3 << 16))
        .mul(&Mat4::rotate(20.0, [1.0, 0.0, 0.0]))
        .mul(&Mat4::rotate(yaw, [0.0, 1.0, 0.0]))
        .mul(&Mat4::scale(s))
        .mul(&Mat4::translate(centre))
}

/// Minus the centre of the bounding box and the scale to a largest extent of 2.
fn fit(positions: &[Vec3]) -> (Vec3, f32) {
    let (mut lo, mut hi) = ([i32::MAX; 3], [i32::MIN; 3]);
    for p in positions {
        for (i, v) in [p.x, p.y, p.z].map(|c| c.to_bits()).into_iter().enumerate() {
            lo[i] = lo[i].min(v);
            hi[i] = hi[i].max(v);
        }
    }
    let ext = (0..3)
        .map(|i| hi[i].saturating_sub(lo[i]))
        .max()
        .unwrap_or(1)
        .max(1);
    let c = |i: usize| -((lo[i] / 2) + (hi[i] / 2));
    (
        Vec3::from_bits(c(0), c(1), c(2)),
        2.0 * 65536.0 / ext as f32,
    )
}

#[hal::entry]
fn main() -> ! {
    let mut pac = pac::Peripherals::take().expect("peripherals");
    let mut watchdog = hal::Watchdog::new(pac.WATCHDOG);
    let Ok(clocks) = hal::clocks::init_clocks_and_plls(
        XTAL_HZ,
        pac.XOSC,
        pac.CLOCKS,
        pac.PLL_SYS,
        pac.PLL_USB,
        &mut pac.RESETS,
        &mut watchdog,
    ) else {
        panic!("clocks");
    };
    let sio = hal::Sio::new(pac.SIO);
    let pins = hal::gpio::Pins::new(
        pac.IO_BANK0,
        pac.PADS_BANK0,
        sio.gpio_bank0,
        &mut pac.RESETS,
    );
    let mut timer = hal::Timer::new(pac.TIMER, &mut pac.RESETS, &clocks);

    // Waveshare Pico-LCD-1.3 pinout (see README): SPI1 on GP10/GP11.
    let sclk = pins.gpio10.into_function::<FunctionSpi>();
    let mosi = pins.gpio11.into_function::<FunctionSpi>();
    let mut cs = pins.gpio9.into_push_pull_output();
    let mut dc = pins.gpio8.into_push_pull_output();
    let rst = pins.gpio12.into_push_pull_output();
    let mut backlight = pins.gpio13.into_push_pull_output();
    let mut bus: Bus = hal::Spi::<_, _, _, 8>::new(pac.SPI1, (mosi, sclk)).init(
        &mut pac.RESETS,
        clocks.peripheral_clock.freq(),
        SPI_HZ.Hz(),
        embedded_hal::spi::MODE_0,
    );
    let _ = cs.set_low();

    let mut scratch = [0u8; 64];
    let di = SpiInterface::new(Borrowed(&mut bus), dc, &mut scratch);
    let display = Builder::new(ST7789, di)
        .display_size(W, H)
        .invert_colors(ColorInversion::Inverted)
        .reset_pin(rst)
        .init(&mut timer)
        .expect("display init");
    let (di, _, _) = display.release();
    (_, dc) = di.release();
    let _ = backlight.set_high();

    let dma = pac.DMA.split(&mut pac.RESETS);
    let mut link = Link {
        idle: Some((dma.ch0, bus)),
        busy: None,
    };
    let mut free: [Option<Buf>; 2] = [
        cortex_m::singleton!(: [u8; BAND_BYTES] = [0; BAND_BYTES]),
        cortex_m::singleton!(: [u8; BAND_BYTES] = [0; BAND_BYTES]),
    ];
    let color = cortex_m::singleton!(: [Rgb565; BAND_PIXELS] = [Rgb565::BLACK; BAND_PIXELS])
        .expect("colour band");
    let depth = cortex_m::singleton!(: [u16; BAND_PIXELS] = [0; BAND_PIXELS]).expect("depth band");
    let cache =
        cortex_m::singleton!(: [CachedVertex; VERTICES] = [CachedVertex::default(); VERTICES])
            .expect("vertex cache");
    let mut fb = Framebuffer::band(color, W, 0..BAND_ROWS).expect("band");
    let mut zb = DepthBuffer::new(depth, W, 0..BAND_ROWS).expect("depth");

    let light = Light::directional(Vec3::from_bits(1 << 15, 3 << 14, 1 << 16));
    let k = Rgb::from_f32(0.85, 0.45, 0.2).unwrap_or(Rgb::BLACK);
    let material = Material {
        ambient: k,
        diffuse: k,
        specular: Rgb::from_f32(0.6, 0.6, 0.6).unwrap_or(Rgb::BLACK),
        shininess: 32,
        ..Material::DEFAULT
    };
    let lighting =
        Lighting::<1>::prepare(&LightModel::opengl(), &[light], &material).expect("lighting");
    let mut r = Renderer::new(&lighting, W, H).expect("renderer");
    r.projection = Mat4::perspective(40.0, 1.0, 1.0, 10.0);
    r.shading = Shading::Gouraud;

    let (centre, scale) = fit(TEAPOT.positions());
    let mut yaw = 0.0f32;
    r.set_modelview(modelview(yaw, centre, scale));
    let _ = r.process(&TEAPOT, cache);
    let background = Rgb565::new(2, 4, 6);

    loop {
        let t0 = timer.get_counter();
        if let Some(bus) = link.bus() {
            begin_frame(bus, &mut dc);
        }
        let (mut render_us, mut wait_us, mut triangles) = (0u64, 0u64, 0u32);
        for band in 0..BANDS {
            let t = timer.get_counter();
            fb.set_rows(band * BAND_ROWS);
            zb.set_rows(band * BAND_ROWS);
            fb.clear(background);
            zb.clear();
            if let Ok(s) = r.draw_processed(&TEAPOT, cache, &mut fb, &mut zb) {
                triangles += s.rasterized;
            }
            // At most one buffer is in flight, so the other is free.
            let out = free
                .iter_mut()
                .find_map(Option::take)
                .expect("a free buffer");
            fb.write_be_bytes(out.as_mut_slice());
            let t1 = timer.get_counter();
            render_us += (t1 - t).to_micros();
            if let Some(done) = link.finish() {
                free[0] = Some(done);
            }
            wait_us += (timer.get_counter() - t1).to_micros();
            link.send(out);
        }
        // The next frame's vertex stage overlaps the last band's transfer.
        let t = timer.get_counter();
        yaw = if yaw >= 357.0 { 0.0 } else { yaw + 3.0 };
        r.set_modelview(modelview(yaw, centre, scale));
        let _ = r.process(&TEAPOT, cache);
        let vertex_us = (timer.get_counter() - t).to_micros();
        if let Some(done) = link.finish() {
            free[1] = Some(done);
        }
        let frame_us = (timer.get_counter() - t0).to_micros();
        defmt::println!(
            "frame {=u64} us: bands {=u64} us, vertex stage {=u64} us, waiting for SPI {=u64} us, {=u32} triangles rasterized (summed over bands)",
            frame_us,
            render_us,
            vertex_us,
            wait_us,
            triangles
        );
    }
}
