#!/usr/bin/env python3
"""Breaks a share of a dataset's OFF meshes on purpose, for the load bench (bench_load.sh).

Each chosen file is rewritten as one kind of bad input, in turn: cut in half, a NaN
coordinate, empty, an edge shared by three faces, a face index out of range, random bytes, a
torus (genus 1), two disconnected copies. Prints "NAME KIND" per broken file.

usage: load_inputs.py DIR --fraction 0.05 --seed 7
"""
import argparse
import math
import os
import random


def read_off(path):
    tok = [t for line in open(path) for t in line.split("#")[0].split()]
    nv, nf = int(tok[1]), int(tok[2])
    v = [tuple(map(float, tok[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
    i, f = 4 + 3 * nv, []
    for _ in range(nf):
        n = int(tok[i])
        f.append(tuple(map(int, tok[i + 1:i + 1 + n])))
        i += 1 + n
    return v, f


def off_text(v, f):
    lines = ["OFF", "%d %d 0" % (len(v), len(f))]
    lines += ["%r %r %r" % p for p in v]
    lines += ["%d %s" % (len(t), " ".join(map(str, t))) for t in f]
    return "\n".join(lines) + "\n"


def torus(n=24, m=12):
    v = [((2 + math.cos(2 * math.pi * j / m)) * math.cos(2 * math.pi * i / n),
          (2 + math.cos(2 * math.pi * j / m)) * math.sin(2 * math.pi * i / n),
          math.sin(2 * math.pi * j / m)) for i in range(n) for j in range(m)]
    f = []
    for i in range(n):
        for j in range(m):
            a, b = i * m + j, ((i + 1) % n) * m + j
            c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
            f += [(a, b, c), (a, c, d)]
    return v, f


def broken(kind, path, rng):
    text = open(path).read()
    v, f = read_off(path)
    if kind == "truncated":
        return text[:len(text) // 2]
    if kind == "nan":
        k = rng.randrange(len(v))
        v[k] = (float("nan"),) + v[k][1:]
        return off_text(v, f)
    if kind == "empty":
        return ""
    if kind == "non-manifold":  # a third face on the first face's first edge
        a, b = f[0][0], f[0][1]
        v.append(tuple(x + 0.1 for x in v[a]))
        return off_text(v, f + [(a, b, len(v) - 1)])
    if kind == "index-out-of-range":
        f[rng.randrange(len(f))] = (0, 1, len(v) + 5)
        return off_text(v, f)
    if kind == "garbage":
        return "".join(chr(rng.randrange(32, 127)) for _ in range(4096))
    if kind == "genus-1":
        return off_text(*torus())
    if kind == "disconnected":
        shifted = [(x + 10, y, z) for x, y, z in v]
        return off_text(v + shifted, f + [tuple(i + len(v) for i in t) for t in f])
    raise ValueError(kind)


KINDS = ["truncated", "nan", "empty", "non-manifold", "index-out-of-range", "garbage",
         "genus-1", "disconnected"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--fraction", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    names = sorted(n for n in os.listdir(a.dir) if n.endswith(".off"))
    chosen = sorted(rng.sample(names, max(1, round(a.fraction * len(names)))))
    for i, name in enumerate(chosen):
        kind = KINDS[i % len(KINDS)]
        path = os.path.join(a.dir, name)
        data = broken(kind, path, rng)
        with open(path, "w") as out:
            out.write(data)
        print(name[:-4], kind)


if __name__ == "__main__":
    main()
