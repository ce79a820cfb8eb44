//! The tool as users expect it: `--format rgb565` (PNG and raw `.bin`), OBJ `vn` normals,
//! `cull_face = "front_and_back"`, `--turntable N` (animated PNG) and `--stats`.
//!
//! `data/s1_sphere.obj` is benchmark scene S1's sphere as `../shared/bench/s1_mesh.py` writes
//! it (with normals); `data/S1_mesa_565.png` is S1 rendered by Mesa (llvmpipe) and quantized to
//! RGB565 (`../shared/bench/S1.md`): an image the library had no part in.

mod common;

use std::path::{Path, PathBuf};

use common::{render_565_with_renderer, root, run_text, scene_file, temp_dir};
use microshade_cli::image::RgbImage;
use microshade_cli::scene::Scene;

fn data(name: &str) -> PathBuf {
    root().join("cli/tests/data").join(name)
}

/// RGB565 to 8 bits by bit replication, as S1.md defines it (written out here, not taken
/// from the tool).
fn replicate(p: u16) -> [u8; 3] {
    let r = u32::from(p >> 11);
    let g = u32::from((p >> 5) & 0x3f);
    let b = u32::from(p & 0x1f);
    [
        (r * 8 + r / 4) as u8,
        (g * 4 + g / 16) as u8,
        (b * 8 + b / 4) as u8,
    ]
}

fn read_bin(path: &Path) -> Vec<u16> {
    std::fs::read(path)
        .unwrap()
        .chunks_exact(2)
        .map(|c| u16::from_le_bytes([c[0], c[1]]))
        .collect()
}

/// Renders through the binary; returns stdout.
fn render(scene: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, stdout, err) = run_text(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    stdout
}

/// The number after `label` in `--stats` output.
fn stat(stdout: &str, label: &str) -> u64 {
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix(label))
        .unwrap_or_else(|| panic!("no `{label}` in {stdout}"));
    line.trim_start()
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn rgb565_png_and_bin_on_s1() {
    let tmp = temp_dir("s1-565");
    let out = tmp.join("s1.png");
    let stdout = render(&data("s1.toml"), &out, &["--format", "rgb565", "--stats"]);
    let raw = read_bin(&tmp.join("s1.bin"));
    assert_eq!(raw.len(), 240 * 240, "one u16 per pixel");
    // The PNG is the .bin expanded by bit replication.
    let png = RgbImage::load_png(&out).unwrap();
    let expanded: Vec<[u8; 3]> = raw.iter().map(|&p| replicate(p)).collect();
    assert!(
        png.pixels == expanded,
        "PNG is not the .bin, bit-replicated"
    );
    // It is what the library's RGB565 framebuffer holds after `Renderer::draw_mesh`.
    let (scene, mesh) = microshade_cli::load_scene(&data("s1.toml")).unwrap();
    let direct = render_565_with_renderer(&scene, &mesh.mesh().unwrap(), 0);
    assert!(raw == direct, "the .bin differs from Framebuffer<Rgb565>");

    // Against Mesa: S1 covers 32720 pixels there; 264 of its 960 triangles face the camera.
    let mesa = RgbImage::load_png(&data("S1_mesa_565.png")).unwrap();
    let covered = raw.iter().filter(|&&p| p != 0).count();
    let mesa_covered = mesa.pixels.iter().filter(|&&p| p != [0; 3]).count();
    assert_eq!(mesa_covered, 32720);
    assert!(covered.abs_diff(mesa_covered) <= 16, "{covered} covered");
    let (mut both, mut exact, mut worst) = (0, 0, 0);
    for (&p, m) in raw.iter().zip(&mesa.pixels) {
        if p == 0 || *m == [0; 3] {
            continue;
        }
        both += 1;
        let ours = [p >> 11, (p >> 5) & 0x3f, p & 0x1f];
        let theirs = [m[0] >> 3, m[1] >> 2, m[2] >> 3].map(u16::from);
        let steps = (0..3).map(|k| ours[k].abs_diff(theirs[k])).max().unwrap();
        worst = worst.max(steps);
        exact += usize::from(steps == 0);
    }
    let share = exact as f64 / both as f64;
    // Measured: 89.8 % (the RGB565 path interpolates 5- and 6-bit levels; the 8-bit path,
    // quantized afterwards, matches 99.5 %).
    assert!(share > 0.89, "{exact} of {both} pixels exact");
    assert_eq!(worst, 1, "never more than one step off");

    assert_eq!(stat(&stdout, "triangles drawn:"), 264);
    assert!(stdout.contains("of 960 submitted (696 culled"), "{stdout}");
    assert_eq!(stat(&stdout, "covered pixels:"), covered as u64);
    assert!(stdout.contains("time: "), "{stdout}");
}

/// `vn` in a file are the mesh's normals (normalized); `normals = "crease"` recomputes them.
#[test]
fn obj_normals_are_honoured() {
    let text = std::fs::read_to_string(data("s1_sphere.obj")).unwrap();
    let vn: Vec<[f64; 3]> = text
        .lines()
        .filter_map(|l| l.strip_prefix("vn "))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|c| c.parse().unwrap()).collect();
            let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [v[0] / len, v[1] / len, v[2] / len]
        })
        .collect();
    assert_eq!(vn.len(), 482);
    let (_, file) = microshade_cli::load_scene(&data("s1.toml")).unwrap();
    assert_eq!(file.positions.len(), 482, "one vertex per (v, vn) pair");
    assert_eq!(file.triangles.len(), 960);
    // Every `f` corner of this file uses the same index for v and vn: vertex i has vn i.
    for (n, want) in file.normals.iter().zip(&vn) {
        let got = [n.x, n.y, n.z].map(|c| c.to_num::<f64>());
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() <= 1.0 / 65536.0,
                "{got:?} {want:?}"
            );
        }
    }
    // The same file with crease normals: other (area/angle-weighted) normals.
    let s = std::fs::read_to_string(data("s1.toml")).unwrap();
    let crease = Scene::parse(
        &s.replace(
            "obj = \"s1_sphere.obj\"",
            "obj = \"s1_sphere.obj\"\nnormals = \"crease\"",
        ),
        &data(""),
    )
    .unwrap();
    let creased = microshade_cli::meshdata::build(&crease.mesh, &crease.base_dir).unwrap();
    let differ = creased
        .normals
        .iter()
        .zip(&file.normals)
        .filter(|(a, b)| a != b)
        .count();
    assert!(differ > 400, "only {differ} normals differ");
    // A `crease` key alone also asks for crease normals.
    let given = Scene::parse(
        &s.replace(
            "obj = \"s1_sphere.obj\"",
            "obj = \"s1_sphere.obj\"\ncrease = 180",
        ),
        &data(""),
    )
    .unwrap();
    let given = microshade_cli::meshdata::build(&given.mesh, &given.base_dir).unwrap();
    assert_eq!(given.normals, creased.normals);
}

#[test]
fn normals_key_errors() {
    let dir = temp_dir("normals-errors");
    std::fs::write(
        dir.join("half.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("flat.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    for (text, needle) in [
        (
            "[mesh]\nobj = \"half.obj\"\nnormals = \"file\"\n",
            "half.obj: the face at line 7 gives no normals",
        ),
        (
            "[mesh]\nobj = \"flat.obj\"\n",
            "flat.obj: the normal at line 4 has no direction",
        ),
        (
            "[mesh]\nshape = \"cube\"\nnormals = \"file\"\n",
            "`normals` applies to `obj` meshes only",
        ),
        (
            "[mesh]\nobj = \"half.obj\"\nnormals = \"file\"\ncrease = 30\n",
            "`crease` and `weighting` need `normals = \"crease\"`",
        ),
        (
            "[mesh]\nobj = \"half.obj\"\nnormals = \"vn\"\n",
            "unknown variant `vn`",
        ),
    ] {
        let scene = dir.join("scene.toml");
        std::fs::write(&scene, text).unwrap();
        let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
        assert_eq!(code, 1, "{text}: {err}");
        assert!(err.contains(needle), "{needle}: {err}");
    }
    // Without `normals`, a file whose faces do not all give normals gets crease normals.
    std::fs::write(dir.join("scene.toml"), "[mesh]\nobj = \"half.obj\"\n").unwrap();
    let (code, _, err) = run_text(&[
        "render",
        dir.join("scene.toml").to_str().unwrap(),
        "-o",
        "/dev/null",
    ]);
    assert_eq!(code, 0, "{err}");
}

const CUBE_SCENE: &str = r#"
cull_face = "CULL"
[image]
width = 64
height = 64
clear = [0.2, 0.4, 0.6]
[camera]
perspective = { fovy = 50, near = 1, far = 10 }
look_at = { eye = [2, 1.5, 3], center = [0, 0, 0] }
[light_model]
two_side = true
[[light]]
position = [1, 2, 3, 0]
[mesh]
shape = "torus"
"#;

#[test]
fn cull_front_and_back_draws_nothing_but_clears() {
    let mut covered = Vec::new();
    for cull in ["none", "back", "front", "front_and_back"] {
        let (dir, scene) = scene_file(&format!("cull-{cull}"), &CUBE_SCENE.replace("CULL", cull));
        let out = dir.join("out.png");
        let stdout = render(&scene, &out, &["--stats", "--format", "rgb565"]);
        let img = RgbImage::load_png(&out).unwrap();
        // [0.2, 0.4, 0.6] in RGB565 by GL's rule is (6, 25, 19); expanded (49, 101, 156).
        let c = img.pixels.iter().filter(|&&p| p != [49, 101, 156]).count();
        assert_eq!(stat(&stdout, "covered pixels:"), c as u64, "{cull}");
        covered.push((cull, c, stat(&stdout, "triangles drawn:")));
    }
    let [none, back, front, both] = covered[..] else {
        unreachable!()
    };
    assert!(back.1 > 500 && front.1 > 500, "{covered:?}");
    assert!(none.1 >= back.1.max(front.1), "{covered:?}");
    // Every submitted triangle is drawn with one of back or front culling (none is both).
    assert_eq!(back.2 + front.2, none.2, "{covered:?}");
    assert_eq!((both.1, both.2), (0, 0), "{covered:?}");
}

#[test]
fn turntable_writes_an_animated_png() {
    let dir = temp_dir("turntable");
    let text = std::fs::read_to_string(root().join("demo/teapot.toml")).unwrap();
    let obj = root().join("assets/teapot.obj");
    let text = text
        .replace("width = 240", "width = 64")
        .replace("height = 240", "height = 64")
        .replace(
            "\"../assets/teapot.obj\"",
            &format!("{:?}", obj.to_str().unwrap()),
        );
    assert!(text.contains("width = 64") && text.contains("height = 64"));
    let scene = dir.join("teapot.toml");
    std::fs::write(&scene, &text).unwrap();

    let anim = dir.join("anim.png");
    let stdout = render(&scene, &anim, &["--turntable", "4", "--stats"]);
    assert!(stdout.contains(", 4 frames"), "{stdout}");
    let frames = decode_apng(&anim);
    assert_eq!(frames.len(), 4);
    // Frame k is the scene with one more transform: a turn of 90k° about the model's y axis.
    for (k, frame) in frames.iter().enumerate() {
        let still = dir.join(&format!("still{k}.png"));
        let turned = dir.join(&format!("turned{k}.toml"));
        let extra = format!("[[transform]]\nrotate = [{}, 0, 1, 0]\n[mesh]", 90 * k);
        std::fs::write(&turned, text.replacen("[mesh]", &extra, 1)).unwrap();
        render(&turned, &still, &[]);
        let want = RgbImage::load_png(&still).unwrap();
        assert!(frame.pixels == want.pixels, "frame {k}");
    }
    assert!(frames[0].pixels != frames[1].pixels && frames[1].pixels != frames[2].pixels);
    let covered: usize = frames
        .iter()
        .map(|f| f.pixels.iter().filter(|&&p| p != f.pixels[0]).count())
        .sum();
    assert_eq!(stat(&stdout, "covered pixels:"), covered as u64);
    // With rgb565 the .bin holds the frames one after the other.
    render(&scene, &anim, &["--turntable", "2", "--format", "rgb565"]);
    let raw = read_bin(&dir.join("anim.bin"));
    let frames = decode_apng(&anim);
    assert_eq!(raw.len(), 2 * 64 * 64);
    let expanded: Vec<[u8; 3]> = raw.iter().map(|&p| replicate(p)).collect();
    assert!(expanded[..4096] == frames[0].pixels[..] && expanded[4096..] == frames[1].pixels[..]);
}

/// Every frame of an APNG (acTL present, each frame the full image).
fn decode_apng(path: &Path) -> Vec<RgbImage> {
    let file = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let n = reader
        .info()
        .animation_control()
        .expect("an animated PNG")
        .num_frames;
    let (w, h) = (reader.info().width, reader.info().height);
    let mut frames = Vec::new();
    for _ in 0..n {
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (w, h), "full-size frames");
        frames.push(RgbImage {
            width: w as u16,
            height: h as u16,
            pixels: buf[..info.buffer_size()]
                .chunks_exact(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect(),
        });
    }
    frames
}
