"""README's generated blocks: the text between <!-- NAME:begin --> and
<!-- NAME:end -->, rewritten by the tool that makes it, or checked against
what it makes (a test), so that none can go stale."""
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


def write_or_check(name, text, check, tool, readme=README):
    """Puts `text` in block `name`, or with `check` says whether it is there
    already. 0: written or current; 1: stale (check); 2: no such block."""
    begin, end = markers(name)
    doc = open(readme).read()
    if begin not in doc or end not in doc:
        print(f"{tool}: README has no {begin} ... {end}", file=sys.stderr)
        return 2
    new = doc[:doc.index(begin) + len(begin)] + "\n" + text + doc[doc.index(end):]
    if check:
        if new != doc:
            print(f"{tool}: README's {name} block is not what {tool} gives: run it", file=sys.stderr)
            return 1
        print(f"{tool}: README's {name} block is current")
        return 0
    with open(readme, "w") as f:
        f.write(new)
    return 0
