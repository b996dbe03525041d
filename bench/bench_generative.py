#!/usr/bin/env python3
"""The generative half on the paper's data (acceptance figures of train-vae / sample).

Teeth (../shared/data/teeth, pnas + hdm, disk): rasterize all, train the disk VAE and the
coordinate baseline on a 90 % split, then for every validation tooth compare
  network:  encode -> decode -> cvt -> dirac-reconstruct -> area-calibrate -> evaluate
  own:      its own tensor -> cvt -> dirac-reconstruct -> area-calibrate -> evaluate
  coords:   the coordinate baseline's reconstruction (cvt surface) -> evaluate
(CD-L1 relative to the input's diagonal, after alignment). Then N random teeth and N random
sphere samples (the generated family) become meshes; counts of those that pass (finite,
right Euler characteristic, no flipped domain faces) and contact sheets.

usage: bench_generative.py BIN_DIR [--work DIR] [--epochs E] [--random N]
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "stages"))
from plyutil import read_ply, flipped_domain_faces  # noqa: E402


def run(cmd, check=True):
    r = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if check and r.returncode != 0:
        sys.exit("bench_generative: %s failed: %s" % (" ".join(cmd[:3]), r.stderr.strip()[-400:]))
    return r.returncode == 0


def make(work, dataset, params, *targets, models="curvature", domain="sphere"):
    nproc = str(os.cpu_count() or 2)
    return run(["make", "-s", "-k", "-f", "Makefile.pipeline", "-j" + nproc, "WORK=" + work,
                "DATASET=" + dataset, "PARAMS=" + params, "MODELS=" + models, "TRAIN_DOMAIN=" + domain, "QUIET=--quiet"]
               + list(targets), check=False)


def params_dir(dst, **edits):
    os.makedirs(dst, exist_ok=True)
    src = os.path.join(ROOT, "pipelines", "params")
    for f in os.listdir(src):
        shutil.copy(os.path.join(src, f), dst)
    for stage, values in edits.items():
        p = os.path.join(dst, stage.replace("_", "-") + ".json")
        j = json.load(open(p)) if os.path.exists(p) else {}
        j.update(values)
        json.dump(j, open(p, "w"), indent=2)
    return dst


def cd_l1(binary, ref, mesh):
    r = subprocess.run([binary + "/bonnet-evaluate", ref, mesh, "--quiet"], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    return json.loads(r.stdout)["chamfer_l1"] if r.returncode == 0 else None


def mesh_ok(domain_mesh, final_mesh, sphere):
    try:
        V, F = read_ply(domain_mesh)
        if flipped_domain_faces(V, F, sphere):
            return False
        V, F = read_ply(final_mesh)
        if not all(math.isfinite(c) for v in V for c in v):
            return False
        edges = set()
        for f in F:
            for k in range(3):
                edges.add(tuple(sorted((f[k], f[(k + 1) % 3]))))
        return len(V) - len(edges) + len(F) == (2 if sphere else 1)
    except (OSError, ValueError, IndexError):
        return False


def random_meshes(work, model):
    ids = [s["id"] for s in json.load(open(os.path.join(work, "sample", model, "samples.json")))["samples"]]
    return ids, sum(mesh_ok(os.path.join(work, "cvt", "samples-" + model, i + ".ply"),
                            os.path.join(work, "area-calibrate", "samples-" + model, i + ".ply"),
                            json.load(open(os.path.join(work, "train-vae", model, "config.json")))["domain"] == "sphere")
                    for i in ids)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bin")
    ap.add_argument("--work", default="/tmp/bonnet-bench-generative")
    ap.add_argument("--epochs", type=int, default=100)
    ap.add_argument("--random", type=int, default=20)
    a = ap.parse_args()
    b = os.path.abspath(a.bin)
    w = os.path.abspath(a.work)
    out = []

    # ---- teeth ---------------------------------------------------------------------------
    teeth = os.path.join(ROOT, "..", "shared", "data", "teeth")
    if not os.path.isdir(teeth):
        out.append("teeth: %s not found, skipped" % teeth)
    else:
        tw = os.path.join(w, "teeth")
        # Not WORK/raw: Makefile.pipeline fills that with the bundled CGAL set.
        raw = os.environ.get("BONNET_TEETH_RAW", os.path.join(w, "teeth-raw"))
        os.makedirs(raw, exist_ok=True)
        for sub in ("pnas", "hdm"):
            for f in sorted(os.listdir(os.path.join(teeth, sub))):
                dst = os.path.join(raw, f)
                if not os.path.exists(dst):
                    os.symlink(os.path.abspath(os.path.join(teeth, sub, f)), dst)
        p = params_dir(os.path.join(tw, "params"),
                       train_vae={"epochs": a.epochs, "batch": 16, "val_split": 0.1},
                       sample={"count": a.random})
        make(tw, raw, p, "rasterize", "rasterize-coords")
        make(tw, raw, p, "train", "generate", models="curvature coords", domain="disk")
        q = json.load(open(os.path.join(tw, "train-vae", "curvature", "model.pt.manifest.json")))["quality"]
        h = q["history"]
        val = q["val_names"]
        # Network and baseline reconstructions of the validation teeth, and their own round trip.
        inputs = [os.path.join(tw, "rasterize-to-icosphere", n + ".h5") for n in val]
        run([b + "/bonnet-sample", tw + "/train-vae/curvature", "-o", tw + "/val-net", "--mode", "reconstruct",
             "--quiet", "--inputs"] + inputs)
        run([b + "/bonnet-sample", tw + "/train-vae/coords", "-o", tw + "/val-xyz", "--mode", "reconstruct",
             "--quiet", "--inputs"] + [os.path.join(tw, "rasterize-to-icosphere-coords", n + ".h5") for n in val])
        make(tw, raw, p, *[os.path.join(tw, "evaluate", n + ".json") for n in val])
        net, own, xyz = [], [], []
        for n in val:
            d = os.path.join(tw, "val-net", n)
            ok = (run([b + "/bonnet-cvt", d + ".h5", "-o", d + ".cvt.ply", "--quiet"], False) and
                  run([b + "/bonnet-dirac-reconstruct", d + ".cvt.ply", "-o", d + ".rec.ply", "--quiet"], False) and
                  run([b + "/bonnet-area-calibrate", d + ".rec.ply",
                       "-o", d + ".ply", "--quiet"], False))
            ref = os.path.join(tw, "remesh", n + ".ply")
            net.append(cd_l1(b, ref, d + ".ply") if ok else None)
            e = os.path.join(tw, "evaluate", n + ".json")
            own.append(json.load(open(e))["chamfer_l1"] if os.path.exists(e) else None)
            x = os.path.join(tw, "val-xyz", n)
            xyz.append(cd_l1(b, ref, x + ".ply") if run([b + "/bonnet-cvt", x + ".h5", "-o", x + ".ply", "--quiet"], False) else None)

        def med(v):
            v = [x for x in v if x is not None]
            return statistics.median(v) if v else float("nan")
        out.append("teeth: %d train / %d validation, %d epochs, %.1f s per epoch (median)" % (
            q["train_count"], q["val_count"], len(h), statistics.median(e["seconds"] for e in h)))
        out.append("  validation recon (MSE, normalized): epoch 1 %.4f -> epoch %d %.4f (%.1fx lower)" % (
            h[0]["val_recon"], len(h), h[-1]["val_recon"], h[0]["val_recon"] / h[-1]["val_recon"]))
        out.append("  median CD-L1 / diagonal over the validation teeth: network %.2f %%, own round trip %.2f %% "
                   "(ratio %.2f), coordinate baseline %.2f %%" % (
                       100 * med(net), 100 * med(own), med(net) / med(own), 100 * med(xyz)))
        qx = json.load(open(os.path.join(tw, "train-vae", "coords", "model.pt.manifest.json")))["quality"]["history"]
        out.append("  coordinate baseline validation recon: epoch 1 %.4f -> %.4f" % (qx[0]["val_recon"], qx[-1]["val_recon"]))
        for n, x, y, z in zip(val, net, own, xyz):
            out.append("    %-28s network %s  own %s  coords %s" % (n, *["%.2f %%" % (100 * v) if v is not None else "failed" for v in (x, y, z)]))
        ids, good = random_meshes(tw, "curvature")
        out.append("  random teeth: %d of %d become valid meshes (sheet %s)" % (
            good, len(ids), os.path.join(tw, "render", "samples-curvature.png")))

    # ---- sphere: the generated family ----------------------------------------------------
    fw = os.path.join(w, "family")
    p = params_dir(os.path.join(fw, "params"), sample={"count": a.random})
    make(fw, "generated", p, "generate")
    ids, good = random_meshes(fw, "curvature")
    out.append("sphere (generated family): %d of %d random samples become valid meshes (sheet %s)" % (
        good, len(ids), os.path.join(fw, "render", "samples-curvature.png")))
    print("\n".join(out))


if __name__ == "__main__":
    main()
