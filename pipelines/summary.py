#!/usr/bin/env python3
"""Status of every shape and stage in a work directory: ok / FAILED (message) / not run.

usage: summary.py --work WORK SHAPE...   (exit status 1 if any stage failed)
"""
import argparse
import os
import sys

STAGES = [("remesh", "remesh", ".ply"), ("conformal-map", "conformal", ".ply"),
          ("align", "aligned", ".ply"), ("rasterize", "raster", ".h5"), ("cvt", "cvt", ".ply"),
          ("dirac", "recon", ".ply"), ("calibrate", "final", ".ply"), ("evaluate", "eval", ".json"),
          ("baseline", "baseline", ".ply"), ("render", "report", ".png")]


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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", required=True)
    ap.add_argument("shapes", nargs="+")
    a = ap.parse_args()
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
