//! A Phong-shaded sphere on a 128 × 64 SSD1306 OLED over I2C, from an STM32F411 (Cortex-M4F at
//! 100 MHz), with the light circling it.
//!
//! The pipeline draws into the `ssd1306` crate's buffered mode through `DrawTargetSpans`;
//! `BinaryColor` pixels are ordered-dithered (8 × 8 Bayer) from the shaded luma, so the
//! shading reads on a 1-bit panel. The light moves, so `Lighting::prepare` runs every frame.
//! Frame times (DWT cycle counter) go to the defmt log over RTT.

#![no_std]
#![no_main]

use defmt_rtt as _;
use panic_probe as _;

use cortex_m::peripheral::DWT;
use microshade::geometry::shapes::{uv_sphere, uv_sphere_size};
use microshade::prelude::*;
use ssd1306::{prelude::*, I2CDisplayInterface, Ssd1306};
use stm32f4xx_hal::{pac, prelude::*, rcc::Config};

const SYSCLK_HZ: u32 = 100_000_000;
const W: u16 = 128;
const H: u16 = 64;
const SEGMENTS: u16 = 24;
const RINGS: u16 = 12;
const VERTICES: usize = SEGMENTS as usize * (RINGS as usize - 1) + 2;
const TRIANGLES: usize = 2 * SEGMENTS as usize * (RINGS as usize - 1);

/// The light's direction after `step` frames: circling the sphere's upper front.
fn light_at(step: u32) -> Light {
    let (s, c) = microshade::transform::sin_cos(step as f32 * 0.08);
    Light::directional(
        Vec3::from_f32(1.5 * c, 0.8, 1.0 + 0.6 * s).unwrap_or(Vec3::from_bits(0, 0, 1 << 16)),
    )
}

#[cortex_m_rt::entry]
fn main() -> ! {
    let dp = pac::Peripherals::take().expect("peripherals");
    let mut cp = cortex_m::Peripherals::take().expect("core peripherals");
    // Black Pill: 25 MHz crystal.
    let mut rcc = dp.RCC.freeze(Config::hse(25.MHz()).sysclk(SYSCLK_HZ.Hz()));
    cp.DCB.enable_trace();
    cp.DWT.enable_cycle_counter();

    let gpiob = dp.GPIOB.split(&mut rcc);
    let scl = gpiob.pb6.internal_pull_up(true);
    let sda = gpiob.pb7.internal_pull_up(true);
    let i2c = dp.I2C1.i2c((scl, sda), 400.kHz(), &mut rcc);
    let mut display = Ssd1306::new(
        I2CDisplayInterface::new(i2c),
        DisplaySize128x64,
        DisplayRotation::Rotate0,
    )
    .into_buffered_graphics_mode();
    display.init().expect("display init");

    let (mut positions, mut normals) = ([Vec3::ZERO; VERTICES], [Vec3::ZERO; VERTICES]);
    let mut triangles = [[0u16; 3]; TRIANGLES];
    debug_assert_eq!(
        uv_sphere_size(SEGMENTS, RINGS).map(|s| (s.vertices, s.triangles)),
        Ok((VERTICES, TRIANGLES))
    );
    uv_sphere(
        1.0,
        SEGMENTS,
        RINGS,
        &mut positions,
        &mut normals,
        &mut triangles,
    )
    .expect("sphere");
    let sphere = Mesh::new(&positions, &normals, &triangles).expect("mesh");

    let material = Material {
        ambient: Rgb::grey(Unit::from_bits(4000)),
        diffuse: Rgb::grey(Unit::from_bits(26000)),
        specular: Rgb::grey(Unit::from_bits(20000)),
        shininess: 24,
        ..Material::DEFAULT
    };
    let model = LightModel::opengl();
    let mut cache = [CachedVertex::default(); VERTICES];
    let mut depth = [0u16; W as usize * H as usize];

    let mut step = 0u32;
    loop {
        let t0 = DWT::cycle_count();
        let Ok(lighting) = Lighting::<1>::prepare(&model, &[light_at(step)], &material) else {
            continue;
        };
        let Ok(mut r) = Renderer::new(&lighting, W, H) else {
            continue;
        };
        r.projection = Mat4::perspective(40.0, 2.0, 1.0, 10.0);
        r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)));
        r.shading = Shading::Phong;
        let t1 = DWT::cycle_count();

        display.clear_buffer();
        let Ok(mut zb) = DepthBuffer::new(&mut depth, W, 0..H) else {
            continue;
        };
        zb.clear();
        let mut spans = DrawTargetSpans::new(&mut display, W, 0..H);
        let stats = r.draw_mesh(&sphere, &mut cache, &mut spans, &mut zb);
        let sent = spans.stats.pixels;
        let t2 = DWT::cycle_count();
        let _ = display.flush();
        let t3 = DWT::cycle_count();

        let us = |c: u32| c / (SYSCLK_HZ / 1_000_000);
        defmt::println!(
            "frame {=u32} us: prepare {=u32} us, render {=u32} us, I2C flush {=u32} us, {=u32} triangles, {=u32} pixels covered",
            us(t3.wrapping_sub(t0)),
            us(t1.wrapping_sub(t0)),
            us(t2.wrapping_sub(t1)),
            us(t3.wrapping_sub(t2)),
            stats.map(|s| s.rasterized).unwrap_or(0),
            sent
        );
        step = step.wrapping_add(1);
    }
}
