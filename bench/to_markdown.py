#!/usr/bin/env python3
"""Turns the JSON of mpc-bench (--benchmark_format=json) into bench/RESULTS.md.

usage: to_markdown.py BENCH.json RESULTS.md [--commit TEXT]
"""
import datetime
import json
import math
import os
import re
import sys


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration":
            continue
        name = re.sub(r"/(iterations|manual_time|real_time).*$", "", b["name"])
        runs[name] = b
    return data.get("context", {}), runs


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def load_average():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"


def us(value):
    """A time given in microseconds, in a readable unit."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    if value >= 1e6:
        return f"{value / 1e6:.2f} s"
    if value >= 1e3:
        return f"{value / 1e3:.3g} ms"
    return f"{value:.3g} µs"


def ratio(value):
    return "–" if value is None else f"×{value:.3g}"


def num(value, digits=3):
    if value is None:
        return "–"
    if abs(value - round(value)) < 1e-9 and abs(value) < 1e6:
        return str(int(round(value)))
    return f"{value:.{digits}g}"


def slope(xs, ys):
    """Least-squares slope of log y against log x."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else None


def replay_tables(runs, loop, out):
    prefix = f"replay/{loop}/"
    rows = [(k, v) for k, v in runs.items() if k.startswith(prefix)]
    if not rows:
        return
    ours = runs.get(prefix + "slsqp_analytic")
    position = loop == "position"
    out.append(f"### {loop.capitalize()} loop, replayed on the recorded run\n")
    if position:
        out.append("The paper's run (constraint mode, both obstacles, nominal contraction) is flown once with our "
                   "configuration, recording every controller input; each configuration replays that sequence in "
                   "order from a fresh controller, timing each solve.\n")
    out.append("*Cost vs ours*: Σ(J − J_ours) / Σ|J_ours| of each sample's objective at the configuration's plan, over "
               "the samples where both kept the contraction and neither failed (a released contraction is a relaxed "
               "problem of lower cost); *contraction lost*: samples where it was released or missed; "
               + ("*obstacle violation*: deepest predicted end point inside radius + safety margin." if position else
                  "*contraction excess*: largest predicted L2 at the period's end above its bound.") + "\n")
    if position:
        hard = int(ours["hard_samples"]) if ours and "hard_samples" in ours else None
        out.append(f"*Hard samples*: the {hard if hard is not None else '?'} samples that ours does not solve in closed "
                   "form; on the others every configuration that keeps the exact shortcuts returns the same closed "
                   "form in about 10 µs, so the solver comparison proper is on these.\n")
        out.append("| configuration | median | p99 | mean | hard: median | hard: p99 | **hard: median / ours** | "
                   "hard: p99 / ours | mean / ours | all solves as timed: median / p99 | CPU: median / p99 | "
                   "evaluations mean / max | solves timed |")
        out.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    else:
        out.append("| configuration | median | p99 | mean | **median / ours** | p99 / ours | mean / ours | "
                   "all solves as timed: median / p99 | CPU: median / p99 | evaluations mean / max | solves timed |")
        out.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    notes = []
    for key, b in rows:
        label = b.get("label", key.split("/")[-1])
        if b.get("error_occurred"):
            out.append(f"| {label} | **{b.get('error_message', 'error')}** |" + " |" * (11 if position else 9))
            continue
        samples, replays = int(b["samples"]), int(b["replays"])
        subset = "" if samples == int(ours["samples"] if ours else samples) else f" (first {samples} samples)"
        common = (f"{us(b.get('raw_median_us'))} / {us(b.get('raw_p99_us'))} | "
                  f"{us(b.get('cpu_median_us'))} / {us(b.get('cpu_p99_us'))} | "
                  f"{num(b['evals_mean'])} / {num(b['evals_max'])} | {replays} × {samples} |")
        if position:
            out.append(
                f"| {label}{subset} | {us(b['median_us'])} | {us(b['p99_us'])} | {us(b.get('mean_us'))} | "
                f"{us(b.get('hard_median_us'))} | {us(b.get('hard_p99_us'))} | **{ratio(b.get('hard_ratio_median'))}** | "
                f"{ratio(b.get('hard_ratio_p99'))} | {ratio(b.get('ratio_mean'))} | " + common)
        else:
            out.append(
                f"| {label}{subset} | {us(b['median_us'])} | {us(b['p99_us'])} | {us(b.get('mean_us'))} | "
                f"**{ratio(b.get('ratio_median'))}** | {ratio(b.get('ratio_p99'))} | {ratio(b.get('ratio_mean'))} | "
                + common)
        if ours and key != prefix + "slsqp_analytic" and "fd" in key and b.get("first_control_max_diff", 1) == 0 \
                and b.get("evals_mean") == ours.get("evals_mean"):
            notes.append(f"*{label}*: bit-identical to the analytic configuration (same controls, same evaluation "
                         "counts): the finite-difference option has no effect in this loop "
                         "(`PositionMpc::solve` never sets `Problem::finiteDifferences`).")
        if b.get("deterministic", 1) != 1:
            why = (" (solves cut off by the 250 ms wall-clock cap end wherever the clock stops them)"
                   if b.get("at_time_cap") else "")
            notes.append(f"*{label}*: replays differed from each other{why}.")
    out.append("")
    out.append("| configuration | solved by NLopt | iteration cap (250 ms time cap) | infeasible / fallback | contraction lost | "
               + ("obstacle violation" if position else "contraction excess (L2)")
               + " | cost vs ours (samples compared) | samples worse / better | max ‖Δ first control‖ |")
    out.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for key, b in rows:
        label = b.get("label", key.split("/")[-1])
        if b.get("error_occurred"):
            continue
        samples = int(b["samples"])
        violation = f"{b['obstacle_violation_mm']:.3g} mm" if position else f"{b['contraction_excess']:.3g}"
        out.append(
            f"| {label} | {samples - int(b['closed_form'])} / {samples} | {num(b['iteration_cap'])}"
            f"{' (' + num(b['at_time_cap']) + ')' if b.get('at_time_cap') else ''} | {num(b['failed'])} | "
            f"{num(b['contraction_lost'])} | {violation} | {b['cost_excess_pct']:+.2g} % ({num(b['cost_compared_samples'])}) | "
            f"{num(b['cost_worse_samples'])} / {num(b['cost_better_samples'])} | {b['first_control_max_diff']:.2g} |")
    out.append("")
    for n in notes:
        out.append(f"- {n}")
    if notes:
        out.append("")


def closed_loop_table(runs, out):
    rows = [(k, v) for k, v in runs.items() if k.startswith("closed_loop/")]
    if not rows:
        return
    out.append("### Whole closed loop, 28 s (both loops with the configuration)\n")
    out.append("`mpc::Simulation` on the paper's scenario, each run in a child process; wall time is "
               "`Simulation::wallSeconds()` (controllers and plant), real-time factor = 28 s / wall. The position-only "
               "variants keep our attitude solver. Each configuration flies its own path, so the solve times are not "
               "on identical problems here.\n")
    out.append("| contraction state | configuration | real-time factor | wall | position median / p99 | "
               "attitude median / p99 | min clearance sphere / cylinder | max / final error | contraction lost | "
               "failures |")
    out.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for key, b in rows:
        state = key.split("/")[1]
        if b.get("error_occurred"):
            out.append(f"| {state} | {b.get('label', key.split('/')[-1])} | **{b.get('error_message', 'error')}** "
                       "| | | | | | | |")
            continue
        wall_s = b["real_time"] / 1e3 if b.get("time_unit") == "ms" else b["real_time"]
        out.append(
            f"| {state} | {b.get('label', key)} | **{b['real_time_factor']:.3g}×** | {wall_s:.3g} s | "
            f"{us(b['position_median_us'])} / {us(b['position_p99_us'])} | "
            f"{us(b['attitude_median_us'])} / {us(b['attitude_p99_us'])} | "
            f"{100 * b['min_clearance_sphere_m']:.2f} / {100 * b['min_clearance_cylinder_m']:.2f} cm"
            f"{' (collision)' if b['collision'] else ''} | {b['max_error_m']:.2f} / {b['final_error_m']:.3f} m | "
            f"{num(b['contraction_lost'])} | {num(b['failures'])} |")
    out.append("")


def scaling_tables(runs, out):
    horizon = sorted(((int(k.split("/")[-1]), v) for k, v in runs.items() if k.startswith("scaling/horizon/")))
    obstacles = sorted(((int(k.split("/")[-1]), v) for k, v in runs.items() if k.startswith("scaling/obstacles/")))
    if horizon:
        out.append("### Scaling with the horizon (ours, same recorded states, both obstacles)\n")
        out.append("| Pp | variables | median | median of NLopt solves | mean | p99 | solved by NLopt | "
                   "evaluations mean | constraints in NLopt problem (mean) |")
        out.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for pp, b in horizon:
            samples = int(b["samples"])
            out.append(f"| {pp} | {3 * pp} | {us(b['median_us'])} | {us(b.get('nlopt_median_us'))} | {us(b['mean_us'])} | "
                       f"{us(b['p99_us'])} | {samples - int(b['closed_form'])} / {samples} | {num(b['evals_mean'])} | "
                       f"{num(b.get('nlopt_constraints_mean'))} |")
        xs = [pp for pp, _ in horizon]
        parts = []
        for label, field in (("NLopt median", "nlopt_median_us"), ("mean", "mean_us"), ("p99", "p99_us")):
            s = slope(xs, [b.get(field) for _, b in horizon])
            if s is not None:
                parts.append(f"{label} {s:.2f}")
        out.append("")
        out.append(f"Log-log slope against Pp (time ∝ Pp^k, least squares over Pp = "
                   f"{', '.join(map(str, xs))}): {'; '.join(parts)}.\n")
    if obstacles:
        out.append("### Scaling with the number of detected obstacles (ours, Pp = 30, same recorded states)\n")
        out.append("| obstacles | median | median of NLopt solves | mean | p99 | mean / mean with 2 | solved by NLopt | "
                   "constraints in NLopt problem (mean) | recorded path's clearance |")
        out.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        base = dict(obstacles).get(2)
        for count, b in obstacles:
            samples = int(b["samples"])
            rel = b["mean_us"] / base["mean_us"] if base else None
            clearance = b.get("recorded_path_clearance_m")
            out.append(f"| {count} | {us(b['median_us'])} | {us(b.get('nlopt_median_us'))} | {us(b['mean_us'])} | "
                       f"{us(b['p99_us'])} | {ratio(rel)} | {samples - int(b['closed_form'])} / {samples} | "
                       f"{num(b.get('nlopt_constraints_mean'))} | "
                       f"{'–' if clearance is None else f'{100 * clearance:.1f} cm'} |")
        xs = [c for c, _ in obstacles if c >= 2]
        parts = []
        for label, field in (("NLopt median", "nlopt_median_us"), ("mean", "mean_us"), ("p99", "p99_us")):
            s = slope(xs, [b.get(field) for c, b in obstacles if c >= 2])
            if s is not None:
                parts.append(f"{label} {s:.2f}")
        out.append("")
        out.append(f"Log-log slope against the number of obstacles (2 to {xs[-1]}): {'; '.join(parts)}.\n")


def headline(runs, out):
    """One table per configuration across the groups: the part pasted into README's "## Benchmark"."""
    keys = []
    for k in runs:
        if k.startswith("replay/position/") or k.startswith("replay/attitude/"):
            key = k.split("/")[-1]
            if key not in keys:
                keys.append(key)
    if not keys:
        return
    out.append("## Headline\n")
    out.append("| configuration | position: median | position, hard samples: median (× ours) | "
               "position: p99 (× ours) | attitude: median (× ours) | attitude: p99 (× ours) | "
               "contraction lost in the replay, position / attitude | closed loop real-time factor, nominal / measured |")
    out.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    footnotes = []
    for key in keys:
        p = runs.get(f"replay/position/{key}")
        a = runs.get(f"replay/attitude/{key}")
        label = (p or a).get("label", key)
        if p and not p.get("error_occurred"):
            mark = ""
            if "fd" in key and p.get("first_control_max_diff", 1) == 0:
                mark = " †"
                footnotes.append("† bit-identical to ours: the finite-difference option has no effect in the position "
                                 "loop (`PositionMpc::solve` never sets `Problem::finiteDifferences`).")
            pos = (f"{us(p['median_us'])}{mark}",
                   f"{us(p.get('hard_median_us'))} (×{p.get('hard_ratio_median', float('nan')):.3g}){mark}",
                   f"{us(p['p99_us'])} (×{p.get('ratio_p99', float('nan')):.3g}){mark}")
        else:
            pos = ("–", "–", "–")
        if a and not a.get("error_occurred"):
            att = (f"{us(a['median_us'])} (×{a.get('ratio_median', float('nan')):.3g})",
                   f"{us(a['p99_us'])} (×{a.get('ratio_p99', float('nan')):.3g})")
        else:
            att = ("ours", "ours") if p else ("–", "–")
        lost = (f"{num(p['contraction_lost']) if p and 'contraction_lost' in p else '–'} / "
                f"{num(a['contraction_lost']) if a and 'contraction_lost' in a else '–'}")
        factors = []
        for state in ("nominal", "measured"):
            c = runs.get(f"closed_loop/{state}/{key}")
            if c is None:
                factors.append("–")
            elif c.get("error_occurred"):
                factors.append("crashed")
            else:
                factors.append(f"{c['real_time_factor']:.3g}×")
        out.append(f"| {label} | {pos[0]} | {pos[1]} | {pos[2]} | {att[0]} | {att[1]} | {lost} | {' / '.join(factors)} |")
        if "crashed" in factors:
            footnotes.append(f"*{label}*: a closed-loop run crashed (each runs in a child process; the signal "
                             "is in the *Whole closed loop* table of `bench/RESULTS.md`).")
    out.append("")
    for f in footnotes:
        out.append(f)
        out.append("")
    horizon = sorted(((int(k.split("/")[-1]), v) for k, v in runs.items() if k.startswith("scaling/horizon/")))
    obstacles = dict((int(k.split("/")[-1]), v) for k, v in runs.items() if k.startswith("scaling/obstacles/"))
    parts = []
    if len(horizon) >= 2:
        k = slope([pp for pp, _ in horizon], [b.get("nlopt_median_us") for _, b in horizon])
        parts.append(f"median NLopt solve ∝ Pp^{k:.2f} ({us(horizon[0][1].get('nlopt_median_us'))} at Pp = "
                     f"{horizon[0][0]}, {us(horizon[-1][1].get('nlopt_median_us'))} at Pp = {horizon[-1][0]})")
    if 2 in obstacles and obstacles:
        top = max(obstacles)
        parts.append(f"{top} obstacles instead of 2: mean × {obstacles[top]['mean_us'] / obstacles[2]['mean_us']:.2g}, "
                     f"median NLopt solve × {obstacles[top]['nlopt_median_us'] / obstacles[2]['nlopt_median_us']:.2g}")
    if parts:
        out.append("Scaling (ours): " + "; ".join(parts) + ".\n")


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    commit = argv[argv.index("--commit") + 1] if "--commit" in argv else "unknown"
    context, runs = load(argv[1])
    replays = next((int(b["replays"]) for k, b in runs.items() if k.startswith("replay/") and "replays" in b), "?")
    out = ["# Benchmark results", "",
           "Generated by `scripts/run-bench.sh` (Google Benchmark JSON → `bench/to_markdown.py`). Every time is the "
           "wall-clock time of one `solve()` call on one core. Every configuration replays the recorded run "
           f"{replays} times; "
           "a sample's time is its fastest replay (the same problem each time, so this takes out the noise of other "
           "load on the machine), and median / p99 / mean are over the samples. *All solves as timed* and *CPU* "
           "(this thread's CPU time) are over every timed solve. Ratios are against *SLSQP, analytic gradients "
           "(ours)* on the same samples.", "",
           "| machine | |", "| --- | --- |",
           f"| CPU | {cpu_model()} |",
           f"| cores (`nproc`) | {os.cpu_count()} |",
           f"| date | {context.get('date', datetime.datetime.now().isoformat(timespec='seconds'))} |",
           f"| commit | {commit} |",
           f"| load average at start / end | {' '.join(f'{x:.2f}' for x in context.get('load_avg', [])) or '?'} / "
           f"{load_average()} |",
           f"| problems recorded through | `{context.get('recorded_through', '?')}` |",
           f"| Google Benchmark | {context.get('library_build_type', '?')} build of the library (Debian package) |",
           ""]
    headline(runs, out)
    out.append("## Details\n")
    replay_tables(runs, "position", out)
    replay_tables(runs, "attitude", out)
    closed_loop_table(runs, out)
    scaling_tables(runs, out)
    text = "\n".join(out).rstrip() + "\n"
    with open(argv[2], "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
