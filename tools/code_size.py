#!/usr/bin/env python3
"""Lists the project's C++ files over N lines and the functions over M lines.

Usage: tools/code_size.py [ROOT] [--file-lines N] [--function-lines M]

A function is a brace block opened at the end of a line that looks like a definition (not a
namespace, class, struct, enum or initialiser list), matched by counting braces outside string
and character literals and comments; clang-format's layout makes that reliable here. Lambdas
count towards the function that holds them.
"""
import os
import re
import sys

SKIP_DIRS = {"build", ".git", "node_modules"}
NOT_FUNCTION = re.compile(r"^\s*(namespace|class|struct|enum|union|extern)\b|=\s*\{\s*$|^\s*(if|for|while|switch|else|do|try|catch)\b")


def strip(line, state):
    """Removes literals and comments; state carries an open block comment."""
    out, i = [], 0
    while i < len(line):
        if state["block"]:
            end = line.find("*/", i)
            if end < 0:
                return "".join(out)
            state["block"], i = False, end + 2
            continue
        c = line[i]
        if line.startswith("//", i):
            break
        if line.startswith("/*", i):
            state["block"], i = True, i + 2
            continue
        if c in "\"'":
            j = i + 1
            while j < len(line) and line[j] != c:
                j += 2 if line[j] == "\\" else 1
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def functions(path):
    state = {"block": False}
    lines = open(path, encoding="utf-8", errors="replace").read().splitlines()
    found, depth, open_fn = [], 0, None
    for n, raw in enumerate(lines, 1):
        code = strip(raw, state)
        if open_fn is None and code.rstrip().endswith("{") and ")" in code and not NOT_FUNCTION.search(code):
            # the signature may span lines: take the line with the opening parenthesis
            start = n
            k = n - 1
            while k > 0 and "(" not in strip(lines[k - 1], {"block": False}) and ")" not in code.split("(")[0]:
                break
            open_fn = (start, depth, raw.strip())
        depth += code.count("{") - code.count("}")
        if open_fn is not None and depth <= open_fn[1]:
            found.append((n - open_fn[0] + 1, open_fn[0], open_fn[2]))
            open_fn = None
    return found


def main():
    args = sys.argv[1:]
    root, file_lines, fn_lines = ".", 300, 80
    while args:
        a = args.pop(0)
        if a == "--file-lines":
            file_lines = int(args.pop(0))
        elif a == "--function-lines":
            fn_lines = int(args.pop(0))
        else:
            root = a
    big_files, big_functions = [], []
    for d, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if x not in SKIP_DIRS]
        for f in files:
            if not f.endswith((".cpp", ".hpp", ".h", ".cc")):
                continue
            p = os.path.join(d, f)
            rel = os.path.relpath(p, root)
            n = sum(1 for _ in open(p, encoding="utf-8", errors="replace"))
            if n > file_lines:
                big_files.append((n, rel))
            for length, line, sig in functions(p):
                if length > fn_lines:
                    big_functions.append((length, f"{rel}:{line}", sig[:70]))
    print(f"files over {file_lines} lines:")
    for n, rel in sorted(big_files, reverse=True):
        print(f"  {n:5d}  {rel}")
    print(f"functions over {fn_lines} lines:")
    for n, where, sig in sorted(big_functions, reverse=True):
        print(f"  {n:5d}  {where}  {sig}")


if __name__ == "__main__":
    main()
