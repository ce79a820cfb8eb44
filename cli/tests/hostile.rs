//! Hostile input through the binary: endless and huge files are refused with bounded memory,
//! errors carry their line and quote only the token at fault, and nothing from outside
//! reaches the Rust that `bake` writes except escaped.

mod common;

use std::os::unix::ffi::OsStrExt as _;
use std::path::Path;
use std::process::Command;

use common::{root, run_text, scene_file, temp_dir};

/// Runs the binary under a 256 MiB address-space limit (`ulimit -v`): a reader that grows
/// with its input dies of it (out-of-memory abort, not exit code 1).
fn run_limited(args: &[&str]) -> (i32, String) {
    let o = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 262144 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_microshade"))
        .args(args)
        .output()
        .expect("run microshade under sh");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn render_limited(scene: &Path) -> (i32, String) {
    run_limited(&["render", scene.to_str().unwrap(), "-o", "/dev/null"])
}

#[test]
fn dev_zero_is_refused_as_obj_and_as_scene() {
    let (_dir, scene) = scene_file("zero-obj", "[mesh]\nobj = \"/dev/zero\"\n");
    let (code, err) = render_limited(&scene);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("/dev/zero:line 1: the line is longer than 65536 bytes"),
        "{err}"
    );
    let (code, err) = run_limited(&["render", "/dev/zero", "-o", "/dev/null"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("longer than 16777216 bytes"), "{err}");
    let (code, err) = run_limited(&["bake", "/dev/zero", "--crease", "30"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("line 1: the line is longer"), "{err}");
}

#[test]
fn huge_files_are_refused() {
    let (dir, scene) = scene_file("huge", "[mesh]\nobj = \"huge.obj\"\n");
    // 200 MB, sparse: refused from its size before a byte is read.
    let f = std::fs::File::create(dir.join("huge.obj")).unwrap();
    f.set_len(200_000_000).unwrap();
    drop(f);
    let (code, err) = render_limited(&scene);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("200000000 bytes, longer than"), "{err}");
    // 40 MB of vertices, under the size cap: refused at the vertex limit, while streaming.
    let line = b"v 1.000000 2.000000 3.000000\n";
    let block: Vec<u8> = line.repeat(40_000_000 / line.len() / 100);
    let mut data = Vec::with_capacity(block.len() * 100);
    for _ in 0..100 {
        data.extend_from_slice(&block);
    }
    std::fs::write(dir.join("huge.obj"), &data).unwrap();
    drop(data);
    let (code, err) = render_limited(&scene);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("huge.obj:line 65537: more than 65536 vertices"),
        "{err}"
    );
    // A scene file past its cap.
    let big = dir.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(17 << 20).unwrap();
    drop(f);
    let (code, err) = render_limited(&big);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("longer than 16777216 bytes"), "{err}");
}

#[test]
fn non_utf8_matters_only_outside_comments() {
    let (dir, scene) = scene_file("latin1", "[mesh]\nobj = \"m.obj\"\n");
    let obj = dir.join("m.obj");
    std::fs::write(
        &obj,
        b"# caf\xe9\nv 0 0 0 # \xff\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 0, "a Latin-1 comment is fine: {err}");
    std::fs::write(&obj, b"v 0 0 0\nv 1 0 0\nv 0 1 0\ng caf\xe9\nf 1 2 3\n").unwrap();
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("m.obj:line 4: byte 0xe9 at column 6 is not UTF-8"),
        "{err}"
    );
    // TOML is UTF-8 throughout: an error, with its position.
    let (_dir, scene) = scene_file("latin1-scene", "");
    std::fs::write(&scene, b"# a scene\n# caf\xe9\n[mesh]\nshape = \"cube\"\n").unwrap();
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("scene.toml:2:6: byte 0xe9 is not UTF-8"),
        "{err}"
    );
}

/// A file that is neither OBJ nor TOML, read through a symlink: the message shows a short
/// token at most, never the line.
#[test]
fn messages_quote_only_the_token() {
    let dir = temp_dir("secret");
    let secret = dir.join("secret.txt");
    std::fs::write(
        &secret,
        "root:x:0:0:root:/root:/bin/bash\nda3m0n pass=hunter2 more words\n",
    )
    .unwrap();
    let link_obj = dir.join("mesh.obj");
    std::os::unix::fs::symlink(&secret, &link_obj).unwrap();
    let link_scene = dir.join("scene.toml");
    std::os::unix::fs::symlink(&secret, &link_scene).unwrap();

    let (code, _, err) = run_text(&["render", link_scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(err.contains("scene.toml:1:"), "{err}");
    assert!(
        !err.contains("/bin/bash") && !err.contains("hunter2"),
        "{err}"
    );

    let (code, _, err) = run_text(&["bake", link_obj.to_str().unwrap(), "--crease", "30"]);
    assert_eq!(code, 1);
    assert!(err.contains("mesh.obj:line 1:"), "{err}");
    assert!(
        !err.contains("/bin/bash") && !err.contains("hunter2"),
        "{err}"
    );

    std::fs::write(
        &secret,
        "v 0 0 0\nv 1 0 pass=hunter2-and-then-a-long-tail\n",
    )
    .unwrap();
    let (code, _, err) = run_text(&["bake", link_obj.to_str().unwrap(), "--crease", "30"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("mesh.obj:line 2: `pass=hunter2-and-then-a-…`"),
        "{err}"
    );
    assert!(!err.contains("long-tail"), "{err}");

    // A TOML value error quotes the value, shortened, not its line.
    let (_d, scene) = scene_file(
        "long-value",
        "[mesh]\nshape = \"cube\"\n[material]\nshininess = 12345678901234567890123456789 # note\n",
    );
    let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(err.contains("scene.toml:4:13:"), "{err}");
    assert!(!err.contains("# note"), "{err}");
}

#[test]
fn inline_triangle_errors_have_lines() {
    let cases = [
        // Two corners at one position (welded): the library rejects the triangle.
        (
            "[mesh]\ntriangles = [\n  [0, 0, 0, 1, 0, 0, 0, 1, 0],\n  [0, 0, 0, 1, 0, 0, 1, 0, 0],\n]\n",
            "mesh.triangles: triangle 1 at line 4 uses one vertex twice",
        ),
        // Beyond the mesh range (±16384) but within the vector range.
        (
            "[mesh]\ntriangles = [\n  [0, 0, 0, 1, 0, 0, 0, 1, 0],\n\n  [0, 0, 0, 20000, 0, 0, 0, 1, 0],\n]\n",
            "mesh.triangles: the vertex at line 5 at [20000.0, 0.0, 0.0] lies outside ±16384",
        ),
        // Beyond any vector: refused while reading, with the line and the corner.
        (
            "[mesh]\ntriangles = [\n  [0, 0, 0, 1, 0, 0, 0, 1, 0],\n  [0, 0, 0, 1, 0, 0, 0, 1e9, 0],\n]\n",
            ":4:3: key `mesh.triangles[1]`: corner 2:",
        ),
    ];
    for (text, needle) in cases {
        let (_d, scene) = scene_file("inline", text);
        let (code, _, err) = run_text(&["render", scene.to_str().unwrap(), "-o", "/dev/null"]);
        assert_eq!(code, 1, "{err}");
        assert!(err.contains(needle), "{needle}: {err}");
    }
}

// ---- bake: what reaches the generated Rust ----

const TRIANGLE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n";

/// Bakes `TRIANGLE_OBJ` saved under `name`; returns the Rust text.
fn bake_named(dir: &Path, name: &[u8]) -> String {
    let path = dir.join(std::ffi::OsStr::from_bytes(name));
    std::fs::write(&path, TRIANGLE_OBJ).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_microshade"))
        .arg("bake")
        .arg(&path)
        .args(["--crease", "30", "--name", "MESH"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).expect("bake writes UTF-8")
}

/// The items of a Rust file, doc attributes removed, as tokens: what the compiler builds.
fn code_of(text: &str) -> String {
    let mut file = syn::parse_file(text).expect("bake writes a valid Rust file");
    assert!(file.attrs.is_empty(), "no inner attributes");
    for item in &mut file.items {
        let syn::Item::Const(c) = item else {
            panic!("only consts, found {}", quote::quote!(#item));
        };
        assert!(
            c.attrs.iter().all(|a| a.path().is_ident("doc")),
            "only doc comments on {}",
            c.ident
        );
        c.attrs.clear();
    }
    let names: Vec<String> = file
        .items
        .iter()
        .map(|i| match i {
            syn::Item::Const(c) => c.ident.to_string(),
            _ => unreachable!(),
        })
        .collect();
    assert_eq!(names, ["MESH_POSITIONS", "MESH_NORMALS", "MESH_TRIANGLES"]);
    quote::quote!(#file).to_string()
}

/// The arguments the header's "Regenerate with" line gives to a shell (bash, as `$'…'` is
/// not in every `sh` yet).
fn shell_words(text: &str) -> Vec<Vec<u8>> {
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("//     microshade bake "))
        .expect("a regenerate line");
    let o = Command::new("bash")
        .arg("-c")
        .arg(format!("printf '%s\\0' {line}"))
        .output()
        .expect("bash");
    assert!(o.status.success(), "{line}");
    o.stdout
        .split(|&b| b == 0)
        .filter(|w| !w.is_empty())
        .map(<[u8]>::to_vec)
        .collect()
}

#[test]
fn bake_escapes_every_file_name() {
    let dir = temp_dir("bake-names");
    let reference = code_of(&bake_named(dir.path(), b"plain.obj"));
    let names: [&[u8]; 8] = [
        b"plain.obj",
        b"evil\npub const INJECTED: u8 = 0;\n#.obj",
        b"evil\r\n#![no_std].obj",
        b"quotes \" and ' and `.obj",
        b"$(touch pwned) `id` ; rm -rf x.obj",
        b"latin1 caf\xe9 \xff.obj",
        "bidi \u{202e}jbo.txt and \u{2028} separator.obj".as_bytes(),
        b"back\\slash\\n.obj",
    ];
    for name in names {
        let text = bake_named(dir.path(), name);
        let shown = String::from_utf8_lossy(name);
        // The compiler sees the same items whatever the name.
        assert_eq!(code_of(&text), reference, "{shown:?}");
        // Every line that is not a comment is the same as for a plain name.
        let code_lines = |t: &str| -> Vec<String> {
            t.lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .map(String::from)
                .collect()
        };
        assert_eq!(
            code_lines(&text),
            code_lines(&bake_named(dir.path(), b"plain.obj")),
            "{shown:?}"
        );
        // rustc rejects bidirectional controls even in comments; no control character at all.
        assert!(
            !text.chars().any(|c| (c.is_control() && c != '\n')
                || ('\u{202a}'..='\u{202e}').contains(&c)
                || ('\u{2066}'..='\u{2069}').contains(&c)
                || c == '\u{2028}'
                || c == '\u{2029}'),
            "{shown:?}"
        );
        // The regenerate command, pasted into a shell, names this very file.
        let words = shell_words(&text);
        assert_eq!(words[0], name, "{shown:?}: {:?}", text.lines().nth(1));
        assert_eq!(
            words[1..],
            [
                &b"--crease"[..],
                b"30",
                b"--name",
                b"MESH",
                b"--weighting",
                b"angle"
            ],
            "{shown:?}"
        );
    }
    // A file name cannot hold `/` (so no `*/` either), but the library function takes any
    // bytes: names with block-comment markers and doc-comment starts write the same code.
    let obj = microshade_cli::obj::parse(TRIANGLE_OBJ).unwrap();
    let opts = microshade_cli::bake::BakeOptions {
        crease: Some(30.0),
        name: "MESH".into(),
        weighting: microshade_cli::scene::WeightingSpec::Angle,
        normalize: false,
    };
    for name in [
        &b"a */ pub const X: u8 = 0; /* b"[..],
        b"/* unclosed",
        b"x\n/// doc\n//! inner\npub const Y: u8 = 1;",
        b"dir/sub/../m.obj",
    ] {
        let text = microshade_cli::bake::bake(&obj, name, &opts).unwrap();
        assert_eq!(
            code_of(&text),
            reference,
            "{:?}",
            String::from_utf8_lossy(name)
        );
    }
    // The committed teapot, for the record, is still written as it was.
    let o = Command::new(env!("CARGO_BIN_EXE_microshade"))
        .current_dir(root().join("assets"))
        .args(["bake", "teapot.obj", "--crease", "60", "--name", "TEAPOT"])
        .output()
        .unwrap();
    assert!(o.stdout == include_bytes!("baked/teapot.rs"));
}
