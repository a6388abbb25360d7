#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026, the surfel_nav developers
"""Draws docs/bench_*.png from the JSON results of the benchmarks (run by scripts/bench-plots).

- bench_planners_<map>.png: success rates per planner, sampler, model and budget, like the paper's Fig.
  "benchmark_result" (solid: exact, goal gap < 0.2 m; light: approximate, < 10 m).
- bench_objectives_<map>.png: one problem's paths for the length, SCOO and combined objectives over the
  top-down cost map.
- bench_baselines.png: solved and physically valid per method and map.
- bench_map_build.png: build time against cloud size, library and PCL reference.
"""
import argparse
import glob
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap  # noqa: E402

SURFEL = "#1b7837"
UNIFORM = "#b2182b"


def load(path):
    with open(path) as f:
        return json.load(f)


def planner_configs(results):
    """Map name -> configurations (all tags merged; a "rerun" tag's replace the same planner, sampler, model and
    budget of the others, as in make_report.py) and the map's description."""
    maps = {}
    key = lambda c: (c["planner"], c["sampler"], c["model"], c["time_budget_s"])
    paths = sorted(glob.glob(os.path.join(results, "planners", "planners_*.json")))
    runs = sorted((load(p) for p in paths), key=lambda d: d.get("tag") == "rerun")  # reruns last
    for d in runs:
        name = d["map"]["name"]
        entry = maps.setdefault(name, {"configs": [], "problems": d["problems"]["count"], "map": d["map"]})
        new = {key(c): c for c in d["configurations"]} if d.get("tag") == "rerun" else {}
        entry["configs"] = [new.pop(key(c), c) for c in entry["configs"]] + \
            [c for c in d["configurations"] if d.get("tag") != "rerun" or key(c) in new]
    return maps


def plot_planners(results, docs):
    written = []
    for name, entry in planner_configs(results).items():
        configs = entry["configs"]
        models = sorted({c["model"] for c in configs}, key=lambda m: ["se2", "dubins", "reeds_shepp"].index(m))
        fig, axes = plt.subplots(len(models), 1, figsize=(11, 3.3 * len(models)), squeeze=False)
        for ax, model in zip(axes[:, 0], models):
            groups = []
            for c in configs:
                if c["model"] != model:
                    continue
                key = (c["planner"], c["time_budget_s"])
                if key not in groups:
                    groups.append(key)
            width = 0.38
            for gi, (planner, budget) in enumerate(groups):
                for si, (sampler, colour) in enumerate((("surfel", SURFEL), ("uniform", UNIFORM))):
                    match = [c for c in configs if c["model"] == model and c["planner"] == planner
                             and c["time_budget_s"] == budget and c["sampler"] == sampler]
                    if not match:
                        continue
                    c = match[0]
                    n = max(1, c["problems"])
                    x = gi + (si - 0.5) * width
                    ax.bar(x, 100.0 * c["approximate"] / n, width, color=colour, alpha=0.3,
                           label=f"{sampler}, approximate (< 10 m)" if gi == 0 else None)
                    ax.bar(x, 100.0 * c["exact"] / n, width, color=colour,
                           label=f"{sampler}, exact (< 0.2 m)" if gi == 0 else None)
                    ax.text(x, 100.0 * c["exact"] / n + 1, f'{c["exact"]}', ha="center", va="bottom", fontsize=7)
            ax.set_xticks(range(len(groups)))
            ax.set_xticklabels([f"{p}\n{b:g} s" for p, b in groups], fontsize=8)
            ax.set_ylim(0, 110)
            ax.set_ylabel("success [%]")
            ax.set_title(f"{name}, {model}: {entry['problems']} problems", fontsize=10)
            ax.grid(axis="y", alpha=0.3)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="upper right", fontsize=8, ncol=2)
        fig.tight_layout(rect=(0, 0, 1, 0.93))
        fig.suptitle(f"Planner success rates in the elevation state space ({name})", fontsize=11, x=0.3, y=0.985)
        out = os.path.join(docs, f"bench_planners_{name}.png")
        fig.savefig(out, dpi=110, bbox_inches="tight")
        plt.close(fig)
        written.append(out)
    return written


def plot_objectives(results, docs):
    written = []
    cmap = LinearSegmentedColormap.from_list("cost", ["#1a9850", "#fee08b", "#f46d43"])
    for path in sorted(glob.glob(os.path.join(results, "objectives", "objectives_*_example.json"))):
        d = load(path)
        r = d["raster"]
        nx, ny, res = r["nx"], r["ny"], r["resolution_m"]
        grid = [[math.nan] * nx for _ in range(ny)]
        blocked = [[math.nan] * nx for _ in range(ny)]
        for k, v in enumerate(r["cost"]):
            iy, ix = divmod(k, nx)
            if v is None:
                continue
            if v < 0:
                blocked[iy][ix] = 1.0
            else:
                grid[iy][ix] = v
        extent = (r["x0"], r["x0"] + nx * res, r["y0"], r["y0"] + ny * res)
        fig, ax = plt.subplots(figsize=(7.5, 7.5 * ny / max(nx, 1) + 0.8))
        im = ax.imshow(grid, origin="lower", extent=extent, cmap=cmap, vmin=0, vmax=r["max_cost"], interpolation="nearest")
        ax.imshow(blocked, origin="lower", extent=extent, cmap=LinearSegmentedColormap.from_list("b", ["#a50026", "#a50026"]),
                  vmin=0, vmax=1, interpolation="nearest")
        styles = {"length": ("#2166ac", "-"), "cost": ("#000000", "-"), "combined": ("#762a83", "--")}
        for objective, p in d["paths"].items():
            if not p["xyz"]:
                continue
            xs = [q[0] for q in p["xyz"]]
            ys = [q[1] for q in p["xyz"]]
            colour, ls = styles.get(objective, ("#444444", ":"))
            label = {"cost": "SCOO"}.get(objective, objective)
            ax.plot(xs, ys, ls, color=colour, lw=2.0,
                    label=f"{label}: {p['length_m']:.1f} m, cost {p['cost']:.0f}" + ("" if p["exact"] else " (not exact)"))
        ax.plot(*d["start"], "o", color="white", mec="black", ms=9, label="start")
        ax.plot(*d["goal"], "*", color="white", mec="black", ms=13, label="goal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"{d['map']}, problem {d['problem']}: PRM* paths over the surfel cost (top-down)\n"
                     "green = low cost, orange = high, dark red = non-traversable, white = no surface", fontsize=9)
        ax.legend(fontsize=8, loc="best")
        fig.colorbar(im, ax=ax, shrink=0.7, label="surfel cost J")
        fig.tight_layout()
        out = os.path.join(docs, f"bench_objectives_{d['map']}.png")
        fig.savefig(out, dpi=110, bbox_inches="tight")
        plt.close(fig)
        written.append(out)
    return written


def plot_baselines(results, docs):
    files = sorted(glob.glob(os.path.join(results, "baselines", "baselines_*.json")))
    files = [f for f in files if not f.endswith("_runs.json")]
    if not files:
        return []
    data = [load(f) for f in files]
    methods = ["elevation_state_space", "grid_2d", "grid_2d_flat", "elevation_grid"]
    colours = {"elevation_state_space": SURFEL, "grid_2d": "#2166ac", "grid_2d_flat": "#67a9cf", "elevation_grid": "#d6604d"}
    fig, ax = plt.subplots(figsize=(11, 4))
    width = 0.2
    for mi, method in enumerate(methods):
        for di, d in enumerate(data):
            m = next((x for x in d["methods"] if x["method"] == method), None)
            if not m or not m["problems"]:
                continue
            x = di + (mi - 1.5) * width
            ax.bar(x, 100.0 * m["solved"] / m["problems"], width, color=colours[method], alpha=0.3)
            ax.bar(x, 100.0 * m["physically_valid"] / m["problems"], width, color=colours[method],
                   label=method if di == 0 else None)
    ax.set_xticks(range(len(data)))
    ax.set_xticklabels([f"{d['map']['name']}\n({next(x for x in d['methods'])['problems']} problems)" for d in data], fontsize=8)
    ax.set_ylim(0, 110)
    ax.set_ylabel("[%] of problems")
    ax.set_title("Solved (light) and physically valid on the surfel map (solid), same planner and budget", fontsize=10)
    ax.legend(fontsize=8, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.18))
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    out = os.path.join(docs, "bench_baselines.png")
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return [out]


def plot_map_build(results, docs):
    path = os.path.join(results, "map_build", "map_build.json")
    if not os.path.exists(path):
        return []
    rows = [r for r in load(path)["results"] if r.get("source", "synthetic terrain") == "synthetic terrain"]
    if not rows:
        return []
    fig, ax = plt.subplots(figsize=(6, 4))
    pts = [r["points"] for r in rows if r["build_s"] is not None]
    ax.loglog(pts, [r["build_s"] for r in rows if r["build_s"] is not None], "o-", color=SURFEL, label="surfel_nav")
    ref = [(r["points"], r["reference_s"]) for r in rows if r.get("reference_s") is not None]
    if ref:
        ax.loglog([p for p, _ in ref], [t for _, t in ref], "s-", color=UNIFORM, label="PCL reference (1 thread)")
    ax.set_xlabel("points")
    ax.set_ylabel("build time [s]")
    ax.set_title("Map build (synthetic terrain, d_s 0.2 m, r_s 0.6 m)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(docs, "bench_map_build.png")
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return [out]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True)
    ap.add_argument("--docs", required=True)
    args = ap.parse_args()
    os.makedirs(args.docs, exist_ok=True)
    written = []
    for f in (plot_planners, plot_objectives, plot_baselines, plot_map_build):
        written += f(args.results, args.docs)
    for w in written:
        print("wrote", w)


if __name__ == "__main__":
    main()
