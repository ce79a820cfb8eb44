#!/usr/bin/env python3
"""Code and RAM of the S1 firmware per configuration, .text attributed to crates.

    size.py [--no-build] [--limit [CONFIG:]KEY=BYTES]...

Builds `bench-fw-s1` (the firmware that renders S1 and nothing else) for thumbv6m-none-eabi at
each configuration (opt-level "s" and 3, LTO, codegen-units 1, panic abort), runs it once on
QEMU's mps2-an385 for its peak stack (the firmware paints the stack before the frame and
scans it after) and prints one row per configuration:

    microshade .text, other crates' .text, total .text, static RAM (.data + .bss + .uninit of
    the ELF), peak stack, buffers (colour, depth, vertex cache: part of the static RAM)

then the .text of every crate. Each function symbol of the ELF (`llvm-nm --print-size`) is
attributed to the crate of its demangled name: the first path segment; for `<T as Trait>`
and `<T>` the crate of T (or of Trait when T is a primitive, a slice or a tuple); symbols
without a Rust name go to compiler_builtins (`__aeabi_*`, `mem*`), cortex_m_rt (the vector
handlers) or `(unnamed)`. With LTO whatever is inlined counts for the function it lands in.
`.text` bytes outside any sized symbol are `(padding)`.

Every run also writes the first table as tab-separated values to target/size.tsv (or SIZE_RESULTS),
for programs (.ci/readme-figures).

--limit KEY=BYTES fails (exit 1) when a configuration exceeds it; KEY is a crate (`microshade`),
`text` (total .text), `ram` (static RAM + peak stack) or `stack`; `CONFIG:` (`opt-s:` or
`opt-3:`) restricts it to one configuration. --no-build uses the ELFs of an earlier run.
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def from_stable_path():
    """Re-runs this script from the fixed path of .ci/stable-path (see there for why)."""
    if os.environ.get("MICROSHADE_STABLE") != "1":
        wrapper = os.path.join(HERE, "..", ".ci", "stable-path")
        os.execvp("bash", ["bash", wrapper, "bench-fw/size.py"] + sys.argv[1:])
TARGET = "thumbv6m-none-eabi"
BIN = "bench-fw-s1"
CONFIGS = [("opt-s", "s"), ("opt-3", "3")]
RT_SYMBOLS = {"Reset", "main", "HardFault", "HardFault_", "DefaultHandler", "DefaultHandler_",
              "DefaultPreInit", "__pre_init", "HardFaultTrampoline"}


def elf_path(config):
    return os.path.join(HERE, "target", "size-" + config, TARGET, "release", BIN)


def build(config, opt):
    env = {k: v for k, v in os.environ.items()
           if k not in ("RUSTFLAGS", "CARGO_ENCODED_RUSTFLAGS", "CARGO_BUILD_RUSTFLAGS",
                        "CARGO_TARGET_DIR", "CARGO_BUILD_TARGET")}
    env["CARGO_PROFILE_RELEASE_OPT_LEVEL"] = opt
    subprocess.run(["cargo", "build", "--manifest-path", os.path.join(HERE, "Cargo.toml"),
                    "--release", "-q", "-p", "microshade-bench-fw", "--bin", BIN,
                    "--target", TARGET, "--target-dir", os.path.join(HERE, "target", "size-" + config)],
                   cwd=HERE, env=env, check=True)


LEGACY_ESC = {"$SP$": "@", "$BP$": "*", "$RF$": "&", "$LT$": "<", "$GT$": ">", "$LP$": "(",
              "$RP$": ")", "$C$": ","}


def demangle(sym):
    """Rust legacy mangling (_ZN...E) to a path; other names unchanged."""
    s = sym[1:] if sym.startswith("__ZN") else sym
    if not s.startswith("_ZN"):
        return sym
    i, parts = 3, []
    while i < len(s) and s[i] != "E":
        j = i
        while j < len(s) and s[j].isdigit():
            j += 1
        if j == i:
            return sym
        n = int(s[i:j])
        parts.append(s[j:j + n])
        i = j + n
    if parts and re.fullmatch(r"h[0-9a-f]{16}", parts[-1]):
        parts.pop()
    out = []
    for p in parts:
        if p.startswith("_$"):
            p = p[1:]
        for k, v in LEGACY_ESC.items():
            p = p.replace(k, v)
        p = re.sub(r"\$u([0-9a-f]+)\$", lambda m: chr(int(m.group(1), 16)), p)
        out.append(p.replace("..", "::"))
    return "::".join(out)


def crate_of(name):
    """The crate a demangled name belongs to."""
    name = name.strip()
    if name.startswith("<"):
        # <T as Trait>::f or <T>::f: T's crate, else Trait's.
        depth, k = 0, 0
        for k, ch in enumerate(name):
            depth += ch == "<"
            depth -= ch == ">"
            if depth == 0:
                break
        inner = name[1:k]
        self_ty, _, trait = inner.partition(" as ")
        self_ty = re.sub(r"^(&mut |&|\*const |\*mut |\[|\(|dyn )+", "", self_ty.strip())
        # A path (crate::...) names its crate; a generic parameter or primitive does not.
        if "::" in re.split(r"<|;|,|\]|\)| ", self_ty, maxsplit=1)[0]:
            return crate_of(self_ty)
        if trait:
            return crate_of(trait)
        return "core"
    if name.startswith("_ZN") or name.startswith("__ZN"):
        return "(unnamed)"
    if name.startswith("_R"):
        # v0 mangling (the precompiled core and compiler_builtins): the first crate root.
        m = re.search(r"C(?:s[0-9A-Za-z]*_)?(\d+)", name[2:])
        if m:
            # The length is followed by "_" when the identifier starts with "_" or a digit.
            start = 2 + m.end() + (name[2 + m.end():].startswith("_"))
            return name[start:start + int(m.group(1))]
        return "(unnamed)"
    if "::" in name:
        return name.split("::", 1)[0]
    if name.startswith(("__aeabi", "__", "mem")) or name in ("memcpy", "memset", "memmove"):
        return "compiler_builtins" if name not in RT_SYMBOLS else "cortex_m_rt"
    if name in RT_SYMBOLS or name.startswith(("HardFault", "DefaultHandler")):
        return "cortex_m_rt"
    return "(unnamed)"


def sections(elf):
    out = subprocess.run(["llvm-size", "-A", elf], capture_output=True, text=True, check=True).stdout
    sec = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) >= 2 and f[0].startswith("."):
            sec[f[0]] = int(f[1])
    return sec


def text_by_crate(elf):
    out = subprocess.run(["llvm-nm", "--print-size", "--size-sort", "--defined-only", elf],
                         capture_output=True, text=True, check=True).stdout
    crates = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) < 4 or f[2] not in "tTW":
            continue
        size = int(f[1], 16)
        c = crate_of(demangle(f[3]))
        crates[c] = crates.get(c, 0) + size
    return crates


def run_s1(elf):
    """Peak stack and buffer bytes of S1 from one run (mps2-an385, -icount)."""
    out = subprocess.run(["timeout", "120", "qemu-system-arm", "-M", "mps2-an385", "-nographic",
                          "-monitor", "none", "-serial", "none", "-semihosting-config",
                          "enable=on,target=native,arg=bench-fw", "-kernel", elf, "-icount",
                          "shift=6"], capture_output=True, text=True).stdout
    peak = buffers = frame = None
    for line in out.splitlines():
        if line.startswith("# S1 "):
            kv = dict(x.split("=", 1) for x in line.split()[3:] if "=" in x)
            peak, buffers = int(kv["stack_peak"]), int(kv["buffers"])
        elif line.startswith("S1 ") and "frame=" in line:
            frame = int(line.split("frame=")[1].split()[0])
    if peak is None:
        sys.exit(f"{elf}: no S1 result from QEMU:\n{out}")
    return peak, buffers, frame


def table(head, rows):
    w = [max(len(str(x)) for x in col) for col in zip(head, *rows)]
    for r in [head] + rows:
        print("  ".join(str(x).rjust(n) if i else str(x).ljust(n) for i, (x, n) in enumerate(zip(r, w))))


def main(argv):
    from_stable_path()
    no_build = "--no-build" in argv
    limits = []
    it = iter([a for a in argv if a != "--no-build"])
    for a in it:
        if a == "--limit":
            a = next(it, "")
            cfg, _, kv = a.rpartition(":")
            key, _, val = kv.partition("=")
            if not key or not val.isdigit():
                sys.exit(f"bad --limit {a!r}: want [CONFIG:]KEY=BYTES")
            limits.append((cfg or None, key, int(val)))
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            sys.exit(f"unknown argument {a!r}")
    rows, crate_rows, values = [], {}, {}
    for config, opt in CONFIGS:
        if not no_build:
            build(config, opt)
        elf = elf_path(config)
        sec = sections(elf)
        crates = text_by_crate(elf)
        total = sec.get(".text", 0) + sec.get(".vector_table", 0)
        crates["(padding)"] = max(0, sec.get(".text", 0) - sum(crates.values()))
        ms = crates.get("microshade", 0)
        static = sec.get(".data", 0) + sec.get(".bss", 0) + sec.get(".uninit", 0)
        peak, buffers, frame = run_s1(elf)
        rows.append([config, ms, total - ms, total, static, peak, buffers, frame])
        values[config] = dict(crates, text=total, ram=static + peak, stack=peak)
        for c, n in crates.items():
            crate_rows.setdefault(c, {})[config] = n
    print(f"== S1 firmware ({BIN}, {TARGET}, LTO) per configuration: bytes; S1 frame in instructions")
    table(["config", "microshade .text", "other .text", "total .text", "static RAM", "peak stack",
           "buffers", "S1 frame"], rows)
    print()
    print("== .text per crate")
    order = sorted(crate_rows, key=lambda c: -max(crate_rows[c].values()))
    table(["crate"] + [c for c, _ in CONFIGS],
          [[c] + [crate_rows[c].get(k, 0) for k, _ in CONFIGS] for c in order])
    results = os.environ.get("SIZE_RESULTS", os.path.join(HERE, "target", "size.tsv"))
    with open(results, "w") as out:
        out.write("config\tmicroshade_text\tother_text\ttotal_text\tstatic_ram\tpeak_stack"
                  "\tbuffers\ts1_frame\n")
        for r in rows:
            out.write("\t".join(str(x) for x in r) + "\n")
    failures = []
    for cfg, key, lim in limits:
        for config, v in values.items():
            if cfg not in (None, config):
                continue
            got = v.get(key, 0)
            if got > lim:
                failures.append(f"{config}: {key} = {got} bytes > limit {lim}")
    if limits:
        print()
        print("limits: " + ("FAILED\n  " + "\n  ".join(failures) if failures else "ok"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
