#!/usr/bin/env python3
"""docs/validation.md quotes `caldem validate --full` rather than copying numbers by hand:
each quoted figure is written as `VALUE (full #N)`, where N is a row of the committed
full report. This check fails when a quoted value is not the report's caldem value of
that row, when a row does not exist, or when the page quotes nothing at all.

    validation_citations.py DOC REPORT
"""
import re
import sys


def report_rows(path):
    rows = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            # | # | scenario | figure | paper | source | tolerance | caldem | verdict | picture |
            if len(cells) >= 8 and cells[0].isdigit():
                rows[int(cells[0])] = {"scenario": cells[1], "figure": cells[2], "caldem": cells[6],
                                       "verdict": cells[7]}
    return rows


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    doc, report = sys.argv[1], sys.argv[2]
    rows = report_rows(report)
    if not rows:
        print(f"{report}: no comparison rows found")
        return 1
    text = open(doc, encoding="utf-8").read()
    # A number with an optional unit right before "(full #N)".
    cite = re.compile(r"(-?[0-9][0-9.]*(?:e[-+]?[0-9]+)?(?: ?[A-Za-zµ%/]+)?) \(full #([0-9]+)\)")
    bad, count = [], 0
    for m in cite.finditer(text):
        count += 1
        value, n = m.group(1), int(m.group(2))
        line = text.count("\n", 0, m.start()) + 1
        if n not in rows:
            bad.append(f"{doc}:{line}: cites row {n}, which {report} does not have")
        elif rows[n]["caldem"] != value:
            bad.append(f"{doc}:{line}: quotes {value!r} for row {n} ({rows[n]['scenario']}, {rows[n]['figure']}), "
                       f"the report has {rows[n]['caldem']!r}")
    if count == 0:
        bad.append(f"{doc}: quotes no row of the full report (write a figure as 'VALUE (full #N)')")
    for b in bad:
        print(b)
    if not bad:
        print(f"{doc}: {count} figures quoted, each the report's value")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
