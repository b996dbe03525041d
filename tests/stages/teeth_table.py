"""Table of reconstruct_one.sh results: one row per tooth, then medians and worst cases against the
targets of docs/results.md#teeth-and-other-disks. --assert-direct: exit 1 when a direct target is missed;
--trip-bounds MEDIAN WORST: exit 1 when the round trip's CD-L1 exceeds these fractions.
usage: teeth_table.py DIR [--assert-direct] [--trip-bounds MEDIAN WORST]"""
import glob, json, statistics, sys

rows = [json.load(open(p)) for p in sorted(glob.glob(sys.argv[1] + "/*.json"))
        if not p.endswith((".e.json", ".ve.json", ".manifest.json"))]
if not rows:
    sys.exit("teeth_table: no results in " + sys.argv[1])
print("%-26s %8s %5s %8s %8s %6s | %8s %8s %8s %6s" % (
    "tooth", "r.W/W", "steps", "CD-L1 %", "Haus. %", "s", "trip r.W", "CD-L1 %", "Haus. %", "s"))
for r in rows:
    trip = ("%8.4f %8.3f %8.2f %6.1f" % (
        r["trip_relative_willmore"], 100 * r["trip_chamfer_l1"], 100 * r["trip_hausdorff"],
        r["trip_seconds"]) if "trip_chamfer_l1" in r else "%8s %8s %8s %6s" % (("-",) * 4))
    print("%-26s %8.4f %5d %8.3f %8.2f %6.1f | %s" % (
        r["shape"], r["relative_willmore"], r["steps"], 100 * r["chamfer_l1"],
        100 * r["hausdorff"], r["seconds"], trip))
col = lambda k: [r[k] for r in rows if k in r]
med, worst = statistics.median, max
fig = {"direct median CD-L1 %": 100 * med(col("chamfer_l1")),
       "direct worst CD-L1 %": 100 * worst(col("chamfer_l1")),
       "direct median r.W/W": med(col("relative_willmore"))}
if col("trip_chamfer_l1"):
    fig["trip median CD-L1 %"] = 100 * med(col("trip_chamfer_l1"))
    fig["trip worst CD-L1 %"] = 100 * worst(col("trip_chamfer_l1"))
targets = {"direct median CD-L1 %": 0.5, "direct worst CD-L1 %": 1.0, "direct median r.W/W": 0.01,
           "trip median CD-L1 %": 0.5, "trip worst CD-L1 %": 1.5}  # issue 36
print("%d teeth (%d with the round trip); median direct %.1f s%s" % (
    len(rows), len(col("trip_seconds")), med(col("seconds")),
    ", round trip %.1f s" % med(col("trip_seconds")) if col("trip_seconds") else ""))
failed = False
for k, v in fig.items():
    hit = v <= targets[k]
    failed |= k.startswith("direct") and not hit and "--assert-direct" in sys.argv
    print("%-22s %8.4f  target <= %g: %s" % (k, v, targets[k], "met" if hit else "missed"))
if "--trip-bounds" in sys.argv:
    i = sys.argv.index("--trip-bounds")
    bounds = (100 * float(sys.argv[i + 1]), 100 * float(sys.argv[i + 2]))
    for k, b in zip(("trip median CD-L1 %", "trip worst CD-L1 %"), bounds):
        if fig.get(k, 0) > b:
            print("%s %.3f above the regression bound %.3f" % (k, fig[k], b))
            failed = True
sys.exit(1 if failed else 0)
