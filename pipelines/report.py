#!/usr/bin/env python3
"""Writes the pipeline report from the stage manifests of a work directory: OUT.md (Markdown)
and, beside it, OUT.html (the same page as HTML, openable from the work directory with no
server; it checks in the browser that every picture loaded).

usage: report.py --work WORK --out OUT.md [--also OTHER_WORK ...] SHAPE...
Shapes whose manifests are missing are listed as failed. --also adds the generative and
latent applications of another work directory (e.g. the generated family's).
"""
import argparse
import html
import json
import os
import re
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def fmt(x, spec):
    return "—" if x is None else format(x, spec)


def density_section(work, shapes):
    """Remeshing by density scaling: every evaluate-density/SHAPE-mM.json, with m = 1 the round
    trip itself; the vertex count against m times the remesh's, CD-L1, Hausdorff, the sheet."""
    rows, sheets = [], []
    for s in shapes:
        remesh = load(os.path.join(work, "remesh", s + ".ply.manifest.json"))
        items = []
        d = os.path.join(work, "evaluate-density")
        if os.path.isdir(d):
            for f in sorted(os.listdir(d)):
                if f.startswith(s + "-m") and f.endswith(".json") and ".manifest" not in f:
                    items.append((float(f[len(s) + 2:-5]), f[:-5]))
        if not items or remesh is None:
            continue
        items.append((1.0, None))
        for m, tag in sorted(items):
            ev = load(os.path.join(work, "evaluate-density" if tag else "evaluate",
                                   (tag or s) + ".json"))
            cvt = load(os.path.join(work, "cvt-density" if tag else "cvt",
                                    (tag or s) + ".ply.manifest.json"))
            if ev is None or cvt is None:
                continue
            target = m * remesh["quality"]["vertices"]
            v = cvt["quality"]["vertices"]
            rows.append("| {} | {:g} | {:.0f} | {} | {:+.1f} | {:.2f} | {:.2f} |".format(
                s, m, target, v, 100 * (v / target - 1), 100 * ev["chamfer_l1"],
                100 * ev["hausdorff"]))
        if os.path.exists(os.path.join(work, "render", s + ".density.png")):
            sheets.append("![{0} density scaling](../render/{0}.density.png)".format(s))
    if not rows:
        return []
    return ["", "## remeshing by density scaling (cvt --density-scale m, then the round trip)", "",
            "Vertex count against m times the remesh's; CD-L1 and Hausdorff against the remesh, "
            "as above.", "",
            "| shape | m | target V | CVT V | V off (%) | CD-L1 (%) | Hausdorff (%) |",
            "|---|---|---|---|---|---|---|"] + rows + [""] + sheets


def generative_section(work, out_dir, title):
    """The applications of one work directory, where run: interpolation in representation
    space, random samples per model, latent interpolation, latent clustering."""
    lines = []
    render = os.path.join(work, "render")

    def picture(name, alt):
        path = os.path.join(render, name)
        if os.path.exists(path):
            lines.extend(["", "![{}]({})".format(alt, os.path.relpath(path, out_dir))])
            return True
        return False

    sheets = sorted(f for f in os.listdir(render)) if os.path.isdir(render) else []
    for f in sheets:
        if f.startswith("samples-") and f.endswith(".png"):
            model = f[len("samples-"):-4]
            lines += ["", "### random samples of the {} model (sample --mode random, then "
                      "cvt → dirac-reconstruct → area-calibrate)".format(model)]
            picture(f, "random samples, " + model)
    if os.path.exists(os.path.join(render, "interpolation.png")):
        lines += ["", "### interpolation in representation space (two landmark-aligned shapes, "
                  "their tensors blended, each blend rebuilt)"]
        picture("interpolation.png", "interpolation in representation space")
    if os.path.exists(os.path.join(render, "latent-interpolation.png")):
        lines += ["", "### latent interpolation among three shapes (linear on the edges, "
                  "bilinear inside; corners are the shapes' own codes)"]
        picture("latent-interpolation.png", "latent interpolation")
    m = load(os.path.join(render, "latent-clusters.png.manifest.json"))
    if m:
        q = m["quality"]
        lines += ["", "### latent clustering (latent means on their two principal components)",
                  "", "Classes: " + ", ".join(q["classes"]) + ". Silhouette in [−1, 1] "
                  "(1: tight, separate classes), on the latent means and on the plane drawn.",
                  "", "| model | shapes | silhouette (latent) | silhouette (PC plane) "
                  "| PC1 + PC2 variance (%) |", "|---|---|---|---|---|"]
        for p in q["panels"]:
            lines.append("| {} | {} | {:.3f} | {:.3f} | {:.0f} |".format(
                p["title"], p["points"], p["silhouette"], p["silhouette_plane"],
                100 * sum(p["pc_variance"])))
        picture("latent-clusters.png", "latent clustering")
    t = load(os.path.join(work, "transformed", "transformed-summary.json"))
    if t:
        lines += ["", "### transformed copies (one shape under random rotation, translation and "
                  "scale; curvature VAE against the coordinate VAE)", "",
                  "Held-out copies encoded, decoded and rebuilt; CD-L1 and Hausdorff after "
                  "centring, RMS-radius scaling and rigid alignment, against each copy's input "
                  "({} held out).".format(t["held_out"]), "",
                  "| model | trained on | epochs | val recon, first → last epoch "
                  "| CD-L1 mean (%) | CD-L1 median (%) | CD-L1 max (%) | Hausdorff mean (%) |",
                  "|---|---|---|---|---|---|---|---|"]
        for m, q in t["models"].items():
            lines.append("| {} | {} | {} | {:.3f} → {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |".format(
                m, q["trained_on"], q["epochs"], q["val_recon_first"], q["val_recon_last"],
                100 * q["chamfer_l1_mean"], 100 * q["chamfer_l1_median"],
                100 * q["chamfer_l1_max"], 100 * q["hausdorff_mean"]))
        path = os.path.join(work, "transformed", "render", "transformed.png")
        if os.path.exists(path):
            lines += ["", "![transformed copies: input, curvature VAE, coordinate VAE]({})".format(
                os.path.relpath(path, out_dir))]
    if not lines:
        return []
    return ["", "## " + title] + lines


def markdown_to_html(lines, title):
    """The subset of Markdown this report writes: headings, paragraphs, pipe tables, images
    and **bold**. A script marks each picture that failed to load and counts them in
    <body data-images=... data-broken=...>, so a headless browser can check the page."""
    def inline(t):
        t = html.escape(t, quote=False)
        return re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", t)

    out, table = [], None
    for line in lines + [""]:
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if table is None:
                table = ["<table>", "<tr>" + "".join("<th>%s</th>" % inline(c) for c in cells) + "</tr>"]
            elif not all(re.fullmatch(r"-+", c) for c in cells):
                table.append("<tr>" + "".join("<td>%s</td>" % inline(c) for c in cells) + "</tr>")
            continue
        if table is not None:
            out += table + ["</table>"]
            table = None
        image = re.fullmatch(r"!\[(.*)\]\((.*)\)", line.strip())
        heading = re.match(r"(#+) (.*)", line)
        if image:
            out.append('<figure><img src="{}" alt="{}"><figcaption>{}</figcaption></figure>'.format(
                html.escape(image.group(2)), html.escape(image.group(1)), inline(image.group(1))))
        elif heading:
            n = len(heading.group(1))
            out.append("<h%d>%s</h%d>" % (n, inline(heading.group(2)), n))
        elif line.strip():
            out.append("<p>%s</p>" % inline(line))
    style = ("body{font-family:sans-serif;margin:2em;max-width:1400px}"
             "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
             "padding:2px 8px;text-align:right}th{background:#eee}td:first-child{text-align:left}"
             "img{max-width:100%;border:1px solid #ddd}img.broken{outline:4px solid red}"
             "figure{margin:1em 0}#image-check{color:#555}")
    check = ("window.addEventListener('load',function(){var im=document.images,bad=[];"
             "for(var i=0;i<im.length;i++)if(!(im[i].complete&&im[i].naturalWidth>0)){"
             "bad.push(im[i].getAttribute('src'));im[i].className='broken';}"
             "document.body.setAttribute('data-images',im.length);"
             "document.body.setAttribute('data-broken',bad.join(' '));"
             "document.getElementById('image-check').textContent=im.length+' pictures, '+"
             "bad.length+' failed to load'+(bad.length?': '+bad.join(', '):'');});")
    return "\n".join(['<!DOCTYPE html>', '<html lang="en"><head><meta charset="utf-8">',
                      "<title>%s</title>" % html.escape(title), "<style>%s</style>" % style,
                      "<script>%s</script>" % check, "</head><body>",
                      '<p id="image-check">pictures not checked yet</p>'] + out +
                     ["</body></html>", ""])


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--also", action="append", default=[],
                    help="another work directory whose generative applications to include")
    ap.add_argument("shapes", nargs="+")
    a = ap.parse_args()

    failed = set()

    def manifest(stage, shape):
        m = load(os.path.join(a.work, stage, shape + ".ply.manifest.json"))
        if m is None:
            failed.add(shape)
        return m

    remesh_rows, conformal_rows, align_rows, raster_rows, trip_rows = [], [], [], [], []
    for s in a.shapes:
        m = manifest("remesh", s)
        if m:
            q = m["quality"]
            remesh_rows.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                s, q["input"]["vertices"], q["vertices"], q["output"]["genus"],
                q["output"]["boundary_loops"], fmt(q["min_angle_deg"], ".1f"),
                fmt(100 * q["fraction_min_angle_ge_20"], ".2f"), fmt(q["area_log_std"], ".3f"),
                fmt(100 * q["hausdorff_relative"], ".2f"), fmt(m["wall_time_s"], ".2f")))
        m = manifest("conformal-map", s)
        if m:
            q = m["quality"]
            conformal_rows.append("| {} | {} | {} | {} | {} | {} | {} | {} |".format(
                s, q["domain"], fmt(q["mean_angle_error_deg"], ".2f"), fmt(q["p99_angle_error_deg"], ".1f"),
                q["flipped_triangles"], fmt(q["mean_dilatation"], ".3f"),
                q["solver"]["untangled_vertices"], fmt(m["wall_time_s"], ".2f")))
        m = manifest("align", s)
        if m:
            q = m["quality"]
            mu = q.get("centering", {}).get("final_mu")
            align_rows.append("| {} | {} | {} | {} | {} |".format(
                s, q["mode"], fmt(mu, ".1e"), q["flipped_after"], fmt(m["wall_time_s"], ".2f")))

        m = load(os.path.join(a.work, "rasterize-to-icosphere", s + ".h5.manifest.json"))
        if m is None:
            failed.add(s)
        else:
            q = m["quality"]
            raster_rows.append("| {} | {} | {} | {} |".format(
                s, "×".join(str(d) for d in q["shape"]), q["vertex_count"], fmt(m["wall_time_s"], ".2f")))

        cvt, rec, fin = manifest("cvt", s), manifest("dirac-reconstruct", s), manifest("area-calibrate", s)
        ev = load(os.path.join(a.work, "evaluate", s + ".json"))
        if ev is None:
            failed.add(s)
        if cvt and rec and fin and ev:
            steps = rec["quality"]["steps"]
            secs = cvt["wall_time_s"] + rec["wall_time_s"] + fin["wall_time_s"]
            trip_rows.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                s, cvt["quality"]["vertices"], fmt(cvt["quality"]["min_angle_deg"], ".1f"),
                fmt(rec["quality"]["relative_willmore"], ".3f"),
                sum(1 for x in steps if x["accepted"]),
                fmt(fin["quality"]["area_log_std_after"], ".3f"),
                fmt(100 * ev["chamfer_l1"], ".2f"), fmt(100 * ev["hausdorff"], ".2f"),
                fmt(secs, ".1f")))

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
    ] + remesh_rows + [
        "",
        "## conformal-map",
        "",
        "Angle errors compare each corner of the remeshed surface with the same corner of the flat "
        "image triangle.",
        "",
        "| shape | domain | mean angle error (°) | p99 (°) | flipped | mean K | untangled vertices | time (s) |",
        "|---|---|---|---|---|---|---|---|",
    ] + conformal_rows + [
        "",
        "## align",
        "",
        "| shape | mode | final ‖μ‖ | flipped | time (s) |",
        "|---|---|---|---|---|",
    ] + align_rows + [
        "",
        "## rasterize-to-icosphere",
        "",
        "| shape | tensor | vertex count | time (s) |",
        "|---|---|---|---|",
    ] + raster_rows + [
        "",
        "## round trip (rasterize → cvt → dirac-reconstruct → area-calibrate), against the remesh",
        "",
        "CD-L1 and Hausdorff after centring, RMS-radius scaling and rigid alignment (ICP from "
        "the PCA frames and a grid of rotations), "
        "relative to the remeshed input's bounding-box diagonal. r.W/W is the flow's, against "
        "the CVT mesh's target h, both after one round of face averaging "
        "(docs/design.md#smoothed-comparison).",
        "",
        "| shape | CVT V | CVT min angle (°) | r.W/W | steps | std log(A/A*) | CD-L1 (%) "
        "| Hausdorff (%) | time (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ] + trip_rows
    pictures = [s for s in a.shapes if os.path.exists(os.path.join(a.work, "render", s + ".png"))]
    if pictures:
        lines += ["", "## pictures (input / round trip / vertex baseline; colour = h, one range per row)", ""]
        lines += ["![{0}](../render/{0}.png)".format(s) for s in pictures]
    lines += density_section(a.work, a.shapes)
    tensors = [s for s in a.shapes
               if os.path.exists(os.path.join(a.work, "render", s + ".tensor.png"))]
    if tensors:
        lines += ["", "## representation tensors (h and log density; sphere: the icosahedron "
                  "net, disk: the square)", ""]
        lines += ["![{0} tensor](../render/{0}.tensor.png)".format(s) for s in tensors]
    out_dir = os.path.dirname(os.path.abspath(a.out))
    lines += generative_section(a.work, out_dir, "applications")
    for other in a.also:
        lines += generative_section(other, out_dir, "applications "
                                    "(" + os.path.basename(os.path.normpath(other)) + ")")
    if failed:
        lines += ["", "**Failed or missing:** " + ", ".join(sorted(failed))]
    write_atomically(a.out, "\n".join(lines) + "\n")
    write_atomically(os.path.splitext(a.out)[0] + ".html",
                     markdown_to_html(lines, "Bonnet pipeline report"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
