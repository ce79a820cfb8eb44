#!/usr/bin/env python3
"""Instruction profile of one scene from a QEMU execution trace.

Usage: profile.py ELF TRACE [TOP] [--bands N]

ELF is the firmware built with `--features profile` (every clock read first calls
`bench_mark`); TRACE is QEMU's log of `-d in_asm,exec,nochain` for a run of one scene (S1, S2 or
S3, selected with `-semihosting-config ...,arg=bench-fw,arg=S1`). Every executed translation
block is logged ("Trace" lines) and its instructions are known from its translation ("IN:"
blocks), so each instruction address gets an exact execution count. The calls to `bench_mark`
cut the trace into the timed regions (prepare, clear, vertex, raster); addresses are
attributed to the innermost (possibly inlined) function and source line with
`llvm-symbolizer --inlining` (the release profile keeps line tables).

`--bands N`: the scene is drawn from a prepared frame in N bands (S1-bands: 4, S1-band8 and
S1-band8-nodepth: 30); its clear and raster regions are summed over the bands, and "vertex" is
`prepare_frame` (vertex stage, culling, binning).
"""
import bisect
import collections
import os
import re
import subprocess
import sys


def symbol_address(elf, name):
    out = subprocess.run(["llvm-nm", elf], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[2] == name:
            return int(parts[0], 16) & ~1
    sys.exit(f"{name} not found in {elf}: build with --features profile")


def parse(trace, mark_pc):
    """Per region (between successive bench_mark calls): Counter of instruction address."""
    tb_insns = {}  # host TB pointer -> instruction addresses
    by_pc = {}  # guest pc -> instruction addresses of its latest translation
    pending = None  # (pc, insns) of the translation just logged
    cur = None
    regions = [collections.Counter()]
    in_re = re.compile(r"^0x([0-9a-f]+):")
    tr_re = re.compile(r"^Trace \d+: (0x[0-9a-f]+) \[[0-9a-f]+/([0-9a-f]+)/")
    with open(trace, "r", errors="replace") as f:
        for line in f:
            if line.startswith("Trace"):
                if cur is not None:
                    pending = (cur[0], cur)
                    by_pc[cur[0]] = cur
                    cur = None
                m = tr_re.match(line)
                if not m:
                    continue
                host, pc = m.group(1), int(m.group(2), 16)
                if pending is not None and pending[0] == pc:
                    tb_insns[host] = pending[1]
                    pending = None
                insns = tb_insns.get(host)
                if insns is None or insns[0] != pc:
                    insns = by_pc.get(pc)
                if insns is None:
                    continue
                if pc == mark_pc:
                    regions.append(collections.Counter())
                c = regions[-1]
                for a in insns:
                    c[a] += 1
            elif line.startswith("IN:"):
                cur = []
            elif cur is not None:
                m = in_re.match(line)
                if m:
                    cur.append(int(m.group(1), 16))
                elif not line.strip() and cur:
                    by_pc[cur[0]] = cur
                    pending = (cur[0], cur)
                    cur = None
    return regions


def symbolize(elf, addrs, src_marker):
    """address -> (library function, innermost function, library source line).

    The library function is the innermost inlined frame whose code lies in the library's
    sources (`src_marker` in its path), so that `core` helpers inlined into it (`clamp`,
    `wrapping_add`, iterators) count for it; out-of-line runtime routines (64-bit division,
    memset) keep their own names.
    """
    addrs = sorted(addrs)
    inp = "".join(f"0x{a:x}\n" for a in addrs)
    out = subprocess.run(
        ["llvm-symbolizer", "--inlining", "--functions=linkage", "--demangle", "-e", elf],
        input=inp, capture_output=True, text=True, check=True,
    ).stdout
    blocks = out.strip("\n").split("\n\n")
    # Function symbols by address, for frames the symbolizer names after a local label (".L0"
    # on RISC-V, where relaxation leaves such labels in the symbol table).
    funcs = []
    nm = subprocess.run(["llvm-nm", "-n", "--defined-only", "--demangle", elf],
                        capture_output=True, text=True, check=True).stdout
    for line in nm.splitlines():
        f = line.split(None, 2)
        if len(f) == 3 and f[1] in "tTW" and not f[2].startswith((".L", "$")):
            funcs.append((int(f[0], 16) & ~1, f[2]))
    starts = [a for a, _ in funcs]

    def by_address(a):
        i = bisect.bisect_right(starts, a) - 1
        return funcs[i][1] if i >= 0 else "?"

    res = {}
    for a, b in zip(addrs, blocks):
        lines = b.splitlines()
        frames = [(short(lines[i] if not lines[i].startswith(".L") else by_address(a)),
                   lines[i + 1] if i + 1 < len(lines) else "??:0")
                  for i in range(0, len(lines), 2)]
        inner = frames[0][0]
        lib = None
        for fn, loc in frames:
            if src_marker in loc:
                path = loc.split(src_marker, 1)[1]
                file, line = (path.split(":") + ["0"])[:2]
                lib = (f"{file}: {fn}", f"{file}:{line}")
                break
        if lib is None:
            # Runtime code (compiler_builtins, core::fmt): the out-of-line routine itself.
            lib = (frames[-1][0], frames[-1][0])
        res[a] = (lib[0], inner, lib[1])
    return res


def short(name):
    name = re.sub(r"::h[0-9a-f]{16}$", "", name)
    name = re.sub(r" \(\.llvm\.\d+\)$", "", name)
    name = name.replace("$LT$", "<").replace("$GT$", ">").replace("$C$", ",")
    # Drop generic arguments (span<3, Framebuffer<Rgb565>, ...> -> span<..>).
    # For "<T as Trait>::f" keep the outer brackets.
    keep = 1 if name.startswith("<") else 0
    out, depth = [], 0
    for ch in name:
        if ch == "<":
            depth += 1
            if depth == keep + 1:
                out.append("<..>")
            if depth > keep:
                continue
        elif ch == ">" and depth > 0:
            depth -= 1
            if depth >= keep:
                continue
        elif depth > keep:
            continue
        out.append(ch)
    return "".join(out)


def report(title, counter, sym, top):
    total = sum(counter.values())
    print(f"== {title}: {total} instructions")
    if total == 0:
        return
    for label, key in (("library function (inlined core helpers counted in it)", 0),
                       ("innermost function", 1),
                       ("library source line", 2)):
        agg = collections.Counter()
        for a, n in counter.items():
            agg[sym.get(a, ("?", "?", "?"))[key]] += n
        print(f"  by {label}:")
        for k, n in agg.most_common(top):
            print(f"    {n:10d} {100.0 * n / total:5.1f}%  {k}")


def band_regions(regions, bands):
    """The timed regions of a banded run (see microshade_bench::banded): overhead a, b,
    prepare t0, t1, setup t0, t1, vertex t0, t1, then per band clear t0, raster t1, end t2,
    and no clock read after the last band's end. Region i starts at mark i."""
    if len(regions) < 3 * bands + 9:
        sys.exit(f"only {len(regions) - 1} clock reads in the trace: run one banded scene")
    named = {"prepare": regions[-3 * bands - 6], "clear": collections.Counter(),
             "vertex": regions[-3 * bands - 2], "raster": collections.Counter()}
    for k in range(1, bands + 1):
        named["clear"].update(regions[-3 * k])
        named["raster"].update(regions[-3 * k + 1])
    return named


def main():
    args = sys.argv[1:]
    bands = 0
    if "--bands" in args:
        i = args.index("--bands")
        bands = int(args[i + 1])
        del args[i:i + 2]
    if len(args) < 2:
        sys.exit(__doc__)
    elf, trace = args[0], args[1]
    top = int(args[2]) if len(args) > 2 else 12
    # Library sources: the microshade checkout this script sits in.
    src_marker = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + "/src/"
    mark = symbol_address(elf, "bench_mark")
    regions = parse(trace, mark)
    # The last ten marks of a whole-frame run: overhead a, b, prepare t0, t1, setup t0, t1,
    # clear t0, vertex t1, raster t2, end t3 (see microshade_bench::run). Region i starts at
    # mark i, so regions[-1] is what follows the end mark.
    if bands:
        named = band_regions(regions, bands)
    elif len(regions) < 11:
        sys.exit(f"only {len(regions) - 1} clock reads in the trace: run one whole-frame scene")
    else:
        named = {"prepare": regions[-8], "clear": regions[-4], "vertex": regions[-3],
                 "raster": regions[-2]}
    addrs = set()
    for c in named.values():
        addrs.update(c)
    sym = symbolize(elf, addrs, src_marker)
    frame = collections.Counter()
    for k in ("clear", "vertex", "raster"):
        frame.update(named[k])
    report("frame (clear + vertex + raster)", frame, sym, top)
    for k in ("prepare", "clear", "vertex", "raster"):
        report(k, named[k], sym, top)


if __name__ == "__main__":
    main()
