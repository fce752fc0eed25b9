"""Derives data/thermal-probes/probes_shallowest_xy.csv from probes.csv (same folder).

The 245 readings of probes.csv come from 75 boreholes (readings sharing x_m, y_m), at the
collar-relative depths 0, 800, 1800, 2800, 3800 m (two holes: 0, 1000, 2000, 3000 m). Every
hole has its shallowest reading; this keeps that one per hole: a planar data set of 75
temperatures over x, y (the map of the shallow thermal anomaly). Its elevation is kept as
`elevation_m`, a name the CSV loader does not take for z, so the file loads as planar data.
Rows in order of first appearance in probes.csv; numbers copied verbatim.

    python3 data/_derive/probes_shallowest.py
"""
import csv
import os

here = os.path.join(os.path.dirname(__file__), "..", "thermal-probes")
rows = list(csv.DictReader(open(os.path.join(here, "probes.csv"))))
top = {}
order = []
for r in rows:
    key = (r["x_m"], r["y_m"])
    if key not in top:
        order.append(key)
        top[key] = r
    elif float(r["z_m"]) > float(top[key]["z_m"]):
        top[key] = r
with open(os.path.join(here, "probes_shallowest_xy.csv"), "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["x_m", "y_m", "temperature_C", "elevation_m"])
    for key in order:
        r = top[key]
        w.writerow([r["x_m"], r["y_m"], r["temperature_C"], r["z_m"]])
