#!/usr/bin/env python3
"""Code and data size of the Cortex-M4F images against the budgets of docs/dsp.md.

  size_budget.py --map IMAGE.map --elf IMAGE.elf [--text-budget B] [--data-budget B] [--image-text-max B]

Reads the link map (the 'Linker script and memory map' part, i.e. only
input sections that were kept after --gc-sections) and adds up, per
archive or object, the bytes of its code (.text*, .rodata*) and of its data
(.data*, .bss*, COMMON). The F28335 puts the firmware and the shim's period
path into .TI.ramfunc (RAML0_L5, 24 K words) and their data into .ebss
(RAML6_L7, 8 K words); the budgets for the M4F figures of those parts are
stated in docs/dsp.md. Exit 0 within budget, 1 over, 2 bad input.
"""
import argparse
import collections
import re
import subprocess
import sys

SECTION_RE = re.compile(r'^ (\.[A-Za-z0-9_.]+|COMMON)(?:\s+(0x[0-9a-f]+)\s+(0x[0-9a-f]+)\s+(\S+))?\s*$')
CONT_RE = re.compile(r'^\s+(0x[0-9a-f]+)\s+(0x[0-9a-f]+)\s+(\S+)\s*$')


def kind(sec):
    if sec.startswith((".text", ".rodata")):
        return "code"
    if sec.startswith((".data", ".bss")) or sec == "COMMON":
        return "data"
    return None


def owner(path):
    m = re.search(r'([^/]+\.a)\(([^)]*)\)', path)
    if m:
        lib = m.group(1)
        return f"{lib}({m.group(2)})" if lib.startswith("libabs_") else lib
    return path.rsplit("/", 1)[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--map", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--flash-objects", default="bcu_params.c.obj,protections_params.c.obj,tyre_nominal_params.c.obj,slip_reference_params.c.obj,laws_params.c.obj",
                    help="firmware objects the C28x build keeps in flash (boot-time initialisation, "
                         "hal/c28x/CMakeLists.txt): not counted in the RAM code budget")
    ap.add_argument("--parts", default="libabs_firmware.a(,libabs_c28x_shim_m4f.a(c28x_",
                    help="prefixes of the archive members that make .TI.ramfunc / .ebss on the F28335 "
                         "(the firmware and the shim, not the register model)")
    ap.add_argument("--text-budget", type=int, default=36864)
    ap.add_argument("--data-budget", type=int, default=8192)
    ap.add_argument("--image-text-max", type=int, default=65536)
    a = ap.parse_args()
    try:
        text = open(a.map, encoding="utf-8", errors="replace").read()
    except OSError as e:
        print(f"size_budget: {a.map}: {e.strerror}", file=sys.stderr)
        return 2
    if "Linker script and memory map" not in text:
        print(f"size_budget: {a.map}: not a GNU ld map", file=sys.stderr)
        return 2
    body = text.split("Linker script and memory map", 1)[1]
    sums = collections.defaultdict(lambda: {"code": 0, "data": 0})
    pending = None
    for line in body.splitlines():
        m = SECTION_RE.match(line)
        if m:
            sec = m.group(1)
            if m.group(2):
                k = kind(sec)
                if k:
                    sums[owner(m.group(4))][k] += int(m.group(3), 16)
                pending = None
            else:
                pending = sec  # name alone on its line, address/size/file follow
            continue
        if pending:
            m = CONT_RE.match(line)
            if m:
                k = kind(pending)
                if k:
                    sums[owner(m.group(3))][k] += int(m.group(2), 16)
            pending = None
    out = subprocess.run([a.size, "-A", a.elf], capture_output=True, text=True)
    if out.returncode != 0:
        print(f"size_budget: {a.size} -A {a.elf}: {out.stderr.strip()}", file=sys.stderr)
        return 2
    secs = {}
    for line in out.stdout.splitlines():
        f = line.split()
        if len(f) == 3 and f[1].isdigit():
            secs[f[0]] = int(f[1])
    print(f"size_budget: {a.elf}")
    for s in (".vectors", ".text", ".ARM.exidx", ".data", ".bss", ".stack"):
        print(f"  {s:<11} {secs.get(s, 0):>7} B")
    print("  per archive/object (kept input sections): code = .text* + .rodata*, data = .data* + .bss*")
    for o, v in sorted(sums.items(), key=lambda kv: -kv[1]["code"]):
        print(f"    {o:<44} code {v['code']:>6} B  data {v['data']:>6} B")
    parts = [p for p in a.parts.split(",") if p]
    flash = [f for f in a.flash_objects.split(",") if f]
    members = [o for o in sums if any(o.startswith(p) for p in parts) and "regmodel" not in o
               and not any(f in o for f in flash)]
    boot = sum(v["code"] for o, v in sums.items() if any(f in o for f in flash))
    print(f"  boot code from flash on the C28x (--ramfunc=off: {', '.join(flash)}): {boot} B, not in the RAM budget")
    missing = [p for p in parts if not any(o.startswith(p) for o in members)]
    if missing:
        print(f"size_budget: {', '.join(missing)} not in {a.map}", file=sys.stderr)
        return 2
    code = sum(sums[o]["code"] for o in members)
    data = sum(sums[o]["data"] for o in members)
    status = 0
    print(f"  .TI.ramfunc part ({len(members)} objects: firmware + shim, without the register model): code {code} B of budget {a.text_budget} B "
          f"({100.0 * code / a.text_budget:.1f} %)")
    print(f"  .ebss part: data {data} B of budget {a.data_budget} B ({100.0 * data / a.data_budget:.1f} %)")
    if code > a.text_budget:
        print(f"size_budget: FAIL: code {code} B over the budget {a.text_budget} B")
        status = 1
    if data > a.data_budget:
        print(f"size_budget: FAIL: data {data} B over the budget {a.data_budget} B")
        status = 1
    img = secs.get(".text", 0) + secs.get(".vectors", 0)
    if img > a.image_text_max:
        print(f"size_budget: FAIL: image .text {img} B over {a.image_text_max} B")
        status = 1
    print("size_budget: " + ("PASS" if status == 0 else "FAIL"))
    return status


if __name__ == "__main__":
    sys.exit(main())
