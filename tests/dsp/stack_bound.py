#!/usr/bin/env python3
"""Worst-case stack of the BCU period task from the Cortex-M4F build.

  stack_bound.py --build DIR --elf IMAGE.elf [--entry c28x_timer0_isr]
                 [--background main] [--c28x-stack-words 1024] [--json OUT]

Call graph and frames:
  * project functions: GCC's -fcallgraph-info=su (.ci, one per object) gives
    every direct call left after optimisation and every function's frame
    (the .su figure); a frame that is not 'static' fails the check;
  * functions without a .ci node (newlib's libm, memcpy, memset, libgcc):
    the linked image is disassembled (arm-none-eabi-objdump) and each
    function's frame is the sum of every sp decrement in it (push, vpush,
    stmdb sp!, str/strd ...[sp, #-n]!, sub sp, #n), its calls are its bl/blx
    <symbol> and its tail branches b/b.w to another function's symbol;
  * every function reachable from the entries is also scanned in the image
    for indirect transfers (blx rN, bx rN other than bx lr, mov pc / ldr pc):
    any one found fails the check, as does recursion (a cycle in the graph)
    and a call whose target is neither a .ci node nor a symbol of the image.

Figures (bytes on the M4F):
  isr      worst path from --entry (the period task run by the timer ISR)
  bg       worst path from --background at the moment the interrupt hits
           (main's own frame for the F28335 main, which is not built for the
           M4F, is given with --c28x-main-frame-bytes)
Exit status: 0 within every budget, 1 a budget exceeded or the graph not
provable, 2 bad input (missing file, unknown entry).
"""
import argparse
import json
import os
import re
import subprocess
import sys

NODE_RE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE_RE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME_RE = re.compile(r'\\n(\d+) bytes \(([a-z,]+)\)')


def fail_input(msg):
    print(f"stack_bound: {msg}", file=sys.stderr)
    sys.exit(2)


def load_ci(build, ci_dirs):
    """{name: (frame, qualifier, file)}, {name: set(callees)}, duplicates."""
    frames, calls, dups = {}, {}, set()
    files = []
    for d in ci_dirs:
        top = os.path.join(build, d)
        if not os.path.isdir(top):
            fail_input(f"{top}: not a directory (is the arm-m4f build complete?)")
        for root, dirs, names in os.walk(top):
            files += [os.path.join(root, n) for n in names if n.endswith(".ci")]
    if not files:
        fail_input(f"no .ci files under {build} (build with -fcallgraph-info=su)")
    for path in sorted(files):
        text = open(path, encoding="utf-8", errors="replace").read()
        for title, label in NODE_RE.findall(text):
            m = FRAME_RE.search(label)
            if not m:
                continue  # an external declaration, not a definition
            if title in frames and frames[title][2] != path:
                dups.add(title)
                frames[title] = (max(frames[title][0], int(m.group(1))), frames[title][1], path)
            else:
                frames[title] = (int(m.group(1)), m.group(2), path)
            calls.setdefault(title, set())
        for src, dst in EDGE_RE.findall(text):
            calls.setdefault(src, set()).add(dst)
    return frames, calls, dups, len(files)


FUNC_HDR = re.compile(r'^([0-9a-f]+) <([^>]+)>:$')
INSN = re.compile(r'^\s*([0-9a-f]+):\s+(\S+)(?:\s+(.*))?$')
JUMP_TABLE = re.compile(r'^pc, \[(r\d+), (r\d+), lsl #2\]$')
REGLIST = re.compile(r'\{([^}]*)\}')


def reg_count(lst):
    n = 0
    for part in lst.split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b[1:]) - int(a[1:]) + 1
        elif part:
            n += 1
    return n


def disassemble(objdump, elf):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], capture_output=True, text=True)
    if out.returncode != 0:
        fail_input(f"{objdump} -d {elf} failed: {out.stderr.strip()}")
    funcs, cur = {}, None
    for line in out.stdout.splitlines():
        m = FUNC_HDR.match(line)
        if m:
            cur = m.group(2)
            funcs[cur] = []
            continue
        m = INSN.match(line)
        if m and cur is not None:
            funcs[cur].append((m.group(2), (m.group(3) or "").split(";")[0].strip(), int(m.group(1), 16)))
    return funcs


def analyse_asm(insns, names, tables=None):
    """(frame bytes, callees, indirect transfers, dynamic sp adjustments).
    A switch's jump table (ldr pc, [rB, rI, lsl #2] followed by .word
    entries) counts as resolved when every entry lies inside the function;
    ldr pc, [sp], #4 and pop {..., pc} are returns."""
    frame, callees, indirect, dynamic = 0, set(), [], []
    lo = insns[0][2] if insns else 0
    hi = insns[-1][2] + 4 if insns else 0
    for i, (op, args, addr) in enumerate(insns):
        base = op.split(".")[0]
        if base in ("push", "stmdb") and ("sp!" in args or base == "push"):
            m = REGLIST.search(args)
            frame += 4 * reg_count(m.group(1)) if m else 0
        elif base == "vpush":
            m = REGLIST.search(args)
            regs = m.group(1) if m else ""
            frame += (8 if regs.strip().startswith("d") else 4) * reg_count(regs)
        elif base in ("str", "strd") and re.search(r'\[sp, #-(\d+)\]!', args):
            frame += int(re.search(r'\[sp, #-(\d+)\]!', args).group(1))
        elif base in ("sub", "subw") and re.match(r'sp, (sp, )?#', args):
            frame += int(re.search(r'#(\d+)', args).group(1))
        elif base in ("sub", "subw") and args.startswith("sp,"):
            dynamic.append(f"{op} {args}")
        elif base in ("mov", "add") and args.startswith("sp,") and "#" not in args and args != "sp, r7":
            dynamic.append(f"{op} {args}")
        if base in ("bl", "blx") or base == "b" or base.startswith("b") and base[1:] in (
                "eq", "ne", "cs", "cc", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le"):
            m = re.search(r'<([^>+]+)>', args)
            if m:
                tgt = m.group(1)
                if base in ("bl", "blx") or tgt in names:
                    callees.add(tgt)
            elif base in ("blx",):
                indirect.append(f"{op} {args}")
        if base in ("bx",) and args != "lr":
            indirect.append(f"{op} {args}")
        if base == "ldr" and JUMP_TABLE.match(args):
            entries = []
            for op2, args2, _ in insns[i + 1:]:
                if op2 != ".word":
                    break
                entries.append(int(args2.split()[0], 16) & ~1)
            if entries and all(lo <= e < hi for e in entries):
                if tables is not None:
                    tables.append(f"{addr:#x}: {len(entries)} targets inside the function")
            else:
                indirect.append(f"{op} {args}")
        elif base == "ldr" and args == "pc, [sp], #4":
            pass  # return
        elif base in ("mov", "ldr", "ldm") and re.match(r'pc,', args):
            indirect.append(f"{op} {args}")
    return frame, callees, indirect, dynamic


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--entry", default="c28x_timer0_isr")
    ap.add_argument("--ci-dirs", default="firmware,hal/c28x,hal/arm_m4f/CMakeFiles/abs_bcu_m4f_pil.dir",
                    help="directories under --build whose .ci files are the image's objects")
    ap.add_argument("--background", default="c28x_background_once",
                    help="what main runs with interrupts on (worst path, below the ISR)")
    ap.add_argument("--preempted-frames", default="c28x_bcu_unit_init",
                    help="functions that enable interrupts in their own body: their own frame is below the ISR")
    ap.add_argument("--c28x-main-frame-bytes", type=int, default=32,
                    help="allowance for main's own frame (c28x_main.c is device-only; no locals but saved registers)")
    ap.add_argument("--infeasible", action="append", default=[],
                    help="CALLER:CALLEE edge left out of the second ('argued') bound; give the reason in docs/dsp.md")
    ap.add_argument("--m4f-stack-bytes", type=int, default=0x4000, help="_stack_size of mps2_an386.ld")
    ap.add_argument("--c28x-stack-words", type=int, default=0x400, help="--stack_size of the F28335 link")
    ap.add_argument("--c28x-isr-context-words", type=int, default=64)
    ap.add_argument("--words-per-m4f-byte", type=float, default=1.0)
    ap.add_argument("--json")
    a = ap.parse_args()

    for p in (a.build, a.elf):
        if not os.path.exists(p):
            fail_input(f"{p}: not found")
    frames, calls, dups, n_ci = load_ci(a.build, [d for d in a.ci_dirs.split(',') if d])
    asm = disassemble(a.objdump, a.elf)
    names = set(asm)
    problems = []
    resolved_by_asm = {}
    jump_tables = {}
    checked_asm = []

    def node(fn):
        """(frame, callees, origin) of fn, or None."""
        if fn in frames:
            if frames[fn][1] != "static":
                problems.append(f"{fn}: frame is {frames[fn][1]} ({frames[fn][2]})")
            return frames[fn][0], calls.get(fn, set()), "ci"
        if fn in asm:
            tabs = []
            fr, cs, ind, dyn = analyse_asm(asm[fn], names, tabs)
            if tabs:
                jump_tables[fn] = ", ".join(tabs)
            for i in ind:
                problems.append(f"{fn}: indirect transfer '{i}' in the image")
            for d in dyn:
                problems.append(f"{fn}: stack pointer set from a register '{d}'")
            resolved_by_asm[fn] = fr
            return fr, cs, "elf"
        return None

    memo, on_path = {}, []
    cut = set()

    def worst(fn):
        if fn in on_path:
            problems.append("recursion: " + " -> ".join(on_path[on_path.index(fn):] + [fn]))
            return 0, [fn]
        if fn in memo:
            return memo[fn]
        info = node(fn)
        if info is None:
            problems.append(f"{fn}: called but neither in a .ci file nor in {os.path.basename(a.elf)}")
            memo[fn] = (0, [fn + "?"])
            return memo[fn]
        fr, cs, _ = info
        # The image's own copy of a project function must not call more than
        # the .ci says (a check that no indirect call hides in it).
        if fn in frames and fn in asm:
            tabs = []
            _, _, ind, _ = analyse_asm(asm[fn], names, tabs)
            if tabs:
                jump_tables[fn] = ", ".join(tabs)
            for i in ind:
                problems.append(f"{fn}: indirect transfer '{i}' in the image")
        on_path.append(fn)
        best, best_path = 0, []
        for c in sorted(cs):
            if (fn, c) in cut:
                continue
            d, p = worst(c)
            if d > best:
                best, best_path = d, p
        on_path.pop()
        memo[fn] = (fr + best, [fn] + best_path)
        return memo[fn]

    if a.entry not in frames:
        fail_input(f"entry {a.entry} has no frame in the .ci files")
    def bounds():
        isr, isr_path = worst(a.entry)
        bg, bg_path = worst(a.background)
        for r in [r for r in a.preempted_frames.split(",") if r]:
            if r not in frames:
                fail_input(f"{r} has no frame in the .ci files")
            if frames[r][0] > bg:
                bg, bg_path = frames[r][0], [f"{r}({frames[r][0]}, own frame)"]
        return isr, isr_path, bg, bg_path

    def fmt(path):
        return " -> ".join(f if f.endswith(")") else
                          f"{f}({frames[f][0] if f in frames else resolved_by_asm.get(f, '?')})" for f in path)

    # Self-check of the disassembly reading: for every project function in
    # the image it must find exactly GCC's own .su frame.
    for fn in sorted(frames):
        if fn in asm:
            fr_asm = analyse_asm(asm[fn], names)[0]
            if fr_asm != frames[fn][0]:
                problems.append(f"{fn}: disassembly gives {fr_asm} B, .su {frames[fn][0]} B (the reader is wrong)")
            checked_asm.append(fn)

    isr, isr_path, bg, bg_path = bounds()
    step, step_path = worst("abs_bcu_step")
    reach = sorted(memo)
    main_frame = a.c28x_main_frame_bytes
    m4f_exc_frame = 104  # exception entry with FP context: 26 words, plus 4 B alignment pad = 108 at most
    m4f_exc_frame = 108
    m4f_total = main_frame + bg + m4f_exc_frame + isr
    full = (isr, isr_path, bg, bg_path)
    for e in a.infeasible:
        if ":" not in e:
            fail_input(f"--infeasible {e}: expected CALLER:CALLEE")
        cut.add(tuple(e.split(":", 1)))
    if cut:
        memo.clear()
        isr2, isr_path2, bg2, bg_path2 = bounds()
    else:
        isr2, isr_path2, bg2, bg_path2 = full
    arg_bytes = main_frame + bg2 + isr2
    c28x_words = a.words_per_m4f_byte * arg_bytes + a.c28x_isr_context_words

    print(f"stack_bound: {n_ci} .ci files, {len(frames)} project functions, "
          f"{len(reach)} functions reachable from {a.entry} and the background")
    print(f"  disassembly reader checked against .su on {len(checked_asm)} project functions of the image")
    print("  resolved from the image's disassembly (no .ci): " +
          (", ".join(f"{k} {v} B" for k, v in sorted(resolved_by_asm.items())) or "none"))
    print("  switch jump tables (ldr pc, [rB, rI, lsl #2]) resolved: " +
          ("; ".join(f"{k}: {v}" for k, v in sorted(jump_tables.items())) or "none"))
    if dups:
        print("  names defined in more than one object (largest frame taken): " + ", ".join(sorted(dups)))
    print(f"  abs_bcu_step worst path {step} B: {fmt(step_path)}")
    print(f"  {a.entry} worst path {isr} B: {fmt(isr_path)}")
    print(f"  background below the ISR {bg} B: {fmt(bg_path)}; main's frame allowance {main_frame} B")
    print(f"  M4F: main {main_frame} + background {bg} + exception frame {m4f_exc_frame} + ISR {isr} "
          f"= {m4f_total} B of {a.m4f_stack_bytes} B ({100.0 * m4f_total / a.m4f_stack_bytes:.1f} %)")
    if cut:
        print(f"  without the argued-infeasible edges {sorted(cut)}: ISR {isr2} B ({fmt(isr_path2)}), "
              f"background {bg2} B")
    print(f"  F28335 estimate: {a.words_per_m4f_byte:g} word per M4F byte x (main {main_frame} + background {bg2} "
          f"+ ISR {isr2} = {arg_bytes} B) + {a.c28x_isr_context_words} words ISR context = {c28x_words:.0f} words of "
          f"{a.c28x_stack_words} (--stack_size=0x{a.c28x_stack_words:x}) "
          f"({100.0 * c28x_words / a.c28x_stack_words:.1f} %)")
    status = 0
    for p in sorted(set(problems)):
        print(f"stack_bound: FAIL: {p}")
        status = 1
    if m4f_total > a.m4f_stack_bytes:
        print(f"stack_bound: FAIL: M4F bound {m4f_total} B exceeds the image's stack {a.m4f_stack_bytes} B")
        status = 1
    if c28x_words > a.c28x_stack_words:
        print(f"stack_bound: FAIL: F28335 estimate {c28x_words:.0f} words exceeds --stack_size {a.c28x_stack_words} words")
        status = 1
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"entry": a.entry, "isr_bytes": isr, "isr_path": isr_path, "step_bytes": step,
                       "background_bytes": bg, "main_frame_bytes": main_frame, "m4f_total_bytes": m4f_total,
                       "argued_isr_bytes": isr2, "argued_background_bytes": bg2, "infeasible": sorted(cut),
                       "c28x_estimate_words": c28x_words, "c28x_stack_words": a.c28x_stack_words,
                       "resolved_by_image": resolved_by_asm, "reachable": reach,
                       "problems": sorted(set(problems))}, f, indent=1)
    print("stack_bound: " + ("PASS" if status == 0 else "FAIL"))
    return status


if __name__ == "__main__":
    sys.exit(main())
