//! The OBJ and scene fuzz targets' properties (`fuzz/src/parsers.rs`: no panic, errors at a
//! line of the text, accepted input consistent, and for accepted scenes the mesh and a small
//! render) over seeded random texts. Random bytes rarely get past a parser's first token, so
//! the texts are assembled from the formats' own statements and keys, with values drawn from
//! both sides of every documented limit, and with stray bytes mixed in.

#[path = "../../tests/fuzz_seeded/mod.rs"]
mod fuzz_seeded;
#[allow(dead_code)]
#[path = "../../fuzz/src/parsers.rs"]
mod parsers;

/// Choices from a generator seeded by a case's bytes; a clean text draws only valid values,
/// so that a good share of the texts get past the parser.
struct Pick {
    state: u64,
    clean: bool,
}

impl Pick {
    fn new(data: &[u8]) -> Self {
        let state = data.iter().fold(0xCBF2_9CE4_8422_2325u64, |h, &b| {
            (h ^ u64::from(b)).wrapping_mul(0x100_0000_01B3)
        }) | 1;
        let clean = data.first().is_some_and(|b| b & 1 == 0);
        Pick { state, clean }
    }
    fn num(&mut self) -> &'static str {
        if self.clean {
            self.of(&["0", "1", "0.5", "2", "3.5", "0.1", "0.75", "10"])
        } else {
            self.of(NUMBERS)
        }
    }
    /// A vector component.
    fn comp(&mut self) -> &'static str {
        if self.clean {
            self.of(&[
                "0", "1", "-1", "0.5", "-0.25", "2", "3.5", "0.1", "-0.75", "10",
            ])
        } else {
            self.of(NUMBERS)
        }
    }
    fn int(&mut self) -> &'static str {
        if self.clean {
            self.of(&["1", "2", "3", "4", "8", "16", "24", "32"])
        } else {
            self.of(NUMBERS)
        }
    }
    fn n(&mut self, n: usize) -> usize {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        (self.state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 33) as usize % n.max(1)
    }
    fn of<'s>(&mut self, xs: &[&'s str]) -> &'s str {
        xs[self.n(xs.len())]
    }
    fn chance(&mut self, in_n: usize) -> bool {
        self.n(in_n) == 0
    }
}

const NUMBERS: &[&str] = &[
    "0",
    "1",
    "-1",
    "0.5",
    "-0.25",
    "2",
    "3.5",
    "16384",
    "16385",
    "-16384.5",
    "32767",
    "32768",
    "65536",
    "1e10",
    "-1e-10",
    "1e38",
    "1e39",
    "3.4e38",
    "nan",
    "inf",
    "-inf",
    "-0",
    "128",
    "129",
    "255",
    "256",
    "2048",
    "2049",
    "0.1",
    "1e-45",
    "99999999999999999999",
];

fn obj_text(p: &mut Pick) -> String {
    let mut s = String::new();
    let nv = 1 + p.n(12);
    if p.clean {
        let nv = nv + 4;
        for _ in 0..nv {
            s += &format!("v {} {} {}\n", p.num(), p.num(), p.num());
        }
        // The corners below name normals 2 and 3 (`/1/2`, `//3`): the reader checks that they
        // exist, as it honours the file's normals.
        for _ in 0..3 {
            s += &format!("vn {} {} {}\n", p.num(), p.num(), p.num());
        }
        for _ in 0..1 + p.n(12) {
            s += "f";
            // Distinct corners: a face may not use a vertex twice.
            let (first, step) = (p.n(nv), 1 + p.n(nv / 4));
            // One corner form a face: a face gives normals for all its corners or for none.
            let form = p.of(&["", "/1", "/1/2", "//3"]);
            for k in 0..3 + p.n(2) {
                let i = 1 + ((first + k * step) % nv) as i64;
                let i = if p.chance(4) { i - 1 - nv as i64 } else { i };
                s += &format!(" {i}{form}");
            }
            s += p.of(&["\n", "\r\n", " # c\n"]);
        }
        return s;
    }
    for _ in 0..p.n(40) {
        match p.n(12) {
            0..=4 => {
                s += "v";
                for _ in 0..if p.chance(8) { p.n(6) } else { 3 } {
                    s += " ";
                    s += p.num();
                }
            }
            5..=8 => {
                s += "f";
                for _ in 0..if p.chance(6) { p.n(8) } else { 3 + p.n(2) } {
                    let i = p.n(nv + 3) as i64;
                    let i = match p.n(8) {
                        0 => -i,
                        1 => 0,
                        2 => i64::MAX,
                        _ => i + 1,
                    };
                    s += &format!(" {i}");
                    s += p.of(&["", "", "/1", "/1/2", "//3", "/", "/x", "abc"]);
                }
            }
            9 => {
                s += p.of(&[
                    "vt 0 1", "vn 0 0 1", "g group", "o x", "s 1", "usemtl m", "l 1 2",
                ])
            }
            10 => {
                s += p.of(&[
                    "# comment",
                    "",
                    "   ",
                    "curv 0 1",
                    "v# 1 2 3",
                    "f 1 2 3 # c",
                ])
            }
            _ => {
                // Stray bytes, invalid UTF-8 among them.
                let b = [0xFFu8, 0xC3, 0x28, b'\t', b'\r', 0, b'#'];
                for _ in 0..p.n(4) {
                    s += &String::from_utf8_lossy(&[b[p.n(b.len())]]);
                }
            }
        }
        s += p.of(&["\n", "\n", "\r\n", " \n", "\t\n"]);
    }
    s
}

fn arr(p: &mut Pick, n: usize) -> String {
    let n = if !p.clean && p.chance(10) { p.n(6) } else { n };
    let v: Vec<&str> = (0..n).map(|_| p.comp()).collect();
    format!("[{}]", v.join(", "))
}

fn value(p: &mut Pick, kind: &str) -> String {
    if !p.clean && p.chance(12) {
        return p
            .of(&["\"x\"", "true", "[]", "{}", "1", "[1, \"a\"]", "-1"])
            .to_string();
    }
    match kind {
        "n" => p.num().to_string(),
        "i" => p.int().to_string(),
        "b" => p.of(&["true", "false"]).to_string(),
        "3" => arr(p, 3),
        "c" if p.clean => {
            let c: Vec<&str> = (0..3).map(|_| p.of(&["0", "0.25", "0.5", "1"])).collect();
            format!("[{}]", c.join(", "))
        }
        "c" => arr(p, 3),
        "lo" if p.clean => p.of(&["-1", "-0.5"]).to_string(),
        "hi" if p.clean => p.of(&["0.5", "1"]).to_string(),
        "near" if p.clean => p.of(&["0.1", "0.5", "1"]).to_string(),
        "far" if p.clean => p.of(&["2", "10", "100"]).to_string(),
        "deg" if p.clean => p.of(&["180", "10", "45", "90"]).to_string(),
        "fov" if p.clean => p.of(&["30", "60", "90"]).to_string(),
        "lo" | "hi" | "near" | "far" | "deg" | "fov" => p.num().to_string(),
        "4" => arr(p, 4),
        s => {
            // The last option is an invalid one.
            let mut opts: Vec<&str> = s.split('|').collect();
            if p.clean {
                opts.pop();
            }
            format!("\"{}\"", p.of(&opts))
        }
    }
}

type Keys = &'static [(&'static str, &'static str)];

const TOP: Keys = &[
    ("shade_model", "smooth|flat|phong|gouraud"),
    ("cull_face", "none|back|front|both"),
    ("front_face", "ccw|cw|up"),
    ("interpolation", "linear|perspective|cubic"),
    ("perspective_step", "i"),
];
const IMAGE: Keys = &[
    ("width", "i"),
    ("height", "i"),
    ("clear", "c"),
    ("depth", "b"),
];
const PERSPECTIVE: Keys = &[
    ("fovy", "fov"),
    ("aspect", "hi"),
    ("near", "near"),
    ("far", "far"),
];
const PLANES: Keys = &[
    ("left", "lo"),
    ("right", "hi"),
    ("bottom", "lo"),
    ("top", "hi"),
    ("near", "near"),
    ("far", "far"),
];
const LOOK_AT: Keys = &[("eye", "3"), ("center", "3"), ("up", "3")];
const MODEL: Keys = &[
    ("ambient", "c"),
    ("local_viewer", "b"),
    ("two_side", "b"),
    ("specular", "half_vector|reflection|phong"),
    ("attenuation", "unclamped|clamped|none"),
    ("spot_on_directional", "b"),
];
const LIGHT: Keys = &[
    ("position", "4"),
    ("ambient", "c"),
    ("diffuse", "c"),
    ("specular", "c"),
    ("constant_attenuation", "n"),
    ("linear_attenuation", "n"),
    ("quadratic_attenuation", "n"),
    ("spot_direction", "3"),
    ("spot_exponent", "i"),
    ("spot_cutoff", "deg"),
];
const MATERIAL: Keys = &[
    ("ambient", "c"),
    ("diffuse", "c"),
    ("specular", "c"),
    ("emission", "c"),
    ("shininess", "i"),
];
const TRANSFORM: Keys = &[("translate", "3"), ("rotate", "4"), ("scale", "3")];
const MESH: Keys = &[
    ("shape", "cube|uv_sphere|icosphere|torus|cylinder|cone"),
    ("crease", "n"),
    ("weighting", "unit|area|angle|mean"),
    ("radius", "n"),
    ("segments", "i"),
    ("rings", "i"),
    ("subdivisions", "i"),
    ("major", "n"),
    ("minor", "n"),
    ("sides", "i"),
    ("half", "n"),
    ("height", "n"),
];

/// Keys of a table: in a clean text each at most once (TOML refuses duplicates), else any.
fn chosen(p: &mut Pick, ks: Keys, most: usize) -> Vec<(&'static str, &'static str)> {
    if p.clean {
        ks.iter().copied().filter(|_| !p.chance(3)).collect()
    } else {
        (0..p.n(most + 1)).map(|_| ks[p.n(ks.len())]).collect()
    }
}

fn keys(p: &mut Pick, ks: Keys, most: usize) -> String {
    let mut s = String::new();
    for (k, kind) in chosen(p, ks, most) {
        s += &format!("{k} = {}\n", value(p, kind));
    }
    s
}

fn inline(p: &mut Pick, ks: Keys) -> String {
    // Clean: every key (most are required).
    let keys = if p.clean {
        ks.to_vec()
    } else {
        chosen(p, ks, ks.len() + 1)
    };
    let body: Vec<String> = keys
        .into_iter()
        .map(|(k, kind)| format!("{k} = {}", value(p, kind)))
        .collect();
    format!("{{ {} }}", body.join(", "))
}

fn scene_text(p: &mut Pick) -> String {
    let mut s = keys(p, TOP, 3);
    if p.chance(2) {
        s += &format!("[image]\n{}", keys(p, IMAGE, 4));
    }
    if p.chance(2) {
        s += "[camera]\n";
        match p.n(4) {
            0 => s += &format!("perspective = {}\n", inline(p, PERSPECTIVE)),
            1 => s += &format!("frustum = {}\n", inline(p, PLANES)),
            2 => s += &format!("ortho = {}\n", inline(p, PLANES)),
            _ => {}
        }
        if p.chance(2) {
            s += &format!("look_at = {}\n", inline(p, LOOK_AT));
        }
    }
    if p.chance(3) {
        s += &format!("[light_model]\n{}", keys(p, MODEL, 4));
    }
    for _ in 0..p.n(4) + if p.chance(20) { 8 } else { 0 } {
        s += &format!("[[light]]\n{}", keys(p, LIGHT, 5));
    }
    if p.chance(2) {
        s += &format!("[material]\n{}", keys(p, MATERIAL, 4));
    }
    for _ in 0..p.n(3) {
        let t = if p.clean {
            let (k, kind) = TRANSFORM[p.n(3)];
            format!("{k} = {}\n", value(p, kind))
        } else {
            keys(p, TRANSFORM, 1)
        };
        s += &format!("[[transform]]\n{t}");
    }
    if !p.chance(20) {
        s += "[mesh]\n";
        match p.n(4) {
            0 => {
                let t: Vec<String> = (0..1 + p.n(3)).map(|_| arr(p, 9)).collect();
                s += &format!("triangles = [{}]\n", t.join(", "));
                if p.chance(2) {
                    s += &format!("normalize = {}\n", value(p, "b"));
                }
            }
            1 => s += "obj = \"missing.obj\"\n",
            _ => {
                s += &format!("shape = {}\n", value(p, MESH[0].1));
                s += &keys(p, &MESH[1..], 3);
            }
        }
    }
    if !p.clean && p.chance(15) {
        // A stray byte somewhere.
        let at = p.n(s.len() + 1);
        let at = (0..=at).rev().find(|&i| s.is_char_boundary(i)).unwrap_or(0);
        s.insert(at, ['"', '[', ']', '=', '\n', '\u{0}', '\u{FFFD}'][p.n(7)]);
    }
    s
}

#[test]
fn obj_reader_properties_over_random_texts() {
    let n = 100_000;
    let mut total = parsers::Report::default();
    fuzz_seeded::run_all(0x5EED_00B1, n, 200, |data| {
        let text = obj_text(&mut Pick::new(data));
        total.add(&parsers::obj(text.as_bytes()));
    });
    eprintln!("{total:?}");
    assert!(total.accepted as usize > n / 10, "{total:?}");
    assert!(total.refused as usize > n / 10, "{total:?}");
    assert!(total.meshes as usize > n / 20, "{total:?}");
}

#[test]
fn scene_parser_properties_over_random_texts() {
    let n = 40_000;
    let mut total = parsers::Report::default();
    fuzz_seeded::run_all(0x5EED_05CE, n, 300, |data| {
        let text = scene_text(&mut Pick::new(data));
        total.add(&parsers::scene(text.as_bytes()));
    });
    eprintln!("{total:?}");
    assert!(total.accepted as usize > n / 20, "{total:?}");
    assert!(total.refused as usize > n / 10, "{total:?}");
    assert!(total.rendered as usize > n / 50, "{total:?}");
}

/// The parsers on raw random bytes too (what the fuzz targets start from).
#[test]
fn parsers_on_random_bytes() {
    fuzz_seeded::run_all(0x5EED_0B17, 100_000, 300, |data| {
        parsers::obj(data);
        parsers::scene(data);
    });
}
