//! The buffers' plumbing against indices worked by hand: every element of a buffer is
//! checked, including elements past the held rows, which no operation may touch.
// The expected row sets are lists of runs, some of one run.
#![allow(clippy::single_range_in_vec_init)]
use super::*;

/// A pixel that names its index.
fn px(i: usize) -> Rgb565 {
    Rgb565::from(RawU16::new(i as u16))
}

fn numbered<const N: usize>() -> [Rgb565; N] {
    core::array::from_fn(px)
}

fn runs(r: &Rows) -> heapless::Vec<Range<u16>, 8> {
    r.runs().collect()
}

#[test]
fn buffers_check_their_rows_and_size() {
    let mut d = [px(0); 12];
    assert!(Framebuffer::band(&mut d, 4, 5..8).is_ok());
    let e = Framebuffer::band(&mut d[..11], 4, 5..8).err();
    assert_eq!(
        e,
        Some(BufferError::TooSmall {
            needed: 12,
            given: 11
        })
    );
    let e = Framebuffer::new(&mut d, 4, 4).err();
    assert_eq!(
        e,
        Some(BufferError::TooSmall {
            needed: 16,
            given: 12
        })
    );
    assert_eq!(
        Framebuffer::band(&mut d, 4, 5..5).err(),
        Some(BufferError::BadRows)
    );
    assert_eq!(
        Framebuffer::band(&mut d, 4, Range { start: 6, end: 5 }).err(),
        Some(BufferError::BadRows)
    );
    assert!(Framebuffer::tracked(&mut d, 3, 4).is_ok());
    let e = Framebuffer::tracked(&mut d, 13, 1).err();
    assert_eq!(
        e,
        Some(BufferError::TooSmall {
            needed: 13,
            given: 12
        })
    );
    assert!(Framebuffer::tracked_band(&mut d, 6, 100..102).is_ok());
    let e = Framebuffer::tracked_band(&mut d, 2, 9..9).err();
    assert_eq!(e, Some(BufferError::BadRows));

    let mut z = [0u16; 12];
    assert!(DepthBuffer::new(&mut z, 4, 5..8).is_ok());
    let e = DepthBuffer::new(&mut z, 4, 5..9).err();
    assert_eq!(
        e,
        Some(BufferError::TooSmall {
            needed: 16,
            given: 12
        })
    );
    assert_eq!(
        DepthBuffer::new(&mut z, 4, 7..7).err(),
        Some(BufferError::BadRows)
    );
    // One row's storage, whatever the rows.
    assert!(DepthBuffer::shared_row(&mut z, 12, 0..1000).is_ok());
    let e = DepthBuffer::shared_row(&mut z, 13, 0..1000).err();
    assert_eq!(
        e,
        Some(BufferError::TooSmall {
            needed: 13,
            given: 12
        })
    );
    let e = DepthBuffer::shared_row(&mut z, 4, 8..8).err();
    assert_eq!(e, Some(BufferError::BadRows));
}

#[test]
fn framebuffer_indexes_and_clears_only_its_rows() {
    // 4 × 3 held, and 2 elements more that belong to no row.
    let mut d: [Rgb565; 14] = numbered();
    let mut fb = Framebuffer::band(&mut d, 4, 5..8).unwrap();
    assert_eq!((fb.width(), fb.rows()), (4, 5..8));
    for y in 5..8 {
        for x in 0..4 {
            let i = usize::from((y - 5) * 4 + x);
            assert_eq!(fb.get(x, y), Some(px(i)));
        }
    }
    for (x, y) in [(4, 5), (0, 4), (0, 8), (u16::MAX, 6)] {
        assert_eq!(fb.get(x, y), None);
    }
    assert_eq!(fb.row(6), Some(&mut numbered::<14>()[4..8]));
    assert_eq!(fb.row(4), None);
    assert_eq!(fb.row(8), None);
    assert_eq!(fb.span_mut(7, 1, 3), Some(&mut [px(9), px(10)][..]));
    assert_eq!(fb.span_mut(7, 3, 5), None);
    assert_eq!(fb.span_mut(4, 0, 1), None);
    assert_eq!(fb.pixels_mut(), Some(&mut numbered::<14>()[..12]));
    assert_eq!(fb.data(), &numbered::<14>());

    fb.set_rows(100);
    assert_eq!(fb.rows(), 100..103);
    assert_eq!(fb.get(1, 101), Some(px(5)));
    assert_eq!(fb.get(1, 6), None);

    fb.clear(px(999));
    let mut want = [px(999); 14];
    want[12..].copy_from_slice(&[px(12), px(13)]);
    assert_eq!(d, want);
}

#[test]
fn runs_stay_within_their_row() {
    let mut d = [px(0); 14];
    let mut fb = Framebuffer::band(&mut d, 4, 5..8).unwrap();
    fb.fill_run(6, 1, 2, px(1)); // elements 5, 6
    fb.fill_run(5, 3, 5, px(2)); // element 3 only: the run is cut at the row's end
    fb.fill_run(7, 5, 1, px(3)); // past the row: nothing
    fb.fill_run(8, 0, 4, px(4)); // row not held: nothing
    fb.write_run(7, 2, &[px(5), px(6), px(7)]); // elements 10, 11; the third is cut
    fb.write_run(6, 4, &[px(8)]); // at the row's end: nothing
    fb.write_run(4, 0, &[px(9)]); // row not held: nothing
    let mut want = [px(0); 14];
    want[5] = px(1);
    want[6] = px(1);
    want[3] = px(2);
    want[10] = px(5);
    want[11] = px(6);
    assert_eq!(d, want);
}

#[test]
fn tracked_buffer_records_rows_written_and_cleared() {
    let mut d: [Rgb565; 26] = numbered();
    let mut fb = Framebuffer::tracked_band(&mut d, 4, 10..16).unwrap();
    assert!(fb.drawn_rows().is_empty());
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[10..16]);
    assert_eq!(fb.pixels_mut(), None);
    fb.clear(px(0));
    assert!(fb.drawn_rows().is_empty());
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[10..16]);

    fb.span_mut(11, 1, 3).unwrap().fill(px(1));
    fb.fill_run(14, 0, 4, px(2));
    fb.write_run(15, 3, &[px(3)]);
    assert_eq!(fb.span_mut(9, 0, 1), None);
    assert_eq!(fb.span_mut(16, 0, 1), None);
    assert_eq!(fb.span_mut(12, 0, 5), None);
    assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[11..12, 14..16]);
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[10..16]);

    // Rows 11, 14, 15: elements 4..8 and 16..24.
    fb.clear_drawn(px(7));
    assert!(fb.drawn_rows().is_empty());
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[11..12, 14..16]);
    fb.fill_run(12, 0, 1, px(8)); // element 8
    assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[12..13]);
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[11..13, 14..16]);
    fb.clear_drawn(px(9));
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[12..13]);

    // The records describe the buffer's own rows and move with it.
    fb.set_rows(100);
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[102..103]);
    let _ = fb.row(101);
    assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[101..102]);
    assert_eq!(runs(&fb.changed_rows()).as_slice(), &[101..103]);

    let mut want = [px(0); 26];
    want[4..8].fill(px(7));
    want[16..24].fill(px(7));
    want[8..12].fill(px(9)); // whole rows are cleared
    want[24..].copy_from_slice(&[px(24), px(25)]);
    assert_eq!(d, want);
    // A band low in the image: the records after a clear still count one row an entry
    // (a record of the band's end row, not its height, would count two).
    let mut d = [px(0); 64];
    let mut fb = Framebuffer::tracked_band(&mut d, 4, 200..216).unwrap();
    fb.clear_drawn(px(0));
    let _ = fb.row(201);
    assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[201..202]);
}

#[test]
fn depth_buffer_indexes_and_clears_only_its_rows() {
    let numbered = || core::array::from_fn::<u16, 14, _>(|i| i as u16);
    let far = DepthBuffer::FAR;
    let mut z = numbered();
    let mut db = DepthBuffer::new(&mut z, 4, 5..8).unwrap();
    assert_eq!((db.width(), db.rows()), (4, 5..8));
    for y in 5..8 {
        for x in 0..4 {
            assert_eq!(db.get(x, y), Some((y - 5) * 4 + x));
        }
    }
    for (x, y) in [(4, 5), (0, 4), (0, 8)] {
        assert_eq!(db.get(x, y), None);
    }
    assert_eq!(db.span_mut(6, 1, 4), Some(&mut [5, 6, 7][..]));
    assert_eq!(db.span_mut(6, 2, 5), None);
    assert_eq!(db.span_mut(6, 3, 2), None);
    assert_eq!(db.span_mut(8, 0, 1), None);
    let (all, stride) = db.rows_mut();
    assert_eq!((&*all, stride), (&numbered()[..12], 4));

    // No rows, rows outside, and a run that starts above the band.
    db.clear_rows(&Rows::none(0, 20));
    let mut r = Rows::none(4, 6);
    r.mark(0); // row 4: not held
    r.mark(2); // row 6: elements 4..8
    r.mark(5); // row 9: not held
    db.clear_rows(&r);
    db.clear_rows(&Rows::all(3, 3)); // rows 3..6: row 5, elements 0..4
    let mut want = numbered();
    want[..8].fill(far);
    assert_eq!(z, want);

    let mut z = numbered();
    let mut db = DepthBuffer::new(&mut z, 4, 5..8).unwrap();
    db.set_rows(20);
    assert_eq!(db.rows(), 20..23);
    assert_eq!((db.get(1, 21), db.get(1, 6)), (Some(5), None));
    db.clear_rows(&Rows::all(22, 5)); // rows 22..27: row 22, elements 8..12
    let mut want = numbered();
    want[8..12].fill(far);
    assert_eq!(z, want);

    let mut z = numbered();
    DepthBuffer::new(&mut z, 4, 5..8).unwrap().clear();
    let mut want = [far; 14];
    want[12..].copy_from_slice(&[12, 13]);
    assert_eq!(z, want);
}

#[test]
fn shared_row_depth_buffer_has_one_row_for_all() {
    let far = DepthBuffer::FAR;
    let mut z = [0, 1, 2, 3, 99];
    let mut db = DepthBuffer::shared_row(&mut z, 4, 10..20).unwrap();
    for y in [10, 15, 19] {
        for x in 0..4 {
            assert_eq!(db.get(x, y), Some(x));
        }
    }
    assert_eq!((db.get(0, 20), db.get(4, 10)), (None, None));
    assert_eq!(db.span_mut(17, 1, 3), Some(&mut [1, 2][..]));
    let (all, stride) = db.rows_mut();
    assert_eq!((&*all, stride), (&[0, 1, 2, 3][..], 0));
    // Whatever rows are asked for, the one row is cleared.
    db.clear_rows(&Rows::none(10, 10));
    assert_eq!(z, [far, far, far, far, 99]);
    let mut z = [0, 1, 2, 3, 99];
    DepthBuffer::shared_row(&mut z, 4, 10..20).unwrap().clear();
    assert_eq!(z, [far, far, far, far, 99]);

    let mut e = DepthBuffer::empty(4, 0..3);
    e.clear();
    assert_eq!((e.get(0, 0), e.span_mut(0, 0, 1)), (None, None));
    let (all, stride) = e.rows_mut();
    assert_eq!((all.len(), stride), (0, 4));
}

/// A target that has only `row`: the trait's defaults answer the rest.
struct OneRow([Rgb565; 4]);

impl Target for OneRow {
    type Pixel = Rgb565;
    fn width(&self) -> u16 {
        4
    }
    fn rows(&self) -> Range<u16> {
        0..1
    }
    fn row(&mut self, y: u16) -> Option<&mut [Rgb565]> {
        (y == 0).then_some(&mut self.0[..])
    }
    fn fill_run(&mut self, _: u16, _: u16, _: u16, _: Rgb565) {}
    fn write_run(&mut self, _: u16, _: u16, _: &[Rgb565]) {}
}

/// A target with no memory.
struct Bus;

impl Target for Bus {
    type Pixel = Rgb565;
    fn width(&self) -> u16 {
        4
    }
    fn rows(&self) -> Range<u16> {
        0..1
    }
    fn fill_run(&mut self, _: u16, _: u16, _: u16, _: Rgb565) {}
    fn write_run(&mut self, _: u16, _: u16, _: &[Rgb565]) {}
}

#[test]
fn target_defaults_take_spans_from_rows() {
    let mut t = OneRow(numbered());
    assert_eq!(t.span_mut(0, 1, 3), Some(&mut [px(1), px(2)][..]));
    assert_eq!(t.span_mut(0, 3, 5), None);
    assert_eq!(t.span_mut(1, 0, 1), None);
    assert_eq!(t.pixels_mut(), None);
    assert_eq!((Bus.row(0), Bus.span_mut(0, 0, 1)), (None, None));
}

/// Fills `a[off..off + len]` with `p` for every length 0..=70 and offset 0..4 (every byte
/// alignment of the start for 1-byte elements, both for 2-byte ones), in a buffer of `g`
/// elsewhere, and checks every element: inside `p`, outside (the guards) untouched. Lengths
/// span the element-by-element path (below 32 bytes) and the word path with every head and
/// tail.
fn check_fill<P: Copy + PartialEq + core::fmt::Debug>(p: P, g: P) {
    for len in 0..=70 {
        for off in 0..4 {
            let mut a = [g; 80];
            fill_pixels(&mut a[off..off + len], p);
            for (i, v) in a.iter().enumerate() {
                let inside = (off..off + len).contains(&i);
                assert_eq!(*v, if inside { p } else { g }, "len {len} off {off} at {i}");
            }
        }
    }
}

#[test]
fn fill_pixels_fills_exactly_the_slice() {
    // Values whose bytes differ from one another, so that a byte copied to the wrong place
    // within a word shows.
    check_fill(0x12ab_u16, 0x5a5a);
    check_fill(DepthBuffer::FAR, 0);
    check_fill(
        Rgb565::from(RawU16::new(0xf00d)),
        Rgb565::from(RawU16::new(0x1234)),
    );
    check_fill(Rgb888::new(1, 2, 3), Rgb888::new(0xaa, 0xbb, 0xcc));
    check_fill(Gray8::new(0x3c), Gray8::new(0xc3));
    check_fill(BinaryColor::On, BinaryColor::Off);
    check_fill(BinaryColor::Off, BinaryColor::On);
    // A 4-byte value of 2-byte alignment: the head may end mid-element.
    check_fill([0x1122_u16, 0x3344], [0x5566, 0x7788]);
    // Element sizes that do not divide a word go element by element.
    check_fill([1u8, 2, 3], [4, 5, 6]);
    check_fill(0x0102_0304_0506_0708_u64, 0);
}

#[test]
fn host_helpers_read_the_channels() {
    assert_eq!(rgb888_of(Rgb888::new(1, 2, 3)), [1, 2, 3]);
    assert_eq!(luma_of(Gray8::new(77)), 77);
}

/// `Rgb565`'s words, as Gouraud's M0 span loop writes them, are its pixels: a word written
/// through the slice reads back as the colour `from_rgb565` makes of it and as its storage,
/// for every word, and the slice is the pixels' own (same length, same order, nothing else).
#[test]
fn rgb565_words_are_the_pixels() {
    use embedded_graphics_core::pixelcolor::{IntoStorage, RgbColor};
    let mut px = [Rgb565::BLACK; 5];
    let w = Rgb565::as_rgb565_words(&mut px).expect("RGB565 is stored as words");
    assert_eq!(w.len(), 5);
    for (i, x) in w.iter_mut().enumerate() {
        *x = 0x1111 * i as u16;
    }
    for (i, p) in px.iter().enumerate() {
        assert_eq!(p.into_storage(), 0x1111 * i as u16);
    }
    let mut one = [Rgb565::BLACK];
    for word in 0..=u16::MAX {
        Rgb565::as_rgb565_words(&mut one).expect("words")[0] = word;
        assert_eq!(
            one[0],
            Rgb565::from_rgb565(u32::from(word) | 0xABCD_0000, 7, 9)
        );
        assert_eq!(one[0].into_storage(), word);
        let (r, g, b) = (one[0].r(), one[0].g(), one[0].b());
        assert_eq!(
            (u16::from(r) << 11) | (u16::from(g) << 5) | u16::from(b),
            word
        );
    }
    // Other formats are not words.
    assert!(Rgb888::as_rgb565_words(&mut [Rgb888::BLACK; 2]).is_none());
    assert!(Gray8::as_rgb565_words(&mut [Gray8::BLACK; 2]).is_none());
}
