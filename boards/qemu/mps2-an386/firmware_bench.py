#!/usr/bin/env python3
"""make firmware-bench: runs the firmware image's bench under QEMU (-icount shift=0: one instruction
is one ns of virtual time; QEMU counts instructions exactly but does not model cycles, so every
figure is instructions, not cycles) on a recorded flight, and prints the issue's table with its
targets, then flash per module (from the link map) and the image's static RAM.

usage: firmware_bench.py IMAGE MAP RECORD"""
import re
import subprocess
import sys
from collections import defaultdict

image, map_file, record = sys.argv[1:4]
run = subprocess.run(
    ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
     "-icount", "shift=0", "-semihosting-config",
     "enable=on,target=native,arg=bench " + record, "-kernel", image],
    capture_output=True, text=True, timeout=600)
out = run.stdout + run.stderr  # (QEMU writes the semihosting console to either)
if run.returncode != 0:
    sys.exit("firmware bench failed (exit %d):\n%s%s" % (run.returncode, out, run.stderr))
values = {}
for line in out.splitlines():
    m = re.match(r"(.*) (-?\d+)$", line)
    if m:
        values[m.group(1)] = int(m.group(2))


def v(key):
    return values.get(key, float("nan"))


def k(n):
    return "%.1f k" % (n / 1000.0) if n < 1e6 else "%.2f M" % (n / 1e6)


rows = [
    ("init() instructions", k(v("init instructions")), "<= 20 M"),
    ("stack, init()", "%d B" % v("init stack_bytes"), "<= 4096 B"),
    ("stack, update() in flight (recorded flight, saturated)",
     "%d B" % v("update stack_bytes (recorded flight, below the replay loop)"), "<= 2560 B"),
    ("stack, update() incl. a parameter push and a CA_* change on the ground",
     "%d B" % v("update stack_bytes (hover, push, rebuild)"), "-"),
    ("hover step, all three loops", k(v("hover mean_instructions")), "<= 4 k"),
    ("hover: rate loop only / attitude + rate loops",
     "%s / %s" % (k(v("hover rate only mean_instructions")),
                  k(v("hover attitude+rate mean_instructions"))), "-"),
    ("saturated step, mean / p99 / worst (recorded flight, %d steps)" % v("saturated steps"),
     "%s / %s / %s" % (k(v("saturated mean_instructions")), k(v("saturated p99_instructions")),
                       k(v("saturated worst_instructions"))), "mean <= 10 k, worst <= 25 k"),
    ("flight step mean / worst (all %d updates)" % v("flight steps"),
     "%s / %s" % (k(v("flight mean_instructions")), k(v("flight worst_instructions"))), "-"),
    ("parameter push (the update that applies it)", k(v("parameter push instructions")), "-"),
    ("CA_* change on the ground: worst update while the table is rebuilt (%d updates)"
     % v("rebuild updates"), k(v("rebuild worst_instructions")), "one LP per update"),
    ("parameter text load (4 lines, a 29-digit value)", k(v("parameter text load instructions")),
     "0 heap (no _sbrk in the link)"),
    ("sizeof(FlightController)", "%d B" % v("sizeof FlightController"), "<= 12288 B"),
]
print("FullAct firmware (QEMU mps2-an386, Cortex-M4F, arm-none-eabi-g++ -O2): instructions "
      "from -icount, not cycles")
print()
print("| what | measured | target |")
print("|---|---|---|")
for r in rows:
    print("| %s | %s | %s |" % r)
print()
print("sizeof of the main classes:")
for key in sorted(values):
    if key.startswith("sizeof "):
        print("  %-40s %6d B" % (key[7:], values[key]))

# Flash per module: the sizes of every input section the link kept, by the archive it came from.
flash = defaultdict(int)
ram = defaultdict(int)
section = None
text = open(map_file).read()
start = text.find("Linker script and memory map")
for line in text[start:].splitlines():
    m = re.match(r"^ (\.[\w.]+)\s*$", line)
    if m:
        section = m.group(1)
        continue
    m = re.match(r"^ (\.[\w.]+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)", line)
    if not m:
        continue
    if m.group(1):
        section = m.group(1)
    size = int(m.group(3), 16)
    src = m.group(4)
    lib = re.search(r"lib(fullact_\w+)\.a\(", src)
    name = lib.group(1) if lib else ("libc/libm/libgcc" if "/arm-none-eabi/" in src or "libgcc" in src
                                     else "board (" + re.sub(r".*/", "", src) + ")")
    if name.startswith("board ("):
        name = "board"
    if section and (section.startswith(".text") or section.startswith(".rodata")):
        flash[name] += size
    elif section and (section.startswith(".data") or section.startswith(".bss")):
        ram[name] += size
print()
print("flash per module (bytes, code + constants kept by the link):")
for name, size in sorted(flash.items(), key=lambda x: -x[1]):
    print("  %-32s %7d" % (name, size))
print("  %-32s %7d" % ("total", sum(flash.values())))
size = subprocess.run(["arm-none-eabi-size", "-A", image], capture_output=True, text=True).stdout
secs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\.\w+)\s+(\d+)", size, re.M)}
print()
print("static RAM: .data %d B + .bss %d B (the controller, its parameter store, the board's "
      "buffers and statistics) + stack %d B" % (secs.get(".data", 0), secs.get(".bss", 0),
                                               secs.get(".stack", 0)))
