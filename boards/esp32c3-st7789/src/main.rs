//! A turning torus, Gouraud shaded, on a 240 × 240 ST7789 over SPI, from an ESP32-C3 (RV32IMC
//! at 160 MHz).
//!
//! The frame is rendered in five bands of 48 rows into one band framebuffer and depth buffer;
//! each band goes to the panel as one `fill_contiguous` (one address window) through
//! `mipidsi`'s blocking SPI interface, so rendering and transfer alternate here (the RP2040
//! crate shows the overlapped DMA version). Frame times go to the serial console.

#![no_std]
#![no_main]

use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::primitives::Rectangle;
use embedded_hal_bus::spi::ExclusiveDevice;
use esp_hal::delay::Delay;
use esp_hal::gpio::{Level, Output, OutputConfig};
use esp_hal::spi::master::{Config as SpiConfig, Spi};
use esp_hal::spi::Mode;
use esp_hal::time::{Instant, Rate};
use esp_println::println;
use microshade::geometry::shapes::torus;
use microshade::prelude::*;
use mipidsi::{interface::SpiInterface, models::ST7789, options::ColorInversion, Builder};

esp_bootloader_esp_idf::esp_app_desc!();

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    println!("panic: {}", info);
    loop {}
}

/// SPI2 through the GPIO matrix; the ST7789 takes a 16 ns write cycle, the matrix 40 MHz.
const SPI_MHZ: u32 = 40;
const W: u16 = 240;
const H: u16 = 240;
const BAND_ROWS: u16 = 48;
const BANDS: u16 = H / BAND_ROWS;
const BAND_PIXELS: usize = W as usize * BAND_ROWS as usize;
const SEGMENTS: u16 = 32;
const SIDES: u16 = 16;
const VERTICES: usize = SEGMENTS as usize * SIDES as usize;
const TRIANGLES: usize = 2 * VERTICES;

#[esp_hal::main]
fn main() -> ! {
    let p =
        esp_hal::init(esp_hal::Config::default().with_cpu_clock(esp_hal::clock::CpuClock::max()));
    let mut delay = Delay::new();

    let spi = Spi::new(
        p.SPI2,
        SpiConfig::default()
            .with_frequency(Rate::from_mhz(SPI_MHZ))
            .with_mode(Mode::_0),
    )
    .expect("spi")
    .with_sck(p.GPIO6)
    .with_mosi(p.GPIO7);
    let cs = Output::new(p.GPIO10, Level::High, OutputConfig::default());
    let dc = Output::new(p.GPIO4, Level::Low, OutputConfig::default());
    let rst = Output::new(p.GPIO5, Level::High, OutputConfig::default());
    let _backlight = Output::new(p.GPIO3, Level::High, OutputConfig::default());
    let device = ExclusiveDevice::new_no_delay(spi, cs).expect("spi device");
    let mut scratch = [0u8; 512];
    let di = SpiInterface::new(device, dc, &mut scratch);
    let mut display = Builder::new(ST7789, di)
        .display_size(W, H)
        .invert_colors(ColorInversion::Inverted)
        .reset_pin(rst)
        .init(&mut delay)
        .expect("display init");

    let (mut positions, mut normals) = ([Vec3::ZERO; VERTICES], [Vec3::ZERO; VERTICES]);
    let mut triangles = [[0u16; 3]; TRIANGLES];
    torus(
        1.0,
        0.4,
        SEGMENTS,
        SIDES,
        &mut positions,
        &mut normals,
        &mut triangles,
    )
    .expect("torus");
    let mesh = Mesh::new(&positions, &normals, &triangles).expect("mesh");

    let k = Rgb::from_f32(0.25, 0.55, 0.85).unwrap_or(Rgb::BLACK);
    let material = Material {
        ambient: k,
        diffuse: k,
        specular: Rgb::from_f32(0.5, 0.5, 0.5).unwrap_or(Rgb::BLACK),
        shininess: 32,
        ..Material::DEFAULT
    };
    let light = Light::directional(Vec3::from_bits(1 << 15, 3 << 14, 1 << 16));
    let lighting =
        Lighting::<1>::prepare(&LightModel::opengl(), &[light], &material).expect("lighting");
    let mut r = Renderer::new(&lighting, W, H).expect("renderer");
    r.projection = Mat4::perspective(40.0, 1.0, 1.0, 10.0);
    r.shading = Shading::Gouraud;

    let mut cache = [CachedVertex::default(); VERTICES];
    let mut depth = [0u16; BAND_PIXELS];
    // On the stack: esp-hal gives the stack all of the RAM that static data leaves.
    let mut color = [Rgb565::BLACK; BAND_PIXELS];
    let mut fb = Framebuffer::band(&mut color, W, 0..BAND_ROWS).expect("band");
    let mut zb = DepthBuffer::new(&mut depth, W, 0..BAND_ROWS).expect("depth");
    let background = Rgb565::new(2, 4, 6);

    let mut angle = 0.0f32;
    loop {
        let t0 = Instant::now();
        r.set_modelview(
            Mat4::translate(Vec3::from_bits(0, 0, -4 << 16))
                .mul(&Mat4::rotate(angle, [1.0, 0.3, 0.0])),
        );
        let _ = r.process(&mesh, &mut cache);
        let (mut render_us, mut send_us, mut rasterized) = (0u64, 0u64, 0u32);
        for band in 0..BANDS {
            let t = Instant::now();
            fb.set_rows(band * BAND_ROWS);
            zb.set_rows(band * BAND_ROWS);
            fb.clear(background);
            zb.clear();
            if let Ok(s) = r.draw_processed(&mesh, &cache, &mut fb, &mut zb) {
                rasterized += s.rasterized;
            }
            let t1 = Instant::now();
            let area = Rectangle::new(
                Point::new(0, i32::from(band * BAND_ROWS)),
                Size::new(u32::from(W), u32::from(BAND_ROWS)),
            );
            let _ = display.fill_contiguous(&area, fb.data().iter().copied());
            render_us += (t1 - t).as_micros();
            send_us += t1.elapsed().as_micros();
        }
        println!(
            "frame {} us: rendering {} us, SPI {} us, {} triangles rasterized (summed over bands)",
            t0.elapsed().as_micros(),
            render_us,
            send_us,
            rasterized
        );
        angle = if angle >= 357.0 { 0.0 } else { angle + 3.0 };
    }
}
