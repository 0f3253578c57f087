#!/usr/bin/env python3
"""README.md and docs/ against the program they describe.

  (a) every command of `reconbench --help` has a section `## `reconbench NAME`` in
      docs/commands.md, and the options in the first column of that section's tables are
      exactly the options its `--help` prints (its usage lines, and the option lines of its
      own help; a command whose help is another's, as merge's is bench's, has only the options
      of its own usage line);
  (b) README.md is at most 12288 bytes and names `make test` (CI's test command) and
      `make bench`;
  (c) README.md and docs/*.md carry no commit hash (7 to 40 hex digits with a digit and a
      letter among them), no "issue N" and no "SPEC §N" (the design contract is not in the
      repository), outside the generated blocks between <!-- generated:NAME --> and
      <!-- /generated:NAME -->;
  (d) every relative link and image of README.md and docs/*.md points at a file that exists
      (and, into README.md or docs/, at a heading that exists; an anchor into results/ needs
      only the file);
  (e) every ```console block of README.md and docs/*.md — `$ build/reconbench ...` then the
      output shown — prints what it shows (README.md must have one).

usage: check_docs.py RECONBENCH"""
import glob
import os
import re
import shlex
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "reconbench")
README_LIMIT = 12288

OPTION = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*|-o)(?![\w-])")
GENERATED = re.compile(r"<!-- generated:([\w-]+) -->.*?<!-- /generated:\1 -->", re.S)
FORBIDDEN = [
    (re.compile(r"(?<![0-9A-Za-z])(?=[0-9a-f]*[0-9])(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}(?![0-9A-Za-z])"),
     "a commit hash"),
    (re.compile(r"\bissues?\s*#?\d+", re.I), "an issue number"),
    (re.compile(r"\bSPEC\b\s*(?:§\s*[\d.]*|\d[\d.]*)"), "a reference into SPEC"),
]
LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")

failures = []


def fail(message):
    failures.append(message)


def read(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return f.read()


def pages():
    return ["README.md"] + sorted(os.path.relpath(p, ROOT)
                                  for p in glob.glob(os.path.join(ROOT, "docs", "*.md")))


def run_help(*args):
    done = subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=60)
    if done.returncode != 0:
        fail(f"reconbench {' '.join(args)} exited {done.returncode}: {done.stderr.strip()}")
    return done.stdout


def commands():
    """The commands `reconbench --help` lists."""
    text = run_help("--help")
    block = re.search(r"^commands:\n(.*?)\n\n", text, re.S | re.M)
    names = re.findall(r"^  ([a-z][a-z0-9-]*)\s", block.group(1), re.M) if block else []
    if not names:
        fail("reconbench --help lists no commands")
    return names


def help_options(command):
    """The options `reconbench COMMAND --help` prints for COMMAND."""
    usage, body, owner, current, in_usage = [], [], None, None, False
    for line in run_help(command, "--help").splitlines():
        if line.startswith("usage:"):
            in_usage = True
        elif not line.strip():
            in_usage = False
        if not in_usage:
            body.append(line)
            continue
        named = re.match(r"\s*(?:usage:\s*)?reconbench ([a-z][a-z0-9-]*)", line)
        if named:
            current = named.group(1)
            owner = owner or current
        usage.append((current, line))
    options = set()
    for who, line in usage:
        if who == command or line.lstrip().startswith("common:"):
            options |= set(OPTION.findall(line))
    if owner == command:
        for line in body:
            # an option line: indented, starting with the option(s), then two spaces and text
            m = re.match(r"\s{1,8}(-.*?)(?:\s{2,}|$)", line)
            if m:
                options |= set(OPTION.findall(m.group(1)))
    return options


def sections(text, level="## "):
    """{heading: body} of the page's sections of that level."""
    out, heading = {}, None
    for line in text.splitlines():
        if line.startswith(level):
            heading = line[len(level):].strip()
            out[heading] = []
        elif heading is not None:
            out[heading].append(line)
    return out


def documented_options(lines):
    """The options in the first column of the section's tables (header rows left out)."""
    options = set()
    for line in lines:
        if not line.startswith("|") or re.match(r"\|\s*[-:]+\s*\|", line):
            continue
        first = re.split(r"(?<!\\)\|", line)[1]
        for code in re.findall(r"`([^`]+)`", first):
            options |= set(OPTION.findall(code))
    return options


def check_options():
    page = "docs/commands.md"
    documented = {}
    for heading, lines in sections(read(page)).items():
        m = re.fullmatch(r"`reconbench ([a-z][a-z0-9-]*)`", heading)
        if m:
            documented[m.group(1)] = documented_options(lines)
    names = commands()
    for command in names:
        if command not in documented:
            fail(f"{page}: no section ## `reconbench {command}`")
            continue
        shown = help_options(command)
        missing = sorted(shown - documented[command])
        extra = sorted(documented[command] - shown)
        if missing:
            fail(f"{page}, {command}: options of its --help not documented: {', '.join(missing)}")
        if extra:
            fail(f"{page}, {command}: documented options that its --help does not print: "
                 f"{', '.join(extra)}")
    for command in sorted(set(documented) - set(names)):
        fail(f"{page}: a section for '{command}', which reconbench --help does not list")


def check_readme():
    size = os.path.getsize(os.path.join(ROOT, "README.md"))
    if size > README_LIMIT:
        fail(f"README.md: {size} bytes, more than {README_LIMIT}")
    text = read("README.md")
    for command in ("make test", "make bench"):
        if f"`{command}`" not in text:
            fail(f"README.md: `{command}` is not documented")


def line_of(text, index):
    return text.count("\n", 0, index) + 1


def check_forbidden():
    for page in pages():
        text = GENERATED.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), read(page))
        for pattern, what in FORBIDDEN:
            for m in pattern.finditer(text):
                fail(f"{page}:{line_of(text, m.start())}: {what}: '{m.group(0)}'")


def slug(heading):
    """GitHub's anchor for a heading."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    text = re.sub(r"^```.*?^```", "", read(path), flags=re.S | re.M)
    return {slug(h) for h in re.findall(r"^#{1,6} (.+)$", text, re.M)}


def check_links():
    for page in pages():
        text = read(page)
        prose = re.sub(r"^```.*?^```", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text,
                       flags=re.S | re.M)
        prose = re.sub(r"`[^`\n]*`", lambda m: " " * len(m.group(0)), prose)
        for m in LINK.finditer(prose):
            target = m.group(1)
            if re.match(r"[a-z]+:", target):
                continue  # http:, https:, mailto:
            where = f"{page}:{line_of(prose, m.start())}"
            path, _, anchor = target.partition("#")
            if not path:
                resolved = page
            else:
                resolved = os.path.normpath(os.path.join(os.path.dirname(page), path))
            if resolved.startswith(".."):
                fail(f"{where}: link '{target}' leaves the repository")
                continue
            if not os.path.exists(os.path.join(ROOT, resolved)):
                fail(f"{where}: link '{target}': no file {resolved}")
                continue
            owned = resolved == "README.md" or resolved.startswith("docs" + os.sep)
            if anchor and owned and anchor not in anchors(resolved):
                fail(f"{where}: link '{target}': no heading #{anchor} in {resolved}")


def check_examples():
    env = {k: v for k, v in os.environ.items() if k != "RECONBENCH_NO_FP64"}
    readme_examples = 0
    for page in pages():
        text = read(page)
        for block in re.finditer(r"^```console\n(.*?)^```", text, re.S | re.M):
            where = f"{page}:{line_of(text, block.start())}"
            runs = re.split(r"^\$ ", block.group(1), flags=re.M)
            if runs[0].strip():
                fail(f"{where}: a console block must start with '$ build/reconbench ...'")
            for run in runs[1:]:
                command, _, shown = run.partition("\n")
                argv = shlex.split(command)
                readme_examples += page == "README.md"
                if not argv or argv[0] != "build/reconbench":
                    fail(f"{where}: '{command}' is not a build/reconbench command")
                    continue
                done = subprocess.run([BINARY] + argv[1:], cwd=ROOT, env=env,
                                      capture_output=True, text=True, timeout=300)
                if done.returncode != 0:
                    fail(f"{where}: '{command}' exited {done.returncode}: {done.stderr.strip()}")
                elif done.stdout.rstrip("\n") != shown.rstrip("\n"):
                    fail(f"{where}: '{command}' prints something else now:\n"
                         f"--- shown\n{shown.rstrip()}\n--- printed\n{done.stdout.rstrip()}")
    if readme_examples == 0:
        fail("README.md: no ```console example of a build/reconbench command with its output")


def main():
    check_options()
    check_readme()
    check_forbidden()
    check_links()
    check_examples()
    if failures:
        print(f"FAIL: {len(failures)} mismatches between the documentation and the program:")
        for message in failures:
            print(f"- {message}")
        sys.exit(1)
    print(f"docs: {len(pages())} pages hold to the program (options, size, no hashes or "
          "tracker references, links, README's example)")


if __name__ == "__main__":
    main()
