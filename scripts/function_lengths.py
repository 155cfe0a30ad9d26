#!/usr/bin/env python3
"""Longest function per C++ file: lines from a function body's opening brace to
its closing brace (both included). Usage:
function_lengths.py FILE... [--max N] [--max-file M]
Prints one line per file: lines, longest function, its length; exits 1 when a
function is longer than --max (default 150) or a file longer than --max-file."""
import re
import sys


def strip(text):
    # Blanks out comments, string and character literals (newlines kept).
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i)
            j = end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i)); i = j + 1
        else:
            out.append(c); i += 1
    return "".join(out)


def functions(text):
    s = strip(text)
    line = 1
    head = []          # text since the last ; { } at this level
    stack = []         # (kind, name, start line)
    found = []
    for c in s:
        if c == "\n":
            line += 1
        inside_function = any(k == "function" for k, _, _ in stack)
        if c == "{":
            h = " ".join("".join(head).split())
            if inside_function:
                kind = "block"
            elif re.match(r"^(namespace\b|extern\b)", h) or h == "":
                kind = "scope"
            elif re.search(r"\b(class|struct|union|enum)\b", h) and "(" not in h.split(":")[0]:
                kind = "scope"
            elif ")" in h and "=" not in h.split("(")[0]:
                kind = "function"
            else:
                kind = "block"
            name = ""
            if kind == "function":
                m = re.search(r"([~\w:]+(?:operator\S*)?)\s*\(", h)
                name = m.group(1) if m else h[:40]
            stack.append((kind, name, line))
            head = []
        elif c == "}":
            kind, name, start = stack.pop() if stack else ("block", "", line)
            if kind == "function":
                found.append((line - start + 1, name, start))
            head = []
        elif c == ";" and not inside_function:
            head = []
        elif not inside_function:
            head.append(c)
    return found


def main(argv):
    limit = 150
    file_limit = None
    if "--max" in argv:
        i = argv.index("--max"); limit = int(argv[i + 1]); del argv[i:i + 2]
    if "--max-file" in argv:
        i = argv.index("--max-file"); file_limit = int(argv[i + 1]); del argv[i:i + 2]
    worst = 0
    too_long = []
    for path in argv:
        text = open(path, encoding="utf-8").read()
        fs = functions(text)
        lines = text.count("\n")
        if file_limit is not None and lines > file_limit:
            too_long.append(f"{path}: {lines} lines, more than {file_limit}")
        if fs:
            n, name, start = max(fs)
            worst = max(worst, n)
            print(f"{path}: {lines} lines; longest function {name} (line {start}): {n} lines")
        else:
            print(f"{path}: {lines} lines; no function bodies")
    for t in too_long:
        print(t)
    if worst > limit:
        print(f"a function has {worst} lines, more than {limit}")
    return 1 if worst > limit or too_long else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
