#!/usr/bin/env bash
# Every relative link in README.md and docs/*.md resolves: the file (or directory) it names is
# tracked by git (outside a git checkout: exists), and an anchor (#section) names a heading of
# the target Markdown file (GitHub's slugs). Links inside code are not links; http(s) and mailto
# links are not checked (no network).
# Usage: check_links.sh SOURCE_DIR
set -euo pipefail
exec python3 - "$1" <<'PYTHON'
import os
import re
import subprocess
import sys

root = os.path.abspath(sys.argv[1])
try:
    tracked = set(subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                                 capture_output=True, text=True).stdout.split("\0")) - {""}
except (OSError, subprocess.CalledProcessError):
    tracked = None  # not a git checkout: the files must exist


def is_tracked(path):
    if tracked is None:
        return os.path.exists(os.path.join(root, path))
    return path in tracked or any(f.startswith(path.rstrip("/") + "/") for f in tracked)


def slug(heading):
    text = re.sub(r"[`*_]|<[^>]*>", "", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def prose(text):
    text = re.sub(r"(?ms)^```.*?^```[^\n]*$", "", text)  # fenced code
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    return re.sub(r"`[^`\n]*`", "", text)  # inline code


def anchors(path):
    with open(os.path.join(root, path), encoding="utf-8") as f:
        return {slug(m.group(1)) for m in re.finditer(r"(?m)^#{1,6}\s+(.*?)\s*#*$", prose(f.read()))}


documents = ["README.md"] + sorted(
    os.path.join("docs", name) for name in os.listdir(os.path.join(root, "docs"))
    if name.endswith(".md"))
bad, count = [], 0
for document in documents:
    with open(os.path.join(root, document), encoding="utf-8") as f:
        text = prose(f.read())
    for match in re.finditer(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)", text):
        target = match.group(1)
        if re.match(r"[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
            continue
        count += 1
        path, _, anchor = target.partition("#")
        resolved = document if not path else os.path.normpath(
            os.path.join(os.path.dirname(document), path))
        if resolved.startswith(".."):
            bad.append("%s: %s leaves the source tree" % (document, target))
        elif not is_tracked(resolved):
            bad.append("%s: %s: %s is not a tracked file" % (document, target, resolved))
        elif anchor and resolved.endswith(".md") and anchor not in anchors(resolved):
            bad.append("%s: %s: no heading '#%s' in %s" % (document, target, anchor, resolved))
for line in bad:
    print("FAIL: " + line)
if bad:
    sys.exit(1)
print("ok   %d relative links in %d documents resolve" % (count, len(documents)))
PYTHON
