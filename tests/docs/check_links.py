#!/usr/bin/env python3
"""Every relative link in the README and the docs resolves: the file or folder it names exists,
and a #fragment names a heading of the file it points into (GitHub's anchors: lower case,
punctuation dropped, spaces as hyphens).

Usage: check_links.py REPOSITORY-ROOT        check_links.py --self-test"""
import os
import re
import sys
import tempfile

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$")


def anchor(title):
    text = re.sub(r"[`*_]", "", title).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors_of(path):
    found, fenced = set(), False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.lstrip().startswith("```"):
                fenced = not fenced
            elif not fenced and (m := HEADING.match(line)):
                found.add(anchor(m.group(1)))
    return found


def documents(root):
    yield os.path.join(root, "README.md")
    for folder, _, files in os.walk(os.path.join(root, "docs")):
        for name in sorted(files):
            if name.endswith(".md"):
                yield os.path.join(folder, name)


def broken_links(root, counted=None):
    problems = []
    for doc in documents(root):
        with open(doc, encoding="utf-8") as f:
            text = f.read()
        # Code blocks hold commands, not links.
        text = re.sub(r"```.*?```", "", text, flags=re.S)
        for m in LINK.finditer(text):
            target = m.group(1) or m.group(2)
            if re.match(r"^[a-z]+:", target):  # https:, mailto:
                continue
            path, _, fragment = target.partition("#")
            where = os.path.normpath(os.path.join(os.path.dirname(doc), path)) if path else doc
            if counted is not None:
                counted.append(target)
            name = os.path.relpath(doc, root)
            if not os.path.exists(where):
                problems.append(f"{name}: ({target}): no such file or folder")
            elif fragment and where.endswith(".md") and fragment not in anchors_of(where):
                problems.append(f"{name}: ({target}): no heading #{fragment} there")
    return problems


def self_test():
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "docs"))
        with open(os.path.join(root, "docs", "a.md"), "w") as f:
            f.write("# A page\n\n## The `limits` (table)\n")
        with open(os.path.join(root, "README.md"), "w") as f:
            f.write("[ok](docs/a.md) [ok](docs/a.md#the-limits-table) [web](https://x.org/y)\n"
                    "```\n[not a link](nowhere.md)\n```\n"
                    "[gone](docs/b.md) [bad anchor](docs/a.md#nothing)\n")
        problems = broken_links(root)
        expected = ["README.md: (docs/b.md): no such file or folder",
                    "README.md: (docs/a.md#nothing): no heading #nothing there"]
        if problems != expected:
            print("self-test: expected", expected, "got", problems)
            return 1
    print("self-test: a missing file and a missing heading are found; code blocks and web "
          "links are left alone")
    return 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    counted = []
    problems = broken_links(sys.argv[1], counted)
    for p in problems:
        print(p)
    if not problems:
        print(f"links: all {len(counted)} relative links in README.md and docs/ resolve")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
