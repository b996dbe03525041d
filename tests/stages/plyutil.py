"""Reads Bonnet's binary little-endian PLY (doubles; optional scalar fields) for test checks."""
import struct


def read_ply(path):
    V, F, _ = read_ply_fields(path)
    return V, F


def read_ply_fields(path):
    """Vertices, faces and the per-face scalar fields ({name: [value per face]})."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    nv = nf = 0
    vprops, fprops, section = [], [], None
    for line in header:
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            nv, section = int(w[2]), "v"
        elif w[:2] == ["element", "face"]:
            nf, section = int(w[2]), "f"
        elif w[0] == "property" and w[1] != "list":
            (vprops if section == "v" else fprops).append(w[2])
    off = end
    V = []
    for _ in range(nv):
        vals = struct.unpack_from("<%dd" % len(vprops), data, off)
        off += 8 * len(vprops)
        V.append(vals[:3])
    F, fields = [], {name: [] for name in fprops}
    for _ in range(nf):
        n = data[off]
        off += 1
        F.append(struct.unpack_from("<%di" % n, data, off))
        off += 4 * n
        for name, value in zip(fprops, struct.unpack_from("<%dd" % len(fprops), data, off)):
            fields[name].append(value)
        off += 8 * len(fprops)
    return V, F, fields


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def flipped_domain_faces(V, F, sphere):
    """Faces of a domain mesh oriented against the outward normal (sphere) or +z (disk)."""
    bad = 0
    for f in F:
        a, b, c = (V[i] for i in f)
        n = cross(sub(b, a), sub(c, a))
        ref = [a[i] + b[i] + c[i] for i in range(3)] if sphere else [0, 0, 1]
        bad += dot(n, ref) <= 0
    return bad


def signed_volume(V, F):
    return sum(dot(V[f[0]], cross(V[f[1]], V[f[2]])) for f in F) / 6
