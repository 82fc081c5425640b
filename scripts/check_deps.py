#!/usr/bin/env python3
"""check_deps.py - the dependency rules of DEVELOPING.md's layout, checked on
the #include lines of every tracked C/C++ file (`make test-deps`).

Each folder may include only from the parts its rule names (its own part is
always allowed). An include is ours when it names a public header
(<gadpp/...> lib, <gadpp_host/...> host, <gadpp_msgs/...> msgs, <fw/...>
firmware), a message type generated from msgs/gadpp.lcm ("gadpp_*_t.h",
msgs), or a file of the tree found next to the including file or under a
public include folder. Anything
else (libc, LCM, Box2D, libccd, cmocka) is not ours and not judged here.

Prints FILE:LINE: what is wrong, for every violation, and exits 1 when there
is one; exits 0 with a one-line count otherwise.

    scripts/check_deps.py [ROOT]     the tree (git's files; every file when ROOT is no checkout)
    scripts/check_deps.py --self-test  the check fails on a made-up violation
"""
import os
import re
import subprocess
import sys

# Longest matching prefix wins. None: may depend on anything of ours.
RULES = [
    ("lib/", set()),
    ("host/", {"lib"}),
    ("host/src/keyring.c", {"lib", "msgs"}),      # the sender ids its keys are derived for
    ("msgs/", set()),
    ("firmware/", {"lib", "msgs"}),               # the node logic and its M4F HAL
    ("firmware/host/", {"lib", "host", "msgs"}),  # the host HAL over LCM and its processes
    ("firmware/m4/keypage_main.c", {"lib", "host"}),  # a host tool that writes the key page
    ("basestation/", {"lib", "host", "msgs"}),
    ("robot/", {"lib", "host", "msgs"}),
    ("pkg/", {"lib"}),                            # the user's example: the installed core only
    ("tools/", {"lib", "host", "msgs", "basestation", "robot"}),  # replay runs both processes' code
    ("bench/", {"lib", "host", "tools"}),         # the planner against its baselines; gadpp-plan's job runner
    ("tests/", None),
]

# Known violations, each with its reason; they pass, and are listed, until
# the move named here is made. A new violation is never added here silently.
KNOWN = {}

PUBLIC = {"gadpp/": "lib", "gadpp_host/": "host", "gadpp_msgs/": "msgs", "fw/": "firmware"}
INCLUDE_DIRS = ["lib/include", "host/include", "msgs/include", "firmware/include"]
GENERATED = re.compile(r"^gadpp_[a-z0-9_]+_t\.h$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SOURCE = re.compile(r"\.(c|h|cpp|hpp|cc|cxx)$")


def rule_for(path):
    best = None
    for prefix, allowed in RULES:
        if path.startswith(prefix) and (best is None or len(prefix) > len(best[0])):
            best = (prefix, allowed)
    return best


def part_of(root, path, kind, name):
    """The part an include names, or None when it is not ours."""
    for prefix, part in PUBLIC.items():
        if name.startswith(prefix):
            return part
    if GENERATED.match(os.path.basename(name)):
        return "msgs"
    candidates = []
    if kind == '"':
        candidates.append(os.path.join(os.path.dirname(path), name))
    candidates += [os.path.join(d, name) for d in INCLUDE_DIRS]
    for c in candidates:
        c = os.path.normpath(c)
        if not c.startswith("..") and os.path.isfile(os.path.join(root, c)):
            return c.split(os.sep)[0]
    # Found through a make fragment's own -I (lib/port/cortex-m4 for
    # "port.h"): a file of the tree whose path ends so. Several parts holding
    # such a file: the own part if it is one of them, else the first.
    parts = sorted(SUFFIXES.get(os.path.basename(name), {}).get(name, set()))
    own = path.split("/")[0]
    if own in parts:
        return own
    return parts[0] if parts else None


SUFFIXES = {}   # basename -> {include name as written -> parts holding it}


def index_tree(files, names):
    for f in files:
        base = os.path.basename(f)
        for n in names.get(base, ()):
            if f == n or f.endswith("/" + n):
                SUFFIXES.setdefault(base, {}).setdefault(n, set()).add(f.split("/")[0])


def self_test():
    """A made-up tree with three violations and allowed includes: the check
    must fail and name both, and pass once they are gone."""
    import tempfile
    with tempfile.TemporaryDirectory() as t:
        def put(path, text):
            os.makedirs(os.path.join(t, os.path.dirname(path)), exist_ok=True)
            with open(os.path.join(t, path), "w") as fh:
                fh.write(text)
        put("lib/include/gadpp/field.h", "#include <stdint.h>\n")
        put("host/include/gadpp_host/map.h", "#include <gadpp/field.h>\n")
        put("basestation/world_model.h", "#include <gadpp_host/map.h>\n#include \"gadpp_path_t.h\"\n")
        put("lib/src/field.c", "#include <gadpp/field.h>\n\n#include <gadpp_host/map.h>\n")
        put("robot/sim.c", "#include <lcm/lcm.h>\n#include \"../basestation/world_model.h\"\n")
        put("tools/x.c", "#include \"../basestation/world_model.h\"\n")
        put("basestation/exact_check.h", "#include <gadpp_host/map.h>\n")
        put("robot/world.c", "#include \"exact_check.h\"\n")   # through a -I of its fragment
        out = subprocess.run([sys.executable, __file__, t], capture_output=True, text=True)
        want = ["lib/src/field.c:3: lib includes gadpp_host/map.h from host/",
                "robot/sim.c:2: robot includes ../basestation/world_model.h from basestation/",
                "robot/world.c:1: robot includes exact_check.h from basestation/"]
        ok = out.returncode == 1 and all(w in out.stdout for w in want) and \
            "3 violations" in out.stdout
        put("lib/src/field.c", "#include <gadpp/field.h>\n")
        put("robot/sim.c", "#include <gadpp_host/map.h>\n")
        put("robot/world.c", "#include <gadpp_host/map.h>\n")
        again = subprocess.run([sys.executable, __file__, t], capture_output=True, text=True)
        ok = ok and again.returncode == 0 and "0 violations" in again.stdout
        print("check_deps: self-test %s" % ("passed" if ok else "FAILED:\n" + out.stdout + again.stdout))
        return 0 if ok else 1


def main():
    if sys.argv[1:2] == ["--self-test"]:
        return self_test()
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    if os.path.isdir(os.path.join(root, ".git")) or os.path.isfile(os.path.join(root, ".git")):
        files = subprocess.run(["git", "-C", root, "ls-files"], check=True, capture_output=True,
                               text=True).stdout.split("\n")
    else:
        files = [os.path.relpath(os.path.join(d, f), root)
                 for d, _, names in os.walk(root) for f in names]
    sources = sorted(f for f in files if SOURCE.search(f) and os.path.isfile(os.path.join(root, f)))
    names = {}
    for path in sources:
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as fh:
            for line in fh:
                m = INCLUDE.match(line)
                if m:
                    names.setdefault(os.path.basename(m.group(2)), set()).add(m.group(2))
    index_tree(files, names)
    bad, known, checked, unruled = 0, {}, 0, []
    for path in sources:
        rule = rule_for(path)
        if rule is None:
            unruled.append(path)
            continue
        prefix, allowed = rule
        own = path.split("/")[0]
        checked += 1
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as fh:
            for lineno, line in enumerate(fh, 1):
                m = INCLUDE.match(line)
                if not m or allowed is None:
                    continue
                part = part_of(root, path, m.group(1), m.group(2))
                if part is None or part == own or part in allowed:
                    continue
                if (path, part) in KNOWN:
                    known[(path, part)] = known.get((path, part), 0) + 1
                    continue
                print("%s:%d: %s includes %s from %s/, but %s may depend only on %s" %
                      (path, lineno, own, m.group(2), part, prefix.rstrip("/"),
                       ", ".join(sorted(allowed)) or "nothing else of ours"))
                bad += 1
    for p in unruled:
        print("%s: no dependency rule covers this folder (add one to scripts/check_deps.py "
              "and DEVELOPING.md)" % p)
        bad += 1
    for (path, part), n in sorted(known.items()):
        print("check_deps: known: %s includes %d header%s from %s/: %s" %
              (path, n, "" if n == 1 else "s", part, KNOWN[(path, part)]))
    print("check_deps: %d files, %d violations, %d known" % (checked, bad, sum(known.values())))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
