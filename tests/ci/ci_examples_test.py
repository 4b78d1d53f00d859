#!/usr/bin/env python3
"""The CI examples in docs/ci/ parse as YAML, and every stonewalk command they run
exists in our command line with the options they give it (checked against
`stonewalk COMMAND --help`); the other programs they run are built by this project.

Usage: ci_examples_test.py SOURCE_DIR BUILD_DIR. Exit 0 pass, 1 fail, 77 skipped."""
import os
import shlex
import subprocess
import sys

try:
    import yaml
except ImportError:
    print("SKIP: python3-yaml is not installed (.ci/install-deps.sh installs it)")
    sys.exit(77)

source_dir, build_dir = sys.argv[1], sys.argv[2]
stonewalk = os.path.join(build_dir, "stonewalk")
failures = []


def github_commands(doc):
    for job in doc["jobs"].values():
        for step in job["steps"]:
            if "run" in step:
                yield from step["run"].splitlines()


def gitlab_commands(doc):
    for name, job in doc.items():
        if isinstance(job, dict) and "script" in job:
            yield from job["script"]


def check_command(file, line):
    # Only the first command of a line ("a || b" runs a).
    words = shlex.split(line.split("||")[0], comments=True)
    if not words:
        return False
    program = words[0]
    if program == "build/stonewalk":
        chain = words[1:2]
        if words[1:3] == ["suite", "merge"]:
            chain = words[1:3]
        options = [w.split("=")[0] for w in words if w.startswith("--")]
        help = subprocess.run([stonewalk] + chain + ["--help"], capture_output=True, text=True)
        if help.returncode != 0:
            failures.append(f"{file}: `{line}`: `stonewalk {' '.join(chain)}` is not a command")
            return True
        for option in options:
            if option not in help.stdout:
                failures.append(f"{file}: `{line}`: {option} is not an option of "
                                f"`stonewalk {' '.join(chain)}`")
        return True
    if program.startswith("build/"):
        if not os.access(os.path.join(build_dir, program[len("build/"):]), os.X_OK):
            failures.append(f"{file}: `{line}`: {program} is not built by this project")
    return False


for name, commands in (("github-actions.yml", github_commands), ("gitlab-ci.yml", gitlab_commands)):
    path = os.path.join(source_dir, "docs", "ci", name)
    with open(path) as f:
        doc = yaml.safe_load(f)
    ran = [line for line in commands(doc) if check_command(name, line.strip())]
    if not any("suite" in line for line in ran):
        failures.append(f"{name}: runs no `stonewalk suite`")
    if not any("--compare" in line for line in ran):
        failures.append(f"{name}: compares no snapshots")
    text = open(path).read()
    if "junit.xml" not in text:
        failures.append(f"{name}: publishes no junit.xml")
    print(f"{name}: {len(ran)} stonewalk commands checked")

for failure in failures:
    print("FAIL:", failure)
sys.exit(1 if failures else 0)
