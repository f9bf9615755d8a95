#!/usr/bin/env python3
"""Record a scenario run as a golden reference for tests/scenario/golden_test.cpp.

  record_golden.py RUN_DIR SCENARIO "FLAGS" SEED OUT.json

Keeps the simulated metrics (compare_runs.py's rule: no wall-clock, real-time factor, solve or
latency figures) and the SHA-256 of every CSV, with the machine architecture they were recorded
on (floating point may round differently on another one: the test says so and skips there).
Re-record only in a commit that says which number changed and why.
"""
import glob
import hashlib
import json
import os
import platform
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_runs import simulated  # noqa: E402


def main(argv):
    if len(argv) != 5:
        print(__doc__)
        return 2
    run_dir, scenario, flags, seed, out = argv
    csv = {os.path.basename(p): hashlib.sha256(open(p, 'rb').read()).hexdigest()
           for p in sorted(glob.glob(os.path.join(run_dir, '*.csv')))}
    golden = {
        'scenario': scenario,
        'flags': flags.split(),
        'seed': int(seed),
        'machine': platform.machine(),
        'metrics': simulated(os.path.join(run_dir, 'metrics.json')),
        'csv_sha256': csv,
    }
    with open(out, 'w') as f:
        json.dump(golden, f, indent=2)
        f.write('\n')
    print(f'wrote {out}: {len(golden["metrics"])} metrics, {len(csv)} CSV')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
