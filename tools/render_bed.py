#!/usr/bin/env python3
"""Pictures of a cylpack bed with POV-Ray (paper Figs. 3, 12, 13): real cylinders, no display.

Reads RUN/particle_measures.csv (written by `cylpack analyze`; centres, unit axes, R, L,
theta_z, stack membership) and RUN/contacts.csv, writes one POV-Ray scene (.pov) per picture into
the report folder and renders it to PNG when `povray` is on the PATH. Standard library only, so
the scenes are written even where matplotlib is missing.

Coordinates: cylpack is right-handed with z up; POV-Ray is left-handed with y up. A scene point
(x, y, z) of the run is written as <x, z, y>, which swaps handedness and so shows the bed
unmirrored: seen from the side (looking along +y) x runs to the right and z up; seen from below
(looking along +z) x runs to the right and y downwards.

Picture size: at most 800 x 600 pixels (the longer side of the bed fills it), no radiosity,
anti-aliasing 0.3; a 10,000-particle bed renders in seconds per picture (README "Report").
Where matplotlib is there, a coloured picture gets its colour bar (range and unit) in a strip
under the render, in the same PNG, so that the picture used alone still has its scale.
"""

import csv
import math
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import contacts_csv  # noqa: E402  (beside this file)

# Colour maps as stops sampled from matplotlib's viridis and inferno (so the HTML legend, drawn
# as a CSS gradient from the same stops, matches the pictures without matplotlib).
VIRIDIS = ["#440154", "#472d7b", "#3b528b", "#2c728e", "#21918c", "#28ae80", "#5ec962",
           "#addc30", "#fde725"]
INFERNO = ["#000004", "#1b0c41", "#4a0c6b", "#781c6d", "#a52c60", "#cf4446", "#ed6925",
           "#fb9b06", "#f7d13d", "#fcffa4"]
# tab20 without its greys: distinct colours for stacks, cycled by stack index.
STACK_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                 "#bcbd22", "#17becf", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5",
                 "#c49c94", "#f7b6d2", "#dbdb8d", "#9edae5"]

MAX_WIDTH, MAX_HEIGHT = 800, 600


def hex_rgb(colour):
    return tuple(int(colour[k:k + 2], 16) / 255.0 for k in (1, 3, 5))


def linear(colour):
    """sRGB (as the hex stops and the HTML legend are) to the linear light POV-Ray's
    assumed_gamma 1.0 works in, so that the rendered colours match the legend."""
    return tuple(c ** 2.2 for c in colour)


def colour_at(stops, t):
    """Linear interpolation in a list of hex stops, t in [0, 1] (clipped)."""
    t = min(max(t, 0.0), 1.0) * (len(stops) - 1)
    k = min(int(t), len(stops) - 2)
    a, b = hex_rgb(stops[k]), hex_rgb(stops[k + 1])
    u = t - k
    return tuple(a[c] + u * (b[c] - a[c]) for c in range(3))


def axis_of(qw, qx, qy, qz):
    """World axis of a cylinder: its orientation quaternion applied to body z (DESIGN.md)."""
    n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    qw, qx, qy, qz = qw / n, qx / n, qy / n, qz / n
    return (2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx), 1 - 2 * (qx * qx + qy * qy))


def checked_rows(path):
    """(row, "path:line") of the CSV file at path, each row with as many fields as the header and
    every field a number; raises ValueError naming the file and line."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = []
        for r in reader:
            where = "%s:%d" % (path, reader.line_num)
            contacts_csv.check_fields(r, reader.fieldnames, where)
            for k, v in r.items():
                try:
                    float(v)
                except ValueError:
                    raise ValueError("%s: %s = %r is not a number" % (where, k, v)) from None
            rows.append((r, where))
    return rows


def read_particles(run):
    """Particles by id from particle_measures.csv; from packing.csv alone (no stacks) when the
    analysis could not be made, so that the bed pictures need no analysis."""
    measures = os.path.join(run, "particle_measures.csv")
    if not os.path.exists(measures):
        particles = []
        for r, where in checked_rows(os.path.join(run, "packing.csv")):
            a = axis_of(*(float(r[k]) for k in ("qw", "qx", "qy", "qz")))
            particles.append({"id": int(r["id"]), "x_m": float(r["x"]), "y_m": float(r["y"]),
                              "z_m": float(r["z"]), "ax": a[0], "ay": a[1], "az": a[2],
                              "R_m": float(r["R"]), "L_m": float(r["L"]),
                              "theta_z_deg": math.degrees(math.asin(max(-1.0, min(1.0, a[2])))),
                              "stacks": {}})
        particles.sort(key=lambda p: p["id"])
        return particles
    particles = []
    for r, where in checked_rows(measures):
        p = {k: float(r[k]) for k in ("x_m", "y_m", "z_m", "ax", "ay", "az", "R_m", "L_m",
                                       "theta_z_deg")}
        p["id"] = int(r["id"])
        p["stacks"] = {k[len("stack_"):]: int(v) for k, v in r.items() if k.startswith("stack_")}
        particles.append(p)
    particles.sort(key=lambda p: p["id"])
    return particles


def read_contacts(run):
    """contacts.csv of either form as contacts_csv.contact_row gives it (j an int, -1 a wall)."""
    return contacts_csv.read_contacts(os.path.join(run, "contacts.csv"))


def total_force(c):
    """|-f_n n + f_t| (N), as analysis/forces.hpp total_contact_force."""
    fn = float(c["fn"])
    n = [float(c[k]) for k in ("nx", "ny", "nz")]
    ft = [float(c[k]) for k in ("ftx", "fty", "ftz")]
    return math.sqrt(sum((-fn * n[k] + ft[k]) ** 2 for k in range(3)))


def pov_vector(x, y, z):
    return "<%.6g, %.6g, %.6g>" % (x, z, y)  # run (x, y, z) -> POV <x, z, y>


def pov_cylinder(p, colour, radius_scale=1.0):
    half = 0.5 * p["L_m"]
    a = (p["ax"], p["ay"], p["az"])
    c = (p["x_m"], p["y_m"], p["z_m"])
    start = pov_vector(*(c[k] - half * a[k] for k in range(3)))
    end = pov_vector(*(c[k] + half * a[k] for k in range(3)))
    return "cylinder { %s, %s, %.6g pigment { rgb <%.4f, %.4f, %.4f> } }\n" % (
        start, end, p["R_m"] * radius_scale, *linear(colour))


def pov_stick(start, end, radius, colour):
    if math.dist(start, end) < 1e-12:
        return ""
    return "cylinder { %s, %s, %.6g pigment { rgb <%.4f, %.4f, %.4f> } }\n" % (
        pov_vector(*start), pov_vector(*end), radius, *linear(colour))


def image_size(width, height):
    """Pixels for a view of width x height (m): the longer side fills 800 x 600."""
    scale = min(MAX_WIDTH / width, MAX_HEIGHT / height)
    return max(16, int(round(width * scale))), max(16, int(round(height * scale)))


def scene_header(view, frame):
    """Camera, lights and finish for 'side' (looking along +y) or 'below' (along +z)."""
    (x0, x1), (v0, v1) = frame
    w, h = x1 - x0, v1 - v0
    cx, cv = 0.5 * (x0 + x1), 0.5 * (v0 + v1)
    if view == "side":  # v = z; camera in front (y < 0), POV direction +z
        camera = ("camera { orthographic location <%.6g, %.6g, -10> direction <0, 0, 1> "
                  "right <%.6g, 0, 0> up <0, %.6g, 0> }\n" % (cx, cv, w, h))
        lights = ("light_source { <%.6g, %.6g, -20> rgb 0.75 parallel point_at <%.6g, %.6g, 0> }\n"
                  "light_source { <%.6g, %.6g, -20> rgb 0.45 parallel point_at <%.6g, %.6g, 0> }\n"
                  % (cx - 8, cv + 14, cx, cv, cx + 10, cv + 4, cx, cv))
    else:  # v = y; camera under the floor, POV direction +y, image up = -y of the run
        camera = ("camera { orthographic location <%.6g, -10, %.6g> direction <0, 1, 0> "
                  "right <%.6g, 0, 0> up <0, 0, %.6g> }\n" % (cx, cv, w, -h))
        lights = ("light_source { <%.6g, -20, %.6g> rgb 0.75 parallel point_at <%.6g, 0, %.6g> }\n"
                  "light_source { <%.6g, -20, %.6g> rgb 0.45 parallel point_at <%.6g, 0, %.6g> }\n"
                  % (cx - 8, cv - 14, cx, cv, cx + 10, cv + 4, cx, cv))
    return ("// cylpack report scene; render: povray +I<this file> +W%d +H%d +A0.3 -D\n"
            "#version 3.7;\n"
            "global_settings { assumed_gamma 1.0 }\n"
            "background { rgb <1, 1, 1> }\n"
            "#default { finish { ambient 0.28 diffuse 0.75 specular 0.15 roughness 0.05 } }\n"
            % image_size(w, h)) + camera + lights


def bed_frames(particles, widths):
    """Side frame (x, z) and below frame (x, y) around the bed, with a margin of one d_p."""
    reach = max(max(p["R_m"], 0.5 * p["L_m"]) for p in particles)
    top = max(p["z_m"] + reach for p in particles)
    margin = reach
    xs = (min(0.0, min(p["x_m"] for p in particles)) - margin,
          max(widths[0], max(p["x_m"] for p in particles)) + margin)
    ys = (min(0.0, min(p["y_m"] for p in particles)) - margin,
          max(widths[1], max(p["y_m"] for p in particles)) + margin)
    return {"side": (xs, (-0.5 * margin, top + 0.5 * margin)), "below": (xs, ys)}


def minimum_image(d, width):
    return d - width * round(d / width) if width > 0 else d


def picture_specs(particles, contacts, widths, weight):
    """(name, view, body, caption, legend) of each picture; body is the scene's objects."""
    specs = []
    angle_colours = [colour_at(VIRIDIS, abs(p["theta_z_deg"]) / 90.0) for p in particles]
    body = "".join(pov_cylinder(p, c) for p, c in zip(particles, angle_colours))
    legend = {"stops": VIRIDIS, "low": "0° (horizontal)", "high": "90° (vertical)",
              "label": "|θ_z|, angle of the axis to the horizontal plane",
              "range": (0.0, 90.0), "unit": "|θ_z| (degrees), angle of the axis to the "
              "horizontal plane", "extend": "neither"}
    specs.append(("bed_side", "side", body,
                  "The bed from the side (looking along +y), each cylinder coloured by the angle "
                  "of its axis to the horizontal plane (Fig. 3).", legend))
    specs.append(("bed_below", "below", body,
                  "The bed from below (looking up through the floor; x to the right, y "
                  "downwards), coloured as above (Fig. 3).", legend))

    keys = list(particles[0]["stacks"].keys()) if particles else []
    key = "0.1" if "0.1" in keys else (keys[len(keys) // 2] if keys else None)
    if key is not None:
        members = [p for p in particles if p["stacks"][key] >= 0]
        body = "".join(pov_cylinder(p, hex_rgb(STACK_COLOURS[p["stacks"][key] % len(STACK_COLOURS)]))
                       for p in members)
        stack_count = len({p["stacks"][key] for p in members})
        specs.append(("stacks_side", "side", body,
                      "Stacks at δ_cr = %s R seen from the side: the %d particles in %d stacks, "
                      "each stack in one colour; particles in no stack are left out (Fig. 12)."
                      % (key, len(members), stack_count), None))

    # Force network (Fig. 13): a stick from centre to centre (minimum image across the periodic
    # sides) per inter-particle contact, and from the centre to the contact point for the floor.
    forces = []
    for c in contacts:
        i = int(c["i"])
        f = total_force(c)
        pi = particles[i]
        start = (pi["x_m"], pi["y_m"], pi["z_m"])
        if c["partner"] == "wall":
            end = (float(c["px"]), float(c["py"]), float(c["pz"]))
        else:
            pj = particles[c["j"]]
            d = (minimum_image(pj["x_m"] - start[0], widths[0]),
                 minimum_image(pj["y_m"] - start[1], widths[1]), pj["z_m"] - start[2])
            end = tuple(start[k] + d[k] for k in range(3))
        forces.append((f, start, end))
    if forces:
        f_max = max(f for f, _, _ in forces) or 1.0
        ranked = sorted(f for f, _, _ in forces)
        colour_top = ranked[min(len(ranked) - 1, int(0.98 * len(ranked)))] / weight
        colour_top = colour_top if colour_top > 0 else 1.0
        r_ref = 0.35 * min(p["R_m"] for p in particles)
        body = "".join(pov_stick(s, e, max(0.04, f / f_max) * r_ref,
                                 colour_at(INFERNO[:-1], (f / weight) / colour_top))
                       for f, s, e in sorted(forces))
        specs.append(("force_network_side", "side", body,
                      "Force network seen from the side: one stick per contact (centre to centre; "
                      "to the contact point for the floor), thickness proportional to |f| "
                      "(thickest %.3g N), colour |f|/mg with mg = %.4g N (Fig. 13)."
                      % (f_max, weight),
                      {"stops": INFERNO[:-1], "low": "0", "high": "≥ %.3g" % colour_top,
                       "label": "|f| / mg (colour clipped at the 98th percentile)",
                       "range": (0.0, colour_top), "extend": "max",
                       "unit": "|f| / mg, mg = %.4g N (clipped at the 98th percentile)"
                               % weight}))
    return specs


COLOUR_BAR_PX = 90  # the strip under a render that holds its colour bar
MIN_WIDTH_PX = 480  # narrower renders are centred on a strip this wide, so the label fits


def add_colour_bar(png_path, legend):
    """Puts the colour bar of `legend` (its stops over its numeric range, with its unit) under
    the render in png_path, in the same file, so that the picture used alone has its scale.
    Needs matplotlib; returns False, leaving the render as it is, without it."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.cm import ScalarMappable
        from matplotlib.colors import LinearSegmentedColormap, Normalize
    except ImportError:
        return False
    image = plt.imread(png_path)
    h, w = image.shape[:2]
    width, height = max(w, MIN_WIDTH_PX), h + COLOUR_BAR_PX
    dpi = 100
    fig = plt.figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    ax = fig.add_axes([0.5 * (width - w) / width, COLOUR_BAR_PX / height, w / width, h / height])
    ax.imshow(image, interpolation="none")
    ax.set_axis_off()
    bar = fig.add_axes([0.12, 52.0 / height, 0.76, 14.0 / height])
    colours = LinearSegmentedColormap.from_list("legend", legend["stops"])
    scale = fig.colorbar(ScalarMappable(Normalize(*legend["range"]), colours), cax=bar,
                         orientation="horizontal", extend=legend.get("extend", "neither"))
    scale.set_label(legend.get("unit", legend["label"]), fontsize=8)
    scale.ax.tick_params(labelsize=8)
    tmp = png_path + ".tmp.png"
    fig.savefig(tmp, dpi=dpi, facecolor="white")
    plt.close(fig)
    os.replace(tmp, png_path)
    return True


def render(run, out, widths, weight, povray=None, log=print):
    """Writes the scenes and renders them; returns a list of picture dicts for the index:
    name, png (or None), pov, caption, legend, seconds, note."""
    particles = read_particles(run)
    contacts = read_contacts(run)
    frames = bed_frames(particles, widths)
    povray = povray if povray is not None else shutil.which("povray")
    pictures = []
    for name, view, body, caption, legend in picture_specs(particles, contacts, widths, weight):
        frame = frames[view]
        pov = name + ".pov"
        # Through a .tmp and a rename, so that a full disk leaves no partial scene (report.py's
        # write_atomic, which imports this file).
        path = os.path.join(out, pov)
        try:
            with open(path + ".tmp", "w") as f:
                f.write(scene_header(view, frame))
                f.write(body)
            os.replace(path + ".tmp", path)
        except OSError as e:  # an error at close names no file: name the one it was
            if os.path.exists(path + ".tmp"):
                os.remove(path + ".tmp")
            raise OSError(e.errno, e.strerror, path + ".tmp") from None
        picture = {"name": name, "png": None, "pov": pov, "caption": caption, "legend": legend,
                   "seconds": 0.0, "note": None}
        if not body:
            picture["note"] = ("no particle is in a stack" if name.startswith("stacks")
                               else "nothing to draw")
        elif povray:
            w, h = image_size(frame[0][1] - frame[0][0], frame[1][1] - frame[1][0])
            png = name + ".png"
            # POV-Ray writes the picture as it renders: into a temporary name in the same folder,
            # renamed once it is whole (with its colour bar), so that an interrupted or failed
            # render leaves no partial PNG under the final name. It keeps a name ending in .png.
            rendering = name + ".tmp.png"
            start = time.monotonic()
            # Relative names and the report folder as working directory: POV-Ray's default file
            # I/O security allows writing there.
            try:
                result = subprocess.run([povray, "+I" + pov, "+O" + rendering, "+W%d" % w,
                                         "+H%d" % h, "+FN", "+A0.3", "-D", "-V", "-GR", "-GS"],
                                        cwd=out, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                        text=True)
                picture["seconds"] = time.monotonic() - start
                made = os.path.join(out, rendering)
                rendered = (result.returncode == 0 and os.path.exists(made)
                            and os.path.getsize(made) > 0)
                if rendered:
                    barred = bool(legend) and add_colour_bar(made, legend)
                    os.replace(made, os.path.join(out, png))
            finally:
                if os.path.exists(os.path.join(out, rendering)):
                    os.remove(os.path.join(out, rendering))
            if rendered:
                picture["png"] = png
                log("rendered %s (%d x %d) in %.1f s" % (png, w, h, picture["seconds"]))
                if barred:
                    log("added the colour bar to %s" % png)
            else:
                tail = (result.stderr or result.stdout).strip().splitlines()[-5:]
                picture["note"] = "povray failed: " + " / ".join(tail)
                log("warning: povray failed on %s: %s" % (pov, " / ".join(tail)))
        pictures.append(picture)
    return pictures
