#!/usr/bin/env python3
"""Writes the pipeline report (Markdown) from the stage manifests of a work directory.

usage: report.py --work WORK --out OUT.md SHAPE...
Shapes whose manifests are missing are listed as failed.
"""
import argparse
import json
import os
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def fmt(x, spec):
    return "—" if x is None else format(x, spec)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("shapes", nargs="+")
    a = ap.parse_args()

    rows, failed = [], []
    for s in a.shapes:
        m = load(os.path.join(a.work, "remesh", s + ".ply.manifest.json"))
        if m is None:
            failed.append(s)
            continue
        q = m["quality"]
        rows.append(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                s,
                q["input"]["vertices"],
                q["vertices"],
                q["output"]["genus"],
                q["output"]["boundary_loops"],
                fmt(q["min_angle_deg"], ".1f"),
                fmt(100 * q["fraction_min_angle_ge_20"], ".2f"),
                fmt(q["area_log_std"], ".3f"),
                fmt(100 * q["hausdorff_relative"], ".2f"),
                fmt(m["wall_time_s"], ".2f"),
            )
        )
    lines = [
        "# Bonnet pipeline report",
        "",
        "## remesh",
        "",
        "Hausdorff is two-sided, on surface samples, relative to the input bounding-box diagonal.",
        "",
        "| shape | input V | V | genus | boundaries | min angle (°) | ≥ 20° (%) "
        "| std log(A/Ā) | Hausdorff (%) | time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ] + rows
    if failed:
        lines += ["", "**Failed or missing:** " + ", ".join(failed)]
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
