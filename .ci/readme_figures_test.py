"""The self-test of .ci/readme-figures: made-up inputs, a README written from them, and that
README broken in each way --check must catch."""
import contextlib
import io

SCENES = ["S1", "S2", "S3", "S2-quad", "S2-K128", "S1-K128", "S1-bands", "S1-band8",
          "S1-band8-nodepth", "fill-flat", "fill-Gouraud", "fill-Phong", "fill-Phong-quad", "S4",
          "teapot", "bunny", "S1-spec0", "S1-spec0-general", "S2-spec0", "S2-spec0-general",
          "S1-nodepth", "S2-nodepth", "S1-frame2-full", "S1-frame2-drawn", "S1-persp4",
          "S2-persp4", "S2-quad-unchecked", "S1-persp0", "S2-persp0", "S1-K256",
          "S1-sub2", "S1-sub3"]


def made_up():
    rows = []
    for i, scene in enumerate(SCENES):
        for j, t in enumerate(["thumbv6m", "thumbv7em", "riscv32imc"]):
            f = 1_000_000 + 10_000 * i + 1_000 * j
            rows.append(dict(scene=scene, target=t, frame=str(f), clear="60000", vertex="200000",
                             raster=str(f - 260_000), prepare="94000", pixels="32712"))
    # Known answers, computed here by hand: 16.40 raster instructions a pixel (the frame's
    # 4 000 of vertex stage not counted); 88.7 per covered pixel.
    for r in rows:
        if (r["scene"], r["target"]) == ("fill-Gouraud", "thumbv7em"):
            r["frame"] = str(64_000 + 16.4 * 57_600).split(".")[0]
            r["raster"] = str(1_640 * 576)
        if (r["scene"], r["target"]) == ("S1", "thumbv6m"):
            r.update(frame="3393314", raster="2902252")
    rows.append(dict(scene="S1-band8-nodepth", target="microbit", frame="3426690", clear="1",
                     vertex="1", raster="1", prepare="1", pixels="32712"))
    sizes = [dict(target=t, binary="normative", microshade=147_000, peak_stack=4200,
                  static_ram=1000, ram_limit=None) for t in ["thumbv6m", "thumbv7em", "riscv32imc"]]
    sizes.append(dict(target="microbit", binary="normative", microshade=1, static_ram=12_444,
                      peak_stack=3_744, ram_limit=16_384))
    results = {"results": rows, "sizes": sizes, "failures": [],
               "mesa": {"exact": "88.97", "max_steps": "1", "coverage_difference": "8"}}
    probes = {p: {"text": 20_000 + i, "rodata": 1808} for i, p in enumerate(
        ["gouraud", "gouraud_noclip", "flat", "flat_noclip", "dynamic565", "dynamic565_lean", "all"])}
    fw = {c: dict(microshade_text=70_768, other_text=22_152, total_text=92_920, static_ram=251_620,
                  peak_stack=5_240, buffers=251_608, s1_frame=4_750_000) for c in ["opt-s", "opt-3"]}
    limits = {p: 30_000 for p in probes}
    suite = {m: dict(mode=m, images=1000, pixels=2_000_000, max=9, max_away=1, over1_away=0,
                     images_over1=0, sum=27_000, coverage_mismatch=0)
             for m in ["gouraud", "gouraud-persp16", "phong", "phong-persp16", "quad4",
                       "quad-unchecked"]}
    # 500 of 2 000 000 pixels over one level: 0.0250 %; mean 27 000 / 6 000 000 = 0.0045.
    suite["quad-unchecked"].update(max=217, max_away=217, over1_away=500)
    return results, probes, fw, limits, suite


def self_test(tool):
    results, probes, fw, limits, suite = made_up()
    data = tool.Data(results, probes, fw, limits, suite)
    tables = {"s1", "spans", "bands", "probes", "s1-firmware", "headline"}
    skeleton = "# made up\n\n" + "".join(
        (f"<!-- figures:{n} -->\n<!-- /figures:{n} -->\n\n" if n in tables
         else f"a phrase: <!-- figures:{n} -->?<!-- /figures:{n} --> in a line.\n")
        for n in tool.GENERATORS)
    quiet = io.StringIO()
    with contextlib.redirect_stdout(quiet):
        good, _ = tool.process(skeleton, data, 0, True)
    first = good.split("<!-- figures:", 1)[0]

    def check(text, margin=0.0, d=data):
        with contextlib.redirect_stdout(io.StringIO()):
            return tool.process(text, d, margin, False)[1]

    def edit(old, new, count=1):
        assert old in good, old
        return good.replace(old, new, count)

    # A number that appears once in the written README: the S1 M0 frame.
    cases = {
        "written README agrees": (check(good), False),
        "a count off by 0.02 % (the checkout's path)": (check(edit("3 393 314", "3 393 992")),
                                                          False),
        "a count off by 0.03 %": (check(edit("3 393 314", "3 394 332")), True),
        "a decimal off by one in its last digit": (check(edit("| 88.7 |", "| 88.8 |")), False),
        "a decimal off by two": (check(edit("| 88.7 |", "| 88.9 |")), True),
        "a small figure off by 2": (check(edit("figures:microbit-margin -->196",
                                               "figures:microbit-margin -->198")), True),
        "a small figure off by 1": (check(edit("figures:microbit-margin -->196",
                                               "figures:microbit-margin -->197")), False),
        "a count 1 % off": (check(edit("3 393 314", "3 427 247")), True),
        "a count 1 % off with a 2 % margin": (check(edit("3 393 314", "3 427 247"), 2), False),
        "a sign lost": (check(edit("figures:microbit-margin -->196", "figures:microbit-margin -->−196")),
                        True),
        "a word changed, any margin": (check(edit("full frame", "whole frame"), 50), True),
        "a row dropped": (check(edit("| flat without the clipper |", "| gone |")), True),
        "no region at all": (check(first), True),
        "a region missing": (check(good.replace("<!-- figures:mesa -->", "").replace(
            "<!-- /figures:mesa -->", "")), True),
        "a region twice": (check(good + "<!-- figures:spans --><!-- /figures:spans -->"), True),
        "an unknown region": (check(good + "x <!-- figures:nope -->1<!-- /figures:nope -->"), True),
        "no bench-fw results": (check(good, d=tool.Data(None, probes, fw, limits, suite)), True),
        "no flash probes": (check(good, d=tool.Data(results, None, fw, limits, suite)), True),
        "no CI limits": (check(good, d=tool.Data(results, probes, fw, {}, suite)), True),
        "no suite figures": (check(good, d=tool.Data(results, probes, fw, limits)), True),
    }
    # A generated report's counts, cell by cell: S1-K128 is scene 5 of SCENES, so its made-up
    # frames are 1 050 000 (M0) and 1 051 000 (M4F).
    report = ("| mode | S1 variant | max | M0 instr | M4F instr |\n|---|---|--:|--:|--:|\n"
              "| gouraud | `S1-K128` | 1 | 1 050 000 | 1 051 000 |\n| persp2 | – | 1 | – | – |\n")
    def rcheck(text, d=data):
        return tool.report_problems(text, d, 0)
    cases["report agrees"] = (rcheck(report), False)
    cases["report count stale"] = (rcheck(report.replace("1 051 000", "1 151 000")), True)
    cases["report count within 16"] = (rcheck(report.replace("1 051 000", "1 051 010")), False)
    cases["report variant unknown"] = (rcheck(report.replace("S1-K128", "S9-nope")), True)
    cases["report without counts"] = (rcheck("| mode | max |\n|---|--:|\n| gouraud | 1 |\n"), True)
    cases["report without results"] = (rcheck(report, tool.Data(None, probes, fw, limits, suite)),
                                       True)
    # A table squeezed into one line no longer starts with a newline: that is refused.
    squeezed = tool.MARK.sub(lambda m: f"<!-- figures:{m.group(1)} -->x<!-- /figures:{m.group(1)} -->"
                             if m.group(1) == "spans" else m.group(0), good)
    cases["a table inside a line"] = (check(squeezed), True)
    # The written figures against answers worked out by hand from the made-up inputs.
    facts = {
        "spans: raster / 57 600 = 16.40": "| 16.40 |" in good,
        "S1 raster per covered pixel: 2 902 252 / 32 712 = 88.7": "| 88.7 |" in good,
        "microbit: 16 384 - 12 444 - 3 744 = 196 bytes left": "?" not in good and
        "figures:microbit-margin -->196<" in good,
        "Mesa's figures in the phrase": "88.97 % of the pixels covered in both exact, never more"
        " than 1 RGB565 step off, 8 pixels" in good,
        "the CI limit from .ci/run in the probes table": "| 30 000 |" in good,
        "suite: share over one level and mean": "| 217 | 217 | 0.0250 % | 0.0045 |" in good,
    }
    bad = [name for name, ok in facts.items() if not ok]
    for name, ok in facts.items():
        print(f"  {'ok  ' if ok else 'BAD '} {name}")
    for name, (got, want_problem) in cases.items():
        failed = bool(got)
        ok = failed == want_problem
        print(f"  {'ok  ' if ok else 'BAD '} {name}: {'fails' if failed else 'passes'}"
              f"{'' if ok else ' (expected the opposite)'}")
        if not ok:
            bad.append(name)
    print("self-test: " + ("FAILED: " + ", ".join(bad) if bad else f"ok: {len(facts)} answers, {len(cases)} cases"))
    return 1 if bad else 0
