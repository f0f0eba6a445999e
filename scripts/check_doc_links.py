#!/usr/bin/env python3
"""No document links to a file missing from the repository.

Checks README.md, CHANGELOG.md and docs/*.md:
- every relative markdown link `[text](target)` (anchors and web links aside) names a file or
  directory that exists, relative to the document;
- every backticked path that starts with a top-level directory of the repository
  (`core/src/plan.rs`, `scenarios/triangle_to_circle.toml`, `cli_tests/plan.rs:84`) exists.

Prints each missing target with its document and line, and exits 1 if there is any.
`--self-test` checks the checker on a temporary repository with one good and one bad link.

Run: `python3 scripts/check_doc_links.py [REPO_ROOT]`.
"""

import os
import re
import sys
import tempfile

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
TICKED = re.compile(r"`([^`\s]+)`")
# A backticked token that is a path: letters, digits and `._-/`, with an optional `:LINE`.
PATHLIKE = re.compile(r"^([A-Za-z0-9_.\-/]+?)(?::\d+(?:-\d+)?)?$")


def documents(root):
    docs = [os.path.join(root, n) for n in ("README.md", "CHANGELOG.md")]
    docs_dir = os.path.join(root, "docs")
    if os.path.isdir(docs_dir):
        docs += sorted(os.path.join(docs_dir, n) for n in os.listdir(docs_dir) if n.endswith(".md"))
    return [d for d in docs if os.path.isfile(d)]


def top_level_dirs(root):
    return {n for n in os.listdir(root) if os.path.isdir(os.path.join(root, n)) and n not in (".git", "target")}


def missing_targets(root):
    """(document, line number, target) for every target that does not exist."""
    tops = top_level_dirs(root)
    missing = []
    for doc in documents(root):
        base = os.path.dirname(doc)
        in_fence = False
        with open(doc, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if line.lstrip().startswith("```"):
                    in_fence = not in_fence
                    continue
                for target in LINK.findall(line):
                    if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                        continue  # a web link, mailto:, or an anchor in this document
                    path = target.split("#", 1)[0]
                    if path and not os.path.exists(os.path.normpath(os.path.join(base, path))):
                        missing.append((doc, number, target))
                if in_fence:
                    continue
                for token in TICKED.findall(line):
                    m = PATHLIKE.match(token)
                    if not m or "/" not in m.group(1):
                        continue
                    path = m.group(1)
                    first = path.split("/", 1)[0]
                    if first not in tops:
                        continue  # not a repository path (an output file, a URL fragment)
                    if not os.path.exists(os.path.join(root, path)):
                        missing.append((doc, number, token))
    return missing


def self_test():
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "docs"))
        os.makedirs(os.path.join(root, "core", "src"))
        open(os.path.join(root, "core", "src", "plan.rs"), "w").close()
        with open(os.path.join(root, "README.md"), "w") as f:
            f.write("See [the plan](core/src/plan.rs), `core/src/plan.rs:12` and [web](https://x.invalid).\n")
            f.write("```\n`core/src/in_a_fence.rs`\n```\n")
        with open(os.path.join(root, "docs", "a.md"), "w") as f:
            f.write("Gone: [model](../MODEL.md) and `core/src/gone.rs`; not a path: `out/plan.json`.\n")
        got = [(os.path.basename(d), n, t) for d, n, t in missing_targets(root)]
        want = [("a.md", 1, "../MODEL.md"), ("a.md", 1, "core/src/gone.rs")]
        assert got == want, got
    print("check_doc_links self-test passed")


def main():
    if sys.argv[1:] == ["--self-test"]:
        self_test()
        return 0
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    missing = missing_targets(os.path.abspath(root))
    for doc, number, target in missing:
        print(f"{os.path.relpath(doc, root)}:{number}: links to {target}, which is not in the repository")
    if missing:
        return 1
    print(f"every link of {len(documents(root))} documents names a file of the repository")
    return 0


if __name__ == "__main__":
    sys.exit(main())
