#!/usr/bin/env python3
"""Writes copies of one mesh under random similarity transforms (the paper's "transformed
cars" experiment): a uniformly random rotation, a translation uniform in [-d, d]^3 (d the
mesh's bounding-box diagonal) and a scale log-uniform in [1/2, 2].

usage: transformed_copies.py MESH.off OUT_DIR --count N [--seed S]
Writes OUT_DIR/copy_0000.off ... and OUT_DIR/transforms.json (per copy: rotation matrix,
translation, scale). Deterministic given the seed; rewrites nothing that is already equal.
"""
import argparse
import json
import math
import os
import random


def read_off(path):
    tok = []
    with open(path) as f:
        for line in f:
            tok += line.split("#")[0].split()
    if not tok or not tok[0].endswith("OFF"):
        raise SystemExit("transformed_copies: %s: not an OFF file" % path)
    i = 1
    nv, nf = int(tok[i]), int(tok[i + 1])
    i += 3
    verts = [tuple(float(x) for x in tok[i + 3 * k:i + 3 * k + 3]) for k in range(nv)]
    i += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(tok[i])
        faces.append(tok[i:i + 1 + n])
        i += 1 + n
    return verts, faces


def random_rotation(rng):
    # A uniform unit quaternion (Shoemake) as a matrix.
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    w, x = a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2)
    y, z = b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("out")
    ap.add_argument("--count", type=int, required=True)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    verts, faces = read_off(a.mesh)
    lo = [min(v[k] for v in verts) for k in range(3)]
    hi = [max(v[k] for v in verts) for k in range(3)]
    diag = math.dist(lo, hi)
    rng = random.Random(a.seed)
    os.makedirs(a.out, exist_ok=True)
    transforms = {}
    face_text = "".join(" ".join(f) + "\n" for f in faces)
    for c in range(a.count):
        R = random_rotation(rng)
        t = [rng.uniform(-diag, diag) for _ in range(3)]
        s = math.exp(rng.uniform(math.log(0.5), math.log(2)))
        name = "copy_%04d" % c
        transforms[name] = {"rotation": R, "translation": t, "scale": s}
        lines = ["OFF", "%d %d 0" % (len(verts), len(faces))]
        for v in verts:
            lines.append("%.9g %.9g %.9g" % tuple(
                s * sum(R[r][k] * v[k] for k in range(3)) + t[r] for r in range(3)))
        text = "\n".join(lines) + "\n" + face_text
        path = os.path.join(a.out, name + ".off")
        if not (os.path.exists(path) and open(path).read() == text):
            with open(path + ".tmp", "w") as f:
                f.write(text)
            os.replace(path + ".tmp", path)
    with open(os.path.join(a.out, "transforms.json.tmp"), "w") as f:
        json.dump({"source": a.mesh, "seed": a.seed, "copies": transforms}, f, indent=1)
    os.replace(os.path.join(a.out, "transforms.json.tmp"), os.path.join(a.out, "transforms.json"))


if __name__ == "__main__":
    main()
