#!/usr/bin/env python3
"""The size limit of a function (issue 26): no function body over LIMIT lines.

    function_length.py --limit 60 DIR_OR_FILE...      fails (exit 1) on a longer function
    function_length.py --limit 0 --list DIR...        every function with its length

A function's length is the number of lines strictly between the line of its
opening brace and the line of its closing brace: comments and blank lines
count, as they do for a reader. C and C++ sources (.c .h .cpp .hpp .cc) are
read with their comments, strings and character literals blanked out, then a
brace opens a function body when the text before it ends in a parameter list
(a ')' followed only by qualifiers: const, noexcept, override, final, a
trailing return type or a constructor's initialiser list) and it is not the
body of a control statement. A lambda or a block inside a function is part of
that function, as a class or a namespace is not.
"""
import argparse
import os
import re
import sys

SOURCE_EXT = ('.c', '.h', '.cpp', '.hpp', '.cc')
CONTROL = re.compile(r'\b(if|for|while|switch|catch|do|else)\s*$')


def blank_comments(text):
    """The text with comments, strings and char literals replaced by spaces (newlines kept)."""
    out = []
    i = 0
    n = len(text)
    while i < n:
        c = text[i]
        two = text[i:i + 2]
        if two == '//':
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i))
            i = j
        elif two == '/*':
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            j = min(j + 1, n)
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return ''.join(out)


def function_name(head):
    """The name before the parameter list of a function head, or None."""
    depth = 0
    end = None
    for pos in range(len(head) - 1, -1, -1):
        ch = head[pos]
        if ch == ')':
            depth += 1
        elif ch == '(':
            depth -= 1
            if depth == 0:
                end = pos
                break
    if end is None:
        return None
    m = re.search(r'([A-Za-z_~][\w:~]*(?:operator\s*\S+)?)\s*$', head[:end])
    if not m or CONTROL.search(head[:end]):
        return None
    return m.group(1)


def trim_head(head):
    """A function head without what may follow its parameter list: a constructor's
    initialiser list (") : a_(x), b_{y}", cut at the ':' after the ')') and the
    qualifiers (const, noexcept, override, final, a trailing return type)."""
    h = head.rstrip()
    init = re.search(r'\)\s*(?:noexcept\s*)?:(?!:)', h)
    if init:
        h = h[:init.start() + 1]
    return re.sub(r'(\s*(const|noexcept|override|final|volatile|&|&&|->\s*[\w:<>,\s*&]+))*$', '', h)


def is_function_head(head):
    """Does the text before a '{' end in a function's parameter list?"""
    h = trim_head(head)
    return h.endswith(')') and function_name(h) is not None


def functions(path):
    """(name, first line of the body's brace, body lines) of every function in a file."""
    with open(path, encoding='utf-8', errors='replace') as f:
        text = blank_comments(f.read())
    found = []
    stack = []  # per open brace: (kind, line, name); kind 'func' or 'scope' or 'inner'
    last = 0    # where the text of the current head starts
    line = 1
    for i, ch in enumerate(text):
        if ch == '\n':
            line += 1
        elif ch == ';':
            last = i + 1
        elif ch == '{':
            inside = any(kind == 'func' for kind, _, _ in stack)
            head = text[last:i]
            if not inside and is_function_head(head):
                stack.append(('func', line, function_name(trim_head(head))))
            else:
                stack.append(('inner' if inside else 'scope', line, None))
            last = i + 1
        elif ch == '}':
            if stack:
                kind, start, name = stack.pop()
                if kind == 'func':
                    found.append((name, start, max(line - start - 1, 0)))
            last = i + 1
    return found


def sources(paths):
    for p in paths:
        if os.path.isfile(p):
            yield p
            continue
        for d, dirs, files in os.walk(p):
            dirs.sort()
            for f in sorted(files):
                if f.endswith(SOURCE_EXT):
                    yield os.path.join(d, f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--limit', type=int, required=True, help='longest body allowed (lines)')
    ap.add_argument('--list', action='store_true', help='print every function over the limit, fail on none')
    ap.add_argument('paths', nargs='+')
    a = ap.parse_args()
    over = []
    count = 0
    for path in sources(a.paths):
        for name, start, length in functions(path):
            count += 1
            if length > a.limit:
                over.append((length, name, path, start))
    over.sort(key=lambda t: (-t[0], t[2], t[3]))
    for length, name, path, start in over:
        print('%5d  %s  %s:%d' % (length, name, path, start))
    if a.list:
        return 0
    if count == 0:
        print('function_length: no function found in %s' % ' '.join(a.paths), file=sys.stderr)
        return 2
    if over:
        print('function_length: %d of %d functions over %d lines' % (len(over), count, a.limit), file=sys.stderr)
        return 1
    print('function_length: %d functions, none over %d lines' % (count, a.limit))
    return 0


if __name__ == '__main__':
    sys.exit(main())
