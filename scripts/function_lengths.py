#!/usr/bin/env python3
"""Longest functions per C++ file: lines from a function's opening brace to its closing brace
(inclusive). Comments and string/char literals are blanked first; lambdas and nested blocks count
toward the function that holds them; functions inside classes/namespaces are found too."""
import re, sys

def strip(src):
    out, i, n = [], 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith('//', i):
            j = src.find('\n', i); j = n if j < 0 else j
            out.append(' ' * (j - i)); i = j
        elif src.startswith('/*', i):
            j = src.find('*/', i + 2); j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', src[i:j])); i = j
        elif src.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', src[i:])
            end = src.find(')' + m.group(1) + '"', i) + len(m.group(1)) + 2
            out.append(re.sub(r'[^\n]', ' ', src[i:end])); i = end
        elif c in '"\'':
            j = i + 1
            while j < n and src[j] != c:
                j += 2 if src[j] == '\\' else 1
            out.append(' ' * (j + 1 - i)); i = j + 1
        else:
            out.append(c); i += 1
    return ''.join(out)

def functions(text):
    s = strip(text)
    stack = []  # (kind, name, open_line)
    head_start = 0
    found = []
    line = 1
    for i, c in enumerate(s):
        if c == '\n':
            line += 1
        elif c in ';':
            if not stack or stack[-1][0] in ('ns', 'class'):
                head_start = i + 1
        elif c == '{':
            head = s[head_start:i]
            inside_fn = any(k == 'fn' for k, _, _ in stack)
            if inside_fn:
                kind, name = 'block', ''
            elif re.search(r'\b(namespace|extern)\b', head) and '(' not in head:
                kind, name = 'ns', ''
            elif re.search(r'\b(class|struct|union|enum)\b', head) and not re.search(r'\)\s*(const)?\s*$', head.split('=')[0]):
                kind, name = 'class', ''
            elif ')' in head and not re.search(r'=\s*$', head.strip()):
                kind = 'fn'
                m = re.findall(r'([~\w:]+(?:<[^()]*>)?|operator\s*\S+)\s*\(', head)
                name = m[0] if m else '?'
            else:
                kind, name = 'block', ''
            stack.append((kind, name.strip(), line))
            head_start = i + 1
        elif c == '}':
            kind, name, start = stack.pop()
            if kind == 'fn':
                found.append((line - start + 1, name, start))
            if not stack or stack[-1][0] in ('ns', 'class'):
                head_start = i + 1
    return found

for path in sys.argv[1:]:
    fns = functions(open(path).read())
    nlines = open(path).read().count('\n')
    if fns:
        n, name, start = max(fns)
        over = [f for f in fns if f[0] > 150]
        print(f'{path}: {nlines} lines; {len(fns)} functions; longest {name} ({n} lines, from line {start})' + (f'; OVER 150: {over}' if over else ''))
    else:
        print(f'{path}: {nlines} lines; no function bodies')
