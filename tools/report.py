#!/usr/bin/env python3
"""`cylpack report` minus the command line: plots, pictures and index.html of one run directory.

    python3 tools/report.py RUN [--out DIR] [--no-render]

Reads what `cylpack analyze RUN` wrote (analysis.json and the CSV curves) and RUN/config.toml,
packing.csv and contacts.csv, and writes into RUN/report/ (or --out):
  <measure>.png/.svg/.pdf one plot per measure, made with matplotlib (python3-matplotlib):
                          PNG at 200 dpi, SVG with its text as text, PDF
  <picture>.pov and .png   POV-Ray scenes of the bed and their renders (povray)
  index.html               all of it with a table of key numbers; relative links only
A missing matplotlib or povray is not an error: the script says what to install (on stderr,
lines starting "warning:"), makes everything else, and exits 0. It exits 1 only when it cannot
read the run at all.
"""

import argparse
import csv
import hashlib
import html
import json
import math
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_bed  # noqa: E402  (beside this file)
from cylpack_constants import GRAVITY  # noqa: E402

try:
    import tomllib  # Python >= 3.11 (Debian 12)
except ImportError:  # pragma: no cover
    tomllib = None

FORMATS = ("png", "svg", "pdf")  # every plot is saved in each
PNG_DPI = 200
VTK_FILES = ("particles.pvd", "contacts.pvd", "surfaces.vtp")  # linked for ParaView
# How to open them, as README.md "In ParaView" says it at more length.
PARAVIEW = ("In ParaView: File > Open particles.pvd (the pour as an animation, one point per "
            "particle); to see cylinders pick the 3D Glyphs representation, Glyph Type Cylinder, "
            "Orientation Mode Quaternion on the array orientation, Scale Mode Vector Components "
            "on size (D, D, L) with scale factor 1, and rotate the glyph 90° about x in its glyph "
            "transform. contacts.pvd (File > Open) is the contact network, one line per contact "
            "coloured by the normal force fn; surfaces.vtp (File > Open) is the settled bed as "
            "cylinder surfaces.")


def warn(message):
    print("warning: " + message, file=sys.stderr)


class InputError(Exception):
    """A file of the run that cannot be read: its message names the file (and line)."""


def read_columns(path):
    """CSV file -> {column: [values]}, numbers as floats where they parse; every column of the
    header is there, with no values when the file has only its header. Raises InputError, naming
    the file and line, for a missing file or a row whose field count differs from the header's
    (a file cut short)."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            columns = {k: [] for k in (reader.fieldnames or [])}
            for r in reader:
                if None in r or None in r.values():
                    fields = (len(reader.fieldnames) - list(r.values()).count(None)
                              + len(r.get(None) or []))
                    raise InputError("%s:%d: %d fields where the header has %d: the file is "
                                     "damaged or cut short"
                                     % (path, reader.line_num, fields, len(reader.fieldnames)))
                for k, v in r.items():
                    try:
                        value = float(v)
                    except (TypeError, ValueError):
                        value = v
                    columns[k].append(value)
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError("%s: %s" % (path, e)) from None
    return columns


def write_atomic(path, write):
    """write(file) into path + ".tmp", then renamed to path: a write that fails (a full disk)
    removes the .tmp and leaves nothing partial under the final name."""
    temporary = path + ".tmp"
    try:
        with open(temporary, "wb") as f:
            write(f)
        os.replace(temporary, path)
    except BaseException as e:
        try:
            os.remove(temporary)
        except OSError:
            pass
        if isinstance(e, OSError):  # an error at close names no file: name the one it was
            raise OSError(e.errno, e.strerror, temporary) from None
        raise


def read_config(run):
    """The few config values the report needs, with the paper's defaults where absent."""
    values = {"box": {"width_x": 0.2, "width_y": 0.2}, "particles": {
        "aspect_ratio": 1.0, "equivalent_diameter": 0.01, "density": 2500.0}}
    path = os.path.join(run, "config.toml")
    if tomllib is not None and os.path.exists(path):
        with open(path, "rb") as f:
            data = tomllib.load(f)
        for section in values:
            values[section].update({k: v for k, v in data.get(section, {}).items()
                                    if k in values[section]})
    p = values["particles"]
    d_p = p["equivalent_diameter"]
    return {"widths": (values["box"]["width_x"], values["box"]["width_y"]),
            "d_p": d_p, "aspect_ratio": p["aspect_ratio"],
            "weight": p["density"] * math.pi * d_p ** 3 / 4.0 * GRAVITY}


class Plotter:
    """One figure per measure, saved as PNG, SVG and PDF with a caption line under the axes."""

    def __init__(self, out, plt):
        self.out, self.plt, self.plots = out, plt, []

    def figure(self):
        fig, ax = self.plt.subplots(figsize=(6.4, 4.4))
        return fig, ax

    def save(self, fig, name, title, caption):
        fig.suptitle(title, fontsize=11)
        fig.text(0.5, 0.01, caption, ha="center", va="bottom", fontsize=7.5, wrap=True)
        fig.tight_layout(rect=(0, 0.07, 1, 1))
        # PNG at 200 dpi for the page; SVG with its text kept as text (searchable, editable;
        # svg.fonttype "none") and PDF for papers; each through a .tmp and a rename.
        with self.plt.rc_context({"svg.fonttype": "none", "pdf.fonttype": 42}):
            for ext in FORMATS:
                write_atomic(os.path.join(self.out, name + "." + ext),
                             lambda f, ext=ext: fig.savefig(f, format=ext, dpi=PNG_DPI))
        self.plt.close(fig)
        plot = {"name": name, "title": title, "caption": caption}
        plot.update({ext: name + "." + ext for ext in FORMATS})
        self.plots.append(plot)


def rdf_markers(ld, span):
    """(r / min(D, L), label) of the RDF's reference distances min(D, L), (D+L)/2 and max(D, L)
    inside span, those at the same distance merged into one label ("min(D, L) = (D+L)/2 =
    max(D, L)" at L/D = 1). The caller puts each label on its own line, so that labels of
    distances close to each other (L/D near 1) do not overlap either."""
    ratio = max(ld, 1 / ld)
    markers = []
    for peak, label in ((1.0, "min(D, L)"), (0.5 * (1 + ratio), "(D+L)/2"),
                        (ratio, "max(D, L)")):
        if not span[0] <= peak <= span[1]:
            continue
        if markers and abs(markers[-1][0] - peak) <= 1e-9 * peak:
            markers[-1] = (markers[-1][0], markers[-1][1] + " = " + label)
        else:
            markers.append((peak, label))
    return markers


# The six contact scenarios of analysis.json, in full (no ff / fb / ... on the page).
SCENARIO_WORDS = ("face–face", "face–band", "face–edge", "band–band", "band–edge", "edge–edge")


def chi_form_words(form, long=False):
    """analysis.json's chi_form in words: which of section 4.5's two order parameters χ is.
    "both" (L/D = 1, neither prolate nor oblate) reports the prolate one."""
    words = {"prolate": "prolate form", "oblate": "oblate form",
             "both": "prolate form"}.get(form, form + " form")
    if long:
        words += {"prolate": ", for L/D > 1", "oblate": ", for L/D < 1",
                  "both": ": L/D = 1 is neither prolate nor oblate"}.get(form, "")
    return words


def stack_bar_offsets(levels):
    """Bar width and offsets of `levels` bars side by side, the group centred on the integer
    size it belongs to and 0.8 wide."""
    width = 0.8 / max(1, levels)
    return width, [(k - 0.5 * (levels - 1)) * width for k in range(levels)]


# The porosity profiles against the distance to the side wall that `cylpack analyze` writes for a
# tube (radial_porosity.csv) or a closed box (wall_porosity.csv): file, its distance column in
# units of d_pe, the axis label, the plot's name, title and what the distance is.
WALL_PROFILES = (
    ("radial_porosity.csv", "r_over_dpe", "radial position r / d_pe (0 = the axis)",
     "radial_porosity", "Radial porosity profile",
     "Porosity of thin cylindrical shells about the tube's axis, from the axis to the wall"),
    ("wall_porosity.csv", "distance_over_dpe", "distance to the nearest side wall / d_pe",
     "wall_porosity", "Porosity against the distance to the wall",
     "Porosity of the contours at equal distance from the box's side walls, from the walls to "
     "the centre"),
)


def plot_wall_profiles(p, run, analysis):
    """The plots of WALL_PROFILES whose file the run has (none for a periodic box); the names of
    the plots made."""
    made = []
    container = analysis.get("container") or {}
    for name, column, xlabel, plot, title, what in WALL_PROFILES:
        path = os.path.join(run, name)
        if not os.path.exists(path):
            continue
        c = read_columns(path)
        fig, ax = p.figure()
        ax.plot(c[column], c["porosity"], "-", color="C0", lw=1.2)
        bulk = container.get("bulk_porosity")
        if bulk is not None:
            ax.axhline(bulk, color="C1", ls="--", lw=1, label="bulk porosity %.4f" % bulk)
            ax.legend(fontsize=8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("porosity (–)")
        ax.set_ylim(0.0, 1.05)
        ax.set_xlim(left=0.0)
        z = container.get("bulk_z_range_m") or [None, None]
        band = ("between z = %.4g and %.4g m" % (z[0], z[1])) if None not in z else "in the band"
        ratio = container.get("tube_to_particle_ratio")
        p.save(fig, plot, title,
               "%s, %s (the central band of the bulk porosity), in bins of d_pe/20; d_pe the "
               "diameter of the sphere of equal volume%s (docs/packed_beds.md)."
               % (what, band, "; D_t/d_pe = %.3g" % ratio if ratio else ""))
        made.append(plot)
    path = os.path.join(run, "wall_orientation.csv")
    if os.path.exists(path):
        c = read_columns(path)
        fig, ax = p.figure()
        keep = [k for k, n in enumerate(c["count"]) if n > 0]
        x = [c["distance_over_dpe"][k] for k in keep]
        ax.plot(x, [c["mean_abs_cos_wall_normal"][k] for k in keep], "o-", color="C0", ms=3,
                lw=1, label="mean |a · n|, n the wall's normal")
        ax.plot(x, [math.sin(math.radians(c["mean_abs_theta_z_deg"][k])) for k in keep], "s-",
                color="C2", ms=3, lw=1, label="sin of mean |θ_z| (1 = vertical)")
        ax.axhline(0.5, color="0.5", ls=":", lw=1, label="random axes: mean |a · n| = 1/2")
        ax.set_xlabel("distance of the centre from the side wall / d_pe")
        ax.set_ylabel("orientation (–)")
        ax.set_ylim(0.0, 1.05)
        ax.set_xlim(left=0.0)
        ax.legend(fontsize=8)
        p.save(fig, "wall_orientation", "Orientation against the distance to the wall",
               "Particles with their centre in the central band, in bins of d_pe/4 of the "
               "centre's distance from the side wall: near the wall the axes lie along it "
               "(|a · n| small) (docs/packed_beds.md).")
        made.append("wall_orientation")
    return made


def make_plots(run, out, analysis, config, plt):
    from matplotlib.ticker import MaxNLocator
    p = Plotter(out, plt)
    d_p = config["d_p"]
    weight = config["weight"]
    at = lambda name: os.path.join(run, name)  # noqa: E731
    ld = config["aspect_ratio"]
    slab = (analysis["packing"]["slab_bottom_m"], analysis["packing"]["slab_top_m"])

    c = read_columns(at("density_profile.csv"))
    fig, ax = p.figure()
    ax.plot([z / d_p for z in c["z_m"]], c["density"], "-", color="C0", lw=1.2)
    ax.axvspan(slab[0] / d_p, slab[1] / d_p, color="C1", alpha=0.12, label="slab")
    ax.axhline(analysis["packing"]["packing_density"], color="C1", ls="--", lw=1,
               label="packing density in the slab %.4f" % analysis["packing"]["packing_density"])
    ax.set_xlabel("height z / d_p (d_p = %.4g m)" % d_p)
    ax.set_ylabel("solid fraction (–)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    p.save(fig, "density_profile", "Density profile along z",
           "Solid fraction in horizontal bins of d_p/4, exact volume of each cylinder in the bin; "
           "the ordered bottom layer shows as the oscillation near the floor (section 4.2).")

    for name, title, what in (("rdf", "Radial distribution function g(r)",
                               "bin 0.02 d_p, particles with centres in the slab, "
                               + ("periodic in x, y"
                                  if (analysis.get("container") or {}).get("periodic_images", True)
                                  else "no periodic images (closed container; shells cut by "
                                  "the walls not corrected)")),
                              ("rdf_local", "Local radial distribution function",
                               "the near range at a finer bin (Fig. 8c)")):
        c = read_columns(at(name + ".csv"))
        fig, ax = p.figure()
        ax.plot(c["r_over_min_dl"], c["g"], "-", lw=1.0, color="C0")
        ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
        if c["r_over_min_dl"]:
            span = (min(c["r_over_min_dl"]), max(c["r_over_min_dl"]))
            top = ax.get_ylim()[1]
            for k, (peak, label) in enumerate(rdf_markers(ld, span)):
                ax.axvline(peak, color="C3", lw=0.6, ls="--")
                ax.text(peak, top * (0.95 - 0.06 * k), " " + label, fontsize=7, color="C3",
                        va="top")
        ax.set_xlabel("r / min(D, L) (min(D, L) = %.4g m)" % analysis["rdf"]["length_unit_m"])
        ax.set_ylabel("g(r) (–)")
        p.save(fig, name, title, "g(r) of particle centres, %s; normalised so that g → 1 far "
               "away (section 4.4)." % what)

    for name, column, xlabel, span in (("theta_z_hist", "theta_deg", "θ_z (degrees)", (-90, 90)),
                                       ("abs_theta_z_hist", "abs_theta_deg", "|θ_z| (degrees)",
                                        (0, 90))):
        fig, ax = p.figure()
        for suffix, label, colour in (("", "slab", "C0"), ("_bottom", "bottom layer", "C1")):
            c = read_columns(at(name + suffix + ".csv"))
            lows, highs, fractions = c[column + "_low"], c[column + "_high"], c["fraction"]
            if not lows:  # no particle there (a pour too short to form a bottom layer)
                ax.plot([], [], color=colour, lw=1.4, label=label + ": no particles")
                continue
            ax.stairs(fractions, [lows[0]] + highs, label=label, color=colour, lw=1.4)
        ax.set_xlim(*span)
        ax.set_xlabel(xlabel + ", angle of the axis to the horizontal plane")
        ax.set_ylabel("fraction of particles per bin (–)")
        o = analysis["orientation"]
        ax.legend(title="order χ: slab %.3f, bottom layer %.3f\n(%s)" % (
            o["slab"]["chi"], o["bottom_layer"]["chi"], chi_form_words(o["slab"]["chi_form"],
                                                                      long=True)),
            fontsize=8, title_fontsize=8)
        p.save(fig, name, "Orientation: histogram of " + xlabel.split(" ")[0],
               "Axis angle to the horizontal plane for particles in the slab and in the bottom "
               "layer (5° bins, Fig. 9); χ the orientational order of section 4.5.")

    c = read_columns(at("coordination_hist.csv"))
    fig, ax = p.figure()
    ax.bar(c["cn"], c["fraction"], width=0.8, color="C0")
    mean = analysis["coordination"]["mean"]
    ax.axvline(mean, color="C3", ls="--", lw=1, label="mean coordination number %.3f" % mean)
    ax.set_xlabel("coordination number CN (contacting neighbours)")
    ax.set_ylabel("fraction of slab particles (–)")
    ax.legend(fontsize=8)
    p.save(fig, "coordination", "Coordination number distribution",
           "Particle-particle contacts (across the periodic sides) of the %d particles with "
           "centres in the slab (Fig. 6)." % analysis["coordination"]["particle_count"])

    c = read_columns(at("scenario_fractions.csv"))
    names = [s for s, part in zip(c["scenario"], c["part_of"]) if part == ""]
    fractions = [f for f, part in zip(c["fraction"], c["part_of"]) if part == ""]
    fig, ax = p.figure()
    ax.bar(range(len(names)), fractions, color="C2")
    ax.set_xticks(range(len(names)), [n.replace("-", "–") for n in names], rotation=20,
                  fontsize=8)
    ax.set_ylabel("fraction of contacts (–)")
    ax.set_xlabel("contact scenario")
    p.save(fig, "scenario_fractions", "Contact-scenario fractions",
           "Fractions of the %d particle-particle contacts whose contact point lies in the slab "
           "(Fig. 7)." % analysis["scenarios"]["total_contacts"])

    c = read_columns(at("stack_sizes.csv"))
    fig, ax = p.figure()
    levels = [s["delta_cr_over_R"] for s in analysis["stacks"]]
    if c.get("size"):
        width, offsets = stack_bar_offsets(len(levels))
        for k, (level, offset) in enumerate(zip(levels, offsets)):
            sizes = [s for s, d in zip(c["size"], c["delta_cr_over_r"]) if d == level]
            counts = [n for n, d in zip(c["count"], c["delta_cr_over_r"]) if d == level]
            ax.bar([s + offset for s in sizes], counts, width=width,
                   label="δ_cr = %g R" % level)
        ax.legend(fontsize=8)
        # Sizes and counts are whole numbers: integer ticks only, each size's group of bars
        # centred on it, and half a size of room on either side.
        smallest, largest = int(min(c["size"])), int(max(c["size"]))
        ax.set_xlim(smallest - 0.6, largest + 0.6)
        if largest - smallest <= 20:
            ax.set_xticks(range(smallest, largest + 1))
        else:
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    else:
        ax.text(0.5, 0.5, "no stacks at any δ_cr", ha="center", transform=ax.transAxes)
    ax.set_xlabel("stack size (particles)")
    ax.set_ylabel("number of stacks")
    p.save(fig, "stack_sizes", "Stacks: size distribution",
           "Connected groups of coaxial neighbours (axial distance < (L_i+L_j)/2, radial "
           "distance < δ_cr) over the whole packing (Fig. 11): %s stacks at δ_cr = %s R." % (
               ", ".join(str(s["stack_count"]) for s in analysis["stacks"]),
               ", ".join("%g" % s for s in levels)))

    f = analysis["forces"]
    for name, title, log in (("force_pdf_linear", "Force distribution P(f/⟨f⟩)", False),
                             ("force_pdf_log", "Force distribution P(f/⟨f⟩), log bins", True)):
        c = read_columns(at(name + ".csv"))
        fig, ax = p.figure()
        xs = [x for x, n in zip(c["f_over_mean_centre"], c["count"]) if n > 0]
        ys = [y for y, n in zip(c["probability_density"], c["count"]) if n > 0]
        ax.plot(xs, ys, "o-" if log else "s-", ms=3, lw=1, color="C0", label="contacts in slab")
        # The reference exp(-f/<f>) over the whole range of the data (log-spaced on the log
        # axis), drawn above the data in a colour of its own.
        low, high = (min(xs), max(xs)) if xs else (0.01, 6.0)
        low, high = min(low, 0.01) if log else 0.0, max(high, 1.0)
        if log:
            grid = [low * (high / low) ** (k / 400) for k in range(401)]
        else:
            grid = [low + (high - low) * k / 400 for k in range(401)]
        ax.plot(grid, [math.exp(-x) for x in grid], color="C3", lw=1.4, ls="--", zorder=5,
                label="reference exp(−f/⟨f⟩)")
        ax.set_yscale("log")
        if log:
            ax.set_xscale("log")
        ax.set_xlabel("f / ⟨f⟩ (⟨f⟩ = %.4g N)" % f["mean_force_N"])
        ax.set_ylabel("probability density P(f/⟨f⟩) (–)")
        ax.legend(fontsize=8)
        p.save(fig, name, title,
               "Total contact force |f| of the %d inter-particle contacts in the slab (Fig. 14); "
               "%.3f of them above 2⟨f⟩, %.3f below 0.2⟨f⟩." % (
                   f["contact_count"], f["fraction_above_2_mean"], f["fraction_below_0.2_mean"]))

    c = read_columns(at("force_profile.csv"))
    fig, ax = p.figure()
    zs = [z / d_p for z, n in zip(c["z_centre_m"], c["contact_count"]) if n > 0]
    fs = [m / weight for m, n in zip(c["mean_force_N"], c["contact_count"]) if n > 0]
    ax.plot(fs, zs, "o-", ms=3, lw=1, color="C3")
    caption = ("Mean total force of the inter-particle contacts in bins of d_p by the height of "
               "their contact point, whole bed; the weight above grows towards the floor "
               "(section 4.6).")
    if not zs:  # a pour too short for any inter-particle contact: an empty plot that says so
        empty = "No inter-particle contacts: force_profile.csv has no rows."
        ax.text(0.5, 0.5, empty, transform=ax.transAxes, ha="center", va="center", fontsize=9)
        caption += " " + empty
    ax.set_xlabel("mean contact force / mg (mg = %.4g N)" % weight)
    ax.set_ylabel("height of the contact point z / d_p")
    p.save(fig, "force_profile", "Vertical force profile", caption)

    c = read_columns(at("excluded_volume_curves.csv"))
    fig, ax = p.figure()
    x = c["aspect_ratio"]
    ax.plot(x, c["cylinder_7b_corrected"], "-", color="C0", label="cylinder, eq. 7b (corrected)")
    ax.plot(x, c["cylinder_7b_as_printed"], ":", color="C0", label="cylinder, eq. 7b as printed")
    ax.plot(x, c["spheroid_7a"], "-", color="C1", label="spheroid, eq. 7a")
    ax.plot(x, c["spherocylinder_7c_cylinder_part"], "-", color="C2",
            label="spherocylinder, eq. 7c (L/D of the cylinder part)")
    ev = analysis["excluded_volume_ratio"]["cylinder_7b_corrected"]
    ax.plot([ld], [ev], "k*", ms=9, label="this run, L/D = %g" % ld)
    ax.set_xscale("log")
    ax.set_xlabel("aspect ratio L/D (–)")
    ax.set_ylabel("V_ex / V_p, isotropic (–)")
    ax.legend(fontsize=7)
    p.save(fig, "excluded_volume", "Excluded volume against aspect ratio",
           "Orientation-averaged excluded volume over particle volume (Fig. 5); eq. 7b as printed "
           "is wrong, see docs/excluded_volume.md.")

    plot_wall_profiles(p, run, analysis)

    fig, ax = p.figure()
    s = analysis["sphericity"]
    ax.plot([s["sphericity"]], [s["porosity"]], "o", color="C0", ms=8,
            label="this run, L/D = %g" % ld)
    ax.set_xlim(0.4, 1.0)
    ax.set_ylim(0.25, 0.65)
    ax.set_xlabel("Wadell sphericity of the particle (–)")
    ax.set_ylabel("porosity of the slab (–)")
    ax.legend(fontsize=8)
    p.save(fig, "porosity_sphericity", "Porosity against sphericity",
           "The porosity-sphericity point of this run (Fig. 4b; a sweep over L/D draws the curve).")
    return p.plots


def key_numbers(analysis):
    """(label, value) rows of the index table."""
    if analysis is None:
        return []
    a = analysis
    rows = [
        ("particles / contacts (+ wall)", "%d / %d (+ %d)" % (
            a["run"]["particle_count"], a["run"]["particle_contact_count"],
            a["run"]["wall_contact_count"])),
        ("L/D; D, L", "%g; %.4g m, %.4g m" % (a["run"]["aspect_ratio_L_over_D"],
                                             a["run"]["diameter_m"], a["run"]["length_m"])),
        ("slab (m)", "%.4g – %.4g (H_max %.4g), %d particles" % (
            a["packing"]["slab_bottom_m"], a["packing"]["slab_top_m"], a["packing"]["H_max_m"],
            a["packing"]["particles_in_slab"])),
        ("packing density", "%.4f" % a["packing"]["packing_density"]),
        ("porosity", "%.4f" % a["packing"]["porosity"]),
        ("sphericity", "%.4f" % a["sphericity"]["sphericity"]),
        ("V_ex/V_p (eq. 7b corrected)", "%.4f" % a["excluded_volume_ratio"]["cylinder_7b_corrected"]),
        ("mean coordination number (standard deviation)", "%.3f (%.3f)" % (
            a["coordination"]["mean"], a["coordination"]["standard_deviation"])),
        ("contact scenarios " + " / ".join(SCENARIO_WORDS), " / ".join(
            "%.3f" % a["scenarios"][k] for k in ("face-face", "face-band", "face-edge",
                                                 "band-band", "band-edge", "edge-edge"))),
        ("RDF highest peak", "g = %.3g at r = %.3g min(D,L)" % (a["rdf"]["peak_g"],
                                                                a["rdf"]["peak_r_over_min_dl"])),
        ("χ slab / bottom layer (%s)" % chi_form_words(a["orientation"]["slab"]["chi_form"]),
         "%.3f ± %.3f / %.3f" % (a["orientation"]["slab"]["chi"],
                                 a["orientation"]["slab"]["chi_%s_standard_error" % (
                                     "oblate" if a["orientation"]["slab"]["chi_form"] == "oblate"
                                     else "prolate")],
                                 a["orientation"]["bottom_layer"]["chi"])),
        ("mean |θ_z| slab", "%.1f°" % a["orientation"]["slab"]["mean_absolute_theta_z_deg"]),
        ("stacks at δ_cr = " + ", ".join("%g" % s["delta_cr_over_R"] for s in a["stacks"]) + " R",
         ", ".join("%d (largest %d)" % (s["stack_count"], s["largest_stack"])
                   for s in a["stacks"])),
        ("⟨f⟩ (slab), max f", "%.4g N, %.4g N" % (a["forces"]["mean_force_N"],
                                                  a["forces"]["max_force_N"])),
        ("⟨f⟩ / mg", "%.4g" % (a["forces"]["mean_force_N"] / a["run"]["particle_weight_N"])
         if a["run"].get("particle_weight_N") else "–"),
        ("fraction f > 2⟨f⟩ / f < 0.2⟨f⟩", "%.3f / %.3f" % (
            a["forces"]["fraction_above_2_mean"], a["forces"]["fraction_below_0.2_mean"])),
        ("analysis time", "%.3f s" % a["timing"]["analysis_s"]
         + (", %d threads" % a["timing"]["threads"] if "threads" in a["timing"] else "")),
    ]
    return rows


def legend_html(legend):
    if not legend:
        return ""
    gradient = ", ".join(legend["stops"])
    return ('<div class="legend"><span>%s</span><div class="bar" style="background: '
            'linear-gradient(to right, %s)"></div><span>%s</span><div class="what">%s</div>'
            '</div>' % (html.escape(legend["low"]), gradient, html.escape(legend["high"]),
                        html.escape(legend["label"])))


def provenance(run):
    """What made the run: cylpack version and source revision (summary.json), the seed and the
    config's SHA-256 (config.toml); None for what the run does not have."""
    found = {"version": None, "revision": None, "seed": None, "config_sha256": None}
    summary = os.path.join(run, "summary.json")
    if os.path.exists(summary):
        try:
            with open(summary) as f:
                data = json.load(f)
            found["version"] = data.get("cylpack_version") or None
            found["revision"] = data.get("source_revision") or None
        except (OSError, ValueError):
            pass
    config = os.path.join(run, "config.toml")
    if os.path.exists(config):
        with open(config, "rb") as f:
            raw = f.read()
        found["config_sha256"] = hashlib.sha256(raw).hexdigest()
        if tomllib is not None:
            try:
                seed = tomllib.loads(raw.decode("utf-8")).get("run", {}).get("seed")
                found["seed"] = seed if isinstance(seed, int) else None
            except (ValueError, UnicodeDecodeError):
                pass
    return found


def provenance_html(run):
    e = html.escape
    p = provenance(run)
    unknown = "unknown"
    parts = ["<h2>Provenance</h2>\n",
             "<p>Poured by cylpack %s, source revision <code>%s</code> (summary.json); "
             "seed %s.</p>\n" % (e(p["version"] or unknown), e(p["revision"] or unknown),
                                  unknown if p["seed"] is None else p["seed"])]
    if p["config_sha256"]:
        parts.append('<p>Config: <a href="../config.toml">config.toml</a>, SHA-256 '
                     '<code>%s</code>.</p>\n' % p["config_sha256"])
    else:
        parts.append("<p>Config: no config.toml in the run.</p>\n")
    return "".join(parts)


def write_index(out, run, analysis, plots, pictures, notes, seconds):
    e = html.escape
    parts = ["""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>cylpack report: %s</title>
<style>
body { font-family: sans-serif; max-width: 1100px; margin: 1em auto; padding: 0 1em; }
table { border-collapse: collapse; } td, th { border: 1px solid #ccc; padding: 3px 8px; }
td:first-child { color: #444; } figure { display: inline-block; margin: 0.5em; vertical-align: top;
max-width: 520px; } figure img { max-width: 100%%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; } .note { background: #fff3cd; padding: 0.5em; }
.legend { font-size: 0.8em; } .legend .bar { display: inline-block; width: 180px; height: 10px;
margin: 0 6px; vertical-align: middle; } .legend .what { color: #555; }
</style></head><body>
<h1>cylpack report</h1>
<p>Run directory: <code>%s</code>. Made by <code>cylpack report</code> in %.1f s.</p>
""" % (e(os.path.basename(os.path.abspath(run))), e(os.path.abspath(run)), seconds)]
    for note in notes:
        parts.append('<p class="note">%s</p>\n' % e(note))
    parts.append(provenance_html(run))
    rows = key_numbers(analysis)
    if rows:
        parts.append("<h2>Key numbers</h2>\n<table>\n")
        for label, value in rows:
            parts.append("<tr><td>%s</td><td>%s</td></tr>\n" % (e(label), e(value)))
        parts.append("</table>\n")
    parts.append("<h2>Pictures of the bed</h2>\n")
    for pic in pictures:
        if pic["png"]:
            body = '<a href="%s"><img src="%s" alt="%s"></a>' % (pic["png"], pic["png"], pic["name"])
        else:
            body = '<p class="note">not rendered: %s</p>' % e(pic["note"] or "povray missing")
        parts.append('<figure>%s<figcaption>%s %s Scene: <a href="%s">%s</a>.</figcaption>'
                     '</figure>\n' % (body, e(pic["caption"]), legend_html(pic["legend"]),
                                      pic["pov"], pic["pov"]))
    parts.append("<h2>Plots</h2>\n")
    for plot in plots:
        parts.append('<figure><a href="%s"><img src="%s" alt="%s"></a><figcaption>%s '
                     '(<a href="%s">PNG</a>, <a href="%s">SVG</a>, <a href="%s">PDF</a>)'
                     '</figcaption></figure>\n' % (
                         plot["png"], plot["png"], plot["name"], e(plot["caption"]), plot["png"],
                         plot["svg"], plot["pdf"]))
    data = [n for n in ("analysis.json", "config.toml", "summary.json", "log.txt", "packing.csv",
                        "contacts.csv") if os.path.exists(os.path.join(run, n))]
    data += sorted(n for n in os.listdir(run) if n.endswith(".csv") and n not in data)
    parts.append("<h2>Data</h2>\n<ul>\n")
    for name in data:
        parts.append('<li><a href="../%s">%s</a></li>\n' % (name, name))
    parts.append("</ul>\n")
    vtk = [n for n in VTK_FILES if os.path.exists(os.path.join(run, n))]
    if vtk:
        parts.append("<h2>For ParaView</h2>\n<ul>\n")
        for name in vtk:
            parts.append('<li><a href="../%s">%s</a></li>\n' % (name, name))
        parts.append("</ul>\n<p>%s</p>\n" % e(PARAVIEW))
    parts.append("</body></html>\n")
    path = os.path.join(out, "index.html")
    write_atomic(path, lambda f: f.write("".join(parts).encode("utf-8")))


def main(argv):
    """Exit status 0 written, 1 failed, 2 a file of the run cannot be read (one line on stderr
    naming it)."""
    try:
        return make_report(argv)
    except InputError as e:
        print("cylpack report: %s" % e, file=sys.stderr)
        return 2
    except OSError as e:  # a file that cannot be written: a full disk, a read-only folder
        print("cylpack report: cannot write %s: %s" % (e.filename or "the report", e.strerror or e),
              file=sys.stderr)
        return 1


def make_report(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run")
    parser.add_argument("--out", help="report folder (default RUN/report)")
    parser.add_argument("--no-render", action="store_true", help="write the scenes, skip povray")
    parser.add_argument("--note", action="append", default=[],
                        help="a line to show at the top of index.html (repeatable)")
    args = parser.parse_args(argv)
    start = time.monotonic()
    run = args.run
    out = args.out or os.path.join(run, "report")
    if not os.path.exists(os.path.join(run, "packing.csv")):
        print("report.py: %s: no packing.csv, not a run directory" % run, file=sys.stderr)
        return 1
    os.makedirs(out, exist_ok=True)
    notes = list(args.note)
    config = read_config(run)

    analysis = None
    analysis_path = os.path.join(run, "analysis.json")
    if os.path.exists(analysis_path):
        try:
            with open(analysis_path) as f:
                analysis = json.load(f)
        except (OSError, ValueError) as e:
            raise InputError("%s: %s" % (analysis_path, e)) from None
        config["weight"] = analysis["run"].get("particle_weight_N", config["weight"])
    else:
        notes.append("No analysis.json: the plots and the key numbers need `cylpack analyze`.")

    plots = []
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        plt = None
        message = ("matplotlib is missing, so there are no plots: install it with "
                   "`apt-get install python3-matplotlib` (Debian) and run `cylpack report` again")
        warn(message)
        notes.append(message)
    if plt is not None and analysis is not None:
        plots = make_plots(run, out, analysis, config, plt)
        print("plotted %d measures" % len(plots))

    povray = None if args.no_render else shutil.which("povray")
    if povray is None and not args.no_render:
        message = ("povray is missing, so the pictures of the bed are scenes (.pov) without "
                   "renders: install it with `apt-get install povray` (Debian) and run "
                   "`cylpack report` again")
        warn(message)
        notes.append(message)
    try:
        pictures = render_bed.render(run, out, config["widths"], config["weight"],
                                     povray=povray or "", log=print)
    except (FileNotFoundError, ValueError) as e:  # render_bed's readers name the file and line
        raise InputError(str(e)) from None
    seconds = time.monotonic() - start
    write_index(out, run, analysis, plots, pictures, notes, seconds)
    print("wrote %s in %.1f s" % (os.path.join(out, "index.html"), seconds))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
