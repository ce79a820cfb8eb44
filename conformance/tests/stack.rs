//! Stack used by the lighting preparation, measured on the host by painting the stack.
//!
//! A host figure (x86-64, this build's opt-level), not a Cortex-M one: it shows what the two
//! ways of preparing cost relative to each other and to `size_of::<Lighting>()`.

use microshade::light::{Light, LightModel, Lighting, Material, Spot};
use microshade::math::{Rgb, Vec3};
use std::hint::black_box;

const PAINT: usize = 256 * 1024;
const MARK: u8 = 0xA5;

/// Fills `PAINT` bytes of stack below the caller's frame with `MARK`; returns the lowest
/// address painted.
#[inline(never)]
fn paint() -> usize {
    let mut buf = [0u8; PAINT];
    for b in buf.iter_mut() {
        // SAFETY: `b` is a valid, exclusive reference into `buf`.
        unsafe { std::ptr::write_volatile(b, MARK) };
    }
    black_box(&buf);
    buf.as_ptr() as usize
}

/// Bytes of stack `f` used below the frame of this function.
#[inline(never)]
fn peak(f: impl FnOnce()) -> usize {
    let top = black_box(0u8);
    let top = &top as *const u8 as usize;
    let low = paint();
    f();
    let mut used = 0;
    for addr in low..top {
        // SAFETY: a measurement hack, host only: the bytes lie in this thread's stack between
        // the painted buffer's lowest address and a live local of this frame, all mapped and
        // written above; their values are whatever the frames of `f` left (read as plain
        // bytes, never as typed values).
        let v = unsafe { std::ptr::read_volatile(addr as *const u8) };
        if v != MARK {
            used = top - addr;
            break;
        }
    }
    used
}

/// A `Lighting` prepared into a local of its own frame, as firmware writing
/// `let l: Lighting = Lighting::new(…)` in a function gets.
#[inline(never)]
fn new_on_stack(model: &LightModel, ls: &[Light], m: &Material) {
    let l: Lighting = Lighting::new(model, ls, m).unwrap();
    black_box(&l);
}

/// The same into a `Lighting` elsewhere (here on the heap; in firmware a `static`).
#[inline(never)]
fn into_place(dest: &mut Lighting, model: &LightModel, ls: &[Light], m: &Material) {
    dest.prepare_into(model, ls, m).unwrap();
    black_box(dest);
}

fn lights() -> Vec<Light> {
    (0..8)
        .map(|i| {
            let at = Vec3::from_f32(i as f32 * 0.3, 1.0, -1.0).unwrap();
            let s = Spot::from_degrees(Vec3::from_f32(0.0, -1.0, -1.0).unwrap(), 40, 30.0).unwrap();
            Light::spot(at, s)
        })
        .collect()
}

#[test]
fn preparing_in_place_needs_a_fraction_of_the_stack() {
    let size = std::mem::size_of::<Lighting>();
    let m = Material {
        specular: Rgb::WHITE,
        shininess: 64,
        ..Material::DEFAULT
    };
    let model = LightModel::opengl();
    let ls = lights();
    let (by_value, in_place) = std::thread::Builder::new()
        .stack_size(4 << 20)
        .spawn(move || {
            let by_value = peak(|| new_on_stack(&model, &ls, &m));
            let mut dest: Box<Lighting> = Box::new(Lighting::empty());
            let in_place = peak(|| into_place(&mut dest, &model, &ls, &m));
            // Both ways give the same lighting.
            let l: Lighting = Lighting::new(&model, &ls, &m).unwrap();
            let p = Vec3::from_f32(0.2, 0.1, -3.0).unwrap();
            let n = Vec3::from_f32(0.0, 0.6, 1.0).unwrap();
            let f = microshade::light::Facing::Front;
            assert_eq!(l.shade(p, n, f), dest.shade(p, n, f));
            (by_value, in_place)
        })
        .unwrap()
        .join()
        .unwrap();
    println!(
        "size_of::<Lighting>() = {size} B; stack peak: Lighting::new into a local {by_value} B, \
         prepare_into a boxed Lighting {in_place} B"
    );
    assert!(
        by_value > size,
        "painting saw {by_value} B, less than the value itself"
    );
    // One prepared light and its tables at a time, not the whole value.
    assert!(in_place < size * 2 / 3, "{in_place} B in place");
    assert!(
        in_place < by_value / 2,
        "{in_place} B in place, {by_value} B by value"
    );
}
