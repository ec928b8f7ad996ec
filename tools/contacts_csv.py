"""The rows of a run directory's contacts.csv, in either of its two forms, for the tools/ scripts.

The current form (DESIGN.md, "A run directory holds") has a numeric `j` in every row: a particle
id, or -1 for a wall, with `partner` = `particle` or `wall` and, in a wall row, the column `wall`
naming the wall (`floor`, ...). The older form wrote `j` = `wall` and had neither column; its only
wall was the floor. contact_row() turns a row of either form into the current one with `j` an int,
so that a script reads `partner` and `j` and never the spelling of the file.
"""
import csv
import re

WALL_J = -1
WALL_NAME = re.compile(r"floor|x0|x1|y0|y1|tube|mesh:[0-9]+")


NUMERIC = ("overlap", "nx", "ny", "nz", "px", "py", "pz", "fn", "ftx", "fty", "ftz")


def check_fields(row, fieldnames, where):
    """Raises ValueError, naming `where`, when a csv.DictReader row has fewer or more fields than
    the header (a file cut short or damaged)."""
    if None in row or None in row.values():
        fields = len(fieldnames) - list(row.values()).count(None) + len(row.get(None) or [])
        raise ValueError("%s: %d fields where the header has %d: the file is damaged or cut short"
                         % (where, fields, len(fieldnames)))


def contact_row(row, where="contacts.csv"):
    """A csv.DictReader row of contacts.csv as the current form: a new dict with `j` an int (-1
    for a wall), `partner` 'particle' or 'wall', and `wall` the wall's name ('' for a particle).
    The other fields are kept as text. Raises ValueError, naming `where`, when j, partner and wall
    disagree."""
    out = dict(row)
    j_text = (row.get("j") or "").strip()
    if j_text == "wall":  # the older form
        j = WALL_J
    else:
        try:
            j = int(j_text)
        except ValueError:
            raise ValueError("%s: j = %r is neither a particle id nor -1 (a wall) nor 'wall'"
                             % (where, j_text)) from None
        if j < WALL_J:
            raise ValueError("%s: j = %d is no particle id" % (where, j))
    is_wall = j == WALL_J
    partner = (row.get("partner") or "").strip()
    if partner and partner != ("wall" if is_wall else "particle"):
        raise ValueError("%s: partner = %r but j = %r is %s" % (
            where, partner, j_text, "a wall" if is_wall else "a particle"))
    wall = (row.get("wall") or "").strip()
    if is_wall:
        if "wall" not in row:  # the older form's one wall
            wall = "floor"
        elif not WALL_NAME.fullmatch(wall):
            raise ValueError("%s: wall = %r names no wall" % (where, wall))
    elif wall:
        raise ValueError("%s: wall = %r in a particle-particle row" % (where, wall))
    out["j"] = j
    out["partner"] = "wall" if is_wall else "particle"
    out["wall"] = wall
    return out


def contact_rows(lines, name="contacts.csv"):
    """Every row of a contacts.csv text (an open file or any iterable of lines) as contact_row
    gives it; a row's problem names the file and line."""
    reader = csv.DictReader(lines)
    rows = []
    for r in reader:
        where = "%s:%d" % (name, reader.line_num)
        check_fields(r, reader.fieldnames, where)
        for k in NUMERIC:
            if k in r:
                try:
                    float(r[k])
                except ValueError:
                    raise ValueError("%s: %s = %r is not a number" % (where, k, r[k])) from None
        rows.append(contact_row(r, where))
    return rows


def read_contacts(path):
    """The rows of the contacts.csv at path, as contact_rows gives them."""
    with open(path, newline="") as f:
        return contact_rows(f, str(path))
