#!/usr/bin/env python3
"""Turns three `calib synth` curves into a lot of three Bluehill exports in three format
variants, as labs send them (README.md in this folder). SYNTHETIC: no laboratory measured them.

    build/calib synth data/examples/lab_lot/lab_scenario.toml --out raw_S.csv --seed S --noise-seed S
    python3 data/examples/lab_lot/make_lot.py data/examples/lab_lot raw_201.csv raw_202.csv raw_203.csv

The CI-scale lot of tests/data/bluehill is made the same way from its own lab_scenario.toml,
with the protocol of that scenario:

    python3 data/examples/lab_lot/make_lot.py tests/data/bluehill raw_301.csv raw_302.csv raw_303.csv \
        --diameter 40 --fill 40 --preload 5 --speed 500 --limit 100 --unload-end 2

Each export keeps every 10th sample (50 Hz; --every) and the synth header's provenance lines, and adds
the specimen and test lines a Bluehill method writes."""
import argparse

KEEP = ("Synthetic", "Note", "Command", "Parameters", "Packing seed", "Noise", "Engine", "Grains",
        "Fill porosity", "graincal commit")


def read(path):
    header, rows, in_rows = {}, [], False
    for line in open(path):
        fields = [f.strip().strip('"') for f in line.rstrip("\n").split('","')]
        if not in_rows:
            if fields[0].startswith("Time"):
                in_rows = True
                continue
            header[fields[0]] = fields[1]
        else:
            rows.append([float(v) for v in line.split(",")])
    return header, rows[::P.every]


def provenance(header, out):
    lines = [(k, header[k]) for k in KEEP if k in header]
    lines.insert(3, ("Converted", f"python3 data/examples/lab_lot/make_lot.py (every {P.every}th sample) -> {out}"))
    return lines


def write_comma(header, rows, out, mass_g):
    with open(out, "w") as f:
        for k, v in provenance(header, out) + [
                ("Specimen diameter (mm)", g(P.diameter)), ("Fill height (mm)", g(P.fill)), ("Fill mass (g)", mass_g),
                ("Preload (N)", g(P.preload)), ("Test speed (mm/min)", g(P.speed)), ("Load limit (N)", g(P.limit)),
                ("Unload end (N)", g(P.unload_end)), ("Sample rate (Hz)", rate)]:
            f.write(f'"{k}","{v}"\n')
        f.write('"Time (s)","Extension (mm)","Load (N)"\n')
        for t, x, F in rows:
            f.write(f"{t:.3f},{x:.5f},{F:.4f}\n")


def write_semicolon_kn(header, rows, out, mass_g):
    c = lambda v: v.replace(".", ",")
    with open(out, "w", newline="\r\n") as f:
        for k, v in provenance(header, out) + [
                ("Specimen diameter (mm)", c(g(P.diameter))), ("Specimen height (mm)", c(g(P.fill))), ("Specimen mass (g)", c(mass_g)),
                ("Preload (kN)", c(g(P.preload / 1000))), ("Crosshead speed (mm/min)", c(g(P.speed))),
                ("Maximum load (kN)", c(g(P.limit / 1000))), ("Return load (kN)", c(g(P.unload_end / 1000))), ("Data rate (Hz)", rate)]:
            f.write(f'"{k}";"{v}"\n')
        f.write('"Time";"Extension";"Load"\n"(s)";"(mm)";"(kN)"\n')
        for t, x, F in rows:
            f.write(f"{c(f'{t:.3f}')};{c(f'{x:.5f}')};{c(f'{F / 1000:.7f}')}\n")


def write_tab_units_in_values(header, rows, out, mass_g):
    # Compression recorded negative, as some Bluehill methods do; units in the values.
    with open(out, "w") as f:
        for k, v in provenance(header, out) + [
                ("Diameter", f"{g(P.diameter)} mm"), ("Fill height", f"{g(P.fill)} mm"), ("Sample mass", f"{mass_g} g"),
                ("Preload", f"{g(P.preload)} N"), ("Rate 1", f"{g(P.speed)} mm/min"), ("Load limit", f"{g(P.limit)} N"),
                ("Unload end", f"{g(P.unload_end)} N"), ("Sample rate", f"{rate} Hz")]:
            f.write(f"{k}\t{v}\n")
        f.write("Time (s)\tCompressive extension (mm)\tLoad (N)\n")
        for t, x, F in rows:
            f.write(f"{t:.3f}\t{-x:.5f}\t{-F:.4f}\n")


parser = argparse.ArgumentParser()
parser.add_argument("folder")
parser.add_argument("raw", nargs=3)
for name, default in [("diameter", 100), ("fill", 80), ("preload", 20), ("speed", 10), ("limit", 800), ("unload-end", 5)]:
    parser.add_argument("--" + name, type=float, default=default)
parser.add_argument("--every", type=int, default=10, help="keep every n-th sample of the 500 Hz curve")
P = parser.parse_args()
rate = f"{500 / P.every:g}"
g = lambda v: f"{v:g}"
writers = [write_comma, write_semicolon_kn, write_tab_units_in_values]
for k, path in enumerate(P.raw):
    header, rows = read(path)
    # The lab weighs the levelled bed to 0.1 g.
    mass_g = f"{round(float(header['Sample mass (g)']), 1)}"
    writers[k](header, rows, f"{P.folder}/specimen_{k + 1}.csv", mass_g)
