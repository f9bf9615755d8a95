#!/usr/bin/env python3
"""Compare two scenario runs for "same seed, same numbers" (a refactoring changes nothing).

  compare_runs.py DIR_A DIR_B [DIR_A2 DIR_B2 ...]

Per pair: metrics.json parsed, without the machine-dependent fields (wall-clock time, the
real-time factor, the allocation's solve times, start-up), numbers exactly equal; every CSV of
DIR_A present in DIR_B with identical bytes. Prints one line per pair and the differences;
exit 1 if any pair differs.
"""
import glob
import hashlib
import json
import os
import sys

# The same rule as tests/scenario/metrics_file.hpp's SimulatedMetrics.
MACHINE = ('wall', 'real_time', 'allocation_', 'startup', 'chain_latency', 'chain_hops')


def simulated(path):
    with open(path) as f:
        m = json.load(f)
    return {k: v for k, v in m.items() if not any(s in k for s in MACHINE)}


def digest(path):
    with open(path, 'rb') as f:
        return hashlib.sha256(f.read()).hexdigest()


def compare(a, b):
    problems = []
    ma, mb = simulated(os.path.join(a, 'metrics.json')), simulated(os.path.join(b, 'metrics.json'))
    for k in sorted(set(ma) | set(mb)):
        if ma.get(k, '<absent>') != mb.get(k, '<absent>'):
            problems.append(f'metric {k}: {ma.get(k, "<absent>")!r} != {mb.get(k, "<absent>")!r}')
    csvs = sorted(os.path.basename(p) for p in glob.glob(os.path.join(a, '*.csv')))
    for c in csvs:
        pb = os.path.join(b, c)
        if not os.path.exists(pb):
            problems.append(f'{c}: absent from {b}')
        elif digest(os.path.join(a, c)) != digest(pb):
            problems.append(f'{c}: contents differ')
    return len(ma), csvs, problems


def main(argv):
    if len(argv) < 2 or len(argv) % 2:
        print(__doc__)
        return 2
    bad = 0
    for a, b in zip(argv[0::2], argv[1::2]):
        n, csvs, problems = compare(a, b)
        status = 'identical' if not problems else f'{len(problems)} difference(s)'
        print(f'{a} vs {b}: {n} simulated metrics, {len(csvs)} CSV ({", ".join(csvs)}): {status}')
        for p in problems[:20]:
            print('  ' + p)
        bad += bool(problems)
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
