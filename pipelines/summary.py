#!/usr/bin/env python3
"""Status of every shape and stage in a work directory: ok / FAILED (message) / not run.

usage: summary.py --work WORK SHAPE...   (exit status 1 if any stage failed)
       summary.py --run RUN_LOG          (what one make run did: Makefile.pipeline's summary)
"""
import argparse
import os
import sys

# (column, output folder = stage, extension)
STAGES = [("remesh", "remesh", ".ply"), ("conformal-map", "conformal-map", ".ply"),
          ("align", "align", ".ply"), ("rasterize", "rasterize-to-icosphere", ".h5"),
          ("cvt", "cvt", ".ply"), ("dirac", "dirac-reconstruct", ".ply"),
          ("calibrate", "area-calibrate", ".ply"), ("evaluate", "evaluate", ".json"),
          ("baseline", "dirac-reconstruct-vertex", ".ply"), ("render", "render", ".png")]


def status(work, folder, shape, ext):
    out = os.path.join(work, folder, shape + ext)
    if os.path.exists(out + ".manifest.json"):
        return "ok", None
    log = os.path.join(work, "logs", folder, shape + ext + ".log")
    if os.path.exists(log):
        lines = [l.strip() for l in open(log, errors="replace") if l.strip()]
        errors = [l for l in lines if "error:" in l]
        if errors or lines:
            return "FAILED", (errors or lines)[-1]
    return "-", None


def run_summary(path):
    """Lines "ok [stage] item 0.4 s" / "failed [stage] item FAILED ..., log: PATH"."""
    ran, failed = {}, []
    for line in open(path, errors="replace"):
        status, _, rest = line.strip().partition(" ")
        if status == "ok":
            stage = rest.split("]")[0].lstrip("[")
            ran[stage] = ran.get(stage, 0) + 1
        elif status == "failed":
            failed.append(rest)
    total = sum(ran.values())
    if total == 0 and not failed:
        print("summary: nothing to do, everything was up to date")
        return 0
    counts = ", ".join("%s %d" % kv for kv in ran.items())
    print("summary: %d ran (%s), %d failed; everything else was up to date" %
          (total, counts or "none", len(failed)))
    for f in failed:
        print("  " + f)
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work")
    ap.add_argument("--run")
    ap.add_argument("shapes", nargs="*")
    a = ap.parse_args()
    if a.run:
        return run_summary(a.run)
    if not a.work or not a.shapes:
        ap.error("--work WORK SHAPE... or --run RUN_LOG")
    failures = []
    width = max(len(s) for s in a.shapes)
    print("shape".ljust(width), *(name.ljust(13) for name, _, _ in STAGES))
    for shape in a.shapes:
        row = []
        for name, folder, ext in STAGES:
            st, msg = status(a.work, folder, shape, ext)
            row.append(st.ljust(13))
            if msg:
                failures.append(f"{shape} {name}: {msg}")
        print(shape.ljust(width), *row)
    if failures:
        print("\nfailures:")
        for f in failures:
            print("  " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
