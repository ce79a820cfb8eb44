//! The results file of the emulator benchmark: `bench-fw/run.sh` writes one tab-separated
//! line per scene and target (`bench-fw/report.py --results`), with a header line:
//! `scene target frame clear vertex raster prepare setup pixels checksum agrees`.

use std::collections::HashMap;

/// One scene on one target.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FwRow {
    /// Instructions per frame (clear + vertex + raster).
    pub frame: u64,
    /// `Lighting::prepare`.
    pub prepare: u64,
    /// Covered pixels.
    pub pixels: u64,
    /// Checksum of the frame.
    pub checksum: String,
    /// Whether the target's frame equals the host's (`ok`); `-` on host lines.
    pub agrees: String,
}

/// The short target names of the Cortex-M0 and Cortex-M4F runs.
pub const M0: &str = "thumbv6m";
/// See [`M0`].
pub const M4F: &str = "thumbv7em";

/// Results by (scene, target).
#[derive(Clone, Debug, Default)]
pub struct FwResults {
    rows: HashMap<(String, String), FwRow>,
}

impl FwResults {
    /// Parses the file's text. Lines with a wrong number of fields or unreadable numbers are
    /// an error naming the line.
    pub fn parse(text: &str) -> Result<FwResults, String> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines
            .next()
            .ok_or("empty results file")?
            .split('\t')
            .collect();
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or(format!("no column {name}"))
        };
        let (scene, target, frame, prepare, pixels, checksum, agrees) = (
            col("scene")?,
            col("target")?,
            col("frame")?,
            col("prepare")?,
            col("pixels")?,
            col("checksum")?,
            col("agrees")?,
        );
        let mut rows = HashMap::new();
        for (n, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split('\t').collect();
            if f.len() != header.len() {
                return Err(format!("line {}: {} fields", n + 2, f.len()));
            }
            let num = |i: usize| {
                f[i].parse::<u64>()
                    .map_err(|e| format!("line {}: {}: {e}", n + 2, f[i]))
            };
            rows.insert(
                (f[scene].to_string(), f[target].to_string()),
                FwRow {
                    frame: num(frame)?,
                    prepare: num(prepare)?,
                    pixels: num(pixels)?,
                    checksum: f[checksum].to_string(),
                    agrees: f[agrees].to_string(),
                },
            );
        }
        Ok(FwResults { rows })
    }

    /// The result of `scene` on `target`, if the target ran it and agreed with the host.
    pub fn get(&self, scene: &str, target: &str) -> Option<&FwRow> {
        self.rows
            .get(&(scene.to_string(), target.to_string()))
            .filter(|r| r.agrees == "ok")
    }

    /// Whether there are no results.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Rows whose target disagreed with the host (scene, target).
    pub fn disagreements(&self) -> Vec<(String, String)> {
        let mut v: Vec<_> = self
            .rows
            .iter()
            .filter(|(_, r)| r.agrees != "ok" && r.agrees != "-")
            .map(|(k, _)| k.clone())
            .collect();
        v.sort();
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_run_sh_results() {
        let text = "scene\ttarget\tframe\tclear\tvertex\traster\tprepare\tsetup\tpixels\tchecksum\tagrees\n\
                    S1\thost-ns\t290000\t4000\t30000\t250000\t15000\t900\t32712\t0x8b08c126\t-\n\
                    S1\tthumbv7em\t3353633\t172900\t498765\t2681958\t209927\t1098\t32712\t0x8b08c126\tok\n\
                    S1-K32\tthumbv6m\t7101096\t1\t2\t3\t4\t5\t32712\t0xc0809e3f\tDIFF\n";
        let r = FwResults::parse(text).unwrap();
        assert_eq!(r.get("S1", M4F).map(|r| r.frame), Some(3_353_633));
        assert_eq!(r.get("S1", M4F).map(|r| r.prepare), Some(209_927));
        // A target that disagrees with the host is not used.
        assert!(r.get("S1-K32", M0).is_none());
        assert_eq!(
            r.disagreements(),
            vec![("S1-K32".to_string(), M0.to_string())]
        );
        assert!(FwResults::parse("scene\ttarget\nS1\n").is_err());
    }
}
