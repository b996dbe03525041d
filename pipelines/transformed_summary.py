#!/usr/bin/env python3
"""Summarizes the transformed-copies application: per model, the held-out copies' CD-L1
and Hausdorff after normalization (evaluate's: centred, RMS-radius scaled, rigidly aligned;
CD-L1 is the paper's CP̄ up to its units) and the model's training figures.

usage: transformed_summary.py --work WORK --models curvature coords -o OUT.json COPY...
"""
import argparse
import json
import os
import statistics


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", required=True)
    ap.add_argument("--models", nargs="+", required=True)
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("copies", nargs="+")
    a = ap.parse_args()
    out = {"held_out": len(a.copies), "models": {}}
    for m in a.models:
        cd, hd = [], []
        for c in a.copies:
            with open(os.path.join(a.work, "evaluate", "samples-%s-val" % m, c + ".json")) as f:
                e = json.load(f)
            cd.append(e["chamfer_l1"])
            hd.append(e["hausdorff"])
        with open(os.path.join(a.work, "train-vae", m + "-train", "model.pt.manifest.json")) as f:
            t = json.load(f)
        hist = t["quality"]["history"]
        with open(os.path.join(a.work, "stack", m + "-train.h5.manifest.json")) as f:
            trained = json.load(f)["quality"]["count"]
        out["models"][m] = {
            "trained_on": trained,
            "epochs": len(hist),
            "train_recon_last": hist[-1]["train_recon"],
            "val_recon_first": hist[0]["val_recon"],
            "val_recon_last": hist[-1]["val_recon"],
            "train_seconds": sum(h["seconds"] for h in hist),
            "chamfer_l1_mean": statistics.mean(cd),
            "chamfer_l1_median": statistics.median(cd),
            "chamfer_l1_max": max(cd),
            "hausdorff_mean": statistics.mean(hd),
        }
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f, indent=2)
    os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
