#!/usr/bin/env python3
"""The plots of output folders: for every table that has a plot (the list of src/output/plots.c),
its PNG (signature, chunks to IEND) and SVG (closed root) exist and are not empty, and the SVG
draws every series of the table: gnuplot writes each curve as a group gnuplot_plot_<n><panel>,
and a curve that drew data has a path of three points or more (a legend sample has two).

Usage: plots_check.py OUT"""
import csv
import os
import re
import struct
import sys

# table -> plot base name (src/output/plots.c, and the summaries')
PLOTS = {
    "bands.csv": "dispersion", "receptance.csv": "receptance", "decay_rate.csv": "decay_rate",
    "regions.csv": "regions", "moving_response.csv": "moving_response",
    "contact_vs_speed.csv": "contact_vs_speed", "settlement.csv": "settlement",
    "crosscheck.csv": "crosscheck", "periodic_response.csv": "periodic_response",
    "periodic_oscillating.csv": "periodic_oscillating", "moving_profile.csv": "moving_profile",
    "comparison_receptance.csv": "comparison_receptance",
    "comparison_decay.csv": "comparison_decay", "optimise_history.csv": "optimise_history",
    "fit_history.csv": "fit_history", "sleeper_response.csv": "sleeper_response",
}


def png_ok(path):
    data = open(path, "rb").read()
    if len(data) < 1000 or data[:8] != b"\x89PNG\r\n\x1a\n":
        return False
    i = 8
    while i + 8 <= len(data):
        n, kind = struct.unpack(">I4s", data[i:i + 8])
        i += 12 + n
        if kind == b"IEND":
            return i == len(data)
    return False


def curves(svg):
    """{group id: number of points drawn} of every gnuplot_plot_ group."""
    parts = re.split(r'<g id="(gnuplot_plot_[0-9]+[a-z]*)"', svg)
    out = {}
    for k in range(1, len(parts), 2):
        body = parts[k + 1]
        pts = len(re.findall(r"-?\d+(?:\.\d+)?,-?\d+(?:\.\d+)?", body))
        # an image (with image) is embedded as a picture: count it as drawn
        if "<image" in body:
            pts = max(pts, 1000)
        out[parts[k]] = out.get(parts[k], 0) + pts
    return out


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def expected(table, path):
    """Curves the plot of the table must show with data (a lower bound), and a description."""
    r = rows(path)
    if table == "bands.csv":
        n = max(int(x["wave"]) for x in r)
        return n, f"{n} waves"
    if table == "receptance.csv" and "response_rail" in r[0]:
        # two rails: the point and the cross receptance under each load (both rails for a load
        # on one rail, rail 0 for a wheelset); the transfer receptances are in the table only
        loads = {(x["load"], x["load_x_m"]) for x in r}
        n = sum(2 if kind in ("rail0", "rail1") else 1 for kind, _ in loads)
        return n, f"{n} point and cross receptances of {len(loads)} loads"
    if table == "receptance.csv":
        n = len({(x["load_at"], x["response_at"]) for x in r})
        return n, f"{n} (load, response) pairs"
    if table in ("comparison_receptance.csv", "comparison_decay.csv"):
        n = len({x["variant"] for x in r})
        return n, f"{n} variants"
    if table == "contact_vs_speed.csv":
        return 4, "static, maximum, mean, minimum"
    if table == "moving_profile.csv":
        n = len({x["speed_m_s"] for x in r})
        return n, f"{n} speeds"
    return 1, "one curve"


def main():
    out = sys.argv[1]
    fail = n_plots = 0
    for root, _, files in os.walk(out):
        if "/.floqtrack" in root:
            continue
        for table, base in PLOTS.items():
            if table not in files:
                continue
            if table == "moving_response.csv" and not rows(os.path.join(root, table)):
                continue
            n_plots += 1
            png, svg = os.path.join(root, base + ".png"), os.path.join(root, base + ".svg")
            where = os.path.relpath(root, out)
            if not os.path.exists(png) or not png_ok(png):
                print(f"FAIL {where}: {base}.png missing, empty or incomplete")
                fail = 1
            if not os.path.exists(svg):
                print(f"FAIL {where}: {base}.svg missing")
                fail = 1
                continue
            text = open(svg, encoding="utf-8").read()
            if not text.rstrip().endswith("</svg>"):
                print(f"FAIL {where}: {base}.svg not closed")
                fail = 1
            # curves with data per panel (the group id's letter), the fullest panel counted
            panels = {}
            for g, n in curves(text).items():
                if n >= 3:
                    panel = re.sub(r"^gnuplot_plot_[0-9]+", "", g)
                    panels[panel] = panels.get(panel, 0) + 1
            drawn = max(panels.values()) if panels else 0
            need, what = expected(table, os.path.join(root, table))
            if drawn < need:
                print(f"FAIL {where}: {base}.svg draws {drawn} curves with data in a panel, the table has {what}")
                fail = 1
    if n_plots == 0:
        print("FAIL no plots found")
        fail = 1
    if not fail:
        print(f"ok   plots: {n_plots} plots rendered (PNG and SVG), each showing every series of its table")
    return fail


sys.exit(main())
