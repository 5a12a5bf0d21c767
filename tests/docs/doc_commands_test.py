#!/usr/bin/env python3
"""Every ehsctl command the documentation shows, run for real.

The commands are taken from the fenced code blocks of README.md and docs/*.md:
`ehsctl ...`, `./build/release/ehsctl ...` and `build/release/ehsctl ...`, with or without a
`$ ` prompt, joined across backslash continuations and open quotes. In a block with `$ `
prompts only the prompted lines are commands (the rest is what the program printed); in a
block without prompts a line such as `ehsctl check: invalid scenario ...` is output, not a
command. Shell assignments and `for` loops of the same block (`U=(...)`, `truth="..."`) run
before each later command of that block, so `$U` means what the page says it means.

Each page runs in a directory of its own, where scenarios/ and tests/ are the repository's and
build/release/ehsctl (and `ehsctl` on PATH) is the program under test; the commands of a page
run in order there, so one may read what an earlier one wrote (`excite --log` then `identify`).

A command must exit 0, unless its trailing comment says otherwise. The conventions, in the
comment after the command:

  # exits N            the page shows a failure on purpose: the command must exit N
  # your file          it needs a file of the user's (a rig's log): not run, listed
  # long ...           it takes too long for this test (a 10^5-run batch): not run, listed

A command with `...` among its words is elided (not runnable as written): not run, listed. A
command that reads the output of a command not run (its --out, --resume or --log path) is not
run either, and listed. Launchers (mpirun, srun) and other programs are not run; the
`python3 -c` one-liners are, when the Python module is built beside the program, and so are
the example programs built beside it (build/release/examples/cosimulate).

  doc_commands_test.py EHSCTL REPO [--only PAGE]... [--list]

Exit 0 when every command ran as its page says, 1 when one did not (each failure with its page
and line), 77 (CTest: skipped) when EHSCTL was built with sanitizers: the pages run the
paper's study, a tuning and Monte Carlo batches, minutes in release and far too long there.
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

# Pages listed here are skipped, each with its reason, and the test says so in its output.
# Empty: every page is run.
PAGES_SKIPPED = {}

CODE_LANGUAGES = {"python", "py", "pycon", "c", "cpp", "c++", "cmake", "toml", "json", "yaml",
                  "ini", "csv", "matlab", "diff", "make"}
EHSCTL_WORDS = {"ehsctl", "./build/release/ehsctl", "build/release/ehsctl"}
# The example programs built beside ehsctl that a page may run (build/release/examples/NAME):
# run as ehsctl is, when built.
EXAMPLE_PROGRAMS = {"cosimulate"}
EXAMPLE_WORDS = {f"build/release/examples/{x}" for x in EXAMPLE_PROGRAMS}
LAUNCHERS = {"mpirun", "mpiexec", "srun", "time", "env", "nice"}
COMMAND_TIMEOUT_S = 300


class Statement:
    def __init__(self, page, line, text, prompt):
        self.page, self.line, self.text, self.prompt = page, line, text, prompt


def sanitized(binary):
    """True when the program was linked with AddressSanitizer, UBSan or TSan."""
    try:
        with open(binary, "rb") as f:
            data = f.read()
    except OSError:
        return False
    return any(s in data for s in (b"__asan_init", b"__ubsan_handle_", b"__tsan_init"))


def quote_state(text, state=None):
    """Scans shell text; returns the open quote (None, "'" or '"') at its end."""
    q = state
    i = 0
    while i < len(text):
        c = text[i]
        if q is None:
            if c == "\\":
                i += 1
            elif c in "'\"":
                q = c
            elif c == "#" and (i == 0 or text[i - 1] in " \t"):
                return None  # the rest of the line is a comment
        elif q == "'":
            if c == "'":
                q = None
        else:
            if c == "\\":
                i += 1
            elif c == '"':
                q = None
        i += 1
    return q


def split_comment(text):
    """(command, comment) of a statement: the comment is after the last line's first unquoted #."""
    q = None
    start = 0
    lines = text.split("\n")
    # Only the last physical line can carry a comment (a comment ends a continuation).
    prefix = "\n".join(lines[:-1])
    if prefix:
        q = quote_state(prefix + "\n")
        start = len(prefix) + 1
    last = lines[-1]
    i = 0
    while i < len(last):
        c = last[i]
        if q is None:
            if c == "\\":
                i += 1
            elif c in "'\"":
                q = c
            elif c == "#" and (i == 0 or last[i - 1] in " \t"):
                return text[:start + i].rstrip(), last[i + 1:].strip()
        elif q == "'":
            if c == "'":
                q = None
        else:
            if c == "\\":
                i += 1
            elif c == '"':
                q = None
        i += 1
    return text.rstrip(), ""


def first_word(line):
    s = line.strip()
    return s.split()[0] if s.split() else ""


def starts_statement(line):
    """Whether a line (prompt removed) begins something this test reads: a command or setup."""
    words = line.strip().split()
    if not words:
        return False
    w = words[0]
    if w in EHSCTL_WORDS or w in EXAMPLE_WORDS:
        return not (len(words) > 1 and words[1].endswith(":"))  # "ehsctl run: ..." is output
    if re.match(r"^[A-Za-z_][A-Za-z0-9_]*\+?=", w) or w in ("for", "export"):
        return True
    if w in LAUNCHERS or w.startswith("python3"):
        return True
    return False


def statements_of(page, path):
    """The statements of every fenced shell block of a page, with their line numbers."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks = []
    i = 0
    while i < len(lines):
        m = re.match(r"^(\s*)(`{3,}|~{3,})\s*([^\s`]*)", lines[i])
        if not m:
            i += 1
            continue
        fence, lang = m.group(2), m.group(3).lower()
        j = i + 1
        while j < len(lines) and not re.match(r"^\s*" + re.escape(fence[0]) + "{%d,}\\s*$" % len(fence), lines[j]):
            j += 1
        if lang not in CODE_LANGUAGES:
            blocks.append((i + 2, lines[i + 1:j]))
        i = j + 1
    result = []
    for first_line, body in blocks:
        prompted = any(l.lstrip().startswith("$ ") for l in body)
        block = []
        k = 0
        while k < len(body):
            raw = body[k]
            if prompted:
                if not raw.lstrip().startswith("$ "):
                    k += 1
                    continue
                line = raw.lstrip()[2:]
            else:
                line = raw
                if not starts_statement(line):
                    k += 1
                    continue
            start = k
            text = line
            depth = 1 if first_word(line) == "for" and not re.search(r"\bdone\b", line) else 0
            while k + 1 < len(body):
                q = quote_state(text)
                if q is None and not text.rstrip().endswith("\\") and depth == 0:
                    break
                k += 1
                nxt = body[k]
                text += "\n" + nxt
                if depth:
                    if first_word(nxt) == "for":
                        depth += 1
                    if first_word(nxt) in ("done", "done;"):
                        depth -= 1
            block.append(Statement(page, first_line + start, text, prompted))
            k += 1
        result.append(block)
    return result


def classify(text):
    """(kind, command, comment): kind is ehsctl, setup, python, launcher or other."""
    command, comment = split_comment(text)
    words = command.split()
    if not words:
        return "other", command, comment
    w = words[0]
    if w in EHSCTL_WORDS or w in EXAMPLE_WORDS:
        return "ehsctl", command, comment
    if re.match(r"^[A-Za-z_][A-Za-z0-9_]*\+?=", w) or w in ("for", "export"):
        return ("setup" if "ehsctl" not in command else "other"), command, comment
    if w in LAUNCHERS and any(x.endswith("ehsctl") for x in words):
        return "launcher", command, comment
    if w == "python3" and len(words) > 1 and words[1] == "-c":
        return "python", command, comment
    return "other", command, comment


def paths_written(command):
    """The --out, --resume and --log paths of a command (what a later one may read)."""
    try:
        words = shlex.split(command.replace("\\\n", " "))
    except ValueError:
        words = command.split()
    out = []
    for a, b in zip(words, words[1:]):
        if a in ("--out", "--resume", "--log"):
            out.append(b.rstrip("/"))
    for a in words:
        for opt in ("--out=", "--resume=", "--log="):
            if a.startswith(opt):
                out.append(a[len(opt):].rstrip("/"))
    return out


def reads_any(command, paths):
    try:
        words = shlex.split(command.replace("\\\n", " "))
    except ValueError:
        words = command.split()
    for w in words:
        for p in paths:
            if w == p or w.startswith(p + "/"):
                return p
    return None


def make_workdir(repo, binary):
    work = tempfile.mkdtemp(prefix="ehs_doc_")
    for d in ("scenarios", "tests", "examples"):
        if os.path.isdir(os.path.join(repo, d)):
            os.symlink(os.path.join(repo, d), os.path.join(work, d))
    os.makedirs(os.path.join(work, "build", "release"))
    os.symlink(binary, os.path.join(work, "build", "release", "ehsctl"))
    os.makedirs(os.path.join(work, ".bin"))
    os.symlink(binary, os.path.join(work, ".bin", "ehsctl"))
    os.makedirs(os.path.join(work, "build", "release", "examples"))
    for x in EXAMPLE_PROGRAMS:
        built = os.path.join(os.path.dirname(binary), "examples", x)
        if os.access(built, os.X_OK):
            os.symlink(built, os.path.join(work, "build", "release", "examples", x))
    return work


def python_module_dir(binary):
    """The build's python/ directory when the module there imports in this python3, else None."""
    d = os.path.join(os.path.dirname(binary), "python")
    if not glob.glob(os.path.join(d, "ehsctl*.so")):
        return None
    env = dict(os.environ, PYTHONPATH=d)
    p = subprocess.run(["python3", "-c", "import ehsctl"], env=env, capture_output=True)
    return d if p.returncode == 0 else None


def main(argv):
    args = [a for a in argv[1:]]
    listing = "--list" in args
    args = [a for a in args if a != "--list"]
    only = []
    while "--only" in args:
        i = args.index("--only")
        only.append(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__.strip().split("\n\n")[-2], file=sys.stderr)
        return 2
    binary, repo = os.path.abspath(args[0]), os.path.abspath(args[1])
    if not os.access(binary, os.X_OK):
        print(f"doc_commands_test: {binary}: not an executable", file=sys.stderr)
        return 2
    if sanitized(binary) and not listing:
        print(f"skipped by design: {binary} is built with sanitizers; the documented commands "
              "(the paper's study, a tuning, Monte Carlo batches) run in the release build")
        return 77

    pages = ["README.md"] + sorted(os.path.relpath(p, repo) for p in glob.glob(os.path.join(repo, "docs", "*.md")))
    if only:
        pages = [p for p in pages if p in only]
    pymod = python_module_dir(binary)
    began = time.monotonic()
    ran, failures, not_run, pages_skipped = [], [], [], []
    env = dict(os.environ)
    for page in pages:
        if page in PAGES_SKIPPED:
            pages_skipped.append((page, PAGES_SKIPPED[page]))
            continue
        blocks = statements_of(page, os.path.join(repo, page))
        work = None if listing else make_workdir(repo, binary)
        env["PATH"] = (os.path.join(work, ".bin") + os.pathsep if work else "") + os.environ.get("PATH", "")
        if pymod:
            env["PYTHONPATH"] = pymod + (os.pathsep + os.environ["PYTHONPATH"] if os.environ.get("PYTHONPATH") else "")
        unmade = {}  # paths a command not run would have written -> why it was not run
        try:
            for block in blocks:
                setup = []
                for st in block:
                    kind, command, comment = classify(st.text)
                    where = f"{st.page}:{st.line}"
                    shown = " ".join(command.replace("\\\n", " ").split())
                    if kind == "setup":
                        setup.append(command)
                        continue
                    if kind == "launcher":
                        not_run.append(("launcher, not run", where, shown))
                        continue
                    if kind == "python" and not pymod:
                        not_run.append(("python, the module is not built or does not import", where, shown))
                        continue
                    if kind not in ("ehsctl", "python"):
                        continue
                    words0 = command.split()[0]
                    if words0 in EXAMPLE_WORDS and not os.access(
                            os.path.join(os.path.dirname(binary), "examples", os.path.basename(words0)), os.X_OK):
                        not_run.append(("the example program is not built", where, shown))
                        for p in paths_written(command):
                            unmade[p] = where
                        continue
                    m = re.search(r"\bexits (\d+)\b", comment)
                    expected = int(m.group(1)) if m else 0
                    reason = None
                    if re.search(r"\byour file\b", comment):
                        reason = "your file"
                    elif re.match(r"long\b", comment):
                        reason = "long"
                    elif "..." in command.split() or "…" in command.split():
                        reason = "elided"
                    else:
                        dep = reads_any(command, unmade)
                        if dep:
                            reason = f"reads {dep}, which a command not run writes ({unmade[dep]})"
                    if reason:
                        not_run.append((reason, where, shown))
                        for p in paths_written(command):
                            unmade[p] = where
                        continue
                    if listing:
                        print(f"{where}: {shown}" + (f"   [exits {expected}]" if expected else ""))
                        continue
                    script = "\n".join(setup + [command])
                    t0 = time.monotonic()
                    try:
                        p = subprocess.run(["bash", "-c", script], cwd=work, env=env, stdin=subprocess.DEVNULL,
                                           capture_output=True, text=True, errors="replace",
                                           timeout=COMMAND_TIMEOUT_S)
                        rc, err, out = p.returncode, p.stderr, p.stdout
                    except subprocess.TimeoutExpired as e:
                        rc, err, out = None, (e.stderr or b"").decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or ""), ""
                    dt = time.monotonic() - t0
                    ran.append((where, shown, dt))
                    if rc != expected:
                        got = "timed out after %d s" % COMMAND_TIMEOUT_S if rc is None else f"exited {rc}"
                        tail = "\n".join(("    " + l) for l in (err.strip() or out.strip()).split("\n")[-6:])
                        failures.append(f"{where}: {shown}\n  {got}, the page implies exit {expected} ({dt:.1f} s)\n{tail}")
                        print(f"FAIL {where} ({dt:.1f} s): {shown}", flush=True)
                    else:
                        print(f"ok   {where} ({dt:.1f} s): {shown}", flush=True)
        finally:
            if work:
                shutil.rmtree(work, ignore_errors=True)
    if listing:
        for reason, where, shown in not_run:
            print(f"{where}: {shown}   [not run: {reason}]")
        return 0

    print()
    print(f"{len(ran)} documented commands run in {time.monotonic() - began:.0f} s, {len(failures)} failed")
    for page, why in pages_skipped:
        print(f"page skipped: {page}: {why}")
    if not_run:
        print(f"{len(not_run)} not run:")
        for reason, where, shown in not_run:
            print(f"  [{reason}] {where}: {shown}")
    slow = sorted(ran, key=lambda r: -r[2])[:5]
    print("slowest: " + ", ".join(f"{w} {d:.1f} s" for w, _, d in slow))
    if failures:
        print()
        print("The pages show these commands, and they do not run as shown:")
        for f in failures:
            print(f)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
