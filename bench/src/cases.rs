//! The configurations the `tradeoff` program renders.
//!
//! Every scene in every mode, with the defaults and one setting changed at a time:
//!
//! - the power-table size `K` (Gouraud and Phong; flat shading lights once per triangle and
//!   keeps the default), against the screen-linear reference;
//! - the subpixel bits, against the screen-linear reference rendered from the triangles
//!   snapped with the same bits;
//! - perspective-correct interpolation every 2^n pixels, against the perspective-correct
//!   reference, with the screen-linear default beside it (Gouraud and Phong on the floor, the
//!   sphere and S1);
//! - the Phong evaluation: quadratic Phong (`PhongEval::Quadratic`, second-order forward
//!   differences) with the tolerances in [`PHONG_TOLERANCES`] against exact per-pixel Phong
//!   (the default), against the screen-linear reference, on S1 and on the directional
//!   versions of the demo scenes ([`DIRECTIONAL_SCENES`]: quadratic Phong applies to
//!   directional lights only; these scenes are rendered in Phong shading alone).
//!
//! The configurations compared with each other (one Pareto front) are those of one scene,
//! mode and reference: a [`Group`].

use microshade::pipeline::{Interpolation, PhongEval, Shading};

use crate::fw;
use crate::render::{Config, DEFAULT_K, DEFAULT_SUBPIXEL_BITS, POW_TABLE_SIZES};

/// The scenes, in table order: the scenes crate's five demo scenes, its floor, the
/// directional versions of four demo scenes ([`DIRECTIONAL_SCENES`]), and the emulator
/// benchmark's S1 sphere.
pub const SCENES: [&str; 11] = [
    "sphere",
    "torus",
    "cube",
    "teapot",
    "bunny",
    "floor",
    "sphere-dir",
    "torus-dir",
    "teapot-dir",
    "bunny-dir",
    "S1",
];
/// Demo scenes with every positional light made directional
/// (`microshade_scenes::directional_scene`, see `render::scene`): rendered in Phong shading
/// only, with the defaults and the Phong evaluation sweep. (The cube is left out: its flat
/// faces have constant normals, which any quadratic fits exactly.)
pub const DIRECTIONAL_SCENES: [&str; 4] = ["sphere-dir", "torus-dir", "teapot-dir", "bunny-dir"];
/// Scenes with the Phong evaluation sweep: the directional scenes and S1 (whose light is
/// directional).
pub const PHONG_EVAL_SCENES: [&str; 5] =
    ["sphere-dir", "torus-dir", "teapot-dir", "bunny-dir", "S1"];
/// Scenes with the interpolation sweep.
pub const PERSPECTIVE_SCENES: [&str; 3] = ["sphere", "floor", "S1"];
/// The modes.
pub const MODES: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];
/// Subpixel bits swept.
pub const SUBPIXEL_BITS: [u32; 4] = [2, 3, 4, 6];
/// Perspective correction intervals swept (log2 of pixels).
pub const PERSPECTIVE_STEPS: [u8; 4] = [0, 2, 3, 4];
/// Quadratic Phong tolerances swept (eighths of an 8-bit level at the check points; 4 is
/// `PhongEval::QUADRATIC`, `u8::MAX` unchecked).
pub const PHONG_TOLERANCES: [u8; 4] = [0, 4, 16, u8::MAX];

/// Which reference a configuration is compared with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Reference {
    /// Screen-linear interpolation (the model the library's default implements).
    Linear,
    /// Perspective-correct interpolation.
    Perspective,
}

impl Reference {
    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Reference::Linear => "linear",
            Reference::Perspective => "persp",
        }
    }
}

/// The setting a case varies from the defaults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// None: the library's defaults.
    Default,
    /// The power-table size.
    PowTable,
    /// The subpixel bits.
    Subpixel,
    /// The interpolation.
    Interpolation,
    /// The Phong evaluation (quadratic Phong and its tolerance).
    PhongEval,
}

/// One configuration of one scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Case {
    /// The scene ([`SCENES`]).
    pub scene: &'static str,
    /// The configuration.
    pub config: Config,
    /// The reference it is compared with.
    pub reference: Reference,
    /// What it varies.
    pub sweep: Sweep,
}

/// Scene, mode and reference: the configurations on one front.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group {
    /// Scene.
    pub scene: &'static str,
    /// Mode.
    pub shading: Shading,
    /// Reference.
    pub reference: Reference,
}

impl Case {
    /// Its group.
    pub fn group(&self) -> Group {
        Group {
            scene: self.scene,
            shading: self.config.shading,
            reference: self.reference,
        }
    }

    /// The emulator scene that renders this configuration (S1 only): `S1-…` for Gouraud,
    /// `S2-…` for Phong, `S3-…` for flat, from `bench-fw`'s variants (the defaults are the
    /// variants binary's `-K128` controls).
    pub fn fw_variant(&self) -> Option<&'static fw::Variant> {
        if self.scene != "S1" {
            return None;
        }
        fw::VARIANTS.iter().find(|v| {
            v.scene.is_s123()
                && v.scene.shading() == self.config.shading
                && v.config.pow_entries == self.config.k
                && u32::from(v.config.subpixel_bits) == self.config.subpixel_bits
                && v.config.interpolation == self.config.interpolation
                && v.config.phong == self.config.phong
        })
    }
}

/// The name of a mode.
pub fn mode_name(s: Shading) -> &'static str {
    match s {
        Shading::Flat => "flat",
        Shading::Gouraud => "Gouraud",
        Shading::Phong => "Phong",
    }
}

/// Every case, in table order: by scene, mode, reference, then sweep.
pub fn all() -> Vec<Case> {
    let mut out = Vec::new();
    for scene in SCENES {
        let modes: &[Shading] = if DIRECTIONAL_SCENES.contains(&scene) {
            &[Shading::Phong]
        } else {
            &MODES
        };
        let directional = DIRECTIONAL_SCENES.contains(&scene);
        for &shading in modes {
            let d = Config::defaults(shading);
            let case = |config: Config, reference, sweep| Case {
                scene,
                config,
                reference,
                sweep,
            };
            out.push(case(d, Reference::Linear, Sweep::Default));
            if shading == Shading::Phong && PHONG_EVAL_SCENES.contains(&scene) {
                for tolerance in PHONG_TOLERANCES {
                    let phong = PhongEval::Quadratic { tolerance };
                    out.push(case(
                        Config { phong, ..d },
                        Reference::Linear,
                        Sweep::PhongEval,
                    ));
                }
            }
            if directional {
                continue;
            }
            if shading != Shading::Flat {
                for k in POW_TABLE_SIZES.into_iter().filter(|&k| k != DEFAULT_K) {
                    out.push(case(Config { k, ..d }, Reference::Linear, Sweep::PowTable));
                }
            }
            for subpixel_bits in SUBPIXEL_BITS
                .into_iter()
                .filter(|&b| b != DEFAULT_SUBPIXEL_BITS)
            {
                out.push(case(
                    Config { subpixel_bits, ..d },
                    Reference::Linear,
                    Sweep::Subpixel,
                ));
            }
            if shading != Shading::Flat && PERSPECTIVE_SCENES.contains(&scene) {
                out.push(case(d, Reference::Perspective, Sweep::Default));
                for log2_step in PERSPECTIVE_STEPS {
                    let interpolation = Interpolation::Perspective { log2_step };
                    out.push(case(
                        Config { interpolation, ..d },
                        Reference::Perspective,
                        Sweep::Interpolation,
                    ));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_s1_case_has_an_emulator_variant_with_its_settings() {
        let cases = all();
        let s1: Vec<&Case> = cases.iter().filter(|c| c.scene == "S1").collect();
        assert!(!s1.is_empty());
        for c in s1 {
            let v = c
                .fw_variant()
                .unwrap_or_else(|| panic!("no variant for {c:?}"));
            let base = match c.config.shading {
                Shading::Gouraud => "S1-",
                Shading::Phong => "S2-",
                Shading::Flat => "S3-",
            };
            assert!(v.name.starts_with(base), "{} for {c:?}", v.name);
            let expected = match (c.sweep, c.config.interpolation) {
                (Sweep::Default, _) => format!("{base}K128"),
                (Sweep::PowTable, _) => format!("{base}K{}", c.config.k),
                (Sweep::Subpixel, _) => format!("{base}sub{}", c.config.subpixel_bits),
                (Sweep::Interpolation, Interpolation::Perspective { log2_step }) => {
                    format!("{base}persp{log2_step}")
                }
                (Sweep::Interpolation, Interpolation::Linear) => unreachable!(),
                (Sweep::PhongEval, _) => match c.config.phong {
                    PhongEval::Quadratic { tolerance: 4 } => format!("{base}quad"),
                    PhongEval::Quadratic { tolerance: u8::MAX } => format!("{base}quad-unchecked"),
                    PhongEval::Quadratic { tolerance } => format!("{base}quad{tolerance}"),
                    PhongEval::Exact => unreachable!(),
                },
            };
            assert_eq!(v.name, expected);
        }
    }

    #[test]
    fn the_phong_evaluation_sweep_is_on_s1_and_the_directional_scenes() {
        let cases = all();
        for scene in PHONG_EVAL_SCENES {
            let q: Vec<u8> = cases
                .iter()
                .filter(|c| c.scene == scene && c.sweep == Sweep::PhongEval)
                .map(|c| {
                    assert_eq!(c.config.shading, Shading::Phong);
                    assert_eq!(c.reference, Reference::Linear);
                    match c.config.phong {
                        PhongEval::Quadratic { tolerance } => tolerance,
                        PhongEval::Exact => panic!("{c:?}"),
                    }
                })
                .collect();
            assert_eq!(q, PHONG_TOLERANCES, "{scene}");
        }
        // Only there; and the directional scenes are Phong only.
        assert!(cases
            .iter()
            .filter(|c| c.config.phong != PhongEval::Exact)
            .all(|c| PHONG_EVAL_SCENES.contains(&c.scene)));
        assert!(cases
            .iter()
            .filter(|c| DIRECTIONAL_SCENES.contains(&c.scene))
            .all(|c| c.config.shading == Shading::Phong
                && matches!(c.sweep, Sweep::Default | Sweep::PhongEval)));
        // The S1 ones run as S2-quad0, S2-quad, S2-quad16 and S2-quad-unchecked.
        let names: Vec<&str> = cases
            .iter()
            .filter(|c| c.scene == "S1" && c.sweep == Sweep::PhongEval)
            .map(|c| c.fw_variant().expect("variant").name)
            .collect();
        assert_eq!(
            names,
            ["S2-quad0", "S2-quad", "S2-quad16", "S2-quad-unchecked"]
        );
    }

    #[test]
    fn directional_scenes_exist_and_have_only_directional_lights() {
        for name in DIRECTIONAL_SCENES {
            let Some(s) = crate::render::scene(name) else {
                // The teapot and the bunny need the scenes crate's assets.
                continue;
            };
            assert_eq!(s.name, name);
            assert!(s
                .lights
                .iter()
                .all(|l| matches!(l.position, microshade::light::LightPosition::Directional(_))));
        }
    }

    #[test]
    fn other_scenes_have_no_emulator_variant() {
        assert!(all()
            .iter()
            .filter(|c| c.scene != "S1")
            .all(|c| c.fw_variant().is_none()));
    }

    #[test]
    fn cases_are_distinct_and_each_group_has_its_default() {
        let cases = all();
        for (i, a) in cases.iter().enumerate() {
            for b in &cases[i + 1..] {
                assert!(a != b, "{a:?} twice");
            }
        }
        for c in &cases {
            let g = c.group();
            assert!(
                cases
                    .iter()
                    .any(|d| d.group() == g && d.config.is_default()),
                "{g:?}"
            );
        }
    }
}
