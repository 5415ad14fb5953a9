#!/usr/bin/env python3
"""Collects what scripts/bench.sh ran into one table: figure, value, goal.

    bench_table.py DIR [--strokes N] [--quick 0|1] [--baseline-rev REV]

Reads DIR/*.json (Google Benchmark), DIR/<run>.time (/usr/bin/time -v) and
DIR/<run>/timings.json; prints the table as Markdown and writes it to
DIR/bench.md and DIR/bench.json. A goal that needs the baseline is shown as
"n/a" when bench.sh ran without --baseline-rev.
"""
import argparse
import datetime
import json
import os
import platform
import re
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def gbench_mean(directory, program, name, field="cpu_time"):
    """The mean of benchmark `name` in DIR/program.json, in its time unit."""
    data = load(os.path.join(directory, program + ".json"))
    if not data:
        return None
    for b in data.get("benchmarks", []):
        if b.get("run_name", b["name"]) == name and b.get("aggregate_name", "mean") == "mean":
            return b[field], b.get("time_unit", "ns")
    return None


def time_v(directory, run):
    """Wall seconds, CPU seconds and peak RSS [MB] of a run from /usr/bin/time -v."""
    try:
        text = open(os.path.join(directory, run + ".time")).read()
    except OSError:
        return None
    def field(label):
        m = re.search(re.escape(label) + r":\s*(\S+)", text)
        return m.group(1) if m else None
    wall = field("Elapsed (wall clock) time (h:mm:ss or m:ss)")
    if wall is None:  # the run is still going, or it was killed
        return None
    parts = [float(p) for p in wall.split(":")]
    seconds = 0.0
    for p in parts:
        seconds = seconds * 60 + p
    cpu = float(field("User time (seconds)")) + float(field("System time (seconds)"))
    rss_mb = int(field("Maximum resident set size (kbytes)")) / 1024.0
    return {"wall": seconds, "cpu": cpu, "rss_mb": rss_mb}


def fmt(x, digits=3):
    if x is None:
        return "n/a"
    if isinstance(x, str):
        return x
    return f"{x:.{digits}g}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--strokes", type=int, default=400)
    ap.add_argument("--quick", type=int, default=0)
    ap.add_argument("--baseline-rev", default="")
    ap.add_argument("--rounds", type=int, default=1)
    a = ap.parse_args()
    d = a.dir
    rows = []

    def row(figure, value, goal="", met=None, unit=""):
        rows.append({"figure": figure, "value": value, "unit": unit, "goal": goal,
                     "met": met})

    # 1. OTG
    new = gbench_mean(d, "otg_bench", "BM_Otg/7")
    old = gbench_mean(d, "otg_bench", "BM_OtgBaseline/7")
    paired = gbench_mean(d, "otg_bench", "BM_OtgPaired/7", "ratio")
    if new and old:
        us = {"ns": 1e-3, "us": 1.0, "ms": 1e3}.get(new[1], 1.0)
        row("OTG 7-DoF solve, CPU time", f"{new[0] * us:.2f} µs (the frozen pre-issue-15 copy {old[0] * us:.2f} µs)")
    if paired:
        # Paired in one benchmark (the two solvers alternate on the same
        # cases), so the machine's drift falls on both; the separate
        # benchmarks' ratio is shown beside it.
        r = paired[0]
        apart = f" ({fmt(new[0] / old[0])} run apart)" if new and old else ""
        row("OTG 7-DoF solve, current / frozen copy, paired CPU time", fmt(r) + apart, "<= 0.6", r <= 0.6)
    elif new and old:
        r = new[0] / old[0]
        row("OTG 7-DoF solve, current / frozen copy", fmt(r), "<= 0.6", r <= 0.6)

    # 2. Planner
    fb1 = gbench_mean(d, "render_bench", "BM_RenderForwardBackward400/1/process_time/real_time", "real_time")
    fb2 = gbench_mean(d, "render_bench", "BM_RenderForwardBackward400/2/process_time/real_time", "real_time")
    if fb1 and fb2:
        row("renderer forward+backward, 400 strokes, 256 px, 1 / 2 threads (wall)",
            f"{fmt(fb1[0])} / {fmt(fb2[0])} {fb1[1]}")
    for n, goal in ((100, 1.5), (400, 1.3)):
        # Paired in one benchmark (the two iterations alternate), so the
        # machine's drift falls on both; the separate benchmarks are shown
        # for their absolute times.
        paired = gbench_mean(d, "guidance_bench", f"BM_GuidanceOverheadPaired/{n}", "ratio")
        img = gbench_mean(d, "guidance_bench", f"BM_PlannerIterationImageOnly/{n}")
        alls = gbench_mean(d, "guidance_bench", f"BM_PlannerIterationAllGuidance/{n}")
        if paired:
            times = f" ({fmt(img[0])} / {fmt(alls[0])} {img[1]} run apart)" if img and alls else ""
            row(f"iteration with all guidance / image only, {n} strokes, paired CPU time",
                fmt(paired[0]) + times, f"<= {goal}", paired[0] <= goal)
    # The reference runs, round by round (bench.sh --rounds: current and
    # baseline alternately); a ratio is given per round and as their mean.
    rounds = range(1, a.rounds + 1)

    def ratio_row(figure, now, old, key, goal, below=True, unit=" s"):
        pairs = [(n[key], o[key]) for n, o in zip(now, old) if n and o and n[key] and o[key]]
        if not pairs:
            return
        ratios = [n / o for n, o in pairs]
        mean = sum(ratios) / len(ratios)
        before = ", ".join(f"{o:.{1 if o < 100 else 0}f}" for _, o in pairs)
        per = "" if len(ratios) == 1 else "; rounds " + ", ".join(f"{r:.3f}" for r in ratios)
        met = None if goal is None else (mean <= goal if below else mean >= goal)
        row(figure, f"{mean:.3f} ({before}{unit} before{per})",
            "" if goal is None else (f"<= {goal}" if below else f">= {goal}"), met)

    plan_now = [time_v(d, f"plan_current_r{r}") for r in rounds]
    plan_old = [time_v(d, f"plan_baseline_r{r}") for r in rounds]
    if plan_now[0]:
        row("plan 400 strokes x 400 iterations, 256 px: wall, peak RSS",
            ", ".join(f"{t['wall']:.1f} s" for t in plan_now if t) + f", {plan_now[0]['rss_mb']:.0f} MB")
    ratio_row("plan 400 x 400: wall, current / baseline", plan_now, plan_old, "wall", 0.4)
    plan_cal = [time_v(d, f"plan_calibrated_current_r{r}") for r in rounds]
    if plan_cal[0]:
        row("plan 400 x 400 with the model calibrate fitted: wall",
            ", ".join(f"{t['wall']:.1f} s" for t in plan_cal if t))
    ratio_row("plan 400 x 400 with the model calibrate fitted: wall, current / baseline's default-model plan",
              plan_cal, plan_old, "wall", 0.8)

    # 3. The painting run
    def paint_figures(who, r):
        t = time_v(d, f"paint_{who}_r{r}")
        tj = load(os.path.join(d, f"paint_{who}_r{r}", "timings.json"))
        if not t or not tj:
            return None
        ex = tj.get("execute", tj)
        return {"wall": t["wall"], "time": t, "execute": ex, "rtf": ex.get("real_time_factor")}
    pn = [paint_figures("current", r) for r in rounds]
    po = [paint_figures("baseline", r) for r in rounds]
    now = [p for p in pn if p]
    if now:
        peak = max(p["time"]["rss_mb"] for p in now)
        row(f"paint {a.strokes} strokes with video: wall, peak RSS",
            ", ".join(f"{p['wall']:.0f} s" for p in now) + f", {peak:.0f} MB", "peak <= 1024 MB", peak <= 1024)
        prtf = [p["execute"].get("physics_real_time_factor") for p in now]
        ok = all(x is not None and x >= 12 for x in prtf)
        row("paint: physics real-time factor", ", ".join(fmt(x) for x in prtf), ">= 12", ok)
        row("paint: whole-run real-time factor (execution)", ", ".join(fmt(p["rtf"]) for p in now))
        b = now[0]["execute"].get("breakdown_s")
        if b:
            parts = []
            for k, v in b.items():
                if isinstance(v, dict):
                    v = sum(v.values())
                parts.append(f"{k} {v:.1f}")
            row("paint: execution breakdown [s] (round 1)", ", ".join(parts))
    ratio_row("paint: wall, current / baseline", pn, po, "wall", 0.5)
    ratio_row("paint: whole-run real-time factor, current / baseline", pn, po, "rtf", 2, below=False, unit="")

    # 4. Sweep throughput
    cal_now = [time_v(d, f"calibrate_current_r{r}") for r in rounds]
    cal_old = [time_v(d, f"calibrate_baseline_r{r}") for r in rounds]
    if cal_now[0]:
        cpu = [t["cpu"] for t in cal_now if t]
        row("calibrate (48-stroke default set): wall, CPU",
            f"{cal_now[0]['wall']:.1f} s, " + ", ".join(f"{c:.1f} s" for c in cpu))
        row("calibrations per hour per core (3600 / CPU s)", f"{3600 * len(cpu) / sum(cpu):.0f}")
    ratio_row("calibrate: CPU, current / baseline", cal_now, cal_old, "cpu", None)

    # Context
    load_avg = os.getloadavg()
    header = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.platform()}",
        "load_average_at_end": [round(x, 2) for x in load_avg],
        "baseline_rev": a.baseline_rev,
        "quick": bool(a.quick),
    }
    lines = [f"Measured {header['date']} on {header['machine']}; load average at the end "
             f"{load_avg[0]:.1f} / {load_avg[1]:.1f} / {load_avg[2]:.1f} (1/5/15 min)"
             + (f"; baseline {a.baseline_rev}" if a.baseline_rev else "; no baseline")
             + ("; QUICK run (not the reported figures)" if a.quick else "") + ".", "",
             "| figure | value | goal | met |", "|---|---|---|---|"]
    for r in rows:
        met = "" if r["met"] is None else ("yes" if r["met"] else "no")
        lines.append(f"| {r['figure']} | {r['value']} | {r['goal']} | {met} |")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    with open(os.path.join(d, "bench.md"), "w") as f:
        f.write(text)
    with open(os.path.join(d, "bench.json"), "w") as f:
        json.dump({"context": header, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
