#!/usr/bin/env python3
"""The project's own C++ files (src, render, report, tests) are as clang-format-14 formats
them with the repository's .clang-format, and no line is longer than its ColumnLimit.

Usage: check_format.py SOURCE_DIR [--fix]. Exit 0 pass, 1 fail (each file and line named)."""
import os
import re
import subprocess
import sys

FOLDERS = ("src", "render", "report", "tests")
CLANG_FORMAT = "clang-format-14"


def project_files(root):
    files = []
    for folder in FOLDERS:
        for base, _, names in os.walk(os.path.join(root, folder)):
            files += [os.path.join(base, n) for n in names if n.endswith((".cc", ".h"))]
    return sorted(files)


def column_limit(root):
    with open(os.path.join(root, ".clang-format"), encoding="utf-8") as f:
        match = re.search(r"^ColumnLimit:\s*(\d+)", f.read(), re.M)
    return int(match.group(1)) if match else 80


def main():
    root = sys.argv[1]
    fix = "--fix" in sys.argv[2:]
    files = project_files(root)
    if fix:
        subprocess.run([CLANG_FORMAT, "-i", "--style=file"] + files, check=True, cwd=root)
    failures = []
    for path in files:
        with open(path, "rb") as f:
            original = f.read()
        formatted = subprocess.run([CLANG_FORMAT, "--style=file", "--assume-filename=" + path],
                                   input=original, capture_output=True, check=True, cwd=root).stdout
        relative = os.path.relpath(path, root)
        if formatted != original:
            old, new = original.decode().split("\n"), formatted.decode().split("\n")
            line = next((i + 1 for i, (a, b) in enumerate(zip(old, new)) if a != b),
                        min(len(old), len(new)))
            failures.append(f"{relative}:{line}: not as {CLANG_FORMAT} formats it")
    limit = column_limit(root)
    for path in files:
        with open(path, encoding="utf-8") as f:
            for number, text in enumerate(f, 1):
                if len(text.rstrip("\n")) > limit:
                    failures.append(f"{os.path.relpath(path, root)}:{number}: longer than {limit}")
    for failure in failures:
        print(failure)
    print(f"check_format: {len(files)} files, {len(failures)} problems")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
