"""Replaces the generated part of a docs page (between <!-- BEGIN GENERATED -->
and <!-- END GENERATED -->): shared by bench/report.py and bench/accuracy/plot.py."""

import sys

BEGIN, END = "<!-- BEGIN GENERATED -->", "<!-- END GENERATED -->"


def replace_generated(path, text):
    with open(path) as f:
        doc = f.read()
    i, j = doc.find(BEGIN), doc.find(END)
    if i < 0 or j < i:
        sys.exit(f"{path}: no {BEGIN} ... {END} section to replace")
    with open(path, "w") as f:
        f.write(doc[: i + len(BEGIN)] + "\n" + text + "\n" + doc[j:])
