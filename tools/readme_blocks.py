"""README's generated blocks: the text between <!-- NAME:begin --> and
<!-- NAME:end -->, rewritten by the tool that makes it, or checked against
what it makes (a test), so that none can go stale. budgets.py,
eval/evaluate.py, eval/sea_grid.py and status.py write theirs through it."""
import os
import sys

README = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "README.md")


def markers(name):
    return f"<!-- {name}:begin -->", f"<!-- {name}:end -->"


def block(doc, name):
    begin, end = markers(name)
    if begin not in doc or end not in doc:
        raise SystemExit(f"README has no {begin} ... {end}")
    return doc[doc.index(begin) + len(begin):doc.index(end)]


def replace(doc, name, text):
    """`doc` with block `name` holding `text` (a missing block: unchanged)."""
    begin, end = markers(name)
    if begin not in doc or end not in doc:
        return doc
    return doc[:doc.index(begin) + len(begin)] + "\n" + text + doc[doc.index(end):]


def write_or_check(name, text, check, tool, fix, readme=README):
    """Puts `text` in block `name`, or with `check` says whether it is there
    already (`fix`: the command that rewrites it). 0: written or current;
    1: stale (check); 2: no such block."""
    begin, end = markers(name)
    doc = open(readme).read()
    if begin not in doc or end not in doc:
        print(f"{tool}: README has no {begin} ... {end}", file=sys.stderr)
        return 2
    new = replace(doc, name, text)
    if check:
        if new != doc:
            print(f"FAIL: README's {name} block is not what a fresh run gives: run {fix}", file=sys.stderr)
            return 1
        print(f"ok: README's {name} block is current")
        return 0
    if new != doc:
        with open(readme, "w") as f:
            f.write(new)
        print(f"README.md: the {name} block updated", file=sys.stderr)
    return 0
