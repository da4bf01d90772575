#!/usr/bin/python3
"""Plot elastic_sim per-step quality and remeshed volume, several runs overlaid.

    plot_steps.py STEPS.csv [more.csv ...] [-o OUT.png] [--labels a,b] [--bounds 10,170]
                  [--x step|time] [--title TEXT] [--size 1200x900]

Each STEPS.csv is an elastic_sim steps.csv (or a run directory containing
one). Three panels share the x axis: the minimum dihedral angle per step, the
maximum dihedral angle per step (both with the remeshing bounds as dashed
lines, default 10 and 170 degrees) and the cumulative remeshed volume in
percent of the current total volume (the CSV stores fractions: 1.0 = 100 %).
Runs (e.g. --remesh dynamic, static, none) are overlaid in one colour each.

Columns used: step (or time, with --x time), min_dihedral, max_dihedral,
remeshed_volume_cumulative. Other columns are ignored. A missing column is
reported, and its panel shows what the other runs have (or says it has no
data); a file with none of the plotted columns is an error.

Default output: steps.png next to the first CSV. Uses only Debian's
python3-matplotlib (Agg backend) and python3-numpy.

Exit codes: 0 success, 1 cannot write the output, 2 bad input (missing or
malformed CSV, bad option).
"""

import argparse
import csv
import os
import re
import sys

PROG = "plot_steps.py"
SERIES = ("min_dihedral", "max_dihedral", "remeshed_volume_cumulative")
ALIASES = {
    "min_dihedral": ("min_dihedral", "min_dihedral_deg"),
    "max_dihedral": ("max_dihedral", "max_dihedral_deg"),
    "remeshed_volume_cumulative": ("remeshed_volume_cumulative", "remeshed_cumulative"),
    "step": ("step",),
    "time": ("time", "t"),
}


class UserError(Exception):
    pass


def read_steps(path):
    """Returns {column: list of floats (nan where empty)} for the known columns."""
    if os.path.isdir(path):
        cand = os.path.join(path, "steps.csv")
        if not os.path.isfile(cand):
            raise UserError("%s: directory has no steps.csv" % path)
        path = cand
    if not os.path.isfile(path):
        raise UserError("%s: no such file" % path)
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise UserError("%s: cannot read (%s)" % (path, e))
    rows = [(n, r) for n, r in enumerate(rows, start=1) if r and any(c.strip() for c in r)]
    if not rows:
        raise UserError("%s: empty file" % path)
    header_line, first = rows[0]
    header = [h.strip() for h in first]
    if all(_isnum(h) or not h for h in header):
        raise UserError("%s:%d: expected a header line of column names, got '%s'" % (path, header_line, ",".join(first)))
    index = {}
    for key, names in ALIASES.items():
        for n in names:
            if n in header:
                index[key] = header.index(n)
                break
    if len(rows) < 2:
        raise UserError("%s: header only, no steps" % path)
    data = {k: [] for k in index}
    for lineno, r in rows[1:]:
        if len(r) != len(header):
            raise UserError("%s:%d: %d fields, the header has %d" % (path, lineno, len(r), len(header)))
        for k, i in index.items():
            c = r[i].strip()
            if c == "" or c.lower() in ("nan", "na", "-"):
                data[k].append(float("nan"))
                continue
            try:
                data[k].append(float(c))
            except ValueError:
                raise UserError("%s:%d: column '%s' has the non-numeric value '%s'" % (path, lineno, header[i], c))
    return path, header, data


def _isnum(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def default_labels(paths):
    """The run directory's name; more of the path if that does not tell runs apart."""
    parts = [os.path.abspath(p).split(os.sep) for p in paths]
    for depth in range(1, 6):
        labels = []
        for pp in parts:
            stem = pp[:-1] if pp[-1].endswith(".csv") else pp
            if pp[-1].endswith(".csv") and pp[-1] != "steps.csv":
                stem = pp[:-1] + [os.path.splitext(pp[-1])[0]]
            labels.append("/".join(stem[-depth:]) or pp[-1])
        if len(set(labels)) == len(labels):
            return labels
    return [os.path.abspath(p) for p in paths]


def parse_size(s):
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", s)
    if not m:
        raise UserError("--size: '%s' is not WIDTHxHEIGHT (e.g. 1200x900)" % s)
    w, h = int(m.group(1)), int(m.group(2))
    if not (300 <= w <= 8000 and 300 <= h <= 8000):
        raise UserError("--size: %dx%d is out of range (300..8000 each)" % (w, h))
    return w, h


def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0].strip(),
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Exit codes: 0 ok, 1 cannot write, 2 bad input.")
    ap.add_argument("csv", nargs="+", metavar="STEPS.csv", help="elastic_sim steps.csv files (or run directories)")
    ap.add_argument("-o", "--output", metavar="OUT.png", default=None,
                    help="output picture (default: steps.png next to the first CSV)")
    ap.add_argument("--labels", default=None, help="comma-separated legend labels, one per CSV")
    ap.add_argument("--bounds", default="10,170", help="MIN,MAX dihedral bound lines in degrees (default 10,170)")
    ap.add_argument("--x", dest="xaxis", default="step", choices=("step", "time"), help="x axis (default step)")
    ap.add_argument("--title", default=None, help="figure title")
    ap.add_argument("--size", default="1200x900", help="picture size WIDTHxHEIGHT in pixels (default 1200x900)")
    args = ap.parse_args(argv)

    w, h = parse_size(args.size)
    try:
        lo_b, hi_b = (float(x) for x in args.bounds.split(","))
        if not (0 <= lo_b < hi_b <= 180):
            raise ValueError
    except ValueError:
        raise UserError("--bounds: '%s' is not MIN,MAX with 0 <= MIN < MAX <= 180" % args.bounds)
    if args.labels is not None:
        labels = [s.strip() for s in args.labels.split(",")]
        if len(labels) != len(args.csv):
            raise UserError("--labels: %d label%s for %d CSV file%s"
                            % (len(labels), "" if len(labels) == 1 else "s", len(args.csv),
                               "" if len(args.csv) == 1 else "s"))
    else:
        labels = default_labels(args.csv)

    runs = []
    for p, label in zip(args.csv, labels):
        path, header, data = read_steps(p)
        if args.xaxis not in data:
            if args.xaxis == "step":
                n = len(next(iter(data.values()))) if data else 0
                print("%s: warning: %s: no 'step' column; using the row number" % (PROG, path), file=sys.stderr)
                data["step"] = [float(i) for i in range(n)]
            else:
                raise UserError("%s: no 'time' column (use --x step)" % path)
        missing = [c for c in SERIES if c not in data]
        if len(missing) == len(SERIES):
            raise UserError("%s: none of the plotted columns (%s) is present; columns are: %s"
                            % (path, ", ".join(SERIES), ", ".join(header)))
        if missing:
            print("%s: warning: %s: missing column%s %s (not plotted for this run)"
                  % (PROG, path, "" if len(missing) == 1 else "s", ", ".join(missing)), file=sys.stderr)
        if not data[args.xaxis]:
            raise UserError("%s: no steps" % path)
        runs.append((label, path, data))

    out = args.output
    if out is None:
        out = os.path.join(os.path.dirname(os.path.abspath(runs[0][1])), "steps.png")

    try:
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.lines
        from matplotlib.figure import Figure
        from matplotlib.backends.backend_agg import FigureCanvasAgg
    except ImportError as e:
        print("%s: error: %s (install python3-matplotlib and python3-numpy: tools/install-deps.sh)" % (PROG, e),
              file=sys.stderr)
        return 1

    dpi = 100.0
    fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [1, 1, 1], "hspace": 0.12})
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
    # distinct dashes too, so identical curves of different runs stay visible
    styles = ["-", (0, (6, 3)), (0, (1.5, 2)), (0, (6, 2, 1.5, 2)), (0, (10, 3)), (0, (3, 3))]
    panels = [
        ("min_dihedral", "min dihedral (\u00b0)", 1.0),
        ("max_dihedral", "max dihedral (\u00b0)", 1.0),
        ("remeshed_volume_cumulative", "cumulative remeshed\nvolume (%)", 100.0),
    ]
    xs_all = []
    handles = []
    for k, (label, path, data) in enumerate(runs):
        x = np.asarray(data[args.xaxis], dtype=float)
        xs_all.append(x)
        style = dict(color=colours[k % len(colours)], ls=styles[k % len(styles)], lw=1.7)
        handles.append(matplotlib.lines.Line2D([], [], label=label, **style))
        for ax, (col, _, scale) in zip(axes, panels):
            if col in data:
                ax.plot(x, np.asarray(data[col], dtype=float) * scale, **style)
    for ax, (col, ylabel, _) in zip(axes, panels):
        ax.set_ylabel(ylabel)
        ax.grid(True, color="#dddddd", lw=0.6)
        ax.set_axisbelow(True)
        without = [label for label, _, data in runs if col not in data]
        if without:
            note = ("no '%s' column" % col) if len(without) == len(runs) else \
                   ("no '%s' column in: %s" % (col, ", ".join(without)))
            ax.text(0.5, 0.5 if len(without) == len(runs) else 0.92, note, transform=ax.transAxes,
                    ha="center", va="center", color="#888888", fontsize=9)
    bound_style = dict(color="#555555", lw=1.0, ls=(0, (5, 4)), zorder=1)
    axes[0].axhline(lo_b, **bound_style)
    axes[1].axhline(hi_b, **bound_style)
    handles.append(matplotlib.lines.Line2D([], [], label="bounds %g\u00b0 / %g\u00b0" % (lo_b, hi_b),
                                           **bound_style))
    # Keep the bound lines in view together with the data.
    for ax, b in ((axes[0], lo_b), (axes[1], hi_b)):
        y0, y1 = ax.get_ylim()
        pad = 0.08 * max(y1 - y0, 1.0)
        ax.set_ylim(max(0.0, min(y0, b - pad)), min(180.0, max(y1, b + pad)))
    y0, y1 = axes[2].get_ylim()
    top = max(y1, 1.0)
    axes[2].set_ylim(-0.03 * top, top)  # a run that never remeshes stays visible above the spine
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.535, 0.945), ncol=min(len(handles), 5),
               fontsize=10, frameon=False, handlelength=3.0)
    xmax = max(float(np.nanmax(x)) for x in xs_all)
    xmin = min(float(np.nanmin(x)) for x in xs_all)
    axes[2].set_xlim(xmin, xmax if xmax > xmin else xmin + 1)
    axes[2].set_xlabel("step" if args.xaxis == "step" else "time (s)")
    title = args.title
    if title is None:
        title = "dihedral angles and remeshed volume per %s" % args.xaxis
    fig.suptitle(title, fontsize=13, fontweight="bold", y=0.985)
    fig.subplots_adjust(left=0.10, right=0.97, top=0.89, bottom=0.07)
    try:
        d = os.path.dirname(os.path.abspath(out))
        os.makedirs(d, exist_ok=True)
        fig.savefig(out, dpi=dpi, facecolor="white")
    except OSError as e:
        print("%s: error: %s: cannot write (%s)" % (PROG, out, e.strerror or e), file=sys.stderr)
        return 1
    print(out)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except UserError as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        sys.exit(130)
