#!/usr/bin/env python3
"""The dsPIC image's static RAM, laid out as the dsPIC lays it out.

    dspic_static_ram.py [--list N]

Compiles the dsPIC image's own sources (hal/dspic30f4012/main.cpp and
vectors.cpp) and the portable core with clang for MSP430, a target whose
ABI matches the dsPIC's where RAM is concerned: 16-bit int and pointers,
and every object of two bytes or more on an even address. No MPLAB XC-DSC
is reachable here, so this stands in for its map file. The AVR proxy's own
.bss cannot: the AVR packs to bytes and carries a different board.

Counts the writable sections (.data, .bss and their per-object COMDAT
parts, each once). Constant data is left out: XC-DSC keeps it in flash
behind PSV. Prints the total, and with --list the largest objects.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FLAGS = ["--target=msp430", "-std=c++14", "-Os", "-ffreestanding", "-fno-exceptions", "-fno-rtti",
         "-Wno-atomic-alignment", "-I", os.path.join(ROOT, "include"),
         "-I", os.path.join(ROOT, "hal/dspic30f4012")]


def sources():
    core = open(os.path.join(ROOT, "cmake/core_sources.cmake")).read()
    names = re.findall(r"^\s*(src/\S+\.cpp)", core, re.M)
    return ["hal/dspic30f4012/main.cpp", "hal/dspic30f4012/vectors.cpp"] + names


def compile_objects(d, flags=FLAGS):
    """The dsPIC image's objects in folder d, one a source (i.o; a
    -fstack-usage flag puts its i.su beside it)."""
    objs = []
    for i, src in enumerate(sources()):
        obj = os.path.join(d, f"{i}.o")
        subprocess.run(["clang++", *flags, "-c", os.path.join(ROOT, src), "-o", obj], check=True)
        objs.append(obj)
    return objs


def writable_sections(obj):
    out = subprocess.run(["llvm-readelf", "-S", "--wide", obj], check=True, text=True,
                         capture_output=True).stdout
    found = {}
    for m in re.finditer(r"\]\s+(\S+)\s+(PROGBITS|NOBITS)\s+\S+\s+\S+\s+([0-9a-f]+)\s+\S+\s+(\S*)", out):
        name, size, flags = m.group(1), int(m.group(3), 16), m.group(4)
        if "W" in flags and "A" in flags and size and re.match(r"\.(bss|data)", name):
            found[name] = size
    return found


def symbols(obj):
    out = subprocess.run(["llvm-nm", "-S", "-C", obj], check=True, text=True, capture_output=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[2] in "bBdDvV":
            rows.append((int(parts[1], 16), parts[3]))
    return rows


def measure():
    sections, objects = {}, {}
    with tempfile.TemporaryDirectory() as d:
        for obj in compile_objects(d):
            sections.update(writable_sections(obj))
            for size, name in symbols(obj):
                objects[name] = size
    # An odd-sized object is followed by a pad byte when the next is even-aligned.
    total = sum(sections.values())
    return total, sorted(objects.items(), key=lambda kv: -kv[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", type=int, default=0, help="the N largest objects too")
    args = ap.parse_args()
    total, objects = measure()
    print(f"dsPIC static RAM (MSP430 layout, 2-byte alignment): {total} B")
    for name, size in objects[:args.list]:
        print(f"  {size:5d}  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
