"""REPORT.md's speed figures (Appendix K), from the record make bench writes (report/bench.json; bench.py).

The record is committed: make all reproduces this block from it on any machine, and only make bench (on
the machine it names) changes it.  Nothing here is timed."""

from __future__ import annotations

import json
import math
from pathlib import Path

RECORD = Path("report/bench.json")
BUILD_TARGET_S = 180.0  # issue 20: make -j2 all from a fresh clone in at most 3 minutes on 2 cores


def _met(ok: bool) -> str:
    return "met" if ok else "not met"


def speed_block(record: Path = RECORD) -> str:
    if not record.is_file():
        return "No speed record yet: `make bench` writes `report/bench.json`.\n"
    r = json.loads(record.read_text())
    m, port, dig = r["machine"], r["port"], r["digital"]
    ratio = port["ours_ns"] / port["port_ns"]
    lines = [
        f"Measured by `make bench` on {r['measured']} ({m['cpu']}, {m['cores']} cores, Python {m['python']}, "
        f"numba {m['numba']}); the figures are `report/bench.json`, which only `make bench` rewrites.",
        "",
        f"- The compiled loop takes {port['ours_ns']:.0f} ns per RK4 step against {port['port_ns']:.0f} ns for a "
        f"plain numba port of the same equations (`replication/bench_port.py`, the same 18 runs in the same "
        f"process): ratio {ratio:.2f}, issue 20's target {port['target']:g}: {_met(ratio <= port['target'])}.",
        f"- The digital reading's runs at their 1 ms sample period (exponential integrator) take "
        f"1/{dig['speedup']:.1f} of RK4 at the 0.1 ms step it would need: target {dig['target']:g}x, "
        f"{_met(dig['speedup'] >= dig['target'])}.",
    ]
    b = r.get("build")
    if b:
        st = b["stages"]
        steps = sum(s["steps"] for s in st.values())
        sim = sum(s["sim"] for s in st.values())
        cpu = sum(s["cpu"] for s in st.values() if math.isfinite(s["cpu"]))
        cores, floor = b["cores"], steps * port["target"] * port["port_ns"] * 1e-9 / b["cores"]
        lines += [
            f"- The last build the stage log holds (`.build/stages.tsv`, every recipe's command) ran "
            f"{b['span_s'] / 60:.1f} min from its first command's start to its last one's end (target "
            f"{BUILD_TARGET_S / 60:g} min: {_met(b['span_s'] <= BUILD_TARGET_S)}). It integrated "
            f"{steps / 1e6:.0f} million RK4 steps in {sim:.0f} core-seconds of compiled loops ({1e9 * sim / steps:.0f} "
            f"ns per step under make -j2), {100 * sim / cpu:.0f} % of its {cpu:.0f} CPU-seconds; the rest "
            f"({cpu - sim:.0f} s: composing and validating configs, files, features, figures, the theory's own "
            f"loops) is Python. On {cores} cores the simulations alone take at least {sim / cores:.0f} s and the "
            f"rest {(cpu - sim) / cores:.0f} s more. At the kernel target ({port['target']:g}x the port, "
            f"{port['target'] * port['port_ns']:.0f} ns per step) the simulations alone would take {floor:.0f} s of "
            f"the whole build's {BUILD_TARGET_S:.0f} s target{' and more' if floor > BUILD_TARGET_S else ''}.",
            "",
            "| stage | wall [s] | CPU [s] | in compiled loops [core-s] | RK4 steps [million] |",
            "|---|---:|---:|---:|---:|",
        ]
        for name, s in st.items():
            c = f"{s['cpu']:.1f}" if math.isfinite(s["cpu"]) else "-"
            loops = f"{s['sim']:.1f} | {s['steps'] / 1e6:.1f}" if s["steps"] else "- | -"
            lines.append(f"| {name} | {s['wall']:.1f} | {c} | {loops} |")
        lines += [
            "",
            "Under `make -j2` two recipes overlap, so the stages' wall times add up to more than the build's.",
        ]
    return "\n".join(lines) + "\n"
