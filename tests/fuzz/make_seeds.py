#!/usr/bin/env python3
"""Writes one small valid file per fuzz harness and encoding into OUTDIR/<harness>/: a closed
octahedron in every mesh format and variant the readers take, and the JSON files. These seed
the fuzzers (bench/fuzz.sh adds real meshes and a small pipeline run's HDF5 files)."""
import base64, gzip, json, os, struct, sys, zlib

V = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
F = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]


def put(out, harness, name, data):
    os.makedirs(os.path.join(out, harness), exist_ok=True)
    with open(os.path.join(out, harness, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def ply_header(fmt, fields):
    h = ["ply", "format %s 1.0" % fmt, "element vertex %d" % len(V)]
    h += ["property float x", "property float y", "property float z"]
    if fields:
        h.append("property double h")
    h += ["element face %d" % len(F), "property list uchar int vertex_indices"]
    if fields:
        h.append("property float quality")
    return "\n".join(h + ["end_header"]) + "\n"


def seeds(out):
    off = "OFF\n%d %d 0\n" % (len(V), len(F))
    off += "".join("%g %g %g\n" % v for v in V) + "".join("3 %d %d %d\n" % f for f in F)
    put(out, "mesh_off", "octahedron.off", off)
    # A cube of quads with per-vertex colours: the fan triangulation and skipped columns.
    cube = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    coff = "COFF\n8 6 12\n" + "".join("%d %d %d 255 0 0 255\n" % v for v in cube)
    put(out, "mesh_off", "cube-colours.off", coff + "".join("4 %d %d %d %d\n" % q for q in quads))
    obj = "".join("v %g %g %g\n" % v for v in V)
    obj += "".join("f %d/1 %d/1 %d/1\n" % tuple(i + 1 for i in f) for f in F[:4])
    obj += "".join("f %d %d %d\n" % tuple(i - len(V) for i in f) for f in F[4:])
    put(out, "mesh_obj", "octahedron.obj", obj)
    for fmt, end in (("ascii", None), ("binary_little_endian", "<"), ("binary_big_endian", ">")):
        for fields in (False, True):
            data = ply_header(fmt, fields).encode()
            for i, v in enumerate(V):
                if end is None:
                    data += ("%g %g %g%s\n" % (v + ((" %g" % i,) if fields else ("",)))).encode()
                else:
                    data += struct.pack(end + "fff", *v) + (struct.pack(end + "d", i) if fields else b"")
            for i, f in enumerate(F):
                if end is None:
                    data += ("3 %d %d %d%s\n" % (f + ((" %g" % i,) if fields else ("",)))).encode()
                else:
                    data += struct.pack(end + "Biii", 3, *f) + (struct.pack(end + "f", i) if fields else b"")
            put(out, "mesh_ply", "octahedron-%s%s.ply" % (fmt, "-fields" if fields else ""), data)
    stl = "solid o\n"
    for f in F:
        stl += " facet normal 0 0 0\n  outer loop\n"
        stl += "".join("   vertex %g %g %g\n" % V[i] for i in f) + "  endloop\n endfacet\n"
    put(out, "mesh_stl", "octahedron-ascii.stl", stl + "endsolid o\n")
    b = b"binary octahedron".ljust(80, b" ") + struct.pack("<I", len(F))
    for f in F:
        b += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *V[i]) for i in f) + b"\0\0"
    put(out, "mesh_stl", "octahedron-binary.stl", b)

    def array(intent, dtype, rows, enc, payload, endian="LittleEndian", order="RowMajorOrder"):
        return ('<DataArray Intent="%s" DataType="%s" ArrayIndexingOrder="%s" Dimensionality="2" '
                'Dim0="%d" Dim1="3" Encoding="%s" Endian="%s" ExternalFileName="" '
                'ExternalFileOffset=""><Data>%s</Data></DataArray>' %
                (intent, dtype, order, rows, enc, endian, payload))

    def gifti(enc, endian="LittleEndian", order="RowMajorOrder"):
        pts = [c for v in V for c in v]
        tri = [i for f in F for i in f]
        if order == "ColumnMajorOrder":
            pts = [V[r][c] for c in range(3) for r in range(len(V))]
            tri = [F[r][c] for c in range(3) for r in range(len(F))]
        e = "<" if endian == "LittleEndian" else ">"

        def payload(values, code):
            if enc == "ASCII":
                return " ".join("%g" % x for x in values)
            raw = struct.pack(e + code * len(values), *values)
            return base64.b64encode(zlib.compress(raw) if enc == "GZipBase64Binary" else raw).decode()

        return ('<?xml version="1.0" encoding="UTF-8"?>\n<GIFTI Version="1.0" NumberOfDataArrays="2">'
                + array("NIFTI_INTENT_POINTSET", "NIFTI_TYPE_FLOAT32", len(V), enc, payload(pts, "f"),
                        endian, order)
                + array("NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", len(F), enc, payload(tri, "i"),
                        endian, order) + "</GIFTI>\n")

    for enc in ("ASCII", "Base64Binary", "GZipBase64Binary"):
        put(out, "mesh_gifti", "octahedron-%s.gii" % enc, gifti(enc))
    put(out, "mesh_gifti", "octahedron-big-column.gii",
        gifti("Base64Binary", "BigEndian", "ColumnMajorOrder"))
    put(out, "mesh_gifti_gz", "octahedron.gii.gz", gzip.compress(gifti("Base64Binary").encode(), mtime=0))
    fs = b"\xff\xff\xfecreated by bonnet\n\n" + struct.pack(">ii", len(V), len(F))
    fs += b"".join(struct.pack(">3f", *v) for v in V) + b"".join(struct.pack(">3i", *f) for f in F)
    put(out, "mesh_freesurfer", "lh.octahedron", fs)

    put(out, "json", "params.json", json.dumps(
        {"steps": 20, "tolerance": 1e-4, "operator": "face", "eigensolver": "arpack",
         "target_vertices": 500, "hausdorff_tolerance": 0.004, "name": "a string",
         "curvature_smoothing": -1}))
    put(out, "json", "landmarks-vertices.json", json.dumps({"vertices": [0, 40, 81]}))
    put(out, "json", "landmarks-points.json", json.dumps({"points": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}))
    put(out, "json", "classes.json", json.dumps({"cow": "animal", "bunny": "animal", "tooth": "tooth"}))
    put(out, "model_config", "config.json", json.dumps(
        {"domain": "sphere", "level": 0, "patch": 4, "patch_half_width": 0.6,
         "channels": ["h", "log_density"], "latent": 8, "invariant": 0,
         "channel_mean": [1.0, 0.0], "channel_std": [1.0, 1.0], "mean_surface_area": 12.5,
         "mean_vertex_count": 1000, "dataset_sha256": "0" * 64, "parameters": 1000,
         "item_shape": [20, 2, 4, 4]}, indent=2))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_seeds.py OUTDIR")
    seeds(sys.argv[1])
