#!/usr/bin/env python3
"""Tables of scripts/benchmark.sh (see benchmarks/README.md).

Reads runs.csv (one line per measured run: section, mesh, setting, tool,
arith, threads, rep, exit status, wall seconds, peak RSS in KB, stats JSON
path) and the stats JSON files, and writes into --out:
  endtoend.md / .csv, scaling.md / .csv / .dat (for scripts/benchmark_plot.gp),
  parallel.md / .csv, kernels.md (from kernels.json), summary.md (targets),
  raw/runs.csv (the runs with their counts).
Times called "in-process" are the tools' own timings (tetratree: stats
timings.total; baselines: their "seconds"), which exclude reading the mesh;
"wall" is the elapsed time of the whole process (scripts/measure_run.py, a
nanosecond clock around spawn and reap); both are best of the repetitions.
"""
import argparse
import csv
import json
import math
import os

SETTING_ORDER = {"d1": 1, "d2": 2, "d3": 3, "d4": 4, "d5": 5, "d6": 6, "adaptive": 9}
SETTING_LABEL = {"adaptive": "adaptive 64 / max 6"}


def load_runs(path):
    runs = []
    with open(path) as f:
        for r in csv.DictReader(f):
            r["status"] = int(r["status"])
            r["threads"] = int(r["threads"])
            r["wall_s"] = float(r["wall_s"]) if r["wall_s"] else float("nan")
            r["maxrss_kb"] = int(r["maxrss_kb"]) if r["maxrss_kb"] else 0
            r["cpu_pct"] = float(r["cpu_pct"]) if r.get("cpu_pct") not in (None, "", "?") else None
            r["load1"] = float(r["load1"]) if r.get("load1") not in (None, "") else None
            st = {}
            if r["stats"] and os.path.exists(r["stats"]):
                try:
                    with open(r["stats"]) as g:
                        st = json.load(g)
                except (OSError, ValueError):
                    st = {}
            r["json"] = st
            if r["tool"] == "verify":
                # No stats file: the wall time of the whole command (reading included).
                r["seconds"] = r["wall_s"]
            elif r["tool"].startswith("tetratree"):
                r["seconds"] = st.get("timings", {}).get("total")
                r["filter"] = st.get("filter", {})
            else:
                r["seconds"] = st.get("seconds")
            r["input_triangles"] = st.get("input_triangles")
            r["final_triangles"] = st.get("final_triangles")
            r["final_points"] = st.get("final_points", st.get("final_vertices"))
            r["leaves"] = st.get("leaves")
            r["mean_leaf_depth"] = st.get("leaf_depth", {}).get("mean")
            r["ok"] = r["status"] == 0 and (bool(st) or r["tool"] == "verify")
            runs.append(r)
    return runs


def best(runs):
    """The successful run with the least in-process time (None if none), its
    wall time the least wall time of those runs (each figure best of the
    repetitions, as the in-process one)."""
    ok = [r for r in runs if r["ok"] and r["seconds"] is not None]
    if not ok:
        return None
    walls = [r["wall_s"] for r in ok if not math.isnan(r["wall_s"])]
    return dict(min(ok, key=lambda r: r["seconds"]), wall_s=min(walls) if walls else float("nan"))


def ratio(a, b):
    if a is None or b is None or not b or (isinstance(a, float) and math.isnan(a)):
        return None
    return a / b


def geomean(xs):
    xs = [x for x in xs if x]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


def fnum(x, digits=2):
    if x is None:
        return ""
    if isinstance(x, float) and math.isnan(x):
        return ""
    return f"{x:.{digits}f}"


def ms(x):
    if x is None:
        return "—"
    return f"{x * 1000:.0f}" if x >= 0.0995 else f"{x * 1000:.1f}"


def mb(kb):
    return f"{kb / 1024:.0f}" if kb else "—"


def cell(r):
    """'time ms · peak MB' of a run, or why there is none."""
    if r is None:
        return "—"
    if not r["ok"]:
        return status_text(r)
    return f"{ms(r['seconds'])} ms · {mb(r['maxrss_kb'])} MB"


def ply_cell(r):
    """'in-process ms / wall ms' of a run with output written."""
    if r is None:
        return "—"
    if not r["ok"]:
        return status_text(r)
    return f"{ms(r['seconds'])} / {ms(r['wall_s'])} ms"


def status_text(r):
    if r is None:
        return "not run"
    if r["status"] == 124:
        return "timeout"
    if r["status"] == 3:
        return "over budget"
    if r["status"] != 0:
        return f"failed ({r['status']})"
    return "ok"


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for row in rows:
            w.writerow(["" if v is None else v for v in row])


def machine_block(machine):
    return "".join(f"    {line}\n" for line in machine.strip().splitlines()) + "\n"


# ---------------------------------------------------------------------------
def endtoend(runs, out, machine):
    rs = [r for r in runs if r["section"] == "endtoend"]
    if not rs:
        return None
    keys = sorted({(r["mesh"], r["setting"]) for r in rs})
    n_in = {}
    for r in rs:
        if r["input_triangles"]:
            n_in[r["mesh"]] = r["input_triangles"]
    keys.sort(key=lambda k: (n_in.get(k[0], 0), k[0], SETTING_ORDER.get(k[1], 99)))
    header = ["mesh", "setting", "leaves", "input_triangles", "final_triangles", "final_points",
              "fast_s", "fast_wall_s", "fast_mem_mb", "fast_triangles", "fast_points",
              "filtered_s", "filtered_wall_s", "filtered_mem_mb", "filtered_fallback_rate",
              "exact_s", "exact_wall_s", "exact_mem_mb", "exact_same_counts",
              "baseline_a_s", "baseline_a_wall_s", "baseline_a_mem_mb", "baseline_a_triangles",
              "baseline_a_points", "baseline_a_same_counts",
              "baseline_b_s", "baseline_b_wall_s", "baseline_b_mem_mb", "baseline_b_triangles",
              "baseline_b_status",
              "filtered_over_fast", "baseline_a_over_filtered", "baseline_b_over_filtered",
              "filtered_over_fast_wall", "baseline_a_over_filtered_wall", "baseline_b_over_filtered_wall",
              "verify_s", "verify_mem_mb", "verify_over_filtered",
              "fast_ply_s", "fast_ply_wall_s", "filtered_ply_s", "filtered_ply_wall_s",
              "filtered_over_fast_ply", "filtered_over_fast_ply_wall", "filtered_coordinate_fallbacks",
              "floor_s", "fast_over_floor", "filtered_over_floor"]
    rows, md, agg = [], [], {"ff": [], "af": [], "bf": [], "ffw": [], "afw": [], "bfw": [], "ffo": [], "ffow": [],
                             "mismatch": [], "target75k": [], "fast_floor": [], "filt_floor": [], "adaptive": []}
    per_tri = {}  # (mesh, setting) -> (filtered in-process s per output triangle, leaves, mean leaf depth)
    for mesh, setting in keys:
        group = [r for r in rs if r["mesh"] == mesh and r["setting"] == setting]
        pick = lambda tool, arith: best([r for r in group if r["tool"] == tool and r["arith"] == arith])
        anyrun = lambda tool, arith: next((r for r in group if r["tool"] == tool and r["arith"] == arith), None)
        fast, filt, exact = pick("tetratree", "fast"), pick("tetratree", "filtered"), pick("tetratree", "exact")
        fast_o, filt_o = pick("tetratree_out", "fast"), pick("tetratree_out", "filtered")
        ba, bb = pick("baseline_a", "exact"), pick("baseline_b", "exact")
        floor = pick("floor", "fast")
        ver = anyrun("verify", "filtered")
        ba = ba or anyrun("baseline_a", "exact")
        bb = bb or anyrun("baseline_b", "exact")
        ex_run = exact or anyrun("tetratree", "exact")
        ref = filt or exact
        ft = ref["final_triangles"] if ref else None
        fp = ref["final_points"] if ref else None
        same = lambda r: (r is not None and r["ok"] and r["final_triangles"] == ft and r["final_points"] == fp)
        ex_same = same(exact) if exact else None
        a_same = same(ba) if ba and ba["ok"] else None
        if ba and ba["ok"] and not a_same:
            agg["mismatch"].append(f"{mesh} {setting}: baseline (a) {ba['final_triangles']} / {ba['final_points']} vs {ft} / {fp}")
        if exact and not ex_same:
            agg["mismatch"].append(f"{mesh} {setting}: exact {exact['final_triangles']} / {exact['final_points']} vs filtered {ft} / {fp}")
        sec = lambda r: r["seconds"] if r and r["ok"] else None
        wall = lambda r: r["wall_s"] if r and r["ok"] else None
        r_ff, r_af = ratio(sec(filt), sec(fast)), ratio(sec(ba), sec(filt))
        r_bf = ratio(sec(bb), sec(filt)) if bb and bb["ok"] else None
        r_ffw, r_afw = ratio(wall(filt), wall(fast)), ratio(wall(ba), wall(filt))
        r_bfw = ratio(wall(bb), wall(filt)) if bb and bb["ok"] else None
        r_ffo, r_ffow = ratio(sec(filt_o), sec(fast_o)), ratio(wall(filt_o), wall(fast_o))
        r_fl, r_ffl = ratio(sec(fast), sec(floor)), ratio(sec(filt), sec(floor))
        if filt and filt["ok"] and filt["final_triangles"]:
            per_tri[(mesh, setting)] = (filt["seconds"] / filt["final_triangles"], filt["leaves"], filt["mean_leaf_depth"])
        if mesh == "camel_x1" and filt_o and filt_o["ok"]:
            agg["target75k"].append((filt_o["wall_s"], filt_o["seconds"], n_in.get(mesh)))
        for k, v in (("ff", r_ff), ("af", r_af), ("bf", r_bf), ("ffw", r_ffw), ("afw", r_afw), ("bfw", r_bfw),
                     ("ffo", r_ffo), ("ffow", r_ffow), ("fast_floor", r_fl), ("filt_floor", r_ffl)):
            if v:
                agg[k].append((v, mesh, setting))
        memmb = lambda r: round(r["maxrss_kb"] / 1024, 1) if r and r["maxrss_kb"] else None
        rows.append([mesh, setting, ref["leaves"] if ref else None, n_in.get(mesh), ft, fp,
                     sec(fast), wall(fast), memmb(fast), fast["final_triangles"] if fast else None,
                     fast["final_points"] if fast else None,
                     sec(filt), wall(filt), memmb(filt),
                     filt["filter"].get("fallback_rate") if filt else None,
                     sec(exact), wall(exact), memmb(exact), ex_same,
                     sec(ba), wall(ba), memmb(ba), ba["final_triangles"] if ba else None,
                     ba["final_points"] if ba else None, a_same,
                     sec(bb), wall(bb), memmb(bb), bb["final_triangles"] if bb and bb["ok"] else None,
                     status_text(bb) if bb else "skipped",
                     fnum(r_ff, 3), fnum(r_af, 2), fnum(r_bf, 2), fnum(r_ffw, 3), fnum(r_afw, 2), fnum(r_bfw, 2),
                     sec(ver), memmb(ver), fnum(ratio(sec(ver), sec(filt)), 2),
                     sec(fast_o), wall(fast_o), sec(filt_o), wall(filt_o), fnum(r_ffo, 3), fnum(r_ffow, 3),
                     filt_o["filter"].get("coordinate_fallbacks") if filt_o else None,
                     sec(floor), fnum(r_fl, 2), fnum(r_ffl, 2)])
        a_counts = "—"
        if ba and ba["ok"]:
            a_counts = f"{ba['final_triangles']} / {ba['final_points']} " + ("✓" if a_same else "✗")
        b_tris = bb["final_triangles"] if bb and bb["ok"] else ("skipped" if bb is None else status_text(bb))
        md.append(f"| {mesh} | {SETTING_LABEL.get(setting, setting)} | {n_in.get(mesh, '')} | {ft} / {fp} | "
                  f"{cell(fast)} | {fast['final_triangles'] if fast else '—'} | {cell(filt)} | "
                  f"{cell(ex_run) if ex_run else 'not run'} | {cell(ba)} | {a_counts} | "
                  f"{cell(bb) if bb else 'skipped'} | {b_tris} | {fnum(r_ff)} | {fnum(r_af, 1)} | {fnum(r_bf, 1)} | "
                  f"{cell(ver) if ver else 'not run'} | {fnum(ratio(sec(ver), sec(filt)), 1)} | "
                  f"{ply_cell(fast_o)} | {ply_cell(filt_o)} | {fnum(r_ffow)} | "
                  f"{ms(sec(floor)) if floor else '—'} | {fnum(r_fl, 1)} | {fnum(r_ffl, 1)} |")
    # Adaptive against the uniform tree of the same mesh nearest in leaves, per
    # output triangle (filtered, in-process).
    # Beside it, the same ratio per unit of mean leaf depth (stats leaf_depth):
    # a piece passes one split per level, and the small leaves of an adaptive
    # tree lie deeper than the uniform tree's.
    for (mesh, setting), (a_cost, a_leaves, a_depth) in per_tri.items():
        if setting != "adaptive" or not a_leaves:
            continue
        uni = [(abs(math.log(l / a_leaves)), c, st, l, d) for (m, st), (c, l, d) in per_tri.items()
               if m == mesh and st != "adaptive" and l]
        if uni:
            _, u_cost, u_set, u_leaves, u_depth = min(uni)
            per_depth = a_cost / a_depth / (u_cost / u_depth) if a_depth and u_depth else None
            agg["adaptive"].append((a_cost / u_cost, mesh, f"{a_leaves} leaves vs {u_set} {u_leaves}", per_depth,
                                    a_depth, u_depth))
    write_csv(os.path.join(out, "endtoend.csv"), header, rows)
    with open(os.path.join(out, "endtoend.md"), "w") as f:
        f.write("# End to end: tetratree remesh vs. two CGAL baselines\n\n")
        f.write(machine_block(machine))
        f.write("Times are in-process (the tools' own timers, mesh reading excluded), best of the repetitions "
                "for fast and filtered, one run otherwise; MB is peak resident memory of the whole process "
                "(GNU time's %M). Wall times (best of the repetitions, nanosecond clock), point counts and filter statistics are in endtoend.csv. "
                "Final triangles / points are filtered's (= exact's). Baseline (a): all-Epeck level-by-level "
                "clipping, same exact model (✓ = same triangle and point counts as ours). Baseline (b): "
                "PMP::clip of a Surface_mesh copy per leaf cone (not conforming across leaves, vertices "
                "duplicated; triangle count of all the clipped copies). Ratios are of in-process times. "
                "verify: `tetratree verify` of the filtered output's exact model (.ttx), wall time of the "
                "whole command (reading the model and the mesh included), one run.\n\n")
        f.write("The last three columns are runs as a user sees them: `-o OUT.ply` (output coordinates built "
                "and a binary PLY written), in-process ms / wall ms of the whole process (reading the OFF and "
                "writing the PLY included), and filtered/fast of those wall times. floor: the bare double kernel "
                "(tetratree_floor: Sutherland–Hodgman through the same tree in double, bounding-sign early exit, "
                "no exactness, vertex identity or output; best of the repetitions), and fast and filtered "
                "(in-process, no output) over it; uniform trees only.\n\n")
        f.write("| mesh | setting | input tris | final tris / pts | fast | fast tris | filtered | exact | "
                "baseline (a) | (a) tris / pts | baseline (b) | (b) tris | filtered/fast | (a)/filtered | "
                "(b)/filtered | verify | verify/filtered | fast -o PLY (in-process / wall) | "
                "filtered -o PLY (in-process / wall) | filtered/fast with PLY (wall) | floor | fast/floor | "
                "filtered/floor |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(md) + "\n")
    return agg


# ---------------------------------------------------------------------------
def scaling(runs, out, machine):
    rs = [r for r in runs if r["section"] == "scaling" and r["ok"]]
    floor = {(r["mesh"], r["setting"]): r["seconds"] for r in rs if r["tool"] == "floor"}
    rs = [r for r in rs if r["tool"] != "floor"]
    if not rs:
        return None
    rs.sort(key=lambda r: (r["input_triangles"] or 0, SETTING_ORDER.get(r["setting"], 99), r["tool"], r["arith"]))
    header = ["mesh", "input_triangles", "depth", "arith", "output", "final_triangles", "final_points", "seconds",
              "wall_s", "peak_mb", "us_per_input_triangle", "bytes_per_input_triangle", "us_per_output_triangle",
              "split_s", "assemble_s",
              "coordinates_s", "fallback_rate", "floor_s", "over_floor"]
    rows, md = [], []
    for r in rs:
        n = r["input_triangles"]
        t = r["json"].get("timings", {})
        out_ply = r["tool"] == "tetratree_out"
        us = r["seconds"] * 1e6 / n
        bpt = r["maxrss_kb"] * 1024 / n
        rows.append([r["mesh"], n, r["setting"][1:], r["arith"], "ply" if out_ply else "none", r["final_triangles"],
                     r["final_points"], fnum(r["seconds"], 3), fnum(r["wall_s"], 2), round(r["maxrss_kb"] / 1024, 1),
                     fnum(us, 3), fnum(bpt, 1), fnum(r["seconds"] * 1e6 / r["final_triangles"], 3),
                     fnum(t.get("split"), 3), fnum(t.get("assemble"), 3),
                     fnum(t.get("coordinates"), 3), r["filter"].get("fallback_rate"),
                     fnum(floor.get((r["mesh"], r["setting"])), 3), fnum(ratio(r["seconds"], floor.get((r["mesh"], r["setting"]))), 2)])
        md.append(f"| {n} | {r['setting'][1:]} | {r['arith']}{' + -o' if out_ply else ''} | {r['final_triangles']} | "
                  f"{r['seconds']:.3f} | {r['wall_s']:.2f} | {r['maxrss_kb'] / 1024:.0f} | {us:.2f} | {bpt:.0f} | "
                  f"{r['seconds'] * 1e6 / r['final_triangles']:.2f} | {fnum(ratio(r['seconds'], floor.get((r['mesh'], r['setting']))), 1)} |")
    write_csv(os.path.join(out, "scaling.csv"), header, rows)
    meshname = rs[0]["mesh"]
    with open(os.path.join(out, "scaling.md"), "w") as f:
        f.write(f"# Scaling: {meshname} subdivided 1-to-4 (midpoints), uniform depths 2, 4, 6\n\n")
        f.write(machine_block(machine))
        f.write("One thread, coordinates off (no -o: counts and statistics only) except the row marked -o "
                "(double coordinates built and a binary PLY written). Seconds: in-process (timings.total); "
                "wall includes reading the OFF file (and writing the PLY). µs/tri and bytes/tri are per input "
                "triangle (peak resident memory of the process / input triangles); the finer the mesh, the fewer of "
                "its triangles are cut, so the cost per input triangle falls with size. × floor: seconds over the "
                "bare double kernel's on the same mesh and depth (tetratree_floor, see endtoend.md). "
                "Plot: scaling.png.\n\n")
        f.write("| input tris | depth | arith | final tris | seconds | wall s | peak MB | µs / input tri | "
                "bytes / input tri | µs / output tri | × floor |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(md) + "\n")
    # gnuplot data: one block per (arith, depth), in index order.
    with open(os.path.join(out, "scaling.dat"), "w") as f:
        for arith in ("fast", "filtered"):
            for d in ("d2", "d4", "d6"):
                f.write(f"# {arith} depth {d[1:]}: input_triangles us_per_tri bytes_per_tri\n")
                for r in rs:
                    if r["arith"] == arith and r["setting"] == d and r["tool"] == "tetratree":
                        n = r["input_triangles"]
                        f.write(f"{n} {r['seconds'] * 1e6 / n:.4f} {r['maxrss_kb'] * 1024 / n:.2f}\n")
                f.write("\n\n")
    return rs


# ---------------------------------------------------------------------------
def parallel(runs, out, machine):
    rs = [r for r in runs if r["section"] == "parallel"]
    if not rs:
        return None
    keys = []
    for r in rs:
        k = (r["mesh"], r["setting"])
        if k not in keys:
            keys.append(k)
    header = ["mesh", "setting", "input_triangles", "final_triangles", "t1_s", "t2_s", "speedup", "t1_wall_s",
              "t2_wall_s", "wall_speedup", "t1_split_s", "t2_split_s", "split_speedup", "t1_rest_s", "t2_rest_s",
              "t1_mem_mb", "t2_mem_mb", "t1_cpu_pct", "t2_cpu_pct", "load1_before_t2", "same_counts"]
    rows, md, speedups = [], [], []
    for mesh, setting in keys:
        g = [r for r in rs if r["mesh"] == mesh and r["setting"] == setting]
        t1 = best([r for r in g if r["threads"] == 1])
        t2 = best([r for r in g if r["threads"] == 2])
        if not t1 or not t2:
            md.append(f"| {mesh} | {setting} | failed | | | | | | |")
            continue
        sp1 = t1["json"]["timings"]["split"]
        sp2 = t2["json"]["timings"]["split"]
        s = t1["seconds"] / t2["seconds"]
        sw = t1["wall_s"] / t2["wall_s"]
        same = t1["final_triangles"] == t2["final_triangles"] and t1["final_points"] == t2["final_points"]
        speedups.append((s, sw, mesh, setting, sp1 / sp2, t1["input_triangles"]))
        rows.append([mesh, setting, t1["input_triangles"], t1["final_triangles"], fnum(t1["seconds"], 3),
                     fnum(t2["seconds"], 3), fnum(s, 3), fnum(t1["wall_s"], 2), fnum(t2["wall_s"], 2), fnum(sw, 3),
                     fnum(sp1, 3), fnum(sp2, 3), fnum(sp1 / sp2, 3), fnum(t1["seconds"] - sp1, 3),
                     fnum(t2["seconds"] - sp2, 3), round(t1["maxrss_kb"] / 1024, 1), round(t2["maxrss_kb"] / 1024, 1),
                     t1["cpu_pct"], t2["cpu_pct"], t2["load1"], same])
        md.append(f"| {mesh} | {SETTING_LABEL.get(setting, setting)} | {t1['input_triangles']} | "
                  f"{t1['seconds']:.3f} | {t2['seconds']:.3f} | **{s:.2f}** | {t1['wall_s']:.2f} | "
                  f"{t2['wall_s']:.2f} | {sw:.2f} | {sp1:.3f} → {sp2:.3f} ({sp1 / sp2:.2f}x) | "
                  f"{t1['seconds'] - sp1:.3f} → {t2['seconds'] - sp2:.3f} | "
                  f"{t1['maxrss_kb'] / 1024:.0f} / {t2['maxrss_kb'] / 1024:.0f} | "
                  f"{t1['cpu_pct'] or 0:.0f} / {t2['cpu_pct'] or 0:.0f} | {'yes' if same else 'NO'} |")
    write_csv(os.path.join(out, "parallel.csv"), header, rows)
    with open(os.path.join(out, "parallel.md"), "w") as f:
        f.write("# Parallel build: tetratree remesh --threads 1 vs 2 (filtered, coordinates off)\n\n")
        f.write(machine_block(machine))
        f.write("Best of the repetitions per thread count. Seconds are in-process (timings.total); wall includes reading the mesh (serial). "
                "\"split\" is the parallel phase (timings.split: for adaptive trees it includes building the "
                "tree); \"rest\" = assemble + coordinates (vertex numbering, T-junction pass, triangulation: in "
                "parallel too). CPU % is "
                "the CPU time (user + system) of the whole process over its wall time (a 2-thread run far below 200% in its split phase "
                "means serial work or another process on the other core).\n\n")
        f.write("| mesh | setting | input tris | 1 thread s | 2 threads s | speedup | 1 thread wall s | "
                "2 threads wall s | wall speedup | split s (speedup) | rest s | peak MB 1 / 2 | CPU % 1 / 2 | "
                "same output |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(md) + "\n")
    return speedups


# ---------------------------------------------------------------------------
def kernels(out, machine):
    path = os.path.join(out, "kernels.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        j = json.load(f)
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations",
            "real_time", "cpu_time", "time_unit", "family_index", "per_family_instance_index", "aggregate_name",
            "items_per_second"}
    lines = []
    for b in j.get("benchmarks", []):
        ips = b.get("items_per_second")
        counters = ", ".join(f"{k}={v:.4g}" for k, v in b.items() if k not in skip and isinstance(v, (int, float)))
        if ips:  # point location: per point
            t = f"{1e9 / ips:.1f} ns / point"
            thr = f"{ips / 1e6:.3g} M points/s"
        else:
            t = f"{b['real_time']:.4g} {b['time_unit']}"
            thr = f"{b['in_tri/s'] / 1e3:.1f} k input tris/s" if "in_tri/s" in b else ""
        lines.append(f"| {b['name']} | {t} | {thr} | {counters} |")
    with open(os.path.join(out, "kernels.md"), "w") as f:
        f.write("# Kernels (Google Benchmark, benchmarks/kernels_bench.cpp)\n\n")
        f.write(machine_block(machine))
        ctx = j.get("context", {})
        f.write(f"Google Benchmark context: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz, "
                f"library build type {ctx.get('library_build_type')} (Debian's libbenchmark; the code measured "
                f"is the Release build).\n\n")
        f.write("BM_Locate*: time per point location (batches of 4096 points, one at a time, root to leaf). "
                "on_face=1: points within an ulp of a leaf face. fallback_rate: share of points the interval "
                "filter could not decide (redone in Gmpq). leaf_differs: share of points where double picks "
                "another leaf than Gmpq (for points on a face both leaves hold the point: a tie broken "
                "differently or a wrong leaf). BM_Remesh*: one tetratree::remesh of sphere966.off at depth 4, "
                "coordinates off; in_tri/s = input triangles per second.\n\n")
        f.write("| benchmark | time | throughput | counters |\n|---|---|---|---|\n")
        f.write("\n".join(lines) + "\n")
    return j


# ---------------------------------------------------------------------------
def summary(out, machine, e2e, scal, par):
    L = ["# Benchmark summary: targets\n", machine_block(machine)]

    def spread(items, fmt="{:.2f}"):
        vals = [v for v, *_ in items]
        worst = max(items)
        best_ = min(items)
        return (f"geometric mean {fmt.format(geomean(vals))}, range {fmt.format(best_[0])} ({best_[1]} "
                f"{best_[2]}) .. {fmt.format(worst[0])} ({worst[1]} {worst[2]})")

    if e2e:
        ff = e2e["ff"]
        if ff:
            ok = sum(v <= 1.5 for v, *_ in ff)
            big = [x for x in ff if x[2] in ("d4", "adaptive")]
            L.append(f"- **filtered within 1.5x of fast** (end-to-end, in-process time): {ok} of {len(ff)} rows "
                     f"met; filtered/fast {spread(ff)}.")
            if big:
                L.append(f"  Depth 4 and adaptive rows only: {spread(big)}.")
            if e2e["ffw"]:
                L.append(f"  Wall time (includes start-up and reading): {spread(e2e['ffw'])}.")
        if e2e["ffow"]:
            fo = e2e["ffow"]
            g = geomean([v for v, *_ in fo])
            worst = max(v for v, *_ in fo)
            L.append(f"- **filtered within 1.2x of fast end to end with output written** (wall, `-o OUT.ply`; "
                     f"geometric mean <= 1.2, no row above 1.5): {'met' if g <= 1.2 and worst <= 1.5 else 'missed'}; "
                     f"{spread(fo)}; {sum(v > 1.5 for v, *_ in fo)} of {len(fo)} rows above 1.5.")
            if e2e["ffo"]:
                L.append(f"  In-process with output coordinates: {spread(e2e['ffo'])}.")
        for wall_s, sec_s, n in e2e["target75k"]:
            L.append(f"- **75,000-triangle mesh at depth 4 with the PLY written under 0.15 s wall, remesh under "
                     f"0.1 s** (camel subdivided once, {n} triangles, filtered, one thread): wall {wall_s:.3f} s "
                     f"({'met' if wall_s < 0.15 else 'missed'}), remesh {sec_s:.3f} s "
                     f"({'met' if sec_s < 0.1 else 'missed'}).")
        for key, keyw, name, target in (("af", "afw", "baseline (a)** (all-Epeck clipping)", 50),
                                        ("bf", "bfw", "baseline (b)** (PMP::clip per leaf)", 100)):
            items = e2e[key]
            if not items:
                continue
            ok = sum(v >= target for v, *_ in items)
            uni = [x for x in items if x[2] != "adaptive"]
            L.append(f"- **filtered >= {target}x faster than {name}: {ok} of {len(items)} rows met; "
                     f"({key[0]})/filtered {spread(items, '{:.1f}')}. Uniform depths only: "
                     f"{spread(uni, '{:.1f}') if uni else 'none'}. Wall: {spread(e2e[keyw], '{:.1f}')}.")
        if e2e["adaptive"]:
            ad = e2e["adaptive"]
            g = geomean([v for v, *_ in ad])
            L.append(f"- **adaptive within 1.5x of a uniform tree of comparable size, per output triangle** "
                     f"(filtered, in-process; the uniform row of the same mesh nearest in leaves): "
                     f"{sum(v <= 1.5 for v, *_ in ad)} of {len(ad)} meshes met; " + spread([x[:3] for x in ad]) + ".")
            nd = [(x[3], x[1], f"mean leaf depth {x[4]:.2f} vs {x[5]:.2f}") for x in ad if x[3] is not None]
            if nd:
                L.append(f"  Per output triangle and unit of mean leaf depth (stats `leaf_depth`): " + spread(nd) + ".")
        if e2e["fast_floor"]:
            L.append(f"- Against the bare double kernel (tetratree_floor, uniform rows, in-process, no output): "
                     f"fast/floor {spread(e2e['fast_floor'])}; filtered/floor {spread(e2e['filt_floor'])}.")
        if e2e["mismatch"]:
            L.append("- **count mismatches** (should be none): " + "; ".join(e2e["mismatch"]))
        else:
            L.append("- Baseline (a) and the exact path report the same final triangle and point counts as "
                     "filtered on every row they ran.")
    if scal:
        big = [r for r in scal if r["input_triangles"] >= 2_000_000 and r["setting"] == "d6"]
        if big:
            parts = [f"{r['arith']}{' with -o' if r['tool'] == 'tetratree_out' else ''}: "
                     f"{r['maxrss_kb'] / 1048576:.2f} GiB ({r['seconds']:.1f} s)" for r in big]
            worst = max(r["maxrss_kb"] for r in big) / 1048576
            L.append(f"- **2M triangles at depth 6 under 4 GiB**: {'met' if worst < 4 else 'missed'} with "
                     f"{big[0]['input_triangles']} input triangles: " + ", ".join(parts) + ".")
        else:
            L.append("- 2M triangles at depth 6: not measured (no input of >= 2M triangles in this run).")
        ratios = []
        for r in scal:
            if r["arith"] == "filtered" and r["tool"] == "tetratree":
                f_ = [x for x in scal if x["arith"] == "fast" and x["tool"] == "tetratree" and
                      x["mesh"] == r["mesh"] and x["setting"] == r["setting"]]
                if f_:
                    ratios.append((r["seconds"] / f_[0]["seconds"], str(r["input_triangles"]), r["setting"]))
        if ratios:
            L.append(f"- filtered/fast on the scaling meshes (in-process): {spread(ratios)}.")
    if par:
        # The target (issue 14) is on meshes of a million triangles or more;
        # the smaller rows are listed beside it.
        def listing(rows):
            return ", ".join(f"{m} {s} ({n} triangles): {v:.2f} (wall {w:.2f}, split phase {sp:.2f})"
                             for v, w, m, s, sp, n in rows)
        big = [r for r in par if r[5] >= 1_000_000]
        small = [r for r in par if r[5] < 1_000_000]
        if big:
            ok = sum(r[0] >= 1.8 for r in big)
            L.append(f"- **parallel speedup >= 1.8x on 2 cores, meshes of >= 1M triangles** (in-process total): "
                     f"{ok} of {len(big)} rows met; speedups " + listing(big) + ".")
        else:
            L.append("- parallel speedup on >= 1M triangles: not measured (no such row in this run).")
        if small:
            L.append("  Smaller meshes (not in the target): " + listing(small) + ".")
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(L) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--machine", required=True)
    ap.add_argument("--sections", default="kernels,endtoend,scaling,parallel")
    a = ap.parse_args()
    with open(a.machine) as f:
        machine = f.read()
    runs = load_runs(a.runs)
    os.makedirs(os.path.join(a.out, "raw"), exist_ok=True)
    secs = a.sections.split(",")
    e2e = endtoend(runs, a.out, machine) if "endtoend" in secs else None
    scal = scaling(runs, a.out, machine) if "scaling" in secs else None
    par = parallel(runs, a.out, machine) if "parallel" in secs else None
    if "kernels" in secs:
        kernels(a.out, machine)
    summary(a.out, machine, e2e, scal, par)
    # Raw runs with their counts (the stats files themselves are temporary).
    with open(os.path.join(a.out, "raw", "runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["section", "mesh", "setting", "tool", "arith", "threads", "rep", "status", "wall_s", "maxrss_kb",
                    "seconds", "input_triangles", "final_triangles", "final_points", "leaves", "sign_evaluations",
                    "exact_fallbacks"])
        for r in runs:
            fl = r.get("filter") or {}
            w.writerow([r["section"], r["mesh"], r["setting"], r["tool"], r["arith"], r["threads"], r["rep"],
                        r["status"], r["wall_s"], r["maxrss_kb"], r["seconds"], r["input_triangles"],
                        r["final_triangles"], r["final_points"], r["leaves"], fl.get("sign_evaluations"),
                        fl.get("exact_fallbacks")])


if __name__ == "__main__":
    main()
