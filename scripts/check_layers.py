#!/usr/bin/env python3
"""Fails when a file of a module under src/ includes a module above it (ARCHITECTURE.md, "Layers").

A module is a folder of src/ (its subfolders belong to it). The layers, lowest first; a module
may include its own files and those of the modules of lower layers, and no other: not a module
above it, and not another module of its own layer. A folder of src/ that no layer names fails
too, so that a new module is given its place here and in ARCHITECTURE.md.

Usage: check_layers.py [SRC_DIR] (default: the src/ beside this script). CI runs it (.ci/run).
"""
import os
import re
import sys

LAYERS = [
    ["geometry"],
    ["contact"],
    ["model", "walls"],
    ["engine"],
    ["io"],
    ["analysis", "sweep", "mesh"],
    ["cli"],
]
LAYER_OF = {module: k for k, layer in enumerate(LAYERS) for module in layer}
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"/]+)/[^"]*"')
SOURCES = (".hpp", ".cpp", ".h", ".cu", ".cuh")


def violations(src):
    """(problems, files checked): each problem a line 'path:line: text'."""
    problems = []
    checked = 0
    for module in sorted(os.listdir(src)):
        if not os.path.isdir(os.path.join(src, module)):
            continue
        if module not in LAYER_OF:
            problems.append("%s: the module %s has no layer; give it one in %s and "
                            "ARCHITECTURE.md" % (os.path.join(src, module), module,
                                                 os.path.basename(__file__)))
            continue
        for folder, _, files in os.walk(os.path.join(src, module)):
            for name in sorted(files):
                if not name.endswith(SOURCES):
                    continue
                path = os.path.join(folder, name)
                checked += 1
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        match = INCLUDE.match(line)
                        if not match:
                            continue
                        included = match.group(1)
                        if included == module or included not in LAYER_OF:
                            continue
                        if LAYER_OF[included] > LAYER_OF[module]:
                            problems.append("%s:%d: %s includes %s, a module above it: %s" % (
                                path, number, module, included, line.strip()))
                        elif LAYER_OF[included] == LAYER_OF[module]:
                            problems.append("%s:%d: %s includes %s, a module of its own "
                                            "layer: %s" % (path, number, module, included,
                                                           line.strip()))
    return problems, checked


def main(argv):
    src = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                     "..", "src")
    problems, checked = violations(os.path.normpath(src))
    if problems:
        print("check_layers: %d include(s) against the layers (%s):" % (
            len(problems), " <- ".join(" / ".join(layer) for layer in LAYERS)))
        for problem in problems:
            print("  " + problem)
        return 1
    print("check_layers: %d files, every include points down the layers" % checked)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
