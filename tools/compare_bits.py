#!/usr/bin/env python3
"""Compares two bit dumps of the same quantities from two builds of a crate, number by number.

The dumps are what `cargo run -p rbfnn --example step_bits` and `cargo run -p sea-dynamics
--example terms_bits` print: a first line `# layout: [["name", count], ...]` (the quantities
of one line, in order), then one line per point of space-separated hexadecimal f64 bit
patterns, or `refused` where the build refused that point (both builds must then refuse).

    tools/compare_bits.py A B [MAX]

prints, for each quantity, how many numbers differ and the largest difference in units of
eps * s (s the largest magnitude of that quantity at that point), and exits non-zero when one
exceeds MAX (0 by default: bit for bit), or when the dumps do not match in shape.
"""

import json
import math
import struct
import sys

EPS = sys.float_info.epsilon
MIN_POSITIVE = sys.float_info.min


def parse(path):
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    if not lines or not lines[0].startswith("# layout: "):
        raise ValueError(f"{path}: no '# layout: ' first line")
    layout = [(name, int(n)) for name, n in json.loads(lines[0][len("# layout: "):])]
    width = sum(n for _, n in layout)
    points = []
    for i, line in enumerate(lines[1:], start=2):
        if line == "refused":
            points.append(None)
            continue
        try:
            values = [struct.unpack("<d", int(h, 16).to_bytes(8, "little"))[0] for h in line.split(" ")]
        except ValueError as e:
            raise ValueError(f"{path}:{i}: {e}") from None
        if len(values) != width:
            raise ValueError(f"{path}:{i}: {len(values)} numbers, the layout has {width}")
        points.append(values)
    return layout, points


def bits(x):
    return struct.pack("<d", x)


def compare(a_path, b_path, max_diff):
    (layout, a), (layout_b, b) = parse(a_path), parse(b_path)
    if layout != layout_b:
        raise ValueError(f"the layouts differ: {layout} against {layout_b}")
    if len(a) != len(b):
        raise ValueError(f"{len(a)} lines against {len(b)}")
    differ = [0] * len(layout)
    worst = [0.0] * len(layout)
    for i, (la, lb) in enumerate(zip(a, b), start=2):
        if la is None or lb is None:
            if (la is None) != (lb is None):
                raise ValueError(f"line {i}: refused in one build only")
            continue
        at = 0
        for k, (_, n) in enumerate(layout):
            va, vb = la[at:at + n], lb[at:at + n]
            scale = max([MIN_POSITIVE] + [abs(v) for v in va if not math.isnan(v)])
            for x, y in zip(va, vb):
                if bits(x) != bits(y):
                    differ[k] += 1
                    d = abs(x - y) / (EPS * scale)
                    worst[k] = d if math.isnan(d) else max(worst[k], d)
            at += n
    ok = True
    for k, (name, n) in enumerate(layout):
        print(f"{name:>12}: {differ[k]} of {n * len(a)} numbers differ, "
              f"largest difference {worst[k]:.2f} ε·s")
        ok &= worst[k] <= max_diff and (max_diff > 0 or differ[k] == 0)
    return ok


def main(argv):
    if len(argv) not in (2, 3):
        print("usage: compare_bits.py A B [MAX]", file=sys.stderr)
        return 2
    try:
        max_diff = float(argv[2]) if len(argv) == 3 else 0.0
        if not max_diff >= 0:
            raise ValueError(f"MAX must be a number >= 0, got {argv[2]!r}")
        ok = compare(argv[0], argv[1], max_diff)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if not ok:
        print("the builds differ by more than allowed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
