#!/usr/bin/env python3
"""Turns Google Benchmark JSON files (bench/run.sh) into bench-report/report.json and report.md:
each figure, its baseline measured in the same run, the ratio and the target."""
import argparse
import json
import pathlib
import platform
import sys


def load(folder):
    runs, context = {}, None
    for name in ("render.json", "analysis.json"):
        path = folder / name
        if not path.exists():
            continue
        data = json.loads(path.read_text())
        context = context or data.get("context", {})
        for b in data["benchmarks"]:
            # Prefer the fastest repetition (the machine's noise only ever adds time), then the
            # median, then a single run.
            base = b.get("run_name", b["name"])
            kind = b.get("aggregate_name", "single")
            rank = {"min": 0, "median": 1, "single": 2, "mean": 3}.get(kind)
            if rank is None:
                continue
            ms = b["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
            if base not in runs or rank < runs[base][0]:
                runs[base] = (rank, ms, kind, b.get("label", ""))
    return {k: {"ms": v[1], "statistic": v[2], "label": v[3]} for k, v in runs.items()}, context


# (figure, measured benchmark, baseline benchmark or None, how to compare, target, unit)
FIGURES = [
    ("shift-full, 289 views: coherent vs OpenCV shift-and-sum", "BM_Coherent/0/real_time",
     "BM_OpenCvShiftSum/0/real_time", "speedup", 10.0),
    ("shift-full vs reading the views' bytes once", "BM_Coherent/0/real_time",
     "BM_MemoryRead/289/real_time", "ratio", 3.0),
    ("shift-disc13, 13 views: coherent vs OpenCV shift-and-sum", "BM_Coherent/1/real_time",
     "BM_OpenCvShiftSum/1/real_time", "speedup", 5.0),
    ("general-tent5, 512x512, 25 cameras", "BM_Coherent/2/real_time", None, "fps", 60.0),
    ("coherent vs the per-pixel ray tracer, 5x5 views", "BM_Coherent/1/real_time",
     "BM_RayTrace/5/real_time", "speedup", None),
    ("depth from focus, 81 views x 80 planes x 512x512", "BM_Depth80Planes/0/real_time", None,
     "seconds", 3.0),
    ("its score sweep alone (3x3 deviation windows where the texture is weak)",
     "BM_DepthSweep80Planes/1/real_time", None, "seconds", None),
    ("the sweep with per-pixel deviations (before the window): window vs none",
     "BM_DepthSweep80Planes/1/real_time", "BM_DepthSweep80Planes/0/real_time", "ratio", None),
    ("4-plane multi-focal set from 16 planes, 512x512", "BM_MultiFocalSet/0/16/real_time", None,
     "ms", 100.0),
    ("4-plane multi-focal set from 8 planes (Fig. 4-15b), 512x512",
     "BM_MultiFocalSet/0/8/real_time", None, "ms", 100.0),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("folder", type=pathlib.Path)
    ap.add_argument("--commit", default="unknown")
    args = ap.parse_args()
    runs, context = load(args.folder)
    if not runs:
        sys.exit(f"bench/report.py: {args.folder}: no benchmark results (render.json, analysis.json)")
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    report = {
        "date": (context or {}).get("date"),
        "machine": {"cpu": cpu, "cores": (context or {}).get("num_cpus"),
                    "mhz": (context or {}).get("mhz_per_cpu"), "host": platform.node(),
                    "load_avg": (context or {}).get("load_avg")},
        "commit": args.commit,
        "benchmarks": runs,
        "figures": [],
    }
    rows = []
    for name, bench, base, how, target in FIGURES:
        if bench not in runs or (base and base not in runs):
            continue
        ms = runs[bench]["ms"]
        fig = {"figure": name, "benchmark": bench, "ms": ms}
        if how == "speedup":
            value = runs[base]["ms"] / ms
            fig.update(baseline=base, baseline_ms=runs[base]["ms"], speedup=value)
            text = f"{ms:.3g} ms vs {runs[base]['ms']:.3g} ms: **{value:.2f}x** faster"
            met = target is None or value >= target
            goal = f">= {target:g}x" if target else ""
        elif how == "ratio":
            value = ms / runs[base]["ms"]
            fig.update(baseline=base, baseline_ms=runs[base]["ms"], ratio=value)
            text = f"{ms:.3g} ms vs {runs[base]['ms']:.3g} ms: **{value:.2f}x** the time"
            met = target is None or value <= target
            goal = f"<= {target:g}x" if target else ""
        elif how == "fps":
            value = 1000.0 / ms
            fig.update(fps=value)
            text = f"{ms:.3g} ms: **{value:.0f} fps**"
            met = value >= target
            goal = f">= {target:g} fps"
        elif how == "seconds":
            value = ms / 1000.0
            text = f"**{value:.2f} s**"
            met = target is None or value <= target
            goal = f"<= {target:g} s" if target else ""
        else:  # ms
            value = ms
            text = f"**{value:.1f} ms**"
            met = value <= target
            goal = f"<= {target:g} ms"
        fig.update(target=goal, met=bool(met))
        report["figures"].append(fig)
        rows.append(f"| {name} | {text} | {goal} | {'yes' if met else '**no**'} |")
    (args.folder / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    m = report["machine"]
    md = [f"Report of `bench/run.sh`, {report['date']}, commit {report['commit']}, on {m['cpu']} "
          f"({m['cores']} cores, load {', '.join(f'{x:.1f}' for x in m['load_avg'] or [])}); "
          f"{runs[next(iter(runs))]['statistic']} of the repetitions.", "",
          "| figure | measured (baseline in the same run) | target | met? |", "|---|---|---|---|"]
    (args.folder / "report.md").write_text("\n".join(md + rows) + "\n")
    print("\n".join(md + rows))
    print(f"\nwrote {args.folder / 'report.json'} and {args.folder / 'report.md'}")


if __name__ == "__main__":
    main()
