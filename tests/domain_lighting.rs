//! The lighting over its whole domain: any light model, material and lights (every field
//! over its whole range, positions and directions any `Vec3`), evaluated at any point with any
//! normal from either side. No panic (this debug profile checks overflow), and every channel
//! in [0, 1] as `Lighting::shade` documents.

mod domain_support;

use domain_support::Rng;
use microshade::light::{Facing, LightError, Lighting};
use microshade::math::Unit;

#[test]
fn any_lighting_at_any_point() {
    let mut rng = Rng::new(40);
    let mut lit = 0u64;
    for _ in 0..20_000 {
        let lights: Vec<_> = (0..rng.below(10)).map(|_| rng.light()).collect();
        let (model, material) = (rng.model(), rng.material());
        let lighting = Lighting::<8, 32>::prepare(&model, &lights, &material);
        let lighting = match lighting {
            Ok(l) => {
                assert!(lights.len() <= 8);
                l
            }
            Err(e) => {
                let want = LightError::TooManyLights {
                    given: lights.len(),
                    max: 8,
                };
                assert_eq!(e, want);
                continue;
            }
        };
        for _ in 0..50 {
            let (p, n) = (rng.vec3(), rng.vec3());
            let facing = rng.pick(&[Facing::Front, Facing::Back]);
            let c = lighting.shade(p, n, facing);
            for ch in [c.r, c.g, c.b] {
                assert!(ch <= Unit::ONE, "{c:?}");
            }
            lit += u64::from(c.to_rgb888().iter().any(|&v| v > 0));
        }
    }
    // Not everything black: the generator reaches the lit paths.
    assert!(lit > 50_000, "{lit}");
}
