#!/usr/bin/env python3
"""No function over MAX_LINES lines in the project's C++ (idl, runtime, components, tools, tests'
support), outside the numerical kernels listed in KERNELS: a function that long does several
things, and a reader should be able to take in one at a time.

A function here is a definition that starts at column 0 (a free function or an out-of-class
member) and ends at the first '}' at column 0 after it; in-class definitions are not measured.
Exit 1 with one line per function (file:line: name, N lines), 0 when none. --self-test plants a
long function in a temporary tree and expects it to be found.
"""
import os
import re
import sys
import tempfile

MAX_LINES = 85  # "~80": a few lines of slack for a signature wrapped by the formatter
ROOTS = ('idl', 'runtime', 'components', 'tools', 'tests/support')
# Numerical kernels, read as one algorithm (file, function name).
KERNELS = {
    ('components/lib/allocation/src/small_qp.cpp', 'SolveWithFactor'),  # Goldfarb-Idnani active set
    ('components/lib/allocation/src/ground_fast.cpp', 'Run'),  # the SQP iteration with its merit line search
}
START = re.compile(r'^[A-Za-z_].*\b([A-Za-z_][A-Za-z_0-9:~]*)\s*\(')
NOT_A_FUNCTION = re.compile(r'^(namespace|class|struct|enum|union|extern|template|typedef|using|#|//)')


def functions(path):
    """(line, name, length) of each column-0 function definition in `path`."""
    with open(path, errors='replace') as f:
        lines = f.read().split('\n')
    found = []
    i = 0
    while i < len(lines):
        line = lines[i]
        m = START.match(line)
        if not m or NOT_A_FUNCTION.match(line) or line.rstrip().endswith(';'):
            i += 1
            continue
        # The signature may be wrapped: its body opens on this line or one of the next few.
        j = i
        while j < min(len(lines), i + 8) and not lines[j].rstrip().endswith('{') and not lines[j].rstrip().endswith(';'):
            j += 1
        if j >= len(lines) or not lines[j].rstrip().endswith('{'):
            i += 1
            continue
        end = j
        while end < len(lines) and lines[end] != '}':
            end += 1
        found.append((i + 1, m.group(1).split('::')[-1], end - i + 1))
        i = end + 1
    return found


def check(root):
    problems = []
    for sub in ROOTS:
        for dirpath, _, files in os.walk(os.path.join(root, sub)):
            for fname in sorted(files):
                if not fname.endswith(('.cpp', '.hpp')):
                    continue
                path = os.path.join(dirpath, fname)
                rel = os.path.relpath(path, root)
                for line, name, n in functions(path):
                    if n > MAX_LINES and (rel, name) not in KERNELS:
                        problems.append(f'{rel}:{line}: {name}, {n} lines (at most {MAX_LINES})')
    return problems


def self_test():
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, 'tools'))
        body = '\n'.join(f'  x += {k};' for k in range(MAX_LINES))
        with open(os.path.join(root, 'tools', 'long.cpp'), 'w') as f:
            f.write(f'int Short() {{\n  return 1;\n}}\n\nint TooLong(int x,\n            int y) {{\n{body}\n  return x;\n}}\n')
        problems = check(root)
        if len(problems) != 1 or 'TooLong' not in problems[0] or 'tools/long.cpp:5' not in problems[0]:
            print('self-test: expected one finding for TooLong at tools/long.cpp:5, got', problems)
            return 1
    print('self-test: the planted long function is found')
    return 0


def main():
    if sys.argv[1:] == ['--self-test']:
        return self_test()
    problems = check(sys.argv[1])
    for p in problems:
        print(p)
    if problems:
        print(f'{len(problems)} function(s) over {MAX_LINES} lines: split them into units that do one thing each')
        return 1
    print(f'no function over {MAX_LINES} lines outside the numerical kernels')
    return 0


if __name__ == '__main__':
    sys.exit(main())
