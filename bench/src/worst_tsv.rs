//! The worst-case suite's figures per mode as tab-separated values: `worst` writes them beside
//! `docs/worst-cases.md`, and `tradeoff` leads `docs/tradeoff.md` with them, so the report's
//! max-error table is the suite's output, not a copy of it.

use crate::worst::Summary;

/// The columns, in order (the first line of the file).
pub const HEADER: &str =
    "mode\timages\tpixels\tmax\tmax_away\tover1_away\timages_over1\tsum\tcoverage_mismatch\tseed";

/// One mode's figures over the suite.
#[derive(Clone, Debug, PartialEq)]
pub struct SuiteRow {
    /// The mode's name (`gouraud`, `phong-persp16`, `quad4`, …).
    pub mode: String,
    /// Images (scenes) measured.
    pub images: u64,
    /// Pixels compared.
    pub pixels: u64,
    /// Largest error, levels.
    pub max: u8,
    /// Largest error away from the spot cutoff and the `N·L > 0` gate.
    pub max_away: u8,
    /// Pixels more than one level off (away from the discontinuities).
    pub over1_away: u64,
    /// Images with such a pixel.
    pub images_over1: u64,
    /// Sum of the channel errors.
    pub sum: u64,
    /// Pixels only one of the two images covers.
    pub coverage_mismatch: u64,
    /// The suite's seed.
    pub seed: u64,
}

impl SuiteRow {
    /// Mean channel error, levels.
    pub fn mean(&self) -> f64 {
        self.sum as f64 / (3 * self.pixels).max(1) as f64
    }

    /// Share of the compared pixels more than one level off.
    pub fn share_over1(&self) -> f64 {
        self.over1_away as f64 / self.pixels.max(1) as f64
    }
}

/// The file's text for the suite's summaries.
pub fn write(seed: u64, rows: &[Summary]) -> String {
    let mut s = format!("{HEADER}\n");
    for r in rows {
        s.push_str(&format!(
            "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{seed:#x}\n",
            r.name,
            r.images,
            r.pixels,
            r.max,
            r.max_away,
            r.over1_away,
            r.images_over1,
            r.sum,
            r.coverage_mismatch
        ));
    }
    s
}

/// Parses what [`write`] wrote; an error names the line.
pub fn read(text: &str) -> Result<Vec<SuiteRow>, String> {
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Err("not a worst-case summary: the header differs".into());
    }
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.is_empty()) {
        let f: Vec<&str> = line.split('\t').collect();
        let bad = |what: &str| format!("line {}: {what}", i + 2);
        if f.len() != 10 {
            return Err(bad("wrong number of fields"));
        }
        let n = |k: usize| {
            f[k].parse::<u64>()
                .map_err(|e| bad(&format!("field {k}: {e}")))
        };
        let level = |k: usize| {
            f[k].parse::<u8>()
                .map_err(|e| bad(&format!("field {k}: {e}")))
        };
        rows.push(SuiteRow {
            mode: f[0].to_string(),
            images: n(1)?,
            pixels: n(2)?,
            max: level(3)?,
            max_away: level(4)?,
            over1_away: n(5)?,
            images_over1: n(6)?,
            sum: n(7)?,
            coverage_mismatch: n(8)?,
            seed: u64::from_str_radix(f[9].trim_start_matches("0x"), 16)
                .map_err(|e| bad(&format!("seed: {e}")))?,
        });
    }
    if rows.is_empty() {
        return Err("no mode in the summary".into());
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_refusals() {
        let text = format!("{HEADER}\nphong\t2\t100\t9\t1\t3\t1\t30\t0\t0x5ca1ab1e\n");
        let rows = read(&text).unwrap();
        assert_eq!(rows.len(), 1);
        assert_eq!(
            (rows[0].max, rows[0].max_away, rows[0].over1_away),
            (9, 1, 3)
        );
        assert!((rows[0].mean() - 0.1).abs() < 1e-12);
        assert!((rows[0].share_over1() - 0.03).abs() < 1e-12);
        assert_eq!(rows[0].seed, 0x5ca1_ab1e);
        assert!(
            read(&format!("{HEADER}\n")).is_err(),
            "an empty summary is refused"
        );
        assert!(read("mode\n").is_err());
        assert!(read(&format!("{HEADER}\nphong\t2\n")).is_err());
    }
}
