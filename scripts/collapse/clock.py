# SPDX-License-Identifier: GPL-2.0-or-later
"""Durations as the tools print them (progress lines, run tables): H:MM:SS.
No dependencies, so that pvbatch's Python (render_pvbatch.py) imports it too."""
import math


def hms(sec):
    """Seconds as H:MM:SS (rounded, never negative); "n/a" for a duration not known."""
    try:
        sec = float(sec)
    except (TypeError, ValueError):
        return "n/a"
    if not math.isfinite(sec):
        return "n/a"
    sec = int(max(0, round(sec)))
    return f"{sec // 3600}:{sec // 60 % 60:02d}:{sec % 60:02d}"
