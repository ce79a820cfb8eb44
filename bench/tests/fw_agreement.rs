//! The tradeoff's S1 rows are the emulator's variants: the host render path with a case's
//! configuration gives the pixels `bench-fw`'s frame gives for the variant the case names,
//! so the instruction counts joined into the table are those of the same frame.

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::pipeline::CachedVertex;
use microshade_bench::cases;
use microshade_bench::fw::{self, Buffers, Clock};
use microshade_bench::render;

struct Zero;
impl Clock for Zero {
    fn now(&mut self) -> u64 {
        0
    }
}

#[test]
fn s1_cases_render_the_firmware_variants() {
    let mut color = vec![Rgb565::BLACK; fw::PIXELS];
    let mut depth = vec![0u16; fw::PIXELS];
    let mut cache = vec![CachedVertex::default(); fw::MAX_VERTICES];
    let scene = render::s1_scene();
    let mut checked = 0;
    for case in cases::all().iter().filter(|c| c.scene == "S1") {
        let v = case.fw_variant().expect("variant");
        let mut buf = Buffers {
            color: &mut color,
            depth: &mut depth,
            cache: &mut cache,
            frame_cache: &mut [],
            frame_cache_nodepth: &mut [],
            bins: &mut [],
            active: &mut [],
        };
        let m = fw::run_variant(v, &mut buf, &mut Zero).expect("variant runs");
        let frame = render::render(
            &scene,
            &case.config,
            fw::WIDTH,
            fw::HEIGHT,
            fw::BACKGROUND,
            0,
        )
        .expect("host render");
        let mut covered = 0;
        let h = fw::hash_pixels(fw::FNV_OFFSET, &frame.pixels, &mut covered);
        assert_eq!(
            (h, covered),
            (m.checksum, m.pixels),
            "{} ({:?})",
            v.name,
            case.config
        );
        checked += 1;
    }
    assert!(checked >= 28, "{checked}");
}

#[test]
fn default_controls_are_the_normative_scenes() {
    let mut color = vec![Rgb565::BLACK; fw::PIXELS];
    let mut depth = vec![0u16; fw::PIXELS];
    let mut cache = vec![CachedVertex::default(); fw::MAX_VERTICES];
    for v in fw::VARIANTS
        .iter()
        .filter(|v| v.config == fw::Config::DEFAULT && v.scene.is_s123())
    {
        let mut buf = Buffers {
            color: &mut color,
            depth: &mut depth,
            cache: &mut cache,
            frame_cache: &mut [],
            frame_cache_nodepth: &mut [],
            bins: &mut [],
            active: &mut [],
        };
        let a = fw::run_variant(v, &mut buf, &mut Zero).expect("variant");
        let mut buf = Buffers {
            color: &mut color,
            depth: &mut depth,
            cache: &mut cache,
            frame_cache: &mut [],
            frame_cache_nodepth: &mut [],
            bins: &mut [],
            active: &mut [],
        };
        let b = fw::run(v.scene, &mut buf, &mut Zero).expect("scene");
        assert_eq!((a.checksum, a.pixels), (b.checksum, b.pixels), "{}", v.name);
    }
}
