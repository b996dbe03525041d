#!/usr/bin/env python3
"""Does the generative model generalize? Held-out figures on a generated family (issue 31).

A family of star-shaped genus-0 bodies (bonnet-generate-family --random-pose: every shape
under a random rotation, translation and scale) goes through remesh, conformal-map, align and
rasterize (the make DAG, at --vertices and --patch). Every --test-every-th shape of each class
is held out before anything is trained; train-vae sees only the rest (and holds out its own
stratified validation split for the loss curves). Each model variant is trained, the held-out
shapes are encoded, and bonnet-evaluate-latent scores their codes (silhouette, leave-one-out
5-NN accuracy, a linear probe) beside the histogram reference (per-shape histograms of h and
log density of the same held-out tensors).

Variants (--variants, comma-separated):
  curvature          h, log density; rotation left free (canonical alignment only)
  curvature-rotate   the same with --augment rotate (a random SO(3) rotation per drawn item)
  curvature-register every shape's free rotation registered to the first shape (align
                     --reference), then rasterized again
  curvature-moments  every shape's free rotation fixed by its own area moments (align
                     --rotation moments), then rasterized again
  curvature-willmore the same with the moments of its Willmore energy (--rotation willmore)
  ...-flips          any variant with --augment flips (the half turns the moment frame
                     cannot tell apart)
  curvature-pooled   --invariant 192 --augment rotate: 192 of the 200 latent dimensions from
                     features pooled over the faces (a rotation only permutes them), scored
                     on those 192
  curvature-pooled-norotate   the same without the augmentation
  ...-betaB          any variant with --kl-weight B --kl-warmup 10
  ...-eN             any variant trained N epochs instead of --epochs
  coords             the coordinate baseline (x, y, z on the domain), rotation free
  coords-willmore    the coordinate baseline in a frame (any frame word above)

--teeth DIR runs the same on the paper's teeth (DIR/pnas, DIR/hdm: disks at 5000 vertices, the
two collections as the classes, the disk's free angle in place of the sphere's rotation).

--rebuild N turns tensors into meshes (cvt, dirac-reconstruct, area-calibrate; cvt alone for
coordinates): the held-out shapes decoded at z = mu and their own tensors, against their
remesh (CD-L1, Hausdorff, |W/W_in - 1| per class, validity), and N samples of each prior,
checked for validity. The rebuilt samples, the rebuilt decoded held-out shapes, N training
shapes (a generator that returns its training set) and the same N training shapes decoded at
z = mu (what a prior that drew exactly where the training codes are could reach with this
decoder) are then judged against the held-out remeshes in CD-L1 (bonnet-evaluate --generated:
class mix, COV, MMD, 1-NNA). --rebuild-bin runs those, the registration, the noise floor and the
reference predictors with other binaries than --bin (whose stamps keep the DAG's cached
tensors).

The reference predictors (bonnet-evaluate-latent --train) give the held-out per-channel MSE of
the training mean, the class mean, PCA per channel and each decoder, beside the noise floor
(--noise shapes per class sampled again, see noise_floor).

usage: bench_learning.py [--bin build/bin] [--work DIR] [--per-class 120] [--epochs 300] ...
Prints one table and writes WORK/summary.json. Nothing here is a test: figures, not bounds.
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, **kw):
    r = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        sys.exit("bench_learning: %s failed (exit %d): %s" % (" ".join(cmd[:2]), r.returncode,
                                                           r.stderr.strip()[-600:]))
    return r.stdout


def log(msg):
    print("bench_learning: " + msg, file=sys.stderr, flush=True)


def rebuild(b, tensor, mesh, reference, coords):
    """tensor -> cvt -> dirac-reconstruct -> area-calibrate -> mesh (a coordinate tensor: cvt
    alone); returns bonnet-evaluate's JSON against `reference` (distances, W of both and the
    result's validity), or with reference None the result's validity alone."""
    base = mesh[:-4]
    steps = [[b + "/bonnet-cvt", tensor, "-o", mesh if coords else base + ".cvt.ply"]]
    if not coords:
        steps += [[b + "/bonnet-dirac-reconstruct", base + ".cvt.ply", "-o", base + ".dirac.ply"],
                  [b + "/bonnet-area-calibrate", base + ".dirac.ply", "-o", mesh]]
    steps.append([b + "/bonnet-evaluate"] + ([reference] if reference else []) + [mesh])
    for cmd in steps:
        r = subprocess.run(cmd + ["--quiet", "--threads", "1"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            return {"failed": os.path.basename(cmd[0])}
    return json.loads(r.stdout)


def decode(b, model, out_dir, inputs):
    """The inputs (tensor files or stacks) encoded and decoded at z = mu into out_dir, unless
    it holds them already."""
    if not os.path.exists(os.path.join(out_dir, "samples.json")):
        run([b + "/bonnet-sample", model, "-o", out_dir, "--seed", "1", "--quiet", "--mode", "reconstruct",
             "--inputs"] + inputs)


def rebuild_all(b, jobs, items):
    """items: (tensor, mesh, reference or None, coords); the evaluations in the same order, each
    cached beside its mesh."""
    def one(item):
        cache = item[1] + ".json"
        if not os.path.exists(cache):
            json.dump(rebuild(b, *item), open(cache, "w"))
        return json.load(open(cache))
    os.makedirs(os.path.dirname(items[0][1]), exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(jobs) as ex:
        return list(ex.map(one, items))


def chamfer_scores(b, generated, references, path):
    """Generated meshes against reference meshes in CD-L1 (bonnet-evaluate --generated: class
    mix, COV, MMD, 1-NNA), cached in `path`."""
    if not os.path.exists(path):
        run([b + "/bonnet-evaluate", "--generated"] + generated + ["--references"] + references +
            ["-o", path, "--quiet"])
    return json.load(open(path))["samples"]


def validity_summary(evals):
    """How many rebuilt meshes are valid, and why the others are not (counts dropped)."""
    reasons = {}
    for e in evals:
        why = e["failed"] + " failed" if "failed" in e else e["validity"]["reason"].lstrip("0123456789 ")
        if why:
            reasons[why] = reasons.get(why, 0) + 1
    valid = sum(1 for e in evals if "validity" in e and e["validity"]["valid"])
    return {"count": len(evals), "valid": valid, "invalid_reasons": reasons}


def fidelity_summary(names, evals):
    """Medians over the held-out shapes of CD-L1 and Hausdorff, and of |W(rebuilt)/W(input) - 1|
    per class."""
    ok = [(n, e) for n, e in zip(names, evals) if "chamfer_l1" in e]
    by_class = {}
    for n, e in ok:
        by_class.setdefault(n.rsplit("_", 1)[0], []).append(abs(e["willmore"] / e["willmore_reference"] - 1))
    return {"rebuilt": len(ok), "chamfer_l1_median": statistics.median(e["chamfer_l1"] for _, e in ok),
            "hausdorff_median": statistics.median(e["hausdorff"] for _, e in ok),
            "willmore_error_median": {c: statistics.median(v) for c, v in sorted(by_class.items())},
            "validity": validity_summary(evals)}


# Variants whose free rotation is fixed before rasterizing: the word in the variant's name ->
# the directory under WORK of its maps and tensors. Their channel set is "curvature-" or
# "coords-" + word.
FRAMES = {"register": "registered", "moments": "moments", "willmore": "willmore"}


def channels_of(variant):
    """The channel set a variant trains on: "curvature" or "coords", then "-" and its frame."""
    words = variant.split("-")
    base = "coords" if words[0] == "coords" else "curvature"
    return next((base + "-" + k for k in FRAMES if k in words), base)


def frame_of(channels):
    """The frame word of a channel set ("coords-willmore" -> "willmore"), or None: canonical."""
    word = channels.split("-", 1)[1] if "-" in channels else None
    return word if word in FRAMES else None


def frame_flags(kind, reference):
    """bonnet-align's flags for a frame: registration to `reference`, or a moment frame."""
    return ["--reference", reference] if kind == "register" else ["--rotation", kind]


def noise_floor(a, b, work, pipe, test, channels, sampling):
    """The pipeline's noise floor: the first --noise held-out shapes of each class sampled again
    and taken to a tensor as the DAG takes them (canonical alignment; "curvature-register":
    registered to the shape's own registered map, so only the sampling differs;
    "curvature-moments": its own moment frame). sampling
    "remesh": the same input remeshed with one more remeshing iteration (the remesher has no
    randomness; this moves every vertex by a fraction of an edge); "finer": the same surfaces
    generated one icosphere level finer, then remeshed alike (also a finer input surface).
    Returns the stack's path."""
    kind = frame_of(channels) or "canonical"
    source = os.path.join(work, "meshes")
    if sampling == "finer":
        source = os.path.join(work, "meshes-finer")
        if not os.path.isdir(source):  # the same seeds give the same first shapes of every class
            run([b + "/bonnet-generate-family", "-o", source, "--per-class", str(a.noise * a.test_every),
                 "--classes", a.classes, "--random-pose", "--seed", str(a.seed), "--level", "5"])
    d = os.path.join(work, "noise-%s-%s" % (sampling, kind))
    os.makedirs(d, exist_ok=True)
    names = [n for n in test if int(n.rsplit("_", 1)[1]) // a.test_every < a.noise]
    params = lambda s: ["--params", "pipelines/params/%s.json" % s] + (
        ["--params", os.path.join(work, "params", s + ".json")]
        if os.path.exists(os.path.join(work, "params", s + ".json")) else [])
    more = []
    if sampling == "remesh":
        resolved = json.loads(run([b + "/bonnet-remesh", "--print-params"] + params("remesh")))
        more = ["--iterations", str(resolved["iterations"] + 1)]
    coords = channels.startswith("coords")
    raster_name = "raster-coords" if coords else "raster"
    def one(n):
        p = lambda stage, ext: os.path.join(d, "%s.%s.%s" % (n, stage, ext))
        if os.path.exists(p(raster_name, "h5")):
            return
        if not os.path.exists(p("align", "ply")):
            run([b + "/bonnet-remesh", os.path.join(source, n + ".off"), "-o", p("remesh", "ply"), "--quiet"] +
                params("remesh") + more)
            run([b + "/bonnet-conformal-map", p("remesh", "ply"), "-o", p("map", "ply"), "--quiet"] +
                params("conformal-map"))
            ref = (frame_flags(kind, os.path.join(work, FRAMES[kind], n + ".ply")) if kind in FRAMES
                   else [])
            run([b + "/bonnet-align", p("map", "ply"), "--surface", p("remesh", "ply"), "-o", p("align", "ply"),
                 "--quiet"] + params("align") + ref)
        run([b + "/bonnet-rasterize-to-icosphere", p("remesh", "ply"), p("align", "ply"), "-o", p(raster_name, "h5"),
             "--quiet"] + params("rasterize-to-icosphere") + (["--channels", "coords"] if coords else []))
    with concurrent.futures.ThreadPoolExecutor(os.cpu_count() or 2) as ex:
        list(ex.map(one, names))
    path = os.path.join(work, "noise-%s-%s-%s.h5" % (sampling, kind, "coords" if coords else "curvature"))
    if not os.path.exists(path):
        run([b + "/bonnet-stack"] + [os.path.join(d, "%s.%s.h5" % (n, raster_name)) for n in names] +
            ["--names", ",".join(names), "-o", path, "--quiet"])
    return path


def held_out_references(a, b, work, pipe, out, test, results, raster):
    """Per channel set: the held-out MSE of the predictors that need no learning (training
    mean, class mean, PCA per channel), of each variant's decoder (z = mu) and, with --noise,
    of another remesh seed of the same shapes (the noise floor)."""
    refs = {}
    for channels in sorted({r["channels"] for r in results.values()}):
        some = [v for v, r in results.items() if r["channels"] == channels]
        compare = [os.path.join(out, "%s-reconstruct-samples.h5" % v) for v in some
                   if os.path.exists(os.path.join(out, "%s-reconstruct-samples.h5" % v))]
        train_stack = os.path.join(out, "%s-train.h5" % channels)
        test_stack = results[some[0]]["test_stack"]
        rows = []
        if a.noise > 0:
            # Only the noise shapes: the floor is judged on its own subset.
            floors = {sampling: noise_floor(a, b, work, pipe, test, channels, sampling)
                      for sampling in (("remesh",) if a.teeth else ("remesh", "finer"))}
            sub = os.path.join(out, "%s-test-noise-subset.h5" % channels)
            subset = [n for n in test if int(n.rsplit("_", 1)[1]) // a.test_every < a.noise]
            if not os.path.exists(sub):
                run([b + "/bonnet-stack"] + [os.path.join(raster[channels], n + ".h5") for n in subset] +
                    ["--names", ",".join(subset), "-o", sub, "--quiet"])
            j = json.loads(run([b + "/bonnet-evaluate-latent", "--stack", sub, "--train", train_stack,
                                "--pca-dims", "200", "--compare", ",".join(floors.values()), "--quiet"]))
            for sampling, floor in floors.items():
                rows += [dict(r, predictor="noise floor, %s (%d shapes)" % (
                    "one more remesh iteration" if sampling == "remesh" else "generated one level finer",
                    len(subset))) for r in j["predictors"]["rows"] if r["predictor"] == floor]
        j = json.loads(run([b + "/bonnet-evaluate-latent", "--stack", test_stack, "--train", train_stack,
                            "--pca-dims", "8,32,200,%d" % (10 ** 6)] +
                           (["--compare", ",".join(compare)] if compare else []) + ["--quiet"]))
        refs[channels] = j["predictors"]["rows"] + rows
    return refs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    ap.add_argument("--work", default=os.path.join(ROOT, "work", "bench-learning"))
    ap.add_argument("--classes", default="elongated,flattened,four-lobed,folded,sulcal")
    ap.add_argument("--per-class", type=int, default=120)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--teeth", help="a teeth directory (pnas/, hdm/): its disks instead of a generated family, "
                                    "the two collections as the classes")
    ap.add_argument("--vertices", type=int, help="remesh target (default 1000; teeth 5000)")
    ap.add_argument("--patch", type=int, default=16)
    ap.add_argument("--test-every", type=int, default=5, help="every n-th shape of a class is held out")
    # The held-out loss of set A flattens after about 35 epochs, but the rebuilt samples and
    # decoded shapes keep improving to 300 (docs/results.md, "Longer training").
    ap.add_argument("--epochs", type=int, default=300)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--train-args", default="", help="extra train-vae flags for every variant")
    ap.add_argument("--variants", default="curvature,curvature-willmore,curvature-willmore-beta100,coords")
    ap.add_argument("--invariant", type=int, default=192, help="pooled latent dimensions of curvature-pooled")
    ap.add_argument("--cached-tensors", action="store_true",
                    help="use WORK's tensors as they are, without the pipeline's make (which reruns the "
                         "stages when --bin's binaries differ from the ones that made them)")
    ap.add_argument("--jobs", type=int, default=2, help="trainings side by side (one thread each)")
    ap.add_argument("--samples", type=int, default=100, help="random codes per prior and curvature model")
    ap.add_argument("--rebuild-bin", help="binaries of the registration, the rebuilds and the evaluation "
                                          "(default --bin)")
    ap.add_argument("--rebuild-heldout", type=int, default=0,
                    help="held-out shapes rebuilt per class (0: all of them)")
    ap.add_argument("--noise", type=int, default=4,
                    help="held-out shapes per class sampled again: the noise floor (0: none)")
    ap.add_argument("--rebuild", type=int, default=100,
                    help="samples per prior rebuilt as meshes (cvt, dirac, calibrate) and checked for validity; "
                         "the held-out reconstructions are all rebuilt and compared with their remesh (0: none)")
    a = ap.parse_args()
    a.vertices = a.vertices or (5000 if a.teeth else 1000)
    b = os.path.abspath(a.bin)
    work = os.path.abspath(a.work)
    meshes, pipe, out = os.path.join(work, "meshes"), os.path.join(work, "pipeline"), os.path.join(work, "runs")
    os.makedirs(out, exist_ok=True)
    t0 = time.time()

    if a.teeth and not os.path.isdir(meshes):
        # Named CLASS_INDEX like the family's shapes, so that the split and the class labels
        # of every tool below read them alike.
        os.makedirs(meshes + ".tmp", exist_ok=True)
        for c in ("pnas", "hdm"):
            for i, f in enumerate(sorted(os.listdir(os.path.join(a.teeth, c)))):
                os.symlink(os.path.abspath(os.path.join(a.teeth, c, f)),
                           os.path.join(meshes + ".tmp", "%s_%03d.off" % (c, i)))
        os.rename(meshes + ".tmp", meshes)
    if not os.path.isdir(meshes):
        run([b + "/bonnet-generate-family", "-o", meshes, "--per-class", str(a.per_class), "--classes",
             a.classes, "--random-pose", "--seed", str(a.seed)])
    overlay = os.path.join(work, "params")
    os.makedirs(overlay, exist_ok=True)
    for stage, values in (("remesh", {"target_vertices": a.vertices}),
                          ("rasterize-to-icosphere", {"patch": a.patch})):
        path = os.path.join(overlay, stage + ".json")  # rewritten only when it changes (the DAG hashes it)
        if not os.path.exists(path) or json.load(open(path)) != values:
            json.dump(values, open(path, "w"))
    log("pipeline to the tensors (%d shapes)" % len(os.listdir(meshes)))
    if not a.cached_tensors:
        run(["make", "-s", "-f", "Makefile.pipeline", "-j%d" % (os.cpu_count() or 2), "BIN=" + b, "WORK=" + pipe,
             "DATASET=" + meshes, "PARAMS_OVERLAY=" + overlay, "rasterize", "rasterize-coords"])
    t_pipe = time.time() - t0

    names = sorted(os.path.splitext(f)[0] for f in os.listdir(meshes) if f.endswith(".off"))
    test = [n for n in names if int(n.rsplit("_", 1)[1]) % a.test_every == a.test_every - 1]
    train = [n for n in names if n not in test]
    held_out_remeshes = [os.path.join(pipe, "remesh", n + ".ply") for n in test]  # the CD references
    variants = a.variants.split(",")

    raster = {"curvature": os.path.join(pipe, "rasterize-to-icosphere"),
              "coords": os.path.join(pipe, "rasterize-to-icosphere-coords")}
    rb = a.rebuild_bin or b
    for kind, sub in FRAMES.items():
        if not any(frame_of(channels_of(v)) == kind for v in variants):
            continue
        # Every shape aligned again in the frame (registration: to the first training shape's
        # aligned map) and rasterized into WORK/sub (coordinates, where a variant needs them,
        # into WORK/sub-coords).
        d = os.path.join(work, sub)
        coords = any(channels_of(v) == "coords-" + kind for v in variants)
        for path in [d] + [d + "-coords"] * coords:
            os.makedirs(path, exist_ok=True)
        todo = [n for n in names if not os.path.exists(os.path.join(d + "-coords" if coords else d, n + ".h5"))]
        log("frame %s: %d shapes to align again" % (kind, len(todo)))
        flags = " ".join(frame_flags(kind, os.path.join(pipe, "align", train[0] + ".ply")))
        raster_cmd = "%s/bonnet-rasterize-to-icosphere %s/remesh/$n.ply %s/$n.ply --patch %d --quiet" % (
            rb, pipe, d, a.patch)
        script = ("set -e; n=$1; %s/bonnet-align %s/conformal-map/$n.ply --surface %s/remesh/$n.ply "
                  "%s -o %s/$n.ply --quiet; %s -o %s/$n.h5") % (rb, pipe, pipe, flags, d, raster_cmd, d)
        if coords:
            script += "; %s --channels coords -o %s-coords/$n.h5" % (raster_cmd, d)
        if todo:
            subprocess.run(["xargs", "-P", str(os.cpu_count() or 2), "-n", "1", "bash", "-c", script, "_"],
                           input="\n".join(todo), text=True, check=True)
        raster["curvature-" + kind] = d
        raster["coords-" + kind] = d + "-coords"

    def stack(channels, which, items):
        path = os.path.join(out, "%s-%s.h5" % (channels, which))
        if not os.path.exists(path):
            run([b + "/bonnet-stack"] + [os.path.join(raster[channels], n + ".h5") for n in items] +
                ["-o", path, "--quiet"])
        return path

    # Train the variants, --jobs at a time, one thread each.
    procs, results = [], {}
    for v in variants:
        channels = channels_of(v)
        model = os.path.join(out, v)
        words = v.split("-")  # e.g. curvature-pooled-norotate-beta10, curvature-rotate-e600
        epochs = next((w[1:] for w in words if w[:1] == "e" and w[1:].isdigit()), str(a.epochs))
        cmd = [b + "/bonnet-train-vae", stack(channels, "train", train), "-o", model, "--epochs", epochs,
               "--batch", str(a.batch), "--lr", str(a.lr), "--threads", "1", "--quiet"] + a.train_args.split()
        if "rotate" in words or ("pooled" in words and "norotate" not in words):
            cmd += ["--augment", "rotate"]
        if "flips" in words:
            cmd += ["--augment", "flips"]
        if "pooled" in words:
            cmd += ["--invariant", str(a.invariant)]
        beta = next((w[4:] for w in words if w.startswith("beta")), None)
        if beta:  # β, warmed up over 10 epochs
            cmd += ["--kl-weight", beta, "--kl-warmup", "10"]
        results[v] = {"channels": channels, "model": model, "test_stack": stack(channels, "test", test)}
        if os.path.exists(os.path.join(model, "model.pt")):
            continue
        while len([p for p in procs if p.poll() is None]) >= a.jobs:
            time.sleep(2)
        log("training " + v)
        procs.append(subprocess.Popen(cmd, cwd=ROOT, stderr=open(model + ".log", "w")))
    for p in procs:
        if p.wait() != 0:
            sys.exit("bench_learning: a training failed (see %s/*.log)" % out)
    t_train = time.time() - t0 - t_pipe

    for v, r in results.items():
        enc = os.path.join(out, v + "-test-encode")
        if not os.path.exists(os.path.join(enc, "latent.h5")):
            run([b + "/bonnet-sample", r["model"], "-o", enc, "--mode", "encode", "--inputs", r["test_stack"],
                 "--quiet"])
        # Generation: --samples codes from each prior, decoded, judged against the held-out
        # tensors in the histogram space (curvature models: their channels are h, log density).
        if a.samples > 0 and not r["channels"].startswith("coords"):
            # The held-out shapes' own reconstructions (z = mu) are the reference: a decoded
            # tensor is a posterior mean, smoother than any input, whatever its code.
            for prior in ("standard", "fitted", "reconstruct"):
                gen = os.path.join(out, "%s-%s-samples" % (v, prior))
                if not os.path.exists(os.path.join(gen, "samples.json")):
                    mode = ["--mode", "reconstruct", "--inputs", r["test_stack"]] if prior == "reconstruct" else [
                        "--mode", "random", "--count", str(a.samples), "--prior", prior]
                    run([b + "/bonnet-sample", r["model"], "-o", gen, "--seed", "1", "--quiet"] + mode)
                files = sorted(f for f in os.listdir(gen) if f.endswith(".h5"))
                run([b + "/bonnet-stack"] + [os.path.join(gen, f) for f in files] + ["-o", gen + ".h5", "--quiet"])
                g = json.loads(run([b + "/bonnet-evaluate-latent", "--stack", r["test_stack"], "--samples", gen + ".h5",
                                    "--quiet"]))["samples"]
                r["samples_" + prior] = g
                if prior != "reconstruct":  # against the decoded held-out shapes: the prior alone
                    rec = os.path.join(out, "%s-reconstruct-samples.h5" % v)
                    if not os.path.exists(rec):
                        rdir = rec[:-3]
                        decode(b, r["model"], rdir, [r["test_stack"]])
                        run([b + "/bonnet-stack"] + [os.path.join(rdir, f) for f in sorted(os.listdir(rdir))
                                                     if f.endswith(".h5")] + ["-o", rec, "--quiet"])
                    r["samples_%s_vs_decoded" % prior] = json.loads(run(
                        [b + "/bonnet-evaluate-latent", "--stack", rec, "--samples", gen + ".h5", "--quiet"]))["samples"]
        if a.rebuild > 0:
            # Meshes: the held-out shapes decoded at z = mu and their own tensors (the round
            # trip's floor), against their remesh; and --rebuild samples of each prior, checked.
            coords = r["channels"].startswith("coords")
            rdir = os.path.join(out, v + "-reconstruct-samples")
            decode(b, r["model"], rdir, [r["test_stack"]])
            def items(src, dst, refs):
                return [(os.path.join(src, n + ".h5"), os.path.join(out, "rebuilt", dst, n + ".ply"),
                         os.path.join(pipe, "remesh", n + ".ply") if refs else None, coords) for n in refs or []]
            held = [n for n in test if a.rebuild_heldout <= 0 or
                    int(n.rsplit("_", 1)[1]) // a.test_every < a.rebuild_heldout]
            log("rebuilding %d held-out shapes of %s" % (len(held), v))
            r["rebuilt_network"] = fidelity_summary(held, rebuild_all(rb, a.jobs, items(rdir, v, held)))
            decoded = [m for _, m, _, _ in items(rdir, v, held) if os.path.exists(m)]
            if not coords and len(decoded) >= 2:  # what a sampler of decoded shapes can reach
                r["chamfer_reconstruct"] = chamfer_scores(rb, decoded, held_out_remeshes,
                                                          os.path.join(out, v + "-reconstruct-chamfer.json"))
            r["rebuilt_own"] = fidelity_summary(
                held, rebuild_all(rb, a.jobs, items(raster[r["channels"]], "own-" + r["channels"], held)))
            for prior in ("standard", "fitted") if not coords else ():
                gen = os.path.join(out, "%s-%s-samples" % (v, prior))
                ids = sorted(f[:-3] for f in os.listdir(gen) if f.endswith(".h5"))[:a.rebuild]
                todo = [(os.path.join(gen, i + ".h5"), os.path.join(out, "rebuilt", v + "-" + prior, i + ".ply"),
                         None, False) for i in ids]
                r["rebuilt_" + prior] = validity_summary(rebuild_all(rb, a.jobs, todo))
                meshes = [m for _, m, _, _ in todo if os.path.exists(m)]
                if len(meshes) >= 2:
                    r["chamfer_" + prior] = chamfer_scores(
                        rb, meshes, held_out_remeshes, os.path.join(out, "%s-%s-chamfer.json" % (v, prior)))
        dims = a.invariant if v.startswith("curvature-pooled") else 0
        sep = json.loads(run([b + "/bonnet-evaluate-latent", os.path.join(enc, "latent.h5"), "--stack",
                              r["test_stack"], "--dims", str(dims), "--quiet"]))
        r["separation"], r["scored_dims"] = sep["codes"][0], dims
        quality = json.load(open(os.path.join(r["model"], "model.pt.manifest.json")))["quality"]
        hist = quality["history"]
        r["latent_aggregate"] = quality.get("latent_aggregate")  # absent in models before 2026-12-24
        r["val_kl_last"] = hist[-1]["val_kl"]
        r["val_recon_first"], r["val_recon_best"] = hist[0]["val_recon"], min(h["val_recon"] for h in hist)
        r["val_recon_channels_first"] = hist[0]["val_recon_channels"]
        r["val_recon_channels_last"] = hist[-1]["val_recon_channels"]
        r["seconds_per_epoch"] = sum(h["seconds"] for h in hist) / len(hist)
    references = held_out_references(a, rb, work, pipe, out, test, results, raster)
    memorizer = None
    if a.rebuild > 1:
        # The training shapes themselves as samples (every k-th, --rebuild of them): what a
        # generator that returned its training set would score against the held-out shapes.
        picked = train[::max(1, len(train) // a.rebuild)][:a.rebuild]
        memorizer = chamfer_scores(rb, [os.path.join(pipe, "remesh", n + ".ply") for n in picked],
                                   held_out_remeshes,
                                   os.path.join(out, "training-shapes-chamfer-%d.json" % len(picked)))
        # The same training shapes decoded at z = mu and rebuilt: what a prior that matched the
        # codes exactly could reach with this decoder (it draws from where those codes are).
        for v, r in results.items():
            if r["channels"].startswith("coords"):
                continue
            ddir = os.path.join(out, v + "-decoded-training-%d" % len(picked))
            decode(b, r["model"], ddir, [os.path.join(raster[r["channels"]], n + ".h5") for n in picked])
            todo = [(os.path.join(ddir, n + ".h5"), os.path.join(out, "rebuilt", v + "-training", n + ".ply"),
                     os.path.join(pipe, "remesh", n + ".ply"), False) for n in picked]
            log("rebuilding %d decoded training shapes of %s" % (len(picked), v))
            r["rebuilt_training"] = fidelity_summary(picked, rebuild_all(rb, a.jobs, todo))
            meshes = [m for _, m, _, _ in todo if os.path.exists(m)]
            if len(meshes) >= 2:
                r["chamfer_training"] = chamfer_scores(rb, meshes, held_out_remeshes,
                                                       os.path.join(out, v + "-training-chamfer.json"))
    sep = json.loads(run([b + "/bonnet-evaluate-latent", "--stack", results[variants[0]]["test_stack"], "--quiet"]))
    summary = {"references": references, "shapes": len(names), "train": len(train), "test": len(test), "classes": sep["classes"],
               "args": vars(a), "pipeline_seconds": round(t_pipe), "training_seconds": round(t_train),
               "variants": results, "histogram_reference": sep["histogram_reference"],
               "training_shapes_as_samples_chamfer": memorizer}
    json.dump(summary, open(os.path.join(work, "summary.json"), "w"), indent=2)
    print("held-out shapes: %d of %d (%d classes), %d epochs of batch %d, P = %d, %d vertices" %
          (len(test), len(names), len(sep["classes"]), a.epochs, a.batch, a.patch, a.vertices))
    print("%-20s %10s %8s %8s %8s %14s %9s" % ("codes", "silhouette", "5-NN", "probe", "dims", "val recon 1st>best", "s/epoch"))
    for v in variants:
        e, r = results[v]["separation"], results[v]
        print("%-20s %10.3f %7.1f%% %7.1f%% %8d %7.3f>%.3f %9.1f" % (
            v, e["silhouette"], 100 * e["knn_accuracy"], 100 * e["probe_accuracy"], e["dimension"],
            r["val_recon_first"], r["val_recon_best"], r["seconds_per_epoch"]))
    print("training codes against N(0, I): active dimensions (E sigma^2 < 1/2); second moment E[mu^2 + sigma^2] "
          "per dimension, median [min, max] (prior: 1); largest variance of mu (prior: 1); effective dimensions; "
          "KL per shape = spread + narrowness; validation KL, last epoch")
    for v in variants:
        g = results[v].get("latent_aggregate")
        if g and "widest_variance" in g:  # models before 2026-12-24 lack the later figures
            print("%-26s %3d  %.3g [%.3g, %.3g]  %.3g  %.1f  %.1f + %.1f  %.1f" % (
                v, g["active"], g["second_moment_median"], g["second_moment_min"], g["second_moment_max"],
                g["widest_variance"], g["effective_dimensions"], g["kl_spread"], g["kl_narrowness"],
                results[v]["val_kl_last"]))
    print("samples (histogram space): class mix by nearest held-out class (5-NN) / COV / MMD / 1-NNA;")
    print("  *_vs_decoded: against the held-out shapes' own decoded tensors instead of their inputs")
    for v in variants:
        for prior in ("standard", "fitted", "reconstruct", "standard_vs_decoded", "fitted_vs_decoded"):
            g = results[v].get("samples_" + prior)
            if g:
                mix = " ".join("%s %.0f%%" % (c[:5], 100 * x) for c, x in sorted(g["class_mix"].items()))
                print("%-26s %-20s %s / %.0f%% / %.3f / %.0f%%" % (v, prior, mix, 100 * g["coverage"], g["mmd"],
                                                               100 * g["one_nna"]))
    if a.rebuild > 0:
        print("rebuilt meshes (cvt, dirac, calibrate): held-out decoded at z = mu against their remesh, their own")
        print("tensors' round trip, and --rebuild training shapes decoded at z = mu; median CD-L1 / Hausdorff (% of")
        print("the diagonal), median |W/W_in - 1| per class; valid")
        for v in variants:
            r = results[v]
            for kind in ("network", "own", "training"):
                f = r.get("rebuilt_" + kind)
                if not f:
                    continue
                w = " ".join("%s %.0f%%" % (c[:5], 100 * x) for c, x in f["willmore_error_median"].items())
                print("%-26s %-8s %.2f%% / %.2f%%  W: %s  valid %d/%d" % (
                    v, kind, 100 * f["chamfer_l1_median"], 100 * f["hausdorff_median"], w,
                    f["validity"]["valid"], f["validity"]["count"]))
            for prior in ("standard", "fitted"):
                g = r.get("rebuilt_" + prior)
                if g:
                    print("%-26s %-8s samples valid %d/%d %s" % (v, prior, g["valid"], g["count"], g["invalid_reasons"]))
        print("rebuilt meshes against the held-out remeshes in CD-L1 (unit RMS radius, rigidly aligned): "
              "class mix / COV / MMD / 1-NNA")
        rows = [(v, k, results[v].get("chamfer_" + k)) for v in variants
                for k in ("standard", "fitted", "reconstruct", "training")]
        for v, k, g in rows + [("training shapes", "(memorizer)", memorizer)]:
            if g:
                mix = " ".join("%s %.0f%%" % (c[:5], 100 * x) for c, x in sorted(g["class_mix"].items()))
                print("%-26s %-12s %s / %.0f%% / %.4f / %.0f%%" % (v, k, mix, 100 * g["coverage"], g["mmd"],
                                                                  100 * g["one_nna"]))
    print("held-out per-channel MSE (train-vae's normalized units; 1 = the channel's mean), per class:")
    for channels, rows in references.items():
        for row in rows:
            classes = " ".join("%s %s" % (c[:5], "/".join("%.2f" % v for v in m.values()))
                               for c, m in sorted(row["mse_by_class"].items()))
            print("%-20s %-40s %s | %s" % (channels, os.path.basename(row["predictor"])[-40:],
                                          " ".join("%.3f" % v for v in row["mse"].values()), classes))
    h = sep["histogram_reference"]
    print("%-20s %10.3f %7.1f%% %7.1f%% %8d" % ("histogram (h, log d)", h["silhouette"], 100 * h["knn_accuracy"],
                                               100 * h["probe_accuracy"], h["dimension"]))
    print("pipeline %.0f s, training %.0f s" % (t_pipe, t_train))


if __name__ == "__main__":
    main()
