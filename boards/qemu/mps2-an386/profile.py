#!/usr/bin/env python3
"""Per-function instruction profile of the image's `profile` command: init(), then 200 hover updates
between two profileMarker() calls. QEMU runs with one instruction per translation block and logs
every block it executes; each logged address is attributed to the function that contains it (the
image's symbols). Prints instructions per update by function, and which functions call memset.
The trace of init() is logged too (about 1 GB, deleted afterwards; a few minutes).

usage: profile.py IMAGE [TOP]"""
import bisect
import collections
import os
import subprocess
import sys
import tempfile

image = sys.argv[1]
top = int(sys.argv[2]) if len(sys.argv) > 2 else 45
syms = []
nm = subprocess.run(["arm-none-eabi-nm", "-n", "-C", "--defined-only", image],
                    capture_output=True, text=True, check=True).stdout
for line in nm.splitlines():
    p = line.split(" ", 2)
    if len(p) == 3 and p[1] in "tTwW":
        syms.append((int(p[0], 16) & ~1, p[2]))
addrs = [a for a, _ in syms]
marker = [a for a, n in syms if "profileMarker" in n][0]
memset = ([a for a, n in syms if n == "memset"] or [-1])[0]

fd, log = tempfile.mkstemp(suffix=".log")
os.close(fd)
try:
    subprocess.run(["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none",
                    "-serial", "none", "-singlestep", "-d", "exec,nochain", "-D", log,
                    "-semihosting-config", "enable=on,target=native,arg=profile", "-kernel",
                    image], check=True, timeout=3600)
    counts = collections.Counter()
    callers = collections.Counter()
    seen = 0
    prev = "?"
    with open(log) as f:
        for line in f:
            if not line.startswith("Trace"):
                continue
            pc = int(line.split("/")[1], 16)  # "Trace 0: host [flags/pc/...]"
            if pc == marker:
                seen += 1
                if seen == 2:
                    break
                continue
            if seen == 1:
                i = bisect.bisect_right(addrs, pc) - 1
                name = syms[i][1] if i >= 0 else "?"
                counts[name] += 1
                if pc == memset:
                    callers[prev] += 1
                prev = name
finally:
    os.remove(log)

updates = 200.0
total = sum(counts.values())
print("instructions per update: %.0f (instructions, not cycles)" % (total / updates))
for name, n in callers.most_common(10):
    print("memset calls per update %.2f from %s" % (n / updates, name[:100]))
for name, n in counts.most_common(top):
    print("%8.1f  %5.1f %%  %s" % (n / updates, 100.0 * n / total, name[:110]))
