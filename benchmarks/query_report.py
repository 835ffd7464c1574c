#!/usr/bin/env python3
"""queries.md from the outputs of tetratree_query_bench (scripts/benchmark.sh, section queries).

Usage: query_report.py RAW_DIR MACHINE_TXT > queries.md
"""
import os
import sys


def parse(path):
    head, tools, cur = {}, [], None
    for line in open(path):
        if ": " not in line:
            continue
        k, v = line.rstrip("\n").split(": ", 1)
        if k == "tool":
            cur = {"tool": v}
            tools.append(cur)
        elif k.startswith("agreement ") or k.startswith("differ_from_cgal_side_epick "):
            t = k.split(" ", 1)[1]
            for x in tools:
                if x["tool"] == t:
                    x[k.split(" ")[0]] = v
        elif cur is None:
            head[k] = v
        else:
            cur[k] = v
    return head, tools


def f(x, d=3):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return "—"
    if v >= 1e5:
        return f"{v:,.0f}"
    return f"{v:.{d}f}"


def main():
    raw, machine = sys.argv[1], sys.argv[2]
    out = ["# Queries: point in solid and rays", "",
           "Made by benchmarks/query_report.py from the outputs of tetratree_query_bench (benchmarks/queries.cpp; "
           "`scripts/benchmark.sh --only queries`; the run below used the command shown). "
           "Point-in-solid queries: uniform random points in the bounding box grown by 5 %, plus limit points "
           "(mesh vertices, rounded edge midpoints and centroids, points exactly on tree rays and faces, the apex). "
           "Agreement: with an exact Epeck brute force (every triangle) on a sample of each kind of point. "
           "`differs from Epick`: answers that differ from CGAL Side_of_triangle_mesh (Epick) over all points. "
           "tetratree build = remesh (filtered, exact) + query index; settings `dD` uniform depth D, `aN` adaptive "
           "(N triangles per leaf, max depth 8). One thread everywhere. Rays: random origins in the box and "
           "Gaussian directions, plus rays from the apex along tree rays and through vertices; tetratree rays run on "
           "the fastest point-in-solid setting; random/s and apex/s split tetratree's all-hits rate between the "
           "random rays and the rays from the apex. `× Epick`: rate over CGAL Side_of_triangle_mesh (Epick)'s "
           "in the same run. Every timing is the best of 3 repetitions (`--reps`).", "", "```",
           open(machine).read().strip(), "```", ""]
    for name in sorted(os.listdir(raw)):
        if not name.endswith(".txt"):
            continue
        head, tools = parse(os.path.join(raw, name))
        if not tools:
            continue
        out += [f"## {os.path.basename(head.get('mesh', name))}", "",
                f"{head.get('triangles')} triangles; {head.get('points_random')} random + {head.get('points_limit')} "
                f"limit points; brute-force sample {head.get('brute_force_sample')} points.", ""]
        solid = [t for t in tools if t["tool"].startswith("cgal_side") or
                 (t["tool"].startswith("tetratree_") and "rays" not in t["tool"])]
        best = max((t for t in solid if t["tool"].startswith("tetratree")),
                   key=lambda t: float(t.get("random_per_second", t.get("queries_per_second", 0))), default=None)
        epick = next((t for t in tools if t["tool"] == "cgal_side_epick"), {})

        def ratio(t, k):
            try:
                return f"{float(t[k]) / float(epick[k]):.2f}"
            except (KeyError, ValueError, ZeroDivisionError):
                return "—"
        out += ["| point in solid | model triangles | leaves | build s | queries/s (all) | random/s | limit/s | "
                "× Epick random / limit | agrees with brute force | differs from Epick | fallback rays |",
                "|---|---|---|---|---|---|---|---|---|---|---|"]
        for t in solid:
            tag = t["tool"] + (" (fastest)" if t is best else "")
            rr = f"{ratio(t, 'random_per_second')} / {ratio(t, 'limit_per_second')}" if t.get("tool", "").startswith("tetratree") else "—"
            out.append(f"| {tag} | {t.get('model_triangles', '—')} | {t.get('leaves', '—')} | {f(t.get('build_seconds'))} | "
                       f"{f(t.get('queries_per_second'), 0)} | {f(t.get('random_per_second'), 0)} | "
                       f"{f(t.get('limit_per_second'), 0)} | {rr} | {t.get('agreement', '—')} | "
                       f"{t.get('differ_from_cgal_side_epick', '—')} | {t.get('fallback_rays', '—')} |")
        rays = [t for t in tools if "rays" in t["tool"]]
        if rays:
            out += ["", "| rays | build s | rays/s | random/s | apex/s | hits | agreement |", "|---|---|---|---|---|---|---|"]
            for t in rays:
                agr = t.get("agreement") or t.get("same_hit_triangles_as_tetratree") or t.get("same_first_hit_as_tetratree") or "—"
                if "same_hit_triangles_as_tetratree" in t:
                    agr = f"same hit triangles as tetratree: {t['same_hit_triangles_as_tetratree']}"
                elif "same_first_hit_as_tetratree" in t:
                    agr = f"same first triangle as tetratree: {t['same_first_hit_as_tetratree']}"
                elif "agreement" in t:
                    agr = f"first hit = brute force: {t['agreement']}"
                out.append(f"| {t['tool']} | {f(t.get('build_seconds'))} | {f(t.get('queries_per_second'), 0)} | "
                           f"{f(t.get('random_per_second'), 0)} | {f(t.get('apex_per_second'), 0)} | "
                           f"{t.get('hits', '—')} | {agr} |")
        out.append("")
    print("\n".join(out))


if __name__ == "__main__":
    main()
