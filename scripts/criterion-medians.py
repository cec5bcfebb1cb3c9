#!/usr/bin/env python3
"""Print the median point estimate of every criterion benchmark under target/criterion (or the given dir)."""
import json, pathlib, sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
for est in sorted(root.glob("**/new/estimates.json")):
    name = str(est.parent.parent.relative_to(root))
    median = json.loads(est.read_text())["median"]["point_estimate"]
    unit, scale = ("ns", 1.0) if median < 1e3 else ("us", 1e3) if median < 1e6 else ("ms", 1e6)
    print(f"{name}\t{median / scale:.3f} {unit}")
