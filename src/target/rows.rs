//! Which rows of a buffer a frame touched: a fixed 256-bit map, so that the next frame clears
//! only those rows and a display driver sends only the rows that changed.
//!
//! The map has 256 entries whatever the buffer's height: each stands for `2^shift` rows, the
//! smallest power of two for which 256 entries cover the buffer (one row per entry up to 256
//! rows, which is every display this crate targets; 2 rows up to 512, and so on). A group is
//! marked when any of its rows is written; clearing a whole group rewrites rows that already
//! hold the background, which changes nothing.

use core::ops::Range;

/// Entries of the map.
const GROUPS: usize = 256;

/// A set of rows of one buffer: 256 entries of `2^shift` rows each, the smallest power of two
/// for which 256 entries cover the buffer (one row per entry up to 256 rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rows {
    bits: [u32; GROUPS / 32],
    /// The first row of the buffer: entries are relative to it.
    start: u16,
    /// Rows held by the buffer.
    height: u16,
    /// Rows per entry: `2^shift`.
    shift: u8,
}

impl Rows {
    /// No rows of a buffer holding `height` rows from `start`.
    pub(crate) const fn none(start: u16, height: u16) -> Rows {
        let mut shift = 0;
        while shift < 8 && (height as usize) > GROUPS << shift {
            shift += 1;
        }
        Rows {
            bits: [0; GROUPS / 32],
            start,
            height,
            shift,
        }
    }

    /// Every row of a buffer holding `height` rows from `start`.
    pub(crate) const fn all(start: u16, height: u16) -> Rows {
        let mut r = Rows::none(start, height);
        let groups = (height as usize).div_ceil(1 << r.shift);
        let mut g = 0;
        while g < groups {
            r.bits[g >> 5] |= 1 << (g & 31);
            g += 1;
        }
        r
    }

    /// Marks the row `local` rows below the buffer's first: one load, an OR and one store.
    #[inline(always)]
    pub(crate) fn mark(&mut self, local: u16) {
        let g = usize::from(local >> self.shift);
        if let Some(w) = self.bits.get_mut(g >> 5) {
            *w |= 1 << (g & 31);
        }
    }

    /// Moves the set with its buffer (a band moved to other rows): the same local rows.
    pub(crate) fn set_start(&mut self, start: u16) {
        self.start = start;
    }

    /// The rows of either set (of the same buffer).
    pub fn union(&self, other: &Rows) -> Rows {
        let mut r = *self;
        for (a, b) in r.bits.iter_mut().zip(other.bits) {
            *a |= b;
        }
        r
    }

    /// Whether no row is in the set.
    pub fn is_empty(&self) -> bool {
        self.bits.iter().all(|&w| w == 0)
    }

    /// Whether image row `y` is in the set.
    pub fn contains(&self, y: u16) -> bool {
        let Some(local) = y.checked_sub(self.start).filter(|&l| l < self.height) else {
            return false;
        };
        let g = usize::from(local >> self.shift);
        self.bits
            .get(g >> 5)
            .is_some_and(|w| w & (1 << (g & 31)) != 0)
    }

    /// The number of image rows in the set.
    pub fn count(&self) -> u32 {
        self.runs().map(|r| u32::from(r.end - r.start)).sum()
    }

    /// The set as ranges of image rows, top to bottom, each maximal: one address window
    /// for a display driver per range.
    pub fn runs(&self) -> RowRuns<'_> {
        RowRuns { rows: self, g: 0 }
    }

    fn has_group(&self, g: usize) -> bool {
        self.bits
            .get(g >> 5)
            .is_some_and(|w| w & (1 << (g & 31)) != 0)
    }

    /// Local rows of group `g`, clipped to the buffer.
    fn group_rows(&self, g: usize) -> Range<u16> {
        let lo = (g << self.shift).min(usize::from(self.height));
        let hi = ((g + 1) << self.shift).min(usize::from(self.height));
        lo as u16..hi as u16
    }

    /// The set as ranges of rows local to the buffer (row 0 = its first).
    pub(crate) fn local_runs(&self) -> impl Iterator<Item = Range<u16>> + '_ {
        self.runs()
            .map(move |r| (r.start - self.start)..(r.end - self.start))
    }
}

/// The maximal ranges of a [`Rows`] set, top to bottom (from [`Rows::runs`]).
#[derive(Clone, Debug)]
pub struct RowRuns<'a> {
    rows: &'a Rows,
    g: usize,
}

impl Iterator for RowRuns<'_> {
    type Item = Range<u16>;

    fn next(&mut self) -> Option<Range<u16>> {
        let r = self.rows;
        while self.g < GROUPS && !r.has_group(self.g) {
            self.g += 1;
        }
        if self.g >= GROUPS {
            return None;
        }
        let first = self.g;
        while self.g < GROUPS && r.has_group(self.g) {
            self.g += 1;
        }
        let lo = r.group_rows(first).start;
        let hi = r.group_rows(self.g - 1).end;
        if lo >= hi {
            self.g = GROUPS;
            return None;
        }
        // Local rows fit u16 and `start + height` does too (a buffer's rows are a `Range<u16>`).
        Some(r.start.saturating_add(lo)..r.start.saturating_add(hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_runs_and_groups() {
        let mut r = Rows::none(10, 240);
        assert!(r.is_empty());
        for y in [0, 1, 2, 7, 239] {
            r.mark(y);
        }
        let runs: heapless::Vec<Range<u16>, 8> = r.runs().collect();
        assert_eq!(runs.as_slice(), &[10..13, 17..18, 249..250]);
        assert_eq!(r.count(), 5);
        assert!(r.contains(12) && !r.contains(13) && !r.contains(9) && !r.contains(250));
        // 600 rows (more than 2 · 256): four rows per entry.
        let mut t = Rows::none(0, 600);
        t.mark(5);
        t.mark(599);
        let runs: heapless::Vec<Range<u16>, 8> = t.runs().collect();
        assert_eq!(runs.as_slice(), &[4..8, 596..600]);
        // 501 rows: two per entry, the last group clipped to the buffer.
        let mut v = Rows::none(0, 501);
        v.mark(500);
        assert_eq!(v.runs().next(), Some(500..501));
        // 16384 rows: 64 per entry; every row falls in the map.
        let mut u = Rows::none(0, 16384);
        u.mark(16383);
        assert!(u.contains(16383) && u.contains(16320) && !u.contains(16319));
        assert_eq!(Rows::all(0, 600).count(), 600);
        assert_eq!(Rows::all(3, 5).runs().next(), Some(3..8));
    }

    /// Each operation against the set it must make, written out by hand.
    #[test]
    fn operations_make_the_sets_they_name() {
        let mut a = Rows::none(10, 240);
        a.mark(0);
        assert!(!a.is_empty() && a.contains(10));
        let mut b = Rows::none(10, 240);
        b.mark(7);
        let u = a.union(&b);
        let runs: heapless::Vec<Range<u16>, 8> = u.runs().collect();
        assert_eq!(runs.as_slice(), &[10..11, 17..18]);
        // Moved with its band: the same local rows, now from row 100.
        let mut m = u;
        m.set_start(100);
        let runs: heapless::Vec<Range<u16>, 8> = m.runs().collect();
        assert_eq!(runs.as_slice(), &[100..101, 107..108]);
        assert!(m.contains(107) && !m.contains(17));
        // Every row is the set of every row marked, and nothing past the buffer: 5 rows, and
        // 501 rows at two a group (the last group half outside).
        for h in [5u16, 240, 501] {
            let mut each = Rows::none(0, h);
            for y in 0..h {
                each.mark(y);
            }
            assert_eq!(Rows::all(0, h), each, "{h} rows");
            assert!(!Rows::all(0, h).contains(h), "{h} rows");
        }
    }

    /// The runs relative to the buffer's first row, written out by hand: a buffer from row 10
    /// with local rows 0–2, 7 and its last (239) marked, and the same set moved to row 1.
    #[test]
    fn local_runs_count_from_the_buffers_first_row() {
        let mut r = Rows::none(10, 240);
        for y in [0, 1, 2, 7, 239] {
            r.mark(y);
        }
        let local: heapless::Vec<Range<u16>, 8> = r.local_runs().collect();
        assert_eq!(local.as_slice(), &[0..3, 7..8, 239..240]);
        r.set_start(1);
        let local: heapless::Vec<Range<u16>, 8> = r.local_runs().collect();
        assert_eq!(local.as_slice(), &[0..3, 7..8, 239..240]);
    }
}
