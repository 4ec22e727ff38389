"""The whole-process pairs of docs/notes/2026-12-25-mixed-precision.md: build the benchmark's
50k-element box in one precision and run 150 whole cycles of ``full`` on the default threads.
Time float32 against float64 in alternating pairs, e.g. five times each of

    /usr/bin/time -f "%e s wall, %U+%S s CPU" .venv/bin/python \
        docs/notes/2026-12-25-mixed-precision-cycles.py full float32   # then ... full float64
"""
import sys

from cordsim.bench import _engine

eng = _engine(50_000, sys.argv[1], precision=sys.argv[2])
for _ in range(150):
    eng.cycle()
