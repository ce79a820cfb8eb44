#!/usr/bin/env python3
"""Builds the flash probes (one binary per configuration, see Cargo.toml) for a target and
prints, per probe, the code (.text) and read-only data of each crate, attributing every symbol
to the crate that its demangled name starts with (`<a::B as c::D>::f` counts for `a`).

    python3 sizes/measure.py [--target thumbv6m-none-eabi] [--profile release]
                             [--limit PROBE=BYTES ...] [--markdown]

Probes in LEAN are built a second time with `--no-default-features` (the library without its
optional subsystems) and reported as PROBE_lean.

Every run also writes the table as tab-separated values (probe, target, profile, microshade
.text, microshade .rodata, compiler builtins, other crates' .text) to target/measure.tsv, or to
MEASURE_RESULTS, for programs (.ci/readme-figures).

With --limit, exits 1 if microshade's .text in a probe exceeds its limit (CI's size check).
Compiler builtins (`__aeabi_*`, `compiler_builtins`) are counted apart from the library.
Every run exits 1 if a probe links a routine that ABSENT says it must not.
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def from_stable_path():
    """Re-runs this script from the fixed path of .ci/stable-path (see there for why)."""
    if os.environ.get("MICROSHADE_STABLE") != "1":
        wrapper = os.path.join(HERE, "..", ".ci", "stable-path")
        os.execvp("bash", ["bash", wrapper, "sizes/measure.py"] + sys.argv[1:])
PROBES = ["gouraud", "gouraud_noclip", "flat", "flat_noclip", "dynamic565", "all"]
# Built a second time without the library's optional features (`--no-default-features`), and
# reported with this suffix.
LEAN = ["dynamic565"]
LEAN_SUFFIX = "_lean"
# Library code inlined into a probe's entry point counts as the library's, less the entry
# point of `null`, which draws nothing.
BASELINE = "null"
# Routines a probe must not link: the fixed probes are of small images (`config::Small`),
# whose guard band keeps every corner inside the 32-bit triangle set-up, so that the 64-bit
# one (`setup_wide`, and `Edge::new` behind it) is left out. Every run fails if one is linked.
WIDE_SETUP = r"microshade::raster::setup::(setup_wide|Edge::new)(::h[0-9a-f]{16})?"
# The probes of configurations without clipping (`NoClip`) link no clipper.
CLIPPER = r"microshade::clip::(clip_convex|clip_polygon|clip_plane|lerp_value)(::h[0-9a-f]{16})?"
ABSENT = {p: [WIDE_SETUP] for p in ["gouraud", "gouraud_noclip", "flat", "flat_noclip"]}
for p in ["gouraud_noclip", "flat_noclip"]:
    ABSENT[p].append(CLIPPER)


def crate_of(name):
    # Trait impls of generic types can stay half-mangled: `_$LT$a..B$u20$as$u20$c..D$GT$::f`.
    name = name.replace("$LT$", "<").replace("$GT$", ">").replace("..", "::")
    if name.startswith("__") or name.startswith("compiler_builtins"):
        return "compiler_builtins"
    m = re.search(r"([A-Za-z_][A-Za-z0-9_]*)::", name)
    if not m:
        return "(firmware)" if name in ("_start", "main") else "(other)"
    return m.group(1)


def sizes(elf):
    out = subprocess.run(
        ["llvm-nm", "--print-size", "--size-sort", "--demangle", elf],
        check=True, capture_output=True, text=True).stdout
    per = {}
    for line in out.splitlines():
        parts = line.split(None, 3)
        if len(parts) < 4:
            continue
        size, kind, name = int(parts[1], 16), parts[2], parts[3]
        sect = "text" if kind in "tT" else "rodata" if kind in "rR" else None
        if sect is None:
            continue
        c = crate_of(name)
        c = {"embedded_graphics_core": "embedded_graphics_core", "microshade_sizes": "(firmware)"}.get(c, c)
        # The lighting the fixed probes prepare at build time is the library's data.
        if re.search(r"::PREPARED_LIGHTING(::h[0-9a-f]{16})?$", name):
            c = "microshade"
        per.setdefault(c, {"text": 0, "rodata": 0})[sect] += size
    return per


def linked(elf, pattern):
    """The demangled names of `elf`'s symbols that match `pattern` whole."""
    out = subprocess.run(["llvm-nm", "--demangle", elf],
                         check=True, capture_output=True, text=True).stdout
    names = (line.split(None, 2)[-1] for line in out.splitlines() if line.strip())
    return sorted(n for n in names if re.fullmatch(pattern, n))


def main():
    from_stable_path()
    ap = argparse.ArgumentParser()
    ap.add_argument("--target", default="thumbv6m-none-eabi")
    ap.add_argument("--profile", default="release")
    ap.add_argument("--limit", action="append", default=[])
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    target_dir = os.environ.get("CARGO_TARGET_DIR", os.path.join(HERE, "target"))
    env = dict(os.environ)
    env.pop("RUSTFLAGS", None)
    build = ["cargo", "build", "-q", "--profile", a.profile, "--target", a.target,
             "--manifest-path", os.path.join(HERE, "Cargo.toml")]
    subprocess.run(build, check=True, env=env)
    lean_dir = os.path.join(target_dir, "lean")
    lean_bins = [x for p in LEAN for x in ("--bin", p)]
    subprocess.run(build + ["--no-default-features", "--target-dir", lean_dir] + lean_bins,
                   check=True, env=env)
    prof_dir = "release" if a.profile == "release" else a.profile
    limits = dict((k, int(v)) for k, v in (l.split("=") for l in a.limit))
    unknown = sorted(set(limits) - set(PROBES) - {p + LEAN_SUFFIX for p in LEAN})
    if unknown:
        sys.exit(f"unknown probe in --limit: {', '.join(unknown)}")
    failed = False
    rows = []
    def elf(p):
        if p.endswith(LEAN_SUFFIX):
            return os.path.join(lean_dir, a.target, prof_dir, p[: -len(LEAN_SUFFIX)])
        return os.path.join(target_dir, a.target, prof_dir, p)
    base = sizes(elf(BASELINE)).get("(firmware)", {"text": 0})["text"]
    probes = PROBES + [p + LEAN_SUFFIX for p in LEAN]
    for p in probes:
        per = sizes(elf(p))
        inlined = max(per.pop("(firmware)", {"text": 0})["text"] - base, 0)
        lib = per.get("microshade", {"text": 0, "rodata": 0})
        lib["text"] += inlined
        builtins = per.get("compiler_builtins", {"text": 0})["text"]
        other = sum(v["text"] for k, v in per.items() if k not in ("microshade", "compiler_builtins"))
        if os.environ.get("SIZES_VERBOSE"):
            print(p, {k: v for k, v in per.items() if k != "microshade"}, file=sys.stderr)
        rows.append((p, lib["text"], lib["rodata"], builtins, other))
        if p in limits and lib["text"] > limits[p]:
            failed = True
            print(f"FAIL: {p}: microshade .text {lib['text']} B > limit {limits[p]} B", file=sys.stderr)
        for pattern in ABSENT.get(p, []):
            for name in linked(elf(p), pattern):
                failed = True
                print(f"FAIL: {p} links {name}, which it must not", file=sys.stderr)
    results = os.environ.get("MEASURE_RESULTS", os.path.join(target_dir, "measure.tsv"))
    with open(results, "w") as out:
        out.write("probe\ttarget\tprofile\ttext\trodata\tbuiltins\tother\n")
        for p, text, rodata, builtins, other in rows:
            out.write(f"{p}\t{a.target}\t{a.profile}\t{text}\t{rodata}\t{builtins}\t{other}\n")
    if a.markdown:
        print(f"| probe ({a.target}, {a.profile}) | microshade .text | microshade .rodata | compiler builtins | other crates' .text |")
        print("|---|--:|--:|--:|--:|")
        for r in rows:
            print("| %s | %d | %d | %d | %d |" % r)
    else:
        for r in rows:
            print("%-8s microshade text %6d  rodata %6d  builtins %6d  other %6d" % r)
    if a.limit and not failed:
        print("size limits hold: " + ", ".join(f"{k} ≤ {v} B" for k, v in limits.items()))
    sys.exit(1 if failed else 0)


main()
