#!/usr/bin/env python3
"""MISRA C:2012 check of firmware/ and hal/c28x/ with cppcheck's misra addon.

  check_misra.py --cppcheck PATH --src DIR --work DIR
                 [--deviations FILE] [--doc FILE] [--files F ...] [--list]

Views (each a full cppcheck run with the addon; docs/misra.md "What was checked"):
  c28x  the F28335 image: firmware/src, hal/c28x (without regmodel/) and
        hal/app as cl2000 sees them (__TMS320C2000__, __TMS320C28XX__ and
        __TI_COMPILER_VERSION__ defined, TI keywords blanked),
        cmake/c28x-platform.xml (16-bit char and int) and c28x-stdint.cfg
        (TI's <stdint.h> types for that platform);
  host  the register-model build (host tests, the Cortex-M4F PIL image):
        the same directories plus hal/c28x/regmodel, __TMS320C28XX__ not
        defined, platform unix32 (ILP32, as arm-none-eabi).
hal/app is analysed with the image so that the cross-unit rules (2.x, 5.x,
8.x) see every unit of the image; its findings are judged like the others.
With --files, one view "files" over just those files (the self-test).

The addon is run with a rule-texts file of our own that holds no MISRA text
(one placeholder entry): without one, cppcheck reports every misra finding
with the same message and keeps only the first finding on a source line.

Deviations (--deviations): one per line,
    RULE  PATH-GLOB  VIEW  SECTION  [TEXT ...]
  RULE      e.g. 15.5
  PATH-GLOB fnmatch pattern on the path relative to --src
  VIEW      c28x, host or * (both)
  SECTION   the id of a "### SECTION" heading in --doc (its reason)
  TEXT      optional: the finding's source line must contain this text
A finding is covered by the first entry that matches it.

Exit status: 0 every finding covered and every entry used; 1 a finding not
covered, an entry that covers nothing (stale), or cppcheck reported something
that is not a misra finding; 2 bad input (cppcheck or a file missing, a bad
deviation line, a section missing in --doc).
"""
import argparse
import fnmatch
import json
import os
import re
import shutil
import subprocess
import sys

SEP = '\x1f'
TEMPLATE = SEP.join(['{file}', '{line}', '{column}', '{severity}', '{id}', '{message}'])
RULE_RE = re.compile(r'^\d+\.\d+$')

HERE = os.path.dirname(os.path.abspath(__file__))
C28X_DEFINES = ['-D__TMS320C2000__=1', '-D__TMS320C28XX__=1', '-D__TI_COMPILER_VERSION__=22006001',
                '-D__cregister=', '-D__interrupt=']


def fail_input(msg):
    print('check_misra: ' + msg, file=sys.stderr)
    sys.exit(2)


def views(src, files):
    inc = ['-I', 'firmware/include', '-I', 'hal/include', '-I', 'hal/app/include', '-I', 'hal/c28x', '-I', 'hal/c28x/include']
    c28x_platform = ['--platform=' + os.path.join(src, 'cmake', 'c28x-platform.xml'),
                     '--library=' + os.path.join(HERE, 'c28x-stdint.cfg')]
    if files:
        return {'files': c28x_platform + inc + C28X_DEFINES + files}
    return {
        'c28x': c28x_platform + inc + C28X_DEFINES +
                ['-i', 'hal/c28x/regmodel', 'firmware/src', 'hal/c28x', 'hal/app'],
        'host': ['--platform=unix32'] + inc +
                ['-U__TMS320C28XX__', 'firmware/src', 'hal/c28x', 'hal/app'],
    }


def read_deviations(path, doc_sections):
    entries = []
    with open(path, encoding='utf-8') as f:
        for n, raw in enumerate(f, 1):
            line = raw.strip()
            if not line or line.startswith('#'):
                continue
            parts = line.split(None, 4)
            if len(parts) < 4:
                fail_input('%s:%d: expected RULE PATH-GLOB VIEW SECTION [TEXT]: %r' % (path, n, raw.rstrip()))
            rule, glob, view, section = parts[:4]
            text = parts[4].strip() if len(parts) == 5 else ''
            if not RULE_RE.match(rule):
                fail_input('%s:%d: bad rule %r' % (path, n, rule))
            if view not in ('c28x', 'host', 'files', '*'):
                fail_input('%s:%d: bad view %r (c28x, host, files or *)' % (path, n, view))
            if doc_sections is not None and section not in doc_sections:
                fail_input('%s:%d: section %r has no "### %s" heading in the deviation document'
                           % (path, n, section, section))
            entries.append({'line': n, 'rule': rule, 'glob': glob, 'view': view,
                            'section': section, 'text': text, 'hits': 0})
    return entries


def doc_sections_of(path):
    secs = set()
    with open(path, encoding='utf-8') as f:
        for line in f:
            m = re.match(r'^###\s+(\S+)', line)
            if m:
                secs.add(m.group(1))
    return secs


def run_view(cppcheck, python, src, work, name, args):
    bdir = os.path.join(work, 'build-' + name)
    shutil.rmtree(bdir, ignore_errors=True)
    os.makedirs(bdir)
    cmd = [cppcheck, '--addon=' + os.path.join(work, 'misra.json'),
           '--cppcheck-build-dir=' + bdir, '--std=c99', '--language=c', '--quiet',
           '--template=' + TEMPLATE]
    if python:
        cmd.append('--addon-python=' + python)
    cmd += args
    p = subprocess.run(cmd, cwd=src, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True)
    findings, other = [], []
    for line in (p.stdout + p.stderr).splitlines():
        f = line.split(SEP)
        if len(f) == 6:
            findings.append({'file': os.path.normpath(f[0]), 'line': int(f[1]) if f[1].isdigit() else 0,
                             'col': f[2], 'severity': f[3], 'id': f[4], 'message': f[5]})
        elif line.strip():
            other.append(line)
    return p.returncode, findings, other


def source_line(src, path, n, cache):
    if path not in cache:
        try:
            with open(os.path.join(src, path), encoding='utf-8', errors='replace') as f:
                cache[path] = f.read().splitlines()
        except OSError:
            cache[path] = []
    lines = cache[path]
    return lines[n - 1] if 0 < n <= len(lines) else ''


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--cppcheck', required=True)
    ap.add_argument('--python', default=sys.executable, help='Python for the addon (default: this one)')
    ap.add_argument('--src', required=True)
    ap.add_argument('--work', required=True)
    ap.add_argument('--deviations', default=os.path.join(HERE, 'deviations.txt'))
    ap.add_argument('--doc', help='deviation document (default: SRC/docs/misra.md; "none" to skip)')
    ap.add_argument('--files', nargs='+', help='check only these files (relative to --src), view "files"')
    ap.add_argument('--list', action='store_true', help='print every finding with the entry covering it')
    a = ap.parse_args()

    src = os.path.abspath(a.src)
    if not a.cppcheck or a.cppcheck.endswith('NOTFOUND') or shutil.which(a.cppcheck) is None:
        fail_input('cppcheck not found (%r): apt-get install cppcheck, or cmake/install-deps.sh, '
                   'then re-run cmake' % a.cppcheck)
    ver = subprocess.run([a.cppcheck, '--version'], stdout=subprocess.PIPE,
                         universal_newlines=True).stdout.strip()
    for path in [a.deviations, os.path.join(src, 'cmake', 'c28x-platform.xml'),
                 os.path.join(HERE, 'c28x-stdint.cfg')]:
        if not os.path.isfile(path):
            fail_input('missing file: ' + path)
    doc = a.doc if a.doc else os.path.join(src, 'docs', 'misra.md')
    if doc != 'none' and not os.path.isfile(doc):
        fail_input('missing deviation document: ' + doc)
    entries = read_deviations(a.deviations, None if doc == 'none' else doc_sections_of(doc))

    os.makedirs(a.work, exist_ok=True)
    # Rule texts of our own: one placeholder entry, no MISRA text (see above).
    rt = os.path.join(a.work, 'rule-texts.txt')
    with open(rt, 'w', encoding='ascii') as f:
        f.write('Appendix A Summary of guidelines\nRule 1.1\n'
                'Placeholder (no rule texts are stored in this project)\n')
    with open(os.path.join(a.work, 'misra.json'), 'w', encoding='ascii') as f:
        json.dump({'script': 'misra', 'args': ['--rule-texts=' + rt]}, f)

    print('check_misra: %s, misra addon, deviations %s' % (ver, os.path.relpath(a.deviations, src)))
    all_findings = {}   # (file, line, rule) -> {'views': set, ...}
    problems = []
    for name, args in views(src, a.files).items():
        rc, findings, other = run_view(a.cppcheck, a.python, src, a.work, name, args)
        if other:
            problems += ['[%s] cppcheck: %s' % (name, o) for o in other]
        if rc != 0 and not findings:
            problems.append('[%s] cppcheck exited with status %d' % (name, rc))
        nmisra = 0
        for f in findings:
            if not f['id'].startswith('misra-c2012-'):
                problems.append('[%s] not a misra finding: %s:%d: %s %s: %s'
                                % (name, f['file'], f['line'], f['severity'], f['id'], f['message']))
                continue
            nmisra += 1
            key = (f['file'], f['line'], f['id'][len('misra-c2012-'):])
            all_findings.setdefault(key, {'views': set(), 'col': f['col']})['views'].add(name)
        print('check_misra: view %-5s %4d misra findings' % (name, nmisra))

    cache = {}
    uncovered = []
    per_rule = {}
    for (path, line, rule), info in sorted(all_findings.items()):
        text = source_line(src, path, line, cache)
        hits = {}
        for view in sorted(info['views']):
            for e in entries:
                if e['rule'] == rule and e['view'] in ('*', view) and \
                        fnmatch.fnmatchcase(path, e['glob']) and (not e['text'] or e['text'] in text):
                    hits[view] = e
                    break
        for e in {id(e): e for e in hits.values()}.values():
            e['hits'] += 1
        r = per_rule.setdefault(rule, [0, 0])
        r[0] += 1
        vtag = '+'.join(sorted(info['views']))
        missing = sorted(info['views'] - set(hits))
        if missing:
            uncovered.append('%s:%d:%s: misra-c2012-%s [%s]: %s'
                             % (path, line, info['col'], rule, '+'.join(missing), text.strip()))
        else:
            r[1] += 1
        if a.list:
            how = ', '.join('%s: %s (line %d)' % (v, e['section'], e['line']) for v, e in sorted(hits.items()))
            print('%s:%d: %s [%s] %s%s' % (path, line, rule, vtag, how,
                                           (' NOT COVERED in ' + '+'.join(missing)) if missing else ''))

    def rule_key(r):
        return tuple(int(x) for x in r.split('.'))
    print('check_misra: rule    findings  deviated')
    for rule in sorted(per_rule, key=rule_key):
        print('check_misra: %-6s %9d %9d' % (rule, per_rule[rule][0], per_rule[rule][1]))
    print('check_misra: total  %9d %9d' % (sum(v[0] for v in per_rule.values()),
                                            sum(v[1] for v in per_rule.values())))
    if a.list:
        for e in entries:
            print('check_misra: entry %s:%d %-5s %-38s %-4s %-4s %3d  %s'
                  % (os.path.basename(a.deviations), e['line'], e['rule'], e['glob'], e['view'],
                     e['section'], e['hits'], e['text']))
    view_names = set(views(src, a.files))
    stale = [e for e in entries if e['hits'] == 0 and (e['view'] == '*' or e['view'] in view_names)]
    status = 0
    for p in problems:
        print('check_misra: FAIL: ' + p)
        status = 1
    for u in uncovered:
        print('check_misra: FAIL: not covered by a deviation: ' + u)
        status = 1
    for e in stale:
        print('check_misra: FAIL: stale deviation (matches nothing) %s:%d: %s %s %s %s %s'
              % (os.path.relpath(a.deviations, src), e['line'], e['rule'], e['glob'], e['view'],
                 e['section'], e['text']))
        status = 1
    if status == 0:
        print('check_misra: PASS: %d findings, every one covered by one of %d deviations (%s)'
              % (len(all_findings), len(entries), os.path.relpath(doc, src) if doc != 'none' else 'no document'))
    return status


if __name__ == '__main__':
    sys.exit(main())
