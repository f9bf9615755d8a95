#!/usr/bin/env python3
"""The pure libraries (components/lib/) stay blind to the component runtime, to DDS and to clocks.

Checks every source and header under components/lib/ and every lib CMakeLists.txt:
  - no #include of delta/runtime/..., of Cyclone DDS (dds/...), of <ctime>/<thread>; <chrono> is
    allowed for core::Duration, its clocks are not;
  - no use of a clock (steady_clock, system_clock, high_resolution_clock, clock_gettime, time());
  - no link to delta_runtime or CycloneDDS in the libraries' CMake files.
Time is an argument of a library function, never read from a clock. Exit 1 with one line per
violation (file:line: what), 0 when clean. --self-test plants a violation in a temporary tree and
expects it to be found.
"""
import os
import re
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
FORBIDDEN_INCLUDES = [
    (re.compile(r'^delta/runtime/'), 'the component runtime'),
    (re.compile(r'^dds/'), 'Cyclone DDS'),
    (re.compile(r'^(ctime|time\.h|thread|sys/time\.h)$'), 'a clock or thread header'),
]
CLOCKS = re.compile(r'\b(steady_clock|system_clock|high_resolution_clock|clock_gettime|gettimeofday)\b|\bstd::time\(')
FORBIDDEN_LINKS = re.compile(r'\b(delta_runtime|CycloneDDS::ddsc|delta_launch)\b')


def check(lib_root):
    problems = []
    for dirpath, _, files in os.walk(lib_root):
        for name in sorted(files):
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, os.path.dirname(os.path.dirname(lib_root)))
            if name == 'CMakeLists.txt':
                for n, line in enumerate(open(path, encoding='utf-8'), 1):
                    code = line.split('#', 1)[0]
                    if FORBIDDEN_LINKS.search(code):
                        problems.append(f'{rel}:{n}: links {FORBIDDEN_LINKS.search(code).group(1)}')
                continue
            if not name.endswith(('.cpp', '.hpp', '.h')):
                continue
            for n, line in enumerate(open(path, encoding='utf-8'), 1):
                m = INCLUDE.match(line)
                if m:
                    for pattern, what in FORBIDDEN_INCLUDES:
                        if pattern.search(m.group(1)):
                            problems.append(f'{rel}:{n}: includes {m.group(1)} ({what})')
                code = line.split('//', 1)[0]
                c = CLOCKS.search(code)
                if c:
                    problems.append(f'{rel}:{n}: reads a clock ({c.group(0)})')
    return problems


def self_test():
    with tempfile.TemporaryDirectory() as tmp:
        lib = os.path.join(tmp, 'components', 'lib', 'x', 'src')
        os.makedirs(lib)
        with open(os.path.join(lib, 'bad.cpp'), 'w') as f:
            f.write('#include <thread>\n#include "delta/runtime/error.hpp"\nauto t = std::chrono::steady_clock::now();\n')
        with open(os.path.join(tmp, 'components', 'lib', 'x', 'CMakeLists.txt'), 'w') as f:
            f.write('target_link_libraries(x PRIVATE delta_runtime)  # no\n')
        found = check(os.path.join(tmp, 'components', 'lib'))
        expected = 4
        if len(found) != expected:
            print(f'self-test: expected {expected} violations, found {len(found)}: {found}')
            return 1
        print('self-test: the planted violations were found:\n  ' + '\n  '.join(found))
        return 0


def main():
    if sys.argv[1:] == ['--self-test']:
        return self_test()
    if len(sys.argv) != 2:
        print('usage: check_library_purity.py SOURCE_DIR | --self-test')
        return 2
    lib_root = os.path.join(sys.argv[1], 'components', 'lib')
    if not os.path.isdir(lib_root):
        print(f'{lib_root}: no such directory')
        return 2
    problems = check(lib_root)
    for p in problems:
        print(p)
    if problems:
        print(f'{len(problems)} violation(s): the libraries under components/lib/ must not see the runtime, DDS or a clock')
        return 1
    print('components/lib/: no runtime, DDS or clock')
    return 0


if __name__ == '__main__':
    sys.exit(main())
