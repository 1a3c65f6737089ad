#!/usr/bin/python3
"""Prints, for each PNG given, the fraction of pixels that are not (near) white: a plot with curves has
several per cent of ink, an empty axes frame well under one per cent."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402

for path in sys.argv[1:]:
    img = mpimg.imread(path)[:, :, :3]
    ink = (img.min(axis=2) < 0.8).mean()
    print(f"{path} {ink:.5f}")
