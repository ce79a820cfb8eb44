#!/usr/bin/env python3
"""Tables for run.sh: results per scene and target against the host, sizes, budgets.

Usage: report.py [--check] [--results FILE] [--json FILE] HOST_OUT FW_OUT...

HOST_OUT is the host renderer's output; each FW_OUT a firmware's semihosting output, preceded
by a line "elf TARGET PATH" (run.sh writes it) naming the target and its ELF for the sizes,
then optionally a line "variants-elf TARGET PATH" and the variants firmware's output (the
configuration variants of lib.rs, printed in a table of their own).

--results FILE writes every result line (host and targets) as tab-separated values: scene,
target, frame, clear, vertex, raster, prepare, setup, pixels, checksum, and whether the target
agrees with the host (ok, DIFF; "-" on the host's lines).

--json FILE writes everything the tables show, for programs (.ci/readme-figures): "results",
one object per scene and target with the result line's fields and the "#" line's (stack_peak,
buffers, active, ...); "sizes", one object per firmware ELF (the code and memory table);
"mesa", S1 against Mesa's image; "failures", the check's.

Exit status 1 with --check if there is no firmware output, if the host did not render every normative scene (S1, S2, S3,
S1-bands) or its S1 falls below the agreement with Mesa's image (host line "mesa S1 ..."; the
thresholds below), or if any target: has no passing counter calibration (two "calib ... ok=1"
lines, each loop measured to within 16 instructions), names no suite ("suite" line), misses a
scene of its suite, reports an error, disagrees with the host on a pixel count or checksum, or
(microbit) needs more RAM than the machine has.

report.py --self-test runs the check on made-up outputs, broken in each of these ways, and
fails unless every broken one fails and the good one passes.
"""
import re
import subprocess
import sys

# Instruction budgets for one S1 frame (the benchmark's targets).
BUDGETS = {"thumbv6m": 1_000_000, "thumbv7em": 750_000}
MACHINES = {"thumbv6m": "Cortex-M0 code on mps2-an385", "thumbv7em": "Cortex-M4F, mps2-an386",
            "riscv32imc": "RV32IMC, virt"}
LINE = re.compile(r"^(\S+) (\S+) (frame=.*)$")
# The scenes the host must render and the normative firmware must run.
NORMATIVE = ["S1", "S2", "S3", "S1-bands"]
# S1 against Mesa's RGB565 image (host/src/lib.rs holds the same thresholds).
MESA_MIN_EXACT, MESA_MAX_STEPS, MESA_MAX_COVERAGE = 88.50, 1, 16
# Instructions a calibration loop may be off by (the firmware's own check uses the same).
CALIB_TOLERANCE = 16
# RAM of the machines with little of it.
RAM_LIMIT = {"microbit": 16 * 1024}
# Scenes drawn in bands (their checksum must be S1's) and the most instructions an 8-row one may
# take on the microbit against the M0's whole S1 frame (issue 9: 1.25x).
BAND_SCENES = ["S1-bands", "S1-band8", "S1-band8-nodepth"]
BAND_LIMIT = 1.25
# The target whose S1 a target's band scenes are compared with (the microbit runs no S1: the
# same Cortex-M0 code on mps2).
S1_OF = {"microbit": "thumbv6m"}


def parse(path):
    res, detail, calib, errors, elf, target = {}, {}, [], [], None, path
    velf, variants, in_variants = None, set(), False
    suite, mesa = [], None
    for line in open(path, errors="replace"):
        line = line.rstrip("\n")
        if line.startswith("elf "):
            _, target, elf = line.split(" ", 2)
        elif line.startswith("variants-elf "):
            _, _, velf = line.split(" ", 2)
            in_variants = True
        elif line.startswith("calib "):
            if " error=" in line:
                errors.append(line)
            else:
                calib.append(dict(kv.split("=", 1) for kv in line.split()[2:]))
        elif line.startswith("suite "):
            suite += line.split()[2:]
        elif line.startswith("mesa "):
            mesa = dict(kv.split("=", 1) for kv in line.split()[3:])
        elif line.startswith("# "):
            f = line[2:].split()
            detail[f[0]] = dict(kv.split("=") for kv in f[2:])
        elif " error=" in line or line.startswith(("panic", "hardfault", "trap")):
            errors.append(line)
        else:
            m = LINE.match(line)
            if m:
                res[m.group(1)] = dict(kv.split("=") for kv in m.group(3).split())
                if in_variants:
                    variants.add(m.group(1))
    return res, detail, calib, errors, elf, target, velf, variants, suite, mesa


def sizes(elf):
    """Section sizes and .text split by origin (symbol sizes from llvm-nm)."""
    sec = {}
    out = subprocess.run(["llvm-size", "-A", elf], capture_output=True, text=True).stdout
    for line in out.splitlines():
        f = line.split()
        if len(f) >= 2 and f[0].startswith("."):
            sec[f[0]] = int(f[1])
    groups = {"microshade": 0, "runtime": 0, "core": 0, "fixed": 0, "bench": 0, "other": 0}
    rodata_ms = 0
    out = subprocess.run(["llvm-nm", "-S", "--size-sort", "--demangle", elf],
                         capture_output=True, text=True).stdout
    for line in out.splitlines():
        f = line.split(None, 3)
        if len(f) < 4:
            continue
        size, kind, name = int(f[1], 16), f[2], f[3]
        if kind in "rR" and "microshade::" in name:
            rodata_ms += size
        if kind not in "tTW":
            continue
        if re.search(r"(^|[<$ ])microshade::|_\$LT\$microshade\.\.", name):
            g = "microshade"
        elif name.startswith(("compiler_builtins", "__aeabi", "__", "memcpy", "memset", "memmove",
                              "memcmp", "<compiler_builtins")) or "compiler_builtins" in name:
            g = "runtime"
        elif name.startswith(("fixed::", "<fixed::", "_$LT$fixed")) or "az::" in name:
            g = "fixed"
        elif "core::" in name or name.startswith(("<&", "<u", "<i", "<str", "_$LT$")):
            g = "core"
        elif "microshade_bench" in name or "bench_fw" in name:
            g = "bench"
        else:
            g = "other"
        groups[g] += size
    return sec, groups, rodata_ms


def main(argv):
    args = list(argv)
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    results_path = json_path = None
    if "--results" in args:
        i = args.index("--results")
        results_path = args[i + 1]
        del args[i:i + 2]
    if "--json" in args:
        i = args.index("--json")
        json_path = args[i + 1]
        del args[i:i + 2]
    host, hdetail, _, herr, _, _, _, _, _, mesa = parse(args[0])
    failures = list(herr)
    machine = {"results": [], "sizes": [], "mesa": mesa, "failures": []}
    for scene, h in host.items():
        machine["results"].append(dict(hdetail.get(scene, {}), **h, scene=scene, target="host-ns"))
    if len(args) < 2:
        failures.append("no firmware output: nothing to compare with the host")
    for scene in NORMATIVE:
        if scene not in host:
            failures.append(f"host: {scene} missing (did the host renderer run?)")
    mesa_row = None
    if mesa is None:
        failures.append("host: no comparison of S1 with Mesa's image")
    else:
        exact, steps, cov = float(mesa["exact"]), int(mesa["max_steps"]), int(mesa["coverage_difference"])
        mesa_row = [f"{exact:.2f} %", steps, cov]
        if exact < MESA_MIN_EXACT or steps > MESA_MAX_STEPS or cov > MESA_MAX_COVERAGE:
            failures.append(f"host: S1 against Mesa: {exact} % exact, {steps} steps, {cov} px coverage"
                            f" (limits: >= {MESA_MIN_EXACT} %, <= {MESA_MAX_STEPS}, <= {MESA_MAX_COVERAGE})")
    rows, size_rows, budget_rows = [], [], []
    tsv = [[s, "host-ns", h["frame"], h["clear"], h["vertex"], h["raster"], h["prepare"],
            hdetail.get(s, {}).get("setup", ""), h["pixels"], h["checksum"], "-"]
           for s, h in host.items()]
    all_variants, by_target, band_detail = set(), {}, {}
    for path in args[1:]:
        res, detail, calib, errors, elf, target, velf, variants, suite, _ = parse(path)
        all_variants |= variants
        by_target[target] = res
        for scene, d in detail.items():
            band_detail[(target, scene)] = d
        for scene, r in res.items():
            h = host.get(scene)
            agrees = h is not None and (r["checksum"], r["pixels"]) == (h["checksum"], h["pixels"])
            machine["results"].append(dict(detail.get(scene, {}), **r, scene=scene, target=target,
                                           variant=scene in variants, agrees=agrees))
        failures += [f"{target}: {e}" for e in errors]
        # Two calibration lines per binary run.
        runs = 1 + (velf is not None)
        if len(calib) < 2 * runs:
            failures.append(f"{target}: {len(calib)} calibration lines, expected {2 * runs}"
                            " (did the firmware run?)")
        for c in calib:
            loop, meas = int(c["loop"]), int(c["measured"])
            if c.get("ok") != "1" or abs(meas - loop) > CALIB_TOLERANCE:
                failures.append(f"{target}: counter calibration {meas} for a {loop}-instruction loop"
                                f" ({c.get('ticks_per_instruction', '?')} ticks per instruction)")
        if not suite:
            failures.append(f"{target}: no suite line (did the firmware run?)")
        elif target not in RAM_LIMIT:
            for scene in NORMATIVE:
                if scene not in suite:
                    failures.append(f"{target}: the normative scene {scene} is not in its suite")
        for scene in suite:
            r, h = res.get(scene), host.get(scene)
            if r is None:
                failures.append(f"{target}: {scene} missing")
                continue
            if h is None:
                failures.append(f"{target}: {scene}: the host did not render it")
                continue
            same = r["checksum"] == h["checksum"] and r["pixels"] == h["pixels"]
            if not same:
                failures.append(f"{target}: {scene} checksum {r['checksum']} pixels {r['pixels']}"
                                f" != host {h['checksum']} {h['pixels']}")
            d = detail.get(scene, {})
            tsv.append([scene, target, r["frame"], r["clear"], r["vertex"], r["raster"],
                        r["prepare"], d.get("setup", ""), r["pixels"], r["checksum"],
                        "ok" if same else "DIFF"])
            if scene in variants:
                continue
            rows.append([scene, target, r["frame"], r["clear"], r["vertex"], r["raster"],
                         r["prepare"], d.get("setup", "?"), r["pixels"], r["per_pixel"],
                         d.get("stack_peak", "?"), r["checksum"], "ok" if same else "DIFF"])
        for name, path_, scenes in [(target, elf, lambda s: s not in variants),
                                    (f"{target} (variants)", velf, lambda s: s in variants)]:
            if not path_:
                continue
            sec, groups, rodata_ms = sizes(path_)
            text = sec.get(".text", 0) + sec.get(".vector_table", 0)
            ram = sec.get(".data", 0) + sec.get(".bss", 0)
            peak = max((int(d.get("stack_peak", 0)) for s, d in detail.items() if scenes(s)),
                       default=0)
            if target in RAM_LIMIT and ram + peak > RAM_LIMIT[target]:
                failures.append(f"{target}: static RAM {ram} + peak stack {peak} bytes exceed"
                                f" {RAM_LIMIT[target]}")
            size_rows.append([name, text, groups["microshade"], groups["runtime"], groups["core"],
                              groups["fixed"], groups["bench"] + groups["other"],
                              sec.get(".rodata", 0), rodata_ms, ram, peak])
            machine["sizes"].append(dict(
                target=target, binary="variants" if path_ == velf else "normative", text=text,
                microshade=groups["microshade"], runtime=groups["runtime"], core=groups["core"],
                fixed=groups["fixed"], other=groups["bench"] + groups["other"],
                rodata=sec.get(".rodata", 0), microshade_rodata=rodata_ms, static_ram=ram,
                peak_stack=peak, ram_limit=RAM_LIMIT.get(target)))
        if target in BUDGETS and "S1" in res:
            f = int(res["S1"]["frame"])
            budget_rows.append([target, MACHINES[target], f, BUDGETS[target],
                                "within" if f <= BUDGETS[target] else f"over x{f / BUDGETS[target]:.1f}"])

    def table(head, body):
        w = [max(len(str(x)) for x in col) for col in zip(head, *body)]
        for r in [head] + body:
            print("  ".join(str(x).rjust(n) if i > 1 else str(x).ljust(n)
                            for i, (x, n) in enumerate(zip(r, w))))

    print("== instructions (QEMU -icount shift=6; per_pixel = raster / covered pixels)")
    table(["scene", "target", "frame", "clear", "vertex", "raster", "prepare", "setup", "pixels",
           "per_px", "stack", "checksum", "host"], rows)
    print()
    if all_variants:
        # The targets that ran the variants binary (not the microbit).
        targets = [t for t, r in by_target.items() if any(v in r for v in all_variants)]
        vrows = []
        for scene, h in host.items():
            if scene not in all_variants:
                continue
            # Against the control in the same binary (the defaults, "-K128"): the variants
            # binary inlines differently, so its counts are compared among themselves; the
            # controls against the normative binary's scene.
            base = scene.split("-")[0] + "-K128"
            if scene == base or base not in all_variants:
                base = scene.split("-")[0]
            row = [scene, base]
            agree = True
            for t in targets:
                r, b = by_target[t].get(scene), by_target[t].get(base)
                if r is None:
                    row += ["-", "-"]
                    agree = False
                    continue
                f = int(r["frame"])
                row += [f, f"{100.0 * (f / int(b['frame']) - 1):+.1f}%" if b else "?"]
                agree &= r["checksum"] == h["checksum"] and r["pixels"] == h["pixels"]
            vrows.append(row + [h["pixels"], h["checksum"], "ok" if agree else "DIFF"])
        print("== configuration variants (bench-fw-variants; frame instructions against the base:"
              " the binary's own default control, the control against the normative scene)")
        head = ["variant", "base"]
        for t in targets:
            head += [t, "vs base"]
        table(head + ["pixels", "checksum", "host"], vrows)
        print()
    band_rows = []
    for target, res in by_target.items():
        base = by_target.get(S1_OF.get(target, target), {}).get("S1")
        for scene in BAND_SCENES:
            r = res.get(scene)
            if r is None:
                continue
            h = host.get("S1")
            if h and (r["checksum"], r["pixels"]) != (h["checksum"], h["pixels"]):
                failures.append(f"{target}: {scene} is not S1's frame (checksum {r['checksum']},"
                                f" S1 {h['checksum']})")
            ratio = int(r["frame"]) / int(base["frame"]) if base else None
            if ratio is not None and target in RAM_LIMIT and scene.startswith("S1-band8") \
                    and ratio > BAND_LIMIT:
                failures.append(f"{target}: {scene} takes {ratio:.3f}x S1's instructions"
                                f" (limit {BAND_LIMIT}x)")
            band_rows.append([scene, target, r["frame"], base["frame"] if base else "-",
                              f"{ratio:.3f}x" if ratio is not None else "-",
                              band_detail.get((target, scene), {}).get("buffers", "?"),
                              band_detail.get((target, scene), {}).get("active", "?"),
                              band_detail.get((target, scene), {}).get("stack_peak", "?")])
    if band_rows:
        print("== bands (frame against the same target's whole S1; the microbit's against"
              " thumbv6m's; buffers: colour, depth, vertices, bins and the active triangles used)")
        table(["scene", "target", "frame", "S1 frame", "ratio", "buffers", "active", "stack"],
              band_rows)
        print()
    print("== code and memory (bytes; .text split by symbol names, inlined code counts where it lands)")
    table(["target", ".text", "microshade", "runtime", "core", "fixed", "bench+rt", ".rodata",
           "ms.rodata", "static RAM", "peak stack"], size_rows)
    if mesa_row:
        print()
        print("== S1 against Mesa's RGB565 image (pixels covered in both; host render)")
        table(["exact", "max steps", "coverage difference"], [mesa_row])
    if budget_rows:
        print()
        print("== S1 frame budgets")
        table(["target", "machine", "S1 frame", "budget", "status"], budget_rows)
    if failures:
        print()
        print("== check failures" if check else "== differences")
        for f in failures:
            print("  " + f)
    if results_path:
        with open(results_path, "w") as out:
            out.write("\t".join(["scene", "target", "frame", "clear", "vertex", "raster", "prepare",
                                 "setup", "pixels", "checksum", "agrees"]) + "\n")
            for r in tsv:
                out.write("\t".join(str(x) for x in r) + "\n")
    if json_path:
        import json
        machine["failures"] = failures
        with open(json_path, "w") as out:
            json.dump(machine, out, indent=1)
            out.write("\n")
    if check:
        print()
        print("check: " + ("FAILED" if failures else
                           f"ok: {len(args) - 1} targets agree with the host on every scene"))
        return 1 if failures else 0
    return 0


def self_test():
    """The check on made-up outputs: the good one passes, each broken one fails."""
    import contextlib
    import io
    import os
    import tempfile

    def scene_lines(target, scenes, checksum="0x00000001", frame=10):
        out = []
        for s in scenes:
            out.append(f"{s} {target} frame={frame} clear=1 vertex=2 raster=7 prepare=3 pixels=5"
                       f" per_pixel=1.40 checksum={checksum}")
            out.append(f"# {s} {target} setup=1 stack_peak=100 buffers=10")
        return out

    host = scene_lines("host-ns", NORMATIVE) + [
        "mesa S1 host-ns exact=88.96 max_steps=1 coverage_difference=8 both=32712"]
    calib = ["calib t ticks_per_instruction=8/5 loop=2000 measured=2009 read_overhead=6 ok=1",
             "calib t ticks_per_instruction=8/5 loop=2000000 measured=2000006 read_overhead=6 ok=1"]
    fw = calib + ["suite t " + " ".join(NORMATIVE)] + scene_lines("t", NORMATIVE) + ["done t"]
    band8 = scene_lines("host-ns", ["S1-band8-nodepth"])
    m0 = ["elf thumbv6m /nonexistent"] + fw

    def microbit(frame):
        return (["elf microbit /nonexistent"] + calib + ["suite microbit S1-band8-nodepth"]
                + scene_lines("microbit", ["S1-band8-nodepth"], frame=frame) + ["done microbit"])

    cases = {
        "good": (host, fw, 0),
        "host printed nothing": ([], fw, 1),
        "host misses S2": ([l for l in host if not l.startswith(("S2 ", "# S2 "))], fw, 1),
        "no Mesa comparison": (host[:-1], fw, 1),
        "Mesa agreement too low": (
            host[:-1] + ["mesa S1 host-ns exact=70.00 max_steps=3 coverage_difference=8"], fw, 1),
        "firmware printed nothing": (host, [], 1),
        "no firmware at all": (host, None, 1),
        "checksum differs": (host, fw[:3] + scene_lines("t", NORMATIVE, "0x00000002"), 1),
        "scene missing": (host, fw[:3] + scene_lines("t", NORMATIVE[:-1]), 1),
        "calibration 64x": (host, [calib[0], calib[1].replace("measured=2000006",
                                                              "measured=128000384")] + fw[2:], 1),
        "calibration failed": (host, ["calib t error=no ticks-per-instruction fraction fits"]
                               + fw[2:], 1),
        "no suite line": (host, calib + scene_lines("t", NORMATIVE), 1),
        "firmware error": (host, fw + ["S1 t error=Draw"], 1),
        "QEMU failed": (host, fw + ["t error=qemu exit status 124"], 1),
        "stack overflow": (host, fw + ["S1 t error=stack overflow (peak 5904 bytes)"], 1),
        "bands not S1's frame": (
            [l for l in host if not l.startswith("S1-bands ")]
            + scene_lines("host-ns", ["S1-bands"], "0x00000002")[:1],
            fw[:3] + scene_lines("t", NORMATIVE[:-1]) + scene_lines("t", ["S1-bands"], "0x00000002"),
            1),
        "microbit bands within 1.25x": (host + band8, [m0, microbit(12)], 0),
        "microbit bands over 1.25x": (host + band8, [m0, microbit(13)], 1),
    }
    bad = []
    with tempfile.TemporaryDirectory() as d:
        for name, (h, f, want) in cases.items():
            hp = os.path.join(d, "host.out")
            with open(hp, "w") as o:
                o.write("\n".join(h) + "\n")
            fps = []
            for i, out in enumerate([] if f is None else f if f and isinstance(f[0], list)
                                    else [f]):
                fps.append(os.path.join(d, f"t{i}.out"))
                with open(fps[-1], "w") as o:
                    o.write("\n".join(out) + "\n")
            with contextlib.redirect_stdout(io.StringIO()):
                got = main(["--check", hp] + fps)
            print(f"  {'ok  ' if got == want else 'BAD '} {name}: exit {got}, expected {want}")
            if got != want:
                bad.append(name)
    print("self-test: " + ("FAILED: " + ", ".join(bad) if bad else f"ok: {len(cases)} cases"))
    return 1 if bad else 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    sys.exit(main(sys.argv[1:]))
