#!/usr/bin/env python3
"""Requirements traced to tests (docs/requirements.md): the check and the matrix.

    check_requirements.py --doc docs/requirements.md --tests-list FILE --src DIR [--out MATRIX.md]
    check_requirements.py --doc docs/requirements.md --ctest CTEST --build BUILD --src DIR [--out MATRIX.md]

Fails (exit 1, one line per finding) when a requirement names no test or no
regulation (its Regulation cell is empty), when a
test it names does not exist in the build's ctest list (a name ending in '*'
is a prefix and must match at least one), when two rows share an ID, or when
a file under SRC/tests claims an ID ("Verifies: ID, ID" in a comment) that
is not in the table. Writes the matrix: every requirement with the tests that
verify it, the ones the table names and the ones that claim it.
"""
import argparse
import os
import re
import subprocess
import sys

ROW = re.compile(r'^\|\s*([A-Z][A-Z0-9]*(?:-[0-9]+)?)\s*\|(.*)\|\s*$')
TICKED = re.compile(r'`([^`]+)`')
CLAIM = re.compile(r'Verifies:\s*([A-Z][A-Z0-9]*(?:-[0-9]+)?(?:\s*,\s*[A-Z][A-Z0-9]*(?:-[0-9]+)?)*)')
SOURCE_EXT = ('.c', '.cpp', '.h', '.hpp', '.py', '.sh', '.cmake', '.txt')


def read_table(path):
    """{ID: (requirement, source, regulation, [test names])} in the order of the document, and findings."""
    reqs, problems = {}, []
    with open(path, encoding='utf-8') as f:
        for n, line in enumerate(f, 1):
            m = ROW.match(line.rstrip('\n'))
            if not m or m.group(1) == 'ID':
                continue
            cells = [c.strip() for c in m.group(2).split('|')]
            if len(cells) != 4:
                problems.append('%s:%d: %s: expected | ID | requirement | source | regulation | tests |' % (
                    path, n, m.group(1)))
                continue
            rid = m.group(1)
            if rid in reqs:
                problems.append('%s:%d: %s: the ID appears twice' % (path, n, rid))
            if not cells[2]:
                problems.append('%s:%d: %s names no regulation' % (path, n, rid))
            reqs[rid] = (cells[0], cells[1], cells[2], TICKED.findall(cells[3]))
    return reqs, problems


def ctest_names(ctest, build):
    p = subprocess.run([ctest, '--test-dir', build, '-N'], capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit('check_requirements: %s -N failed: %s' % (ctest, p.stderr.strip()))
    return [m.group(1) for m in re.finditer(r'Test\s+#\d+:\s+(\S+)', p.stdout)]


def claims(src, exclude=()):
    """{ID: [(file, line)]} of every 'Verifies:' comment under SRC/tests, but in the folders exclude
    (relative to SRC: the check's own fixture)."""
    out = {}
    root = os.path.join(src, 'tests')
    skip = {os.path.abspath(os.path.join(src, e)) for e in exclude}
    for d, dirs, files in os.walk(root):
        dirs[:] = sorted(x for x in dirs if os.path.abspath(os.path.join(d, x)) not in skip)
        for name in sorted(files):
            if not name.endswith(SOURCE_EXT):
                continue
            path = os.path.join(d, name)
            if os.path.abspath(path) == os.path.abspath(__file__):
                continue  # its own usage text
            with open(path, encoding='utf-8', errors='replace') as f:
                for n, line in enumerate(f, 1):
                    for m in CLAIM.finditer(line):
                        for rid in re.split(r'\s*,\s*', m.group(1)):
                            out.setdefault(rid, []).append((os.path.relpath(path, src), n))
    return out


def matches(pattern, names):
    if pattern.endswith('*'):
        return [t for t in names if t.startswith(pattern[:-1])]
    return [t for t in names if t == pattern]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--doc', required=True)
    ap.add_argument('--src', required=True, help='the repository (its tests/ are scanned for claims)')
    ap.add_argument('--tests-list', help='a file with one ctest name per line')
    ap.add_argument('--ctest', help='ctest, to list the build\'s tests (with --build)')
    ap.add_argument('--build')
    ap.add_argument('--out', help='where to write the matrix (markdown)')
    ap.add_argument('--exclude', action='append', default=[], help='a folder under SRC not scanned for claims')
    a = ap.parse_args()
    if a.tests_list:
        with open(a.tests_list, encoding='utf-8') as f:
            names = [x.strip() for x in f if x.strip()]
    elif a.ctest and a.build:
        names = ctest_names(a.ctest, a.build)
    else:
        ap.error('give --tests-list, or --ctest and --build')
    reqs, problems = read_table(a.doc)
    if not reqs:
        problems.append('%s: no requirement found' % a.doc)
    claimed = claims(a.src, a.exclude)
    matrix = []
    for rid, (text, source, regulation, tests) in reqs.items():
        found = []
        if not tests:
            problems.append('%s: %s names no test' % (a.doc, rid))
        for t in tests:
            hit = matches(t, names)
            if not hit:
                problems.append('%s: %s: no test %s in the build' % (a.doc, rid, t))
            found += hit
        by_claim = ['%s:%d' % c for c in claimed.get(rid, [])]
        matrix.append((rid, text, source, regulation, sorted(set(found)), by_claim))
    for rid, where in sorted(claimed.items()):
        if rid not in reqs:
            for path, n in where:
                problems.append('%s:%d: claims %s, which %s does not have' % (path, n, rid, a.doc))
    if a.out:
        with open(a.out, 'w', encoding='utf-8') as f:
            f.write('# Requirements matrix (generated by tests/ci/check_requirements.py from %s)\n\n' % a.doc)
            f.write('| ID | source | regulation | tests | claimed in |\n|---|---|---|---|---|\n')
            for rid, text, source, regulation, found, by_claim in matrix:
                f.write('| %s | %s | %s | %d: %s | %s |\n' % (rid, source, regulation, len(found), ', '.join(found),
                                                              ', '.join(by_claim) or '-'))
    for p in problems:
        print('check_requirements: ' + p)
    n_tests = len({t for m in matrix for t in m[4]})
    print('check_requirements: %d requirements, %d distinct tests, %d claims; %s' % (
        len(reqs), n_tests, sum(len(v) for v in claimed.values()),
        'FAIL' if problems else 'every requirement has a test that exists'))
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
