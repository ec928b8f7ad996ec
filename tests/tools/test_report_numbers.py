"""tools/report.py's index.html against the analysis.json it is drawn from.

A small pour (60 cylinders of L/D 0.4, so that d_p, D, L and min(D, L) all differ; seed 3, which
leaves stacks of different sizes and counts at every δ_cr) is analysed and reported (`cylpack
report --no-render`) by the built binary, which ctest names in CYLPACK_BINARY. Then every number
the page prints is found in its place and checked: one from analysis.json must equal the JSON
value rounded to the digits printed; the few that analysis.json does not hold (the report's own
run time, what render_bed.py computes from contacts.csv, the density-profile bin that only
density_profile.csv holds) are named below, each with what it is checked against. Table cells
must match their pattern whole; in captions, once the rules have taken their numbers and figure,
section and equation references are set aside, no digit may remain. Every rule must find its
number, and a minimum count of numbers must have been matched, so that a page that prints less
than it should fails too.
"""
import csv
import hashlib
import html.parser
import json
import math
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time
import tomllib
import unittest

from debian_python import matplotlib_or_reexec

matplotlib = matplotlib_or_reexec(__file__)  # report.py draws the plots, whose captions are checked

ROOT = pathlib.Path(__file__).resolve().parents[2]
BINARY = os.environ.get("CYLPACK_BINARY") or (
    str(ROOT / "build" / "cylpack") if (ROOT / "build" / "cylpack").exists() else None)

POUR = ["pour", "--set", "particles.count=60", "--set", "particles.aspect_ratio=0.4",
        "--set", "run.seed=3", "--set", "box.width_x=0.035", "--set", "box.width_y=0.035",
        "--set", "box.height=0.3", "--set", "run.max_time=0.5",
        "--set", "output.vtk_frames=false", "--threads", "1", "--no-report"]

NUMBER = r"(-?\d+(?:\.\d+)?(?:e[-+]\d+)?)"
WORD = r"(\S+)"
# Text that holds digits without being a number of this run: references to the paper and to
# files.
REFERENCE = re.compile(r"\b(?:Figs?\.|section|eqs?\.)\s+\d+(?:\.\d+)?[a-z]?"
                       r"|[\w.-]+\.(?:pov|png|svg)")


def lookup(analysis, path):
    """analysis.json's value at a dotted path; a key may hold dots ("fraction_below_0.2_mean")."""
    value, parts = analysis, path.split(".")
    while parts:
        if isinstance(value, list):
            value, parts = value[int(parts[0])], parts[1:]
            continue
        for n in range(len(parts), 0, -1):
            if ".".join(parts[:n]) in value:
                value, parts = value[".".join(parts[:n])], parts[n:]
                break
        else:
            raise KeyError(path)
    return value


def printed_as(token, value):
    """Whether `value` rounded to the digits of `token` (fixed or exponent form) is `token`."""
    m = re.fullmatch(r"-?\d+(?:\.(\d+))?(e[-+]\d+)?", token)
    if m is None or isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    digits = len(m.group(1) or "")
    rounded = ("%.*e" if m.group(2) else "%.*f") % (digits, value)
    return float(rounded) == float(token)


def half_unit(token):
    """Half a unit in the last digit printed."""
    m = re.fullmatch(r"-?\d+(?:\.(\d+))?(?:e([-+]\d+))?", token)
    return 0.5 * 10.0 ** (int(m.group(2) or 0) - len(m.group(1) or ""))


# What a printed number is checked against. Each takes (token, checker) and returns an error
# text or None; `counts` says whether it is a number of analysis.json (for the minimum count).
class Json:
    counts = True

    def __init__(self, path):
        self.path = path

    def check(self, token, c):
        value = lookup(c.analysis, self.path)
        if printed_as(token, value):
            return None
        return "%s printed as %s, analysis.json has %r" % (self.path, token, value)


class Derived:
    """A number the page derives from analysis.json values."""
    counts = True

    def __init__(self, what, compute):
        self.what, self.compute = what, compute

    def check(self, token, c):
        value = self.compute(c.analysis)
        if printed_as(token, value):
            return None
        return "%s printed as %s, from analysis.json %r" % (self.what, token, value)


class KeyNumber:
    """A threshold printed in a label whose value is part of a key name of analysis.json."""
    counts = True

    def __init__(self, template):
        self.template = template

    def check(self, token, c):
        path = self.template % token
        try:
            lookup(c.analysis, path)
        except (KeyError, IndexError, ValueError):
            return "%s printed, but analysis.json has no %s" % (token, path)
        return None


class Text:
    """A word or path printed on the page, compared as a string."""
    counts = False

    def __init__(self, what, expected):
        self.what, self.expected = what, expected

    def check(self, token, c):
        value = self.expected(c)
        return None if token == value else "%s printed as %r, expected %r" % (
            self.what, token, value)


class Elsewhere:
    """A number analysis.json does not hold; `check` says what it is compared with instead."""
    counts = False

    def __init__(self, what, check):
        self.what, self._check = what, check

    def check(self, token, c):
        return self._check(token, c)


def chi_standard_error(a):
    """The standard error of the χ that orientation.slab.chi holds (prolate or oblate form)."""
    slab = a["orientation"]["slab"]
    forms = [f for f in ("prolate", "oblate") if slab["chi_" + f] == slab["chi"]]
    if len(forms) != 1:
        raise AssertionError("orientation.slab.chi is neither chi_prolate nor chi_oblate alone")
    return slab["chi_%s_standard_error" % forms[0]]


def uniform_step(values):
    steps = [b - a for a, b in zip(values, values[1:])]
    if not steps or max(steps) - min(steps) > 1e-9 * max(abs(s) for s in steps):
        raise AssertionError("bins of unequal width: %r" % steps)
    return steps[0]


def within_time(token, c):
    value = float(token)
    if 0.0 <= value <= c.report_seconds + half_unit(token):
        return None
    return "report time %s s, but the report ran %.2f s" % (token, c.report_seconds)


def density_bin_divisor(token, c):
    z = [float(r["z_m"]) for r in c.csv_rows("density_profile.csv")]
    divisor = c.analysis["run"]["equivalent_diameter_m"] / uniform_step(z)
    return None if printed_as(token, divisor) else (
        "density bins of d_p/%s, density_profile.csv has d_p/%r" % (token, divisor))


def contact_forces_over_weight(c):
    """|-f_n n + f_t| / mg of every contact in contacts.csv, wall contacts included (the
    force network draws them all)."""
    weight = c.analysis["run"]["particle_weight_N"]
    forces = []
    for r in c.csv_rows("contacts.csv"):
        n = [float(r[k]) for k in ("nx", "ny", "nz")]
        t = [float(r[k]) for k in ("ftx", "fty", "ftz")]
        fn = float(r["fn"])
        forces.append(math.sqrt(sum((-fn * n[k] + t[k]) ** 2 for k in range(3))) / weight)
    return sorted(forces)


def thickest_stick(token, c):
    largest = contact_forces_over_weight(c)[-1] * c.analysis["run"]["particle_weight_N"]
    bed = c.analysis["forces"]["bed"]["max_force_N"]
    if not printed_as(token, largest):
        return "thickest stick %s N, contacts.csv has %r N" % (token, largest)
    if float(token) + half_unit(token) < bed:
        return "thickest stick %s N below forces.bed.max_force_N %r" % (token, bed)
    return None


def colour_top(token, c):
    """The force colour scale's top: the |f|/mg of a contact with about 98 % of them at or
    below it."""
    forces = contact_forces_over_weight(c)
    value, h = float(token), half_unit(token)
    if not any(abs(f - value) <= h for f in forces):
        return "colour top %s: no contact has that |f|/mg" % token
    share = sum(f <= value + h for f in forces) / len(forces)
    if not 0.98 - 1.0 / len(forces) <= share <= 0.98 + 2.0 / len(forces):
        return "colour top %s: %.3f of the contacts at or below it, not 0.98" % (token, share)
    return None


def summary(c):
    with open(os.path.join(c.run, "summary.json")) as f:
        return json.load(f)


def config_digest(c):
    with open(os.path.join(c.run, "config.toml"), "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def config_seed(token, c):
    with open(os.path.join(c.run, "config.toml"), "rb") as f:
        seed = tomllib.load(f)["run"]["seed"]
    return None if token == str(seed) else "seed %s, config.toml has run.seed = %r" % (token,
                                                                                       seed)


def stacks_json(key):
    return [Json("stacks.%d.%s" % (k, key)) for k in range(3)]


# The key-number table: (label pattern, its sources, value pattern, its sources); "{}" is a
# number, "{w}" a word. Each row of the page must match one rule whole, and each rule one row.
TABLE = [
    ("particles / contacts (+ wall)", [], "{} / {} (+ {})",
     [Json("run.particle_count"), Json("run.particle_contact_count"),
      Json("run.wall_contact_count")]),
    ("L/D; D, L", [], "{}; {} m, {} m",
     [Json("run.aspect_ratio_L_over_D"), Json("run.diameter_m"), Json("run.length_m")]),
    ("slab (m)", [], "{} – {} (H_max {}), {} particles",
     [Json("packing.slab_bottom_m"), Json("packing.slab_top_m"), Json("packing.H_max_m"),
      Json("packing.particles_in_slab")]),
    ("packing density", [], "{}", [Json("packing.packing_density")]),
    ("porosity", [], "{}", [Json("packing.porosity")]),
    ("sphericity", [], "{}", [Json("sphericity.sphericity")]),
    ("V_ex/V_p (eq. 7b corrected)", [], "{}",
     [Json("excluded_volume_ratio.cylinder_7b_corrected")]),
    ("mean coordination number (standard deviation)", [], "{} ({})",
     [Json("coordination.mean"), Json("coordination.standard_deviation")]),
    ("contact scenarios face–face / face–band / face–edge / band–band / band–edge / edge–edge",
     [], " / ".join(["{}"] * 6),
     [Json("scenarios." + k) for k in ("face-face", "face-band", "face-edge", "band-band",
                                       "band-edge", "edge-edge")]),
    ("RDF highest peak", [], "g = {} at r = {} min(D,L)",
     [Json("rdf.peak_g"), Json("rdf.peak_r_over_min_dl")]),
    ("χ slab / bottom layer ({w} form)",
     # "both" (L/D = 1) reports the prolate form, and says so.
     [Text("χ form", lambda c: c.analysis["orientation"]["slab"]["chi_form"].replace(
         "both", "prolate"))], "{} ± {} / {}",
     [Json("orientation.slab.chi"), Derived("standard error of orientation.slab.chi",
                                            chi_standard_error),
      Json("orientation.bottom_layer.chi")]),
    ("mean |θ_z| slab", [], "{}°", [Json("orientation.slab.mean_absolute_theta_z_deg")]),
    ("stacks at δ_cr = {}, {}, {} R", stacks_json("delta_cr_over_R"),
     ", ".join(["{} (largest {})"] * 3),
     [s for k in range(3) for s in (Json("stacks.%d.stack_count" % k),
                                    Json("stacks.%d.largest_stack" % k))]),
    ("⟨f⟩ (slab), max f", [], "{} N, {} N",
     [Json("forces.mean_force_N"), Json("forces.max_force_N")]),
    ("⟨f⟩ / mg", [], "{}",
     [Derived("forces.mean_force_N / run.particle_weight_N",
              lambda a: a["forces"]["mean_force_N"] / a["run"]["particle_weight_N"])]),
    ("fraction f > {}⟨f⟩ / f < {}⟨f⟩",
     [KeyNumber("forces.fraction_above_%s_mean"), KeyNumber("forces.fraction_below_%s_mean")],
     "{} / {}", [Json("forces.fraction_above_2_mean"), Json("forces.fraction_below_0.2_mean")]),
    ("analysis time", [], "{} s, {} threads",
     [Json("timing.analysis_s"), Json("timing.threads")]),
]

# Captions, by figure (the name of its .svg or .pov): (pattern, sources) found in the caption;
# literal digits in a pattern are text (formulae, the colour scale's fixed ends).
PICTURES = {
    "bed_side": [("0° (horizontal)", []), ("90° (vertical)", [])],
    "bed_below": [("0° (horizontal)", []), ("90° (vertical)", [])],
    # render_bed.py counts these from particle_measures.csv; analysis.json has them too.
    "stacks_side": [("Stacks at δ_cr = {} R seen from the side: the {} particles in {} stacks",
                     [Json("stacks.1.delta_cr_over_R"), Json("stacks.1.particles_in_stacks"),
                      Json("stacks.1.stack_count")])],
    "force_network_side": [
        ("(thickest {} N)", [Elsewhere("largest |f| of contacts.csv", thickest_stick)]),
        ("mg = {} N", [Json("run.particle_weight_N")]),
        ("0 ≥ {} |f| / mg (colour clipped at the 98th percentile)",
         [Elsewhere("98th percentile of |f|/mg over contacts.csv", colour_top)])],
}
FORCE_PDF = [("of the {} inter-particle contacts in the slab", [Json("forces.contact_count")]),
             ("{} of them above {}⟨f⟩, {} below {}⟨f⟩",
              [Json("forces.fraction_above_2_mean"), KeyNumber("forces.fraction_above_%s_mean"),
               Json("forces.fraction_below_0.2_mean"), KeyNumber("forces.fraction_below_%s_mean")])]


def rdf_bin_over_dp(a):
    return (a["rdf"]["bin_width_over_min_dl"] * a["rdf"]["length_unit_m"]
            / a["run"]["equivalent_diameter_m"])


def theta_bin(key):
    return Derived("orientation.slab.%s step" % key,
                   lambda a: uniform_step(a["orientation"]["slab"][key]))


PLOTS = {
    "density_profile": [("bins of d_p/{}",
                         [Elsewhere("density_profile.csv bin", density_bin_divisor)])],
    "rdf": [("g → 1 far away", []),
            ("bin {} d_p", [Derived("rdf.bin_width_over_min_dl x length_unit_m / d_p",
                                    rdf_bin_over_dp)])],
    "rdf_local": [("g → 1 far away", [])],
    "theta_z_hist": [("({}° bins", [theta_bin("theta_z_bin_low_deg")])],
    "abs_theta_z_hist": [("({}° bins", [theta_bin("abs_theta_z_bin_low_deg")])],
    "coordination": [("of the {} particles with centres in the slab",
                      [Json("coordination.particle_count")])],
    "scenario_fractions": [("Fractions of the {} particle-particle contacts",
                            [Json("scenarios.total_contacts")])],
    "stack_sizes": [("(axial distance < (L_i+L_j)/2,", []),
                    ("{}, {}, {} stacks at δ_cr = {}, {}, {} R",
                     stacks_json("stack_count") + stacks_json("delta_cr_over_R"))],
    "force_pdf_linear": FORCE_PDF,
    "force_pdf_log": FORCE_PDF,
    "force_profile": [],
    "excluded_volume": [],
    "porosity_sphericity": [],
}


def pattern_regex(pattern):
    parts = re.split(r"(\{w?\})", pattern)
    return "".join(NUMBER if p == "{}" else WORD if p == "{w}" else re.escape(p) for p in parts)


class Page(html.parser.HTMLParser):
    """index.html as text units: each <title>, <h1>, <h2>, <p>, <td>, <figcaption> and <li>
    with all the text inside it (whitespace collapsed), the figure it is in and, for cells, the
    row. <style> is skipped."""
    UNITS = {"title", "h1", "h2", "p", "td", "figcaption", "li"}
    BLOCKS = {"div", "p", "figure", "figcaption", "table", "tr", "td", "br", "li", "ul"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.units, self.rows, self.figures = [], [], []
        self._unit = None
        self._figure = None
        self._row = None
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "style":
            self._in_style = True
        elif tag == "figure":
            self._figure = {"links": [], "units": []}
            self.figures.append(self._figure)
        elif tag == "tr":
            self._row = []
            self.rows.append(self._row)
        if self._figure is not None:
            for key in ("href", "src"):
                if attrs.get(key):
                    self._figure["links"].append(attrs[key])
        if tag in self.UNITS and self._unit is None:
            self._unit = {"tag": tag, "text": [], "figure": self._figure}
        elif tag in self.BLOCKS and self._unit is not None:
            self._unit["text"].append(" ")

    def handle_endtag(self, tag):
        if tag == "style":
            self._in_style = False
        elif self._unit is not None and tag == self._unit["tag"]:
            self._unit["text"] = " ".join("".join(self._unit["text"]).split())
            self.units.append(self._unit)
            if self._figure is not None:
                self._figure["units"].append(self._unit)
            if tag == "td" and self._row is not None:
                self._row.append(self._unit["text"])
            self._unit = None
        elif tag in self.BLOCKS and self._unit is not None:
            self._unit["text"].append(" ")
        elif tag == "figure":
            self._figure = None
        elif tag == "tr":
            self._row = None

    def handle_data(self, data):
        if self._unit is not None and not self._in_style:
            self._unit["text"].append(data)


def figure_name(figure):
    for link in figure["links"]:
        if link.endswith((".svg", ".pov")):
            return link.rsplit(".", 1)[0]
    return None


class Checker:
    def __init__(self, run, analysis, report_seconds):
        self.run, self.analysis, self.report_seconds = run, analysis, report_seconds
        self.errors, self.matched, self.elsewhere = [], [], []
        self._csv = {}

    def csv_rows(self, name):
        if name not in self._csv:
            with open(os.path.join(self.run, name), newline="") as f:
                self._csv[name] = list(csv.DictReader(f))
        return self._csv[name]

    def take(self, where, tokens, sources):
        for token, source in zip(tokens, sources, strict=True):
            error = source.check(token, self)
            if error:
                self.errors.append("%s: %s" % (where, error))
            elif source.counts:
                self.matched.append((where, token))
            elif isinstance(source, Elsewhere):
                self.elsewhere.append((where, token, source.what))

    def whole(self, where, text, pattern, sources):
        m = re.fullmatch(pattern_regex(pattern), text)
        if m is None:
            self.errors.append("%s: %r is not of the form %r" % (where, text, pattern))
            return False
        self.take(where, m.groups(), sources)
        return True

    def caption(self, where, text, rules):
        """Each rule found once; then no digit left outside references."""
        rest = text
        for pattern, sources in rules:
            found = list(re.finditer(pattern_regex(pattern), rest))
            if len(found) != 1:
                self.errors.append("%s: %r found %d times in %r" % (where, pattern, len(found),
                                                                    text))
                continue
            self.take(where, found[0].groups(), sources)
            rest = rest[:found[0].start()] + " · " + rest[found[0].end():]
        self.leftover(where, rest)

    def leftover(self, where, text):
        rest = REFERENCE.sub(" ", text)
        if re.search(r"\d", rest):
            self.errors.append("%s: a number no rule accounts for in %r" % (where, rest))


@unittest.skipUnless(BINARY, "CYLPACK_BINARY not set and no build/cylpack (ctest sets it)")
class ReportNumbers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.run_dir = os.path.join(cls.tmp.name, "run")
        pour = subprocess.run([BINARY, *POUR, "--out", cls.run_dir], capture_output=True,
                              text=True)
        if pour.returncode != 0:
            raise AssertionError("pour failed: " + pour.stdout + pour.stderr)
        start = time.monotonic()
        report = subprocess.run([BINARY, "report", cls.run_dir, "--no-render"],
                                capture_output=True, text=True)
        cls.report_seconds = time.monotonic() - start
        if report.returncode != 0:
            raise AssertionError("report failed: " + report.stdout + report.stderr)
        with open(os.path.join(cls.run_dir, "analysis.json")) as f:
            cls.analysis = json.load(f)
        cls.page = Page()
        with open(os.path.join(cls.run_dir, "report", "index.html")) as f:
            cls.page.feed(f.read())
        cls.page.close()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def checker(self):
        return Checker(self.run_dir, self.analysis, self.report_seconds)

    def assert_clean(self, c):
        self.assertEqual(c.errors, [], "\n" + "\n".join(c.errors))

    def test_key_numbers_table(self):
        c = self.checker()
        rows = [r for r in self.page.rows if r]
        self.assertEqual(len(rows), len(TABLE), rows)
        used = set()
        for label, value in rows:
            rule = [k for k, (pattern, *_rest) in enumerate(TABLE)
                    if re.fullmatch(pattern_regex(pattern), label)]
            if len(rule) != 1:
                c.errors.append("row %r: %d rules" % (label, len(rule)))
                continue
            label_pattern, label_sources, value_pattern, value_sources = TABLE[rule[0]]
            used.add(rule[0])
            c.whole("label %r" % label, label, label_pattern, label_sources)
            c.whole("row %r" % label, value, value_pattern, value_sources)
        self.assertEqual(used, set(range(len(TABLE))))
        self.assert_clean(c)
        self.assertGreaterEqual(len(c.matched), 45, c.matched)

    def figures_named(self, names):
        found = {}
        for figure in self.page.figures:
            name = figure_name(figure)
            if name in names:
                self.assertNotIn(name, found, "two figures named " + name)
                found[name] = figure
        self.assertEqual(set(found), set(names))
        return found

    def check_figures(self, rules):
        c = self.checker()
        for name, figure in self.figures_named(rules).items():
            captions = [u for u in figure["units"] if u["tag"] == "figcaption"]
            self.assertEqual(len(captions), 1, name)
            c.caption(name, captions[0]["text"], rules[name])
            for unit in figure["units"]:
                if unit["tag"] != "figcaption":
                    c.leftover(name, unit["text"])
        self.assert_clean(c)
        return c

    def test_picture_captions(self):
        c = self.check_figures(PICTURES)
        self.assertGreaterEqual(len(c.matched), 4, c.matched)
        self.assertEqual(len(c.elsewhere), 2, c.elsewhere)

    @unittest.skipIf(matplotlib is None, "matplotlib is not installed: no plots to check")
    def test_plot_captions(self):
        c = self.check_figures(PLOTS)
        self.assertGreaterEqual(len(c.matched), 20, c.matched)
        self.assertEqual(len(c.elsewhere), 1, c.elsewhere)

    def test_the_rest_of_the_page(self):
        c = self.checker()
        figure_units = {id(u) for f in self.page.figures for u in f["units"]}
        run = os.path.abspath(self.run_dir)
        titles = 0
        for unit in self.page.units:
            if id(unit) in figure_units or unit["tag"] == "td":
                continue
            text = unit["text"]
            if unit["tag"] == "title":
                titles += c.whole("title", text, "cylpack report: {w}",
                                  [Text("run name", lambda c: os.path.basename(run))])
            elif text.startswith("Run directory:"):
                c.whole("header", text, "Run directory: {w}. Made by cylpack report in {} s.",
                        [Text("run directory", lambda c: run),
                         Elsewhere("the report's own run time", within_time)])
            elif text.startswith("Poured by"):
                c.whole("provenance", text,
                        "Poured by cylpack {w}, source revision {w} (summary.json); seed {}.",
                        [Text("cylpack version", lambda c: summary(c)["cylpack_version"]),
                         Text("source revision", lambda c: summary(c)["source_revision"]),
                         Elsewhere("the seed of config.toml", config_seed)])
            elif text.startswith("Config:"):
                c.whole("config", text, "Config: config.toml, SHA-256 {w}.",
                        [Text("SHA-256 of config.toml", config_digest)])
            elif text.startswith("In ParaView:"):
                # Its only digits are the recipe's.
                for words in ("3D Glyphs", "scale factor 1", "90° about x"):
                    text = text.replace(words, "")
                c.leftover("ParaView", text)
            elif unit["tag"] == "li":
                # The data files, named as they are on disk.
                if not os.path.isfile(os.path.join(run, text)):
                    c.errors.append("data list names %r, not a file of the run" % text)
            else:
                c.leftover(unit["tag"], text)
        self.assertEqual(titles, 1)
        self.assert_clean(c)
        self.assertEqual(sorted(e[2] for e in c.elsewhere),
                         ["the report's own run time", "the seed of config.toml"])

    def test_a_wrong_number_is_caught(self):
        """The comparison itself: one digit off in the last place printed fails."""
        self.assertTrue(printed_as("0.5887", 0.58872))
        self.assertFalse(printed_as("0.5887", 0.58864))
        self.assertFalse(printed_as("0.5888", 0.58872))
        self.assertTrue(printed_as("1.5e-05", 1.46e-5))
        self.assertFalse(printed_as("1.5e-05", 1.56e-5))
        self.assertTrue(printed_as("60", 60))
        self.assertFalse(printed_as("60", 61))
        c = self.checker()
        analysis = json.loads(json.dumps(self.analysis))
        analysis["packing"]["packing_density"] += 1e-3
        c.analysis = analysis
        row = next(r for r in self.page.rows if r and r[0] == "packing density")
        c.whole("row", row[1], "{}", [Json("packing.packing_density")])
        self.assertEqual(len(c.errors), 1)


if __name__ == "__main__":
    unittest.main()
