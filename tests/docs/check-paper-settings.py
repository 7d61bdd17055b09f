#!/usr/bin/python3
"""The paper's tracker is written down in several places: the core's
LSPF_PAPER_SETTINGS (src/lspf.h), PAPER_SETTINGS of tools/eval/paper.py
(the benchmarks' and the evaluation's) and the gst-launch lines of
docs/element.md and of the element's documentation.  Fails when they
disagree.

Usage: check-paper-settings.py SOURCE_ROOT
"""
import os
import re
import sys


def main():
    root = sys.argv[1]
    with open(os.path.join(root, "src", "lspf.h")) as f:
        header = f.read()
    m = re.search(r"#define LSPF_PAPER_SETTINGS((?:\s*\"[^\"]*\"\s*\\?)+)",
                  header)
    if not m:
        print("LSPF_PAPER_SETTINGS not found in src/lspf.h")
        return 1
    c = "".join(re.findall(r"\"([^\"]*)\"", m.group(1))).split()
    sys.path.insert(0, os.path.join(root, "tools"))
    from eval import paper
    py = paper.PAPER_SETTINGS.split()
    with open(os.path.join(root, "docs", "element.md")) as f:
        doc = f.read()
    lines = [ln for ln in doc.splitlines()
             if ln.startswith("gst-launch-1.0") and "grid-cols=1" in ln]
    ok = True
    if py != c:
        print("tools/eval/paper.py: PAPER_SETTINGS %r != "
              "LSPF_PAPER_SETTINGS %r" % (py, c))
        ok = False
    if not lines or not all(w in lines[0].split() for w in c):
        print("docs/element.md's gst-launch line for the paper's tracker "
              "lacks some of %r: %r" % (c, lines[:1]))
        ok = False
    # The element's own documentation gives the line as an example.
    with open(os.path.join(root, "gst", "gstlspftracker.c")) as f:
        src = f.read()
    joined = re.sub(r"\\\n \*\s*", " ", src)
    examples = [ln for ln in joined.splitlines()
                if "gst-launch-1.0" in ln and "grid-cols=1" in ln]
    if not examples or not all(w in examples[0].split() for w in c):
        print("gst/gstlspftracker.c's example of the paper's tracker lacks "
              "some of %r: %r" % (c, examples[:1]))
        ok = False
    if ok:
        print("the paper's settings agree: %s" % " ".join(c))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
