#!/usr/bin/env python3
"""Mutation fuzzer of caldem's inputs.

Makes variants of the example scenarios (resources/scenarios/*.yaml) and of
the fuzz seeds beside this file (particle and bond CSVs, a LAMMPS data file):
deleted lines, duplicated keys, swapped values, extreme and non-finite
numbers, wrong and nested units, deep nesting, huge, binary and special files,
non-UTF-8 bytes, hostile names. Each variant goes through `caldem check` and,
when its base is small enough, a short `caldem run`, under a time limit and a
memory limit, and is classed:

  crash       a signal, an abort, a sanitizer report
  hang        over the time limit and not stopped by SIGTERM within the grace
  unlocated   an error (exit 1) without a FILE:LINE:COLUMN: location, line >= 1
  false-claim check said ok and run refused before stepping; a stop that says
              "(outputs of the last state were written)" without them; a run
              that exits 0 without its outputs or without stepping; a run
              stopped by SIGTERM without the outputs of its last state
  left-files  a run refused (exit 1) that left files in its output folder

The corpus is fixed by --seed and --count, so a failure is reproduced by the
same command; --keep keeps the failing variants' folders. Exit code 1 when any
variant is in one of the classes (0 with --report-only).
"""

import argparse
import concurrent.futures
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SEEDS = os.path.join(HERE, "seeds")
AUX_FILES = ["bed.csv", "bed_bonds.csv", "bed.data"]
LOCATION = re.compile(r"(?m)(?:^|: )([^\s:][^:\n]*):(\d+):(\d+): ")
CLASSES = ["crash", "hang", "unlocated", "false-claim", "left-files"]

EXTREME_NUMBERS = [
    "0", "-0", "-1", "1e308", "-1e308", "1e-308", "4.9e-324", "1e23", "1e300", "1e302", "nan", "inf", "-inf",
    ".nan", ".inf", "-.inf", "2147483648", "-2147483649", "4294967296", "4294967297", "9223372036854775808",
    "99999999999", "1e19", "0x10", "1_000", "1e", "--1", "+", "1.5.5", "3e38",
]
UNITS_WRONG = ["kg", "s", "K", "Pa", "m", "N/m3", "J/(kg K)", "bar", "rpm", "%", "furlong", "um^2", "1/s"]
UNIT_EXPONENTS = ["m^-2147483648", "m^2147483647", "m^99999999999", "um^-99", "(um)^-2147483648",
                  "m^", "m^+", "m^-", "m*", "*m", "/", "m//s", "()", "(((m", "m)))"]
HOSTILE_NAMES = ["../../escaped", "/tmp/caldem-fuzz-absolute", "a/b", ".", "..", "", "'\\x00'", "x" * 300,
                 "\xff\xfe bad", "name\twith\ttabs", "~", "[a, b]", "{a: 1}", "-rf", "nul\\0l"]
TYPE_CONFUSION = ["{a: 1}", "[1, 2]", "[]", "{}", "~", "\"\"", "!!binary AAAA", "*undefined_alias", "&anchor 1",
                  "[[1, [2, [3]]]]", "? a", "|\n  block", "true", "yes", "0.5 0.5"]


def fresh_dir(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)


# Lines longer than this are left out of the key and value patterns: their lazy groups backtrack
# quadratically, and a nested-unit mutation makes lines of 10^5 characters.
LONG_LINE = 4096


def scalar_lines(lines):
    """Indices of lines holding `key: value` with a scalar value."""
    out = []
    for k, line in enumerate(lines):
        if len(line) > LONG_LINE:
            continue
        m = re.match(r"^(\s*-?\s*)([A-Za-z_][\w]*):\s+([^\s{\[#][^#]*?)\s*(#.*)?$", line)
        if m:
            out.append(k)
    return out


def key_lines(lines):
    return [k for k, line in enumerate(lines) if len(line) <= LONG_LINE and re.match(r"^\s*-?\s*[A-Za-z_]\w*:", line)]


def replace_value(line, value):
    if len(line) > LONG_LINE:
        return line
    m = re.match(r"^(\s*-?\s*[A-Za-z_]\w*:\s+)([^#]*?)(\s*#.*)?$", line)
    if not m:
        return line
    return m.group(1) + value + (m.group(3) or "")


def number_spans(line):
    return [m.span() for m in re.finditer(r"(?<![\w.])[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?(?![\w.])", line)]


class Variant:
    def __init__(self, index, base, runnable):
        self.index = index
        self.base = base
        self.runnable = runnable
        self.steps = []  # what was done, for the report
        self.scenario_path = None  # when the scenario is a special file instead of scenario.yaml


def mutate_text(rng, lines, v, files):
    """One mutation of the scenario text (a list of lines) or of an aux file."""
    kind = rng.choice(["delete", "duplicate", "swap", "number", "number", "unit", "unit_nest", "deep", "type",
                       "nonscalar_key", "name", "binary", "utf8", "truncate", "aux", "aux", "path", "crlf_bom",
                       "dup_section", "indent"])
    keys = key_lines(lines)
    scalars = scalar_lines(lines)
    if kind == "delete" and lines:
        k = rng.randrange(len(lines))
        v.steps.append(f"delete line {k + 1}: {lines[k].strip()[:60]}")
        del lines[k]
    elif kind == "duplicate" and keys:
        k = rng.choice(keys)
        dup = lines[k]
        if k in scalars and rng.random() < 0.7:
            dup = replace_value(dup, rng.choice(EXTREME_NUMBERS + ["7"]))
        # The copy right after the original: the same map, a duplicated key.
        lines.insert(k + 1, dup)
        v.steps.append(f"duplicate key at line {k + 1}: {dup.strip()[:60]}")
    elif kind == "dup_section":
        top = [k for k, line in enumerate(lines) if re.match(r"^[a-z_]+:", line)]
        if top:
            k = rng.choice(top)
            end = k + 1
            while end < len(lines) and (lines[end].startswith(" ") or not lines[end].strip()):
                end += 1
            lines.extend(lines[k:end])
            v.steps.append(f"duplicate section {lines[k].strip()[:40]}")
    elif kind == "swap" and len(scalars) >= 2:
        a, b = rng.sample(scalars, 2)
        va = re.match(r"^\s*-?\s*\w+:\s+([^#]*?)\s*(#.*)?$", lines[a]).group(1)
        vb = re.match(r"^\s*-?\s*\w+:\s+([^#]*?)\s*(#.*)?$", lines[b]).group(1)
        lines[a], lines[b] = replace_value(lines[a], vb), replace_value(lines[b], va)
        v.steps.append(f"swap values of lines {a + 1} and {b + 1}")
    elif kind == "number":
        cands = [k for k, line in enumerate(lines) if number_spans(line) and not line.lstrip().startswith("#")]
        if cands:
            k = rng.choice(cands)
            s, e = rng.choice(number_spans(lines[k]))
            new = rng.choice(EXTREME_NUMBERS)
            lines[k] = lines[k][:s] + new + lines[k][e:]
            v.steps.append(f"number at line {k + 1} -> {new}: {lines[k].strip()[:70]}")
    elif kind == "unit":
        cands = [k for k, line in enumerate(lines) if re.search(r"\d\s+[A-Za-z%µ]", line) and not line.lstrip().startswith("#")]
        if cands:
            k = rng.choice(cands)
            new = rng.choice(UNITS_WRONG + UNIT_EXPONENTS)
            lines[k] = re.sub(r"(\d)\s+[A-Za-z%µ][\w/^().*%µ -]*?(?=[,\]}]|\s*$|\s*#)", lambda m: m.group(1) + " " + new,
                              lines[k], count=1)
            v.steps.append(f"unit at line {k + 1} -> {new[:30]}")
    elif kind == "unit_nest":
        cands = [k for k, line in enumerate(lines) if re.search(r"\d\s+[A-Za-z%µ]", line) and not line.lstrip().startswith("#")]
        if cands:
            k = rng.choice(cands)
            depth = rng.choice([2, 50, 600, 60000])
            new = "(" * depth + "um" + ")" * depth
            if rng.random() < 0.3:
                new = "(" * depth + "um"  # unbalanced
            lines[k] = re.sub(r"(\d)\s+[A-Za-z%µ][\w/^().*%µ]*", lambda m: m.group(1) + " " + new, lines[k], count=1)
            v.steps.append(f"unit at line {k + 1} nested {depth} deep")
    elif kind == "deep":
        depth = rng.choice([100, 1500, 5000, 100000])
        style = rng.choice(["flow_seq", "flow_map", "block"])
        if style == "flow_seq":
            value = "[" * depth + "1" + "]" * depth
        elif style == "flow_map":
            value = "{a: " * depth + "1" + "}" * depth
        else:
            depth = min(depth, 3000)
            value = "\n" + "".join("  " * (d + 1) + "a:\n" for d in range(depth)) + "  " * (depth + 1) + "b: 1"
        target = rng.choice(keys) if keys and rng.random() < 0.5 else None
        if target is not None and style != "block":
            lines[target] = re.sub(r":.*$", ": " + value, lines[target], count=1)
            v.steps.append(f"value of line {target + 1} nested {depth} deep ({style})")
        else:
            lines.append("deep:" + (value if style == "block" else " " + value))
            v.steps.append(f"a key nested {depth} deep ({style})")
    elif kind == "type" and keys:
        k = rng.choice(keys)
        new = rng.choice(TYPE_CONFUSION)
        lines[k] = re.sub(r":(\s.*)?$", ": " + new, lines[k], count=1)
        v.steps.append(f"value at line {k + 1} -> {new[:30]}")
    elif kind == "nonscalar_key":
        new = rng.choice(["? [a, b]\n: 1", "? {a: 1}\n: 2", "{[x]: 1}", "[1, 2]: 3"])
        at = rng.randrange(len(lines) + 1)
        # at the top level or inside a flow map of a line
        if rng.random() < 0.5:
            lines.insert(at if at < len(lines) and not lines[at].startswith(" ") else len(lines), new)
        else:
            ms = [k for k, line in enumerate(lines) if "{" in line and ":" in line.split("{", 1)[1]]
            if ms:
                k = rng.choice(ms)
                lines[k] = lines[k].replace("{", "{[k1, k2]: 1, ", 1)
            else:
                lines.append(new)
        v.steps.append(f"a non-scalar key {new!r}")
    elif kind == "name":
        name = rng.choice(HOSTILE_NAMES + ["BIG"])
        if name == "BIG":
            name = "n" * rng.choice([5_000_000, 70_000])
        named = [k for k, line in enumerate(lines) if line.startswith("name:")]
        text = json.dumps(name) if rng.random() < 0.5 and "\xff" not in name else name
        if named:
            lines[named[0]] = "name: " + text
        else:
            lines.insert(1, "name: " + text)
        v.steps.append(f"name -> {name[:40]!r} ({len(name)} chars)")
    elif kind == "binary" and lines:
        k = rng.randrange(len(lines))
        junk = bytes(rng.randrange(256) for _ in range(rng.choice([1, 8, 64]))).decode("ascii", "surrogateescape")
        pos = rng.randrange(len(lines[k]) + 1)
        lines[k] = lines[k][:pos] + junk + lines[k][pos:]
        v.steps.append(f"{len(junk)} random bytes into line {k + 1}")
    elif kind == "utf8" and scalars:
        k = rng.choice(scalars)
        bad = rng.choice([b"\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\xf8\x88\x80\x80\x80"]).decode("ascii", "surrogateescape")
        lines[k] = lines[k] + bad if rng.random() < 0.5 else lines[k].replace(":", bad + ":", 1)
        v.steps.append(f"invalid UTF-8 at line {k + 1}")
    elif kind == "truncate" and lines:
        text = "\n".join(lines)
        cut = rng.randrange(len(text) + 1)
        lines[:] = text[:cut].split("\n")
        v.steps.append(f"truncated at byte {cut}")
    elif kind == "crlf_bom":
        choice = rng.choice(["crlf", "bom", "tabs", "nul"])
        if choice == "crlf":
            lines[:] = [line + "\r" for line in lines]
        elif choice == "bom":
            lines[0] = "\ufeff" + lines[0] if lines else "\ufeff"
        elif choice == "tabs" and keys:
            k = rng.choice(keys)
            lines[k] = lines[k].replace("  ", "\t", 1)
        elif choice == "nul" and lines:
            k = rng.randrange(len(lines))
            lines[k] = lines[k] + "\x00"
        v.steps.append(choice)
    elif kind == "indent" and keys:
        k = rng.choice(keys)
        lines[k] = (" " * rng.choice([1, 3, 7])) + lines[k]
        v.steps.append(f"indent line {k + 1}")
    elif kind == "aux":
        mutate_aux(rng, v, files)
    elif kind == "path":
        mutate_path(rng, lines, v)


def mutate_aux(rng, v, files):
    present = [f for f in AUX_FILES if f in files]
    if not present:
        return
    name = rng.choice(present)
    rows = files[name].split("\n")
    data_rows = [k for k, r in enumerate(rows) if r and r[0].isdigit()]
    kind = rng.choice(["number", "number", "delete", "empty", "header", "self_bond", "far_bond", "big_id", "far",
                       "dup_rows", "junk", "no_newline", "box"])
    if kind == "number" and data_rows:
        k = rng.choice(data_rows)
        spans = number_spans(rows[k])
        if spans:
            s, e = rng.choice(spans)
            new = rng.choice(EXTREME_NUMBERS)
            rows[k] = rows[k][:s] + new + rows[k][e:]
            v.steps.append(f"{name} line {k + 1} number -> {new}")
    elif kind == "delete" and rows:
        k = rng.randrange(len(rows))
        v.steps.append(f"{name} delete line {k + 1}")
        del rows[k]
    elif kind == "empty":
        rows = [] if rng.random() < 0.5 else ["# only a comment"]
        v.steps.append(f"{name} empty")
    elif kind == "header" and rows:
        hk = next((k for k, r in enumerate(rows) if r and not r[0].isdigit() and not r.startswith("#")), 0)
        rows[hk] = rng.choice(["x,y", "a,b,c", "", "x,y,z,diameter,x", "id_a,id_b", ",,,,"])
        v.steps.append(f"{name} header -> {rows[hk]!r}")
    elif kind == "self_bond" and name == "bed_bonds.csv":
        rows.append("5,5,2e-06")
        v.steps.append("bond joins a particle to itself")
    elif kind == "far_bond" and name == "bed_bonds.csv":
        files["bed.csv"] = files.get("bed.csv", "") + "6000,5,5,10,grain\n"
        rows.append("0,32,2e-06")
        v.steps.append("bond to a particle 150 boxes away")
    elif kind == "big_id" and name == "bed_bonds.csv":
        rows.append(rng.choice(["4294967296,1,2e-06", "4294967297,1,2e-06", "1e300,2,2e-06", "-1,2,2e-06",
                                "0.5,2,2e-06", "32,33,2e-06"]))
        v.steps.append(f"bond row {rows[-1]}")
    elif kind == "far" and name == "bed.csv":
        rows.append(rng.choice(["5,5,1e23,10,grain", "1e302,5,5,10,grain", "5,5,5,1e300,grain", "-1e308,5,5,10,grain",
                                "5,5,-1e23,10,grain", "5,5,5,1e-300,grain"]))
        v.steps.append(f"bed.csv row {rows[-1]}")
    elif kind == "far" and name == "bed.data":
        rows.append(rng.choice(["33 1 1e-05 2200 1e-05 1e-05 1e17", "33 1 1e300 2200 1e-05 1e-05 1e-05"]))
        rows = [r.replace("32 atoms", "33 atoms") for r in rows]
        v.steps.append(f"bed.data row {rows[-1]}")
    elif kind == "box" and name == "bed.data":
        rows = [r.replace("0 4e-05 ylo yhi", rng.choice(["6e-05 0 ylo yhi", "0 0 ylo yhi", "0 1e308 ylo yhi",
                                                         "-1e308 1e308 ylo yhi"])) for r in rows]
        v.steps.append("bed.data box bounds changed")
    elif kind == "dup_rows" and data_rows:
        k = rng.choice(data_rows)
        rows.insert(k, rows[k])
        v.steps.append(f"{name} duplicated row {k + 1}")
    elif kind == "junk" and rows:
        k = rng.randrange(len(rows))
        rows[k] = rows[k] + bytes(rng.randrange(256) for _ in range(16)).decode("ascii", "surrogateescape")
        v.steps.append(f"{name} junk bytes at line {k + 1}")
    elif kind == "no_newline":
        rows = [",".join(rows)]
        v.steps.append(f"{name} as one line")
    files[name] = "\n".join(rows)


SPECIAL = ["/dev/zero", "/dev/null", "/dev/urandom", "DIR", "FIFO", "HUGE", "MISSING", "SELF", "/proc/self/mem",
           "LONGLINE"]


def mutate_path(rng, lines, v):
    """Points a file key (particles.csv, bonds.csv, lammps_data) at a special file."""
    cands = [k for k, line in enumerate(lines) if re.match(r"^\s*(csv|lammps_data):", line)]
    if not cands:
        return
    k = rng.choice(cands)
    target = rng.choice(SPECIAL)
    lines[k] = replace_value(lines[k], target)
    v.steps.append(f"line {k + 1} names {target}")


def make_special_files(d):
    os.makedirs(os.path.join(d, "DIR"), exist_ok=True)
    fifo = os.path.join(d, "FIFO")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    with open(os.path.join(d, "HUGE"), "wb") as f:  # sparse: 3 GB of zeros that take no disk
        f.truncate(3 << 30)
    with open(os.path.join(d, "LONGLINE"), "w") as f:
        f.write("x,y,z,diameter\n" + "1," * 4_000_000 + "\n")
    if not os.path.exists(os.path.join(d, "SELF")):
        os.symlink("SELF", os.path.join(d, "SELF"))


def fixed_cases():
    """Hand-made hostile inputs of issue 39, run before the random ones."""
    c = []
    c.append(("bonded.yaml", "collector at 1e23 um", [("sub", "z: 0 um, facing: up", "z: 1e23 um, facing: up")]))
    c.append(("bonded.yaml", "CSV diameter 1e300", [("aux", "bed.csv", "5,5,5.2,10,grain", "5,5,5.2,1e300,grain")]))
    c.append(("default.yaml", "unit nested 60000 deep", [("sub", "height: 120 um", "height: 120 " + "(" * 60000 + "um" + ")" * 60000)]))
    c.append(("default.yaml", "skin 1 km", [("sub", "skin: 2 um", "skin: 1 km")]))
    c.append(("default.yaml", "count 1e9", [("sub", "count: 1800", "count: 1000000000")]))
    c.append(("bonded.yaml", "CSV is /dev/zero", [("sub", "csv: bed.csv", "csv: /dev/zero")]))
    c.append(("lammps.yaml", "LAMMPS file is /dev/zero", [("sub", "lammps_data: bed.data", "lammps_data: /dev/zero")]))
    c.append(("bonded.yaml", "positions 1e308", [("aux", "bed.csv", "5,5,5.2,10,grain", "1e308,5,5.2,10,grain")]))
    c.append(("default.yaml", "unit exponent -2^31", [("sub", "height: 120 um", "height: 120 m^-2147483648")]))
    c.append(("gimenez2018_c1.yaml", "thickness 1e23 um", [("sub", "thickness: 76.50 um", "thickness: 1e23 um")]))
    c.append(("default.yaml", "box 1e308 m", [("sub", "box: {x: 160 um, y: 160 um}", "box: {x: 1e308 m, y: 1e308 m}")]))
    c.append(("bonded.yaml", "bond id 2^32", [("aux", "bed_bonds.csv", "0,1,2e-06", "4294967296,1,2e-06")]))
    c.append(("default.yaml", "format version 2^32+1", [("sub", "caldem: 1", "caldem: 4294967297")]))
    c.append(("list.yaml", "5 MB name", [("sub", "name: fuzz-list", "name: " + "n" * 5_000_000)]))
    c.append(("bonded.yaml", "bond too stiff", [("sub", "normal_stiffness: 1e13 N/m3", "normal_stiffness: 1e19 N/m3")]))
    c.append(("bonded.yaml", "bond over 100 cells", [("aux", "bed.csv", "5,5,5.2,10,grain", "5,405000,5.2,10,grain")]))
    c.append(("bonded.yaml", "self-bond", [("aux", "bed_bonds.csv", "0,1,2e-06", "1,1,2e-06")]))
    c.append(("list.yaml", "empty particle list", [("cut", "    - {x: 5 um", 4)]))
    c.append(("list.yaml", "duplicate run key", [("sub", "run: {steps: 40}", "run: {steps: 40}\nrun: {steps: 7}")]))
    c.append(("list.yaml", "positions 1e302 m", [("sub", "{x: 5 um, y: 5 um, z: 5 um", "{x: 1e302 m, y: 5 um, z: 5 um")]))
    c.append(("list.yaml", "modulus 1e308 MPa", [("sub", "youngs_modulus: 1 GPa", "youngs_modulus: 1e308 MPa")]))
    c.append(("list.yaml", "run time 1e300 s", [("sub", "run: {steps: 40}", "run: {time: 1e300 s}")]))
    c.append(("lammps.yaml", "LAMMPS ylo > yhi", [("aux", "bed.data", "0 4e-05 ylo yhi", "6e-05 0 ylo yhi")]))
    c.append(("bonded.yaml", "two walls named alike", [("sub", "name: plate", "name: collector")]))
    c.append(("bonded.yaml", "particle CSV /dev/null", [("sub", "csv: bed.csv", "csv: /dev/null")]))
    c.append(("bonded.yaml", "particle CSV a folder", [("sub", "csv: bed.csv", "csv: DIR")]))
    c.append(("bonded.yaml", "particle CSV empty", [("aux", "bed.csv", None, "")]))
    c.append(("list.yaml", "non-scalar key", [("sub", "run: {steps: 40}", "run: {steps: 40}\n? [a, b]\n: 1")]))
    c.append(("list.yaml", "non-UTF-8 name", [("sub", "name: fuzz-list", "name: fuzz-\udcff\udcfe")]))
    c.append(("list.yaml", "name ../../x", [("sub", "name: fuzz-list", "name: ../../escaped-by-name")]))
    c.append(("list.yaml", "absolute name", [("sub", "name: fuzz-list", "name: /tmp/caldem-fuzz-absolute-name")]))
    c.append(("bonded.yaml", "particle CSV a FIFO", [("sub", "csv: bed.csv", "csv: FIFO")]))
    c.append(("bonded.yaml", "bond CSV 3 GB sparse", [("sub", "csv: bed_bonds.csv", "csv: HUGE")]))
    c.append(("list.yaml", "steps 1e12", [("sub", "run: {steps: 40}", "run: {steps: 1000000000000}")]))
    return c


def apply_fixed(text, files, edits):
    for e in edits:
        if e[0] == "sub":
            if e[1] not in text:
                raise SystemExit(f"fuzz: fixed case text not found: {e[1]!r}")
            text = text.replace(e[1], e[2], 1)
        elif e[0] == "aux":
            _, name, old, new = e
            files[name] = new if old is None else files[name].replace(old, new, 1)
        elif e[0] == "cut":
            _, start, n = e
            lines = text.split("\n")
            k = next(i for i, line in enumerate(lines) if line.startswith(start))
            del lines[k:k + n]
            lines[k - 1] = lines[k - 1] + " []"
            text = "\n".join(lines)
    return text


def set_short_run(text, steps):
    """A short run of a runnable base: run.steps, output.every, no saved-state folder growth."""
    lines = text.split("\n")
    out, skip = [], False
    for line in lines:
        if skip and (line.startswith(" ") or not line.strip()):
            continue
        skip = False
        if re.match(r"^run:", line):
            out.append(f"run: {{steps: {steps}}}")
            skip = not line.rstrip().endswith("}")
            continue
        out.append(line)
    return "\n".join(out)


def make_corpus(args, bases):
    rng = random.Random(args.seed)
    variants = []
    for base_name, label, edits in fixed_cases():
        if len(variants) >= args.count:
            break
        base = bases[base_name]
        v = Variant(len(variants), base_name, base["runnable"])
        v.steps.append("fixed: " + label)
        files = dict(base["files"])
        text = apply_fixed(base["text"], files, edits)
        if base["runnable"] and not any(e[0] == "sub" and "run:" in e[2] for e in edits):
            text = set_short_run(text, args.steps)
        v.text, v.files = text, files
        variants.append(v)
    names = sorted(bases)
    runnable = [n for n in names if bases[n]["runnable"]]
    while len(variants) < args.count:
        i = len(variants)
        if rng.random() < 0.04:
            v = Variant(i, "special", False)
            v.scenario_path = rng.choice(SPECIAL)
            v.steps.append(f"scenario file is {v.scenario_path}")
            v.text, v.files = "", {}
            variants.append(v)
            continue
        name = rng.choice(runnable) if rng.random() < 0.7 else rng.choice(names)
        base = bases[name]
        v = Variant(i, name, base["runnable"])
        files = dict(base["files"])
        text = set_short_run(base["text"], args.steps) if base["runnable"] else base["text"]
        lines = text.split("\n")
        for _ in range(rng.choice([1, 1, 2, 3])):
            mutate_text(rng, lines, v, files)
        v.text, v.files = "\n".join(lines), files
        variants.append(v)
    return variants


def limits(memory_mb):
    def set_limits():
        os.setsid()
        if memory_mb:
            resource.setrlimit(resource.RLIMIT_AS, (memory_mb << 20, memory_mb << 20))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        resource.setrlimit(resource.RLIMIT_FSIZE, (2 << 30, 2 << 30))
    return set_limits


def execute(cmd, cwd, timeout, grace, memory_mb, env):
    """Runs cmd; at the time limit sends SIGTERM and waits `grace` s. Returns (rc, out, err, timed_out, hung)."""
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                         preexec_fn=limits(memory_mb), env=env)
    timed_out = hung = False
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(p.pid, signal.SIGTERM)
        try:
            out, err = p.communicate(timeout=grace)
        except subprocess.TimeoutExpired:
            hung = True
            os.killpg(p.pid, signal.SIGKILL)
            out, err = p.communicate()
    return p.returncode, out.decode("utf-8", "replace"), err.decode("utf-8", "replace"), timed_out, hung


def crashed(rc, err):
    return rc < 0 or rc >= 128 and rc not in (130, 143) or "Sanitizer" in err or "runtime error:" in err


def located(err):
    return any(int(m.group(2)) >= 1 for m in LOCATION.finditer(err))


def files_in(path):
    out = []
    for root, _, names in os.walk(path):
        out += [os.path.relpath(os.path.join(root, n), path) for n in names]
    return out


def outputs_written(out_dir):
    return all(os.path.isfile(os.path.join(out_dir, f)) for f in ("summary.json", "particles_final.csv", "timeseries.csv"))


def run_variant(v, args, work):
    d = os.path.join(work, f"v{v.index:04d}")
    fresh_dir(d)
    for name, content in v.files.items():
        with open(os.path.join(d, name), "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(content)
    make_special_links(d, work)
    if v.scenario_path:
        scenario = v.scenario_path if v.scenario_path.startswith("/") else os.path.join(work, "special", v.scenario_path)
    else:
        scenario = os.path.join(d, "scenario.yaml")
        with open(scenario, "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(v.text)
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="PASSIVE")
    found = []
    notes = []
    t = args.time_factor
    rc, out, err, timed_out, hung = execute([args.caldem, "check", scenario], d, 20 * t, 10 * t, args.memory_mb, env)
    check_ok = rc == 0
    if hung or timed_out:
        found.append(("hang", f"check: over {20 * t} s"))
    elif crashed(rc, err):
        found.append(("crash", f"check: exit {rc}: {last_lines(err)}"))
    elif rc != 0 and not located(err):
        found.append(("unlocated", f"check: {last_lines(err)}"))
    notes.append(f"check exit {rc}")
    if v.runnable or v.scenario_path:
        out_dir = os.path.join(d, "out")
        rc, out, err, timed_out, hung = execute([args.caldem, "run", scenario, "--out", out_dir, "--threads", "1"], d,
                                                60 * t, 20 * t, args.memory_mb, env)
        notes.append(f"run exit {rc}")
        claim = "(outputs of the last state were written)" in err
        if hung:
            found.append(("hang", f"run: over {60 * t} s and not stopped by SIGTERM"))
        elif timed_out and not (rc == 143 and outputs_written(out_dir)):
            found.append(("hang", f"run: over {60 * t} s, SIGTERM gave exit {rc} without the outputs"))
        elif timed_out:  # a long run stopped at the time limit, its outputs written: what SIGTERM promises
            notes.append("stopped by SIGTERM at the time limit")
        elif crashed(rc, err):
            found.append(("crash", f"run: exit {rc}: {last_lines(err)}"))
        elif rc == 1:
            if not located(err):
                found.append(("unlocated", f"run: {last_lines(err)}"))
            if check_ok:
                found.append(("false-claim", f"check said ok, run refused: {last_lines(err)}"))
            left = files_in(out_dir) if os.path.isdir(out_dir) else []
            if left:
                found.append(("left-files", f"run refused but left {left[:4]}"))
        elif rc == 3:
            if claim and not outputs_written(out_dir):
                found.append(("false-claim", f"run said its outputs were written: {last_lines(err)}"))
            if check_ok and not outputs_written(out_dir):
                found.append(("false-claim", f"check said ok, run stopped before stepping: {last_lines(err)}"))
        elif rc == 0:
            if not outputs_written(out_dir):
                found.append(("false-claim", "run exit 0 without its outputs"))
            else:
                try:
                    with open(os.path.join(out_dir, "summary.json"), encoding="utf-8", errors="replace") as f:
                        steps = json.load(f).get("steps", 0)
                except ValueError:
                    steps = -1
                if steps <= 0:
                    found.append(("false-claim", f"run exit 0 after {steps} steps"))
        elif rc != 2:
            found.append(("crash", f"run: exit {rc}: {last_lines(err)}"))
        for escaped in ("/tmp/caldem-fuzz-absolute", "/tmp/caldem-fuzz-absolute-name"):
            if os.path.exists(escaped):
                found.append(("false-claim", f"wrote outside its output folder: {escaped}"))
                shutil.rmtree(escaped, ignore_errors=True)
        for root in (d, os.path.dirname(d), os.path.dirname(os.path.dirname(d))):
            esc = os.path.join(root, "escaped-by-name")
            if os.path.exists(esc):
                found.append(("false-claim", f"wrote outside its output folder: {esc}"))
                shutil.rmtree(esc, ignore_errors=True)
        # A run without --out writes into caldem-out/<name> of its folder; none of ours does.
    keep = bool(found) and args.keep
    if not keep:
        shutil.rmtree(d, ignore_errors=True)
    return v, found, notes


def make_special_links(d, work):
    for name in ("DIR", "FIFO", "HUGE", "LONGLINE", "SELF"):
        target = os.path.join(work, "special", name)
        link = os.path.join(d, name)
        if not os.path.lexists(link):
            os.symlink(target, link)


def last_lines(text, n=2):
    lines = [line for line in text.strip().split("\n") if line.strip()]
    return " | ".join(line[:200] for line in lines[-n:])


def load_bases(args):
    bases = {}
    for folder, runnable_default in ((args.scenarios, None), (SEEDS, True)):
        for name in sorted(os.listdir(folder)):
            if not name.endswith(".yaml"):
                continue
            with open(os.path.join(folder, name), encoding="utf-8") as f:
                text = f.read()
            files = {}
            for aux in AUX_FILES:
                p = os.path.join(folder, aux)
                if aux in text and os.path.exists(p):
                    with open(p, encoding="utf-8") as f:
                        files[aux] = f.read()
            # A recipe (electrode:) is generated before a run: seconds to minutes, too slow here.
            runnable = runnable_default if runnable_default is not None else "\nelectrode:" not in text
            bases[name] = {"text": text, "files": files, "runnable": runnable}
    return bases


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--caldem", required=True, help="the caldem program")
    ap.add_argument("--scenarios", required=True, help="folder of example scenarios")
    ap.add_argument("--work", required=True, help="scratch folder (emptied)")
    ap.add_argument("--seed", type=int, default=39)
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--steps", type=int, default=30, help="steps of the short runs")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--memory-mb", type=int, default=4096, help="address-space limit (0: none, for sanitizers)")
    ap.add_argument("--time-factor", type=float, default=1.0, help="scales the time limits (sanitizer builds)")
    ap.add_argument("--keep", action="store_true", help="keep the folders of failing variants")
    ap.add_argument("--report-only", action="store_true", help="exit 0 whatever is found")
    ap.add_argument("--only", type=int, nargs="*", help="run only these variant numbers")
    args = ap.parse_args()
    args.caldem = os.path.abspath(args.caldem)
    work = os.path.abspath(args.work)
    fresh_dir(work)
    make_special_files(os.path.join(work, "special"))
    bases = load_bases(args)
    variants = make_corpus(args, bases)
    if args.only:
        variants = [v for v in variants if v.index in args.only]
    start = time.time()
    counts = {c: 0 for c in CLASSES}
    failing = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for v, found, notes in pool.map(lambda x: run_variant(x, args, work), variants):
            for c in {f[0] for f in found}:
                counts[c] += 1
            if found:
                failing.append((v, found, notes))
    failing.sort(key=lambda f: f[0].index)
    for v, found, notes in failing:
        print(f"variant {v.index} ({v.base}; {'; '.join(v.steps)}) [{', '.join(notes)}]")
        for c, why in found:
            print(f"  {c}: {why}")
    shutil.rmtree(os.path.join(work, "special"), ignore_errors=True)
    print(f"fuzz: {len(variants)} variants (seed {args.seed}) in {time.time() - start:.0f} s: " +
          ", ".join(f"{counts[c]} {c}" for c in CLASSES))
    bad = sum(counts.values())
    print(f"{len(variants) - len(failing)} passed, {len(failing)} failed")
    return 0 if args.report_only or not bad else 1


if __name__ == "__main__":
    sys.exit(main())
