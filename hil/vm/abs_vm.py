#!/usr/bin/env python3
"""abs-vm: the SocketCAN HIL run inside a QEMU virtual machine (docs/hil.md).

The kernels of the build machines have no CAN support, so this boots Debian's
stock kernel (package linux-image-amd64, fetched with `apt-get download` into a
cache directory and reused) under QEMU/TCG with an initramfs assembled here:

  busybox (static), the kernel's own can, can-raw, can-dev and vcan modules
  (plus virtio-blk for the results disk) with their dependencies, abs-vm-tool
  (static: vcan creation, candump logger, CAN_RAW ping), and the project's
  abs-bcu and abs-plant with the shared libraries ldd lists and the loader.

Inside, hil/vm/init.sh creates vcan0 and runs the scenario over SocketCAN in each
mode (lockstep, realtime) with the command lines abs-hil uses, recording the bus
in candump log format; the results go back as a tar archive written onto a raw
disk image. A VM failure, a kernel panic or a timeout is a clear error and a
nonzero exit.

  abs_vm.py run  [--build build/host] [--scenario hil/scenarios/dry.toml]
                 [--modes lockstep,realtime,free_running] [--algorithm NAME]
                 [--python-can [--python build/pyvenv/bin/python]] --out DIR
  abs_vm.py smoke [--count 2000] --out DIR     CAN_RAW ping over vcan0 only
  abs_vm.py kernel                              fetch (or show) the cached kernel and its PVH vmlinux

free_running is abs-bcu --no-harness against abs-plant --free-running (real time,
no HIL_TICK/HIL_ACK, issue 15). --python-can shares the host's / read-only into
the VM over virtio-9p and runs python-can's stock socketcan interface
(hil/vm/pycan_client.py) beside each run, with the host's python in a chroot.

DIR gets console.log, vm.json (timings, status) and, per mode, MODE/record.json,
summary.txt, trace.csv, timing.json, bus.log (candump -L format), *.err, and with
--python-can MODE/pycan.blf, MODE/pycan.asc, MODE/pycan.json.
Exit status: 0 ok, 1 a run failed inside the VM, 2 usage, 3 VM/boot/setup error.
"""

import argparse
import gzip
import io
import json
import os
import pathlib
import queue
import re
import shutil
import stat
import subprocess
import sys
import tarfile
import threading
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
HERE = pathlib.Path(__file__).resolve().parent
KERNEL_META = "linux-image-amd64"
CAN_MODULES = ["can", "can-raw", "can-dev", "vcan"]
DISK_MODULES = ["virtio_pci", "virtio_blk"]
# the host's root filesystem over virtio-9p, for the host's python (--python-can)
NINEP_MODULES = ["9p", "9pnet_virtio"]
MODES = ("lockstep", "realtime", "free_running")
PROG = "abs-vm"


class VmError(Exception):
    """Setup, boot or VM failure: exit 3."""


class UsageError(Exception):
    """A bad option or a missing input file: exit 2."""


def log(msg):
    print("%s: %s" % (PROG, msg), file=sys.stderr, flush=True)


def sh(cmd, cwd=None, check=True):
    p = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise VmError("'%s' failed (exit %d): %s" % (" ".join(str(c) for c in cmd), p.returncode,
                                                     (p.stderr or p.stdout).strip()[-800:]))
    return p


# --- the kernel ------------------------------------------------------------------


def _download(pkg, cache):
    """apt-get download PKG into cache; runs apt-get update once if apt does not know it."""
    p = sh(["apt-get", "download", pkg], cwd=cache, check=False)
    if p.returncode != 0 and os.geteuid() == 0:
        log("apt-get download %s failed; running apt-get update once" % pkg)
        sh(["apt-get", "update", "-q"])
        p = sh(["apt-get", "download", pkg], cwd=cache, check=False)
    if p.returncode != 0:
        raise VmError("cannot fetch the kernel package %s with apt-get download: %s" % (pkg, p.stderr.strip()[-500:]))
    debs = sorted(cache.glob(pkg + "_*.deb"), key=lambda f: f.stat().st_mtime)
    if not debs:
        raise VmError("apt-get download %s left no .deb in %s" % (pkg, cache))
    return debs[-1]


def fetch_kernel(cache, refresh=False):
    """Returns (vmlinuz, modules dir, release). The extracted kernel in cache is reused."""
    cache.mkdir(parents=True, exist_ok=True)
    if not refresh:
        have = sorted(cache.glob("kernel-*/boot/vmlinuz-*"))
        if have:
            vmlinuz = have[-1]
            release = vmlinuz.name[len("vmlinuz-"):]
            root = vmlinuz.parent.parent
            return vmlinuz, root / "lib" / "modules" / release, release
    log("fetching %s with apt-get download into %s" % (KERNEL_META, cache))
    meta = _download(KERNEL_META, cache)
    depends = sh(["dpkg-deb", "-f", meta, "Depends"]).stdout.strip()
    m = re.search(r"(linux-image-[0-9][^\s,(]*)", depends)
    if not m:
        raise VmError("%s depends on no versioned kernel package (Depends: %r)" % (meta.name, depends))
    deb = _download(m.group(1), cache)
    release = m.group(1)[len("linux-image-"):]
    root = cache / ("kernel-" + release)
    tmp = cache / ("kernel-" + release + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    sh(["dpkg-deb", "-x", deb, tmp])
    vmlinuz = tmp / "boot" / ("vmlinuz-" + release)
    if not vmlinuz.exists():
        raise VmError("%s has no boot/vmlinuz-%s" % (deb.name, release))
    shutil.rmtree(root, ignore_errors=True)
    tmp.rename(root)
    for f in (meta, deb):
        f.unlink()  # the extracted tree is the cache
    log("kernel %s cached in %s" % (release, root))
    return root / "boot" / ("vmlinuz-" + release), root / "lib" / "modules" / release, release


def boot_image(vmlinuz):
    """The kernel QEMU boots: the ELF vmlinux inside vmlinuz (xz in Debian's), extracted once
    beside it, when it has a PVH entry (XEN_ELFNOTE_PHYS32_ENTRY: QEMU then jumps straight into
    it); vmlinuz itself otherwise. Under TCG with the instruction clock the kernel's own
    decompressor took 5-7 s of wall time at every boot (2026-12-21, by hand with this module's
    qemu command line and a busybox init that powers off, not by a command of the project: 14.7 s
    from vmlinuz, 9.2 s from vmlinux; the vm tests' own boot-to-init figure, vm.json
    boot_to_init_s, went from 15-18 s to 5-6 s)."""
    vmlinux = vmlinuz.with_name("vmlinux-pvh" + vmlinuz.name[len("vmlinuz"):])
    if vmlinux.exists():
        return vmlinux
    data = vmlinuz.read_bytes()
    at = data.find(b"\xfd7zXZ\x00")
    if at < 0:
        return vmlinuz
    import lzma
    try:
        elf = lzma.LZMADecompressor().decompress(data[at:])
    except lzma.LZMAError:
        return vmlinuz
    # an x86-64 ELF whose notes hold type 18 (PHYS32_ENTRY) of owner "Xen"
    if elf[:4] != b"\x7fELF" or not _has_pvh_note(elf):
        return vmlinuz
    tmp = vmlinux.with_name(vmlinux.name + ".tmp")
    tmp.write_bytes(elf)
    tmp.rename(vmlinux)
    log("kernel: %s extracted from %s for a PVH boot" % (vmlinux.name, vmlinuz.name))
    return vmlinux


def _has_pvh_note(elf):
    """True when the ELF64 image has a PT_NOTE with owner "Xen" and type 18."""
    import struct
    if len(elf) < 64 or elf[4] != 2:
        return False
    phoff, = struct.unpack_from("<Q", elf, 0x20)
    phentsize, phnum = struct.unpack_from("<HH", elf, 0x36)
    for k in range(phnum):
        p_type, _, p_offset, _, _, p_filesz = struct.unpack_from("<IIQQQQ", elf, phoff + k * phentsize)
        if p_type != 4:  # PT_NOTE
            continue
        off, end = p_offset, p_offset + p_filesz
        while off + 12 <= end:
            namesz, descsz, ntype = struct.unpack_from("<III", elf, off)
            name = elf[off + 12:off + 12 + namesz].rstrip(b"\x00")
            if name == b"Xen" and ntype == 18:
                return True
            off += 12 + ((namesz + 3) & ~3) + ((descsz + 3) & ~3)
    return False


def _modinfo(path):
    """The .modinfo strings of a .ko as a dict (depends, vermagic, ...)."""
    data = path.read_bytes()
    info = {}
    for key in (b"depends=", b"vermagic=", b"name="):
        i = data.find(b"\0" + key)
        if i >= 0:
            j = data.index(b"\0", i + 1)
            info[key[:-1].decode()] = data[i + 1 + len(key):j].decode(errors="replace")
    return info


def module_closure(moddir, release, wanted):
    """Module files of wanted plus their dependencies (from each module's
    .modinfo, as modules.dep would list them), in load order."""
    index = {}
    for ko in moddir.rglob("*.ko"):
        index[ko.name[:-3].replace("-", "_")] = ko
    order, seen = [], set()

    def visit(name, chain):
        key = name.replace("-", "_")
        if key in seen:
            return
        if key not in index:
            raise VmError("kernel %s has no module %s (needed by %s)" % (release, name, " <- ".join(chain) or "the VM"))
        info = _modinfo(index[key])
        vermagic = info.get("vermagic", "")
        if not vermagic.startswith(release + " "):
            raise VmError("module %s is for %r, not kernel %s" % (name, vermagic, release))
        seen.add(key)
        for dep in filter(None, info.get("depends", "").split(",")):
            visit(dep, chain + [name])
        order.append(index[key])

    for name in wanted:
        visit(name, [])
    return order


# --- user space ----------------------------------------------------------------------


def ldd_closure(binaries):
    """Shared libraries and the loader the binaries need: [(path in VM, host file)]."""
    libs = {}
    for b in binaries:
        p = sh(["ldd", b], check=False)
        if "not a dynamic executable" in (p.stdout + p.stderr):
            continue
        if p.returncode != 0:
            raise VmError("ldd %s failed: %s" % (b, p.stderr.strip()))
        for line in p.stdout.splitlines():
            line = line.strip()
            m = re.match(r"\S+ => (/\S+) \(0x", line) or re.match(r"(/\S+) \(0x", line)
            if m:
                libs[m.group(1)] = pathlib.Path(m.group(1)).resolve()
            elif "=> not found" in line:
                raise VmError("%s: shared library not found: %s" % (b, line))
    return sorted(libs.items())


class Cpio:
    """A gzip-compressed newc cpio archive (the initramfs format), built in memory."""

    def __init__(self):
        self.buf = io.BytesIO()
        self.ino = 1
        self.dirs = set()

    def _entry(self, name, mode, data=b""):
        name_b = name.encode() + b"\0"
        hdr = "070701" + "".join("%08X" % v for v in (
            self.ino, mode, 0, 0, 1, 0, len(data), 0, 0, 0, 0, len(name_b), 0))
        self.ino += 1
        self.buf.write(hdr.encode() + name_b)
        self.buf.write(b"\0" * ((4 - (110 + len(name_b)) % 4) % 4))
        self.buf.write(data)
        self.buf.write(b"\0" * ((4 - len(data) % 4) % 4))

    def mkdir(self, path):
        path = path.strip("/")
        parts = path.split("/")
        for i in range(1, len(parts) + 1):
            d = "/".join(parts[:i])
            if d and d not in self.dirs:
                self.dirs.add(d)
                self._entry(d, stat.S_IFDIR | 0o755)

    def file(self, path, data, mode=0o644):
        path = path.strip("/")
        self.mkdir(os.path.dirname(path))
        self._entry(path, stat.S_IFREG | mode, data)

    def symlink(self, path, target):
        path = path.strip("/")
        self.mkdir(os.path.dirname(path))
        self._entry(path, stat.S_IFLNK | 0o777, target.encode())

    def finish(self):
        self._entry("TRAILER!!!", 0)
        return gzip.compress(self.buf.getvalue(), compresslevel=6)


def stripped(path, tmpdir):
    """The binary without its debug sections (smaller initramfs, same code)."""
    out = tmpdir / (path.name + ".stripped")
    if shutil.which("objcopy") and sh(["objcopy", "--strip-debug", path, out], check=False).returncode == 0:
        return out.read_bytes()
    return path.read_bytes()


def find_tool(build, tool):
    """abs-vm-tool: given, in the build tree, or in build/host."""
    for cand in ([pathlib.Path(tool)] if tool else []) + [build / "hil" / "vm" / "abs-vm-tool",
                                                          REPO / "build" / "host" / "hil" / "vm" / "abs-vm-tool"]:
        if cand.exists():
            return cand.resolve()
    return build / "hil" / "vm" / "abs-vm-tool"


def build_initramfs(kernel, build, tool, conf, scenario_files, workdir):
    vmlinuz, moddir, release = kernel
    bcu = build / "hil" / "bcu" / "abs-bcu"
    plant = build / "hil" / "plant" / "abs-plant"
    busybox = pathlib.Path(shutil.which("busybox") or "/bin/busybox")
    need = [(tool, "cmake --build %s (target abs-vm-tool)" % build)]
    if conf["SMOKE"] != "1":
        need += [(bcu, "cmake --build %s (abs-bcu)" % build), (plant, "cmake --build %s (abs-plant)" % build)]
    for f, how in need:
        if not f.exists():
            raise VmError("%s is missing: %s" % (f, how))
    if not busybox.exists() or "=>" in sh(["ldd", busybox], check=False).stdout:
        raise VmError("%s is not a static busybox: install busybox-static (cmake/install-deps.sh)" % busybox)

    c = Cpio()
    for d in ("bin", "dev", "proc", "sys", "tmp", "out", "lib/modules"):
        c.mkdir(d)
    c.file("bin/busybox", busybox.read_bytes(), 0o755)
    applets = sh([busybox, "--list"]).stdout.split()
    for a in applets:
        if a != "busybox":
            c.symlink("bin/" + a, "busybox")
    c.file("bin/abs-vm-tool", tool.read_bytes(), 0o755)
    bins = [tool]
    if conf["SMOKE"] != "1":
        c.file("bin/abs-bcu", stripped(bcu, workdir), 0o755)
        c.file("bin/abs-plant", stripped(plant, workdir), 0o755)
        bins += [bcu, plant]
        sim = build / "hil" / "abs-sim"
        if conf.get("EXEC") and sim.exists():  # for --exec experiments: the in-process loop too
            c.file("bin/abs-sim", stripped(sim, workdir), 0o755)
            bins.append(sim)
    for vm_path, host in ldd_closure(bins):
        c.file(vm_path, host.read_bytes(), 0o755)
    mods = module_closure(moddir, release, CAN_MODULES + DISK_MODULES +
                          (NINEP_MODULES if conf.get("HOSTROOT") == "1" else []))
    listing = []
    for ko in mods:
        rel = ko.relative_to(moddir).as_posix()
        c.file("lib/modules/" + rel, ko.read_bytes())
        listing.append(rel)
    c.file("modules.list", ("\n".join(listing) + "\n").encode())
    for f in scenario_files:  # at their host paths, so relative aircraft_file references still resolve
        c.file(str(f), f.read_bytes())
    c.file("vm.conf", "".join("%s=%s\n" % (k, shell_quote(v)) for k, v in conf.items()).encode())
    c.file("init", (HERE / "init.sh").read_bytes(), 0o755)
    c.file("etc/passwd", b"root:x:0:0:root:/:/bin/sh\n")
    img = workdir / "initramfs.gz"
    img.write_bytes(c.finish())
    return img, [ko.name for ko in mods]


def shell_quote(v):
    return "'" + str(v).replace("'", "'\\''") + "'"


def source_dir(build):
    """The source tree the build was configured from (its compiled-in paths point there)."""
    cache = build / "CMakeCache.txt"
    if cache.exists():
        m = re.search(r"^CMAKE_HOME_DIRECTORY:INTERNAL=(.*)$", cache.read_text(), re.MULTILINE)
        if m:
            return pathlib.Path(m.group(1))
    return REPO


def scenario_files(scenario, build):
    """The scenario file, the aircraft and BCU parameter files it names, and the
    reference aircraft and BCU parameter files the build's plant reads by default
    (plant_host/params, hil/bcu/params)."""
    src = source_dir(build)
    files = [scenario] + sorted((src / "plant_host" / "params").glob("*.toml")) + \
        sorted((src / "hil" / "bcu" / "params").glob("*.toml"))
    try:
        import tomllib
        with open(scenario, "rb") as f:
            t = tomllib.load(f)
        for rel in (t.get("scenario", {}).get("aircraft_file"), t.get("controller", {}).get("parameters")):
            if rel:
                p = pathlib.Path(rel)
                files.append((p if p.is_absolute() else scenario.parent / p).resolve())
    except ImportError:
        pass
    return files


# --- QEMU ------------------------------------------------------------------------------


# With the instruction clock, the calibration of the local APIC timer at boot took 4 s of wall
# time (a boot to a trivial init: 9.2 s with it, 4.6 s without, 2026-12-21, timed by hand as in
# boot_image); the guest's clock
# events then come from the HPET, in one-shot mode as before (high-resolution timers).
GUEST_CLOCK_ARGS = "noapictimer "


def qemu_command(vmlinuz, initrd, disk, memory, smp, cpu, extra_args, icount=None, hostroot=False):
    qemu = shutil.which("qemu-system-x86_64")
    if not qemu:
        raise VmError("qemu-system-x86_64 not found: install qemu-system-x86 (cmake/install-deps.sh)")
    # icount: the guest's clock is its instruction count (2^shift ns each) and
    # idle time is skipped (sleep=off), so host load slows the VM's wall time
    # but cannot make the guest's deadlines late (docs/hil.md "Guest time")
    timing = ["-icount", "shift=%d,sleep=off" % icount] if icount is not None else []
    # --python-can: the host's / read-only over virtio-9p (multidevs=remap: inode numbers of
    # different host file systems cannot collide in the guest)
    share = ["-virtfs", "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap"] \
        if hostroot else []
    return [qemu, "-accel", "tcg", "-cpu", cpu, "-m", memory, "-smp", str(smp)] + timing + share + [
            "-nographic", "-no-reboot", "-nodefaults", "-serial", "stdio", "-monitor", "none",
            "-kernel", str(vmlinuz), "-initrd", str(initrd),
            "-drive", "file=%s,format=raw,if=virtio,cache=unsafe" % disk,
            "-append", ("console=ttyS0 panic=-1 oops=panic quiet loglevel=4 mitigations=off " +
                        (GUEST_CLOCK_ARGS if icount is not None else "idle=poll ") + extra_args).strip()]


def run_vm(cmd, console_path, timeout, echo):
    """Boots and follows the console. Returns (events, end_status, lines)."""
    log("booting: " + " ".join(cmd))
    t_start = time.monotonic()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    q = queue.Queue()

    def reader():
        for raw in iter(proc.stdout.readline, b""):
            q.put((time.monotonic(), raw.decode(errors="replace").rstrip("\r\n")))
        q.put((time.monotonic(), None))

    threading.Thread(target=reader, daemon=True).start()
    events, lines, end, panic = [], [], None, None
    deadline = t_start + timeout
    with open(console_path, "w") as con:
        while True:
            try:
                t, line = q.get(timeout=max(0.05, min(1.0, deadline - time.monotonic())))
            except queue.Empty:
                if time.monotonic() >= deadline:
                    proc.kill()
                    proc.wait()
                    raise VmError("timeout: the VM did not finish within %d s (console: %s); last lines:\n  %s" %
                                  (timeout, console_path, "\n  ".join(lines[-15:])))
                continue
            if line is None:
                break
            rel = t - t_start
            con.write("[%8.3f] %s\n" % (rel, line))
            con.flush()
            i = line.find("ABS-VM")
            if i > 0:  # glued to the firmware's last screen-control codes
                line = line[i:]
            lines.append(line)
            if echo or line.startswith(("ABS-VM", "Kernel panic", "---[ end Kernel panic")):
                print("  vm %7.2f s | %s" % (rel, line), file=sys.stderr, flush=True)
            if line.startswith("ABS-VM"):
                events.append((rel, line))
            if "Kernel panic" in line and panic is None:
                panic = line.strip()
            m = re.match(r"ABS-VM-END (\w+)", line)
            if m:
                end = m.group(1)
        rc = proc.wait()
    wall = time.monotonic() - t_start
    if panic:
        raise VmError("kernel panic in the VM: %s (console: %s); last lines:\n  %s" %
                      (panic, console_path, "\n  ".join(lines[-15:])))
    if end is None:
        raise VmError("the VM stopped (qemu exit %d) without finishing its runs (console: %s); last lines:\n  %s" %
                      (rc, console_path, "\n  ".join(lines[-15:])))
    return events, end, wall


def unpack_results(disk, out):
    try:
        with tarfile.open(disk, "r:") as tf:
            members = [m for m in tf.getmembers() if m.isfile() or m.isdir()]
            for m in members:
                if m.name.startswith("/") or ".." in pathlib.PurePosixPath(m.name).parts:
                    raise VmError("unsafe path in the results archive: %s" % m.name)
            tf.extractall(out, members=members)
    except tarfile.TarError as e:
        raise VmError("the results disk holds no readable archive (%s): the VM did not write its results" % e)


def parse_times(out):
    times = {}
    f = out / "vm-times.txt"
    if f.exists():
        for line in f.read_text().splitlines():
            k, _, v = line.partition("=")
            try:
                times[k] = float(v)
            except ValueError:
                pass
    return times


# --- commands ----------------------------------------------------------------------------


def cmd_vm(args, smoke):
    """One VM at a time per kernel cache: two guests on a 2-core host ruin each
    other's real time, and parallel runs of one build tree share its OUT."""
    import fcntl
    check_options(args, smoke)
    cache = pathlib.Path(args.cache).resolve()
    cache.mkdir(parents=True, exist_ok=True)
    with open(cache / ".vm.lock", "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            log("another VM run holds %s: waiting" % (cache / ".vm.lock"))
            fcntl.flock(lock, fcntl.LOCK_EX)
        return _cmd_vm(args, smoke)


def check_options(args, smoke):
    """The options that need no VM, checked before anything is touched."""
    if smoke:
        return
    for m in [m for m in args.modes.split(",") if m] or [""]:
        if m not in MODES:
            raise UsageError("--modes: any of %s, got %r" % (", ".join(MODES), m))
    if not pathlib.Path(args.scenario).exists():
        raise UsageError("no scenario file %s" % pathlib.Path(args.scenario).resolve())
    if args.player_periods < 0:
        raise UsageError("--player-periods: must be >= 0, got %d" % args.player_periods)
    if args.python_can:
        python = pathlib.Path(os.path.abspath(args.python))
        if not python.exists():
            raise UsageError("--python: no interpreter %s (cmake/install-deps.sh makes build/pyvenv)" % python)
        if "lockstep" not in args.modes.split(",") and args.player_periods:
            raise UsageError("--player-periods plays a lockstep run's frames: --modes must include lockstep")
    elif args.player_periods:
        raise UsageError("--player-periods needs --python-can")


def _cmd_vm(args, smoke):
    out = pathlib.Path(args.out).resolve()
    build = pathlib.Path(args.build).resolve()
    cache = pathlib.Path(args.cache).resolve()
    if out.exists():
        for name in MODES + ("smoke", "player"):
            shutil.rmtree(out / name, ignore_errors=True)
        for name in ("vm.json", "console.log", "vm-times.txt", "iface.txt"):
            (out / name).unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    work = out / ".vm"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    t0 = time.monotonic()

    kernel = fetch_kernel(cache, args.refresh_kernel)
    conf = {"IFACE": args.iface, "SMOKE": "1" if smoke else "0", "LOG_PRIO": "70", "MODES": "", "SCENARIO": "",
            "ALGARGS": "", "PING_COUNT": "0", "EXEC": args.exec,
            "PLANTARGS": "--trace-every %d" % getattr(args, "trace_every", 10),
            "HOSTROOT": "0", "PYCAN": "0", "PYTHON": "", "PYCAN_CLIENT": "", "HOSTOUT": str(out),
            "PLAYER_PERIODS": "0"}
    if not smoke and args.python_can:
        python = pathlib.Path(os.path.abspath(args.python))  # not resolved: a venv's python is a symlink
        conf.update({"HOSTROOT": "1", "PYCAN": "1", "PYTHON": str(python),
                     "PYCAN_CLIENT": str(HERE / "pycan_client.py"), "PLAYER_PERIODS": str(args.player_periods)})
    scen = []
    if smoke:
        conf["PING_COUNT"] = str(args.count)
    else:
        modes = [m for m in args.modes.split(",") if m]
        scenario = pathlib.Path(args.scenario).resolve()
        scen = scenario_files(scenario, build)
        conf.update({"MODES": " ".join(modes), "SCENARIO": str(scenario),
                     "ALGARGS": ("--algorithm " + args.algorithm) if args.algorithm else ""})
    initrd, mods = build_initramfs(kernel, build, find_tool(build, args.tool), conf, scen, work)
    t_prep = time.monotonic() - t0
    log("kernel %s, initramfs %.1f MB (modules: %s) in %.1f s" %
        (kernel[2], initrd.stat().st_size / 1e6, ", ".join(mods), t_prep))

    disk = work / "results.img"
    with open(disk, "wb") as f:
        f.truncate(256 << 20)
    image = boot_image(kernel[0])
    events, end, wall = run_vm(qemu_command(image, initrd, disk, args.memory, args.smp, args.cpu, args.kernel_args,
                                            args.icount_shift if args.clock == "icount" else None,
                                            conf["HOSTROOT"] == "1"),
                               out / "console.log", args.timeout, args.verbose)
    unpack_results(disk, out)
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)

    times = parse_times(out)
    host = {}
    for rel, line in events:
        m = re.match(r"ABS-VM: (init|start mode=(\w+)|end mode=(\w+)|smoke start|smoke end|python-can client"
                     r"|player start|player end)", line)
        if m:
            key = m.group(1).split(" ")[0] if not (m.group(2) or m.group(3)) else \
                ("start_" + m.group(2) if m.group(2) else "end_" + m.group(3))
            host.setdefault(key.replace(" ", "_"), rel)
    fails = [line for _, line in events if line.startswith("ABS-VM-FAIL")]
    summary = {"status": end, "kernel": kernel[2], "kernel_image": image.name, "failures": fails, "prepare_s": round(t_prep, 3),
               "guest_clock": ("icount shift=%d (%.3g GIPS guest, idle skipped)" %
                               (args.icount_shift, 1.0 / 2 ** args.icount_shift)) if args.clock == "icount"
               else "host",
               "vm_wall_s": round(wall, 3), "total_s": round(time.monotonic() - t0, 3),
               "boot_to_init_s": round(host.get("init", -1.0), 3), "guest_uptime": times, "runs": {}}
    if "python-can" in host:  # --python-can: boot to the first python-can client ready (wall time)
        summary["boot_to_python_s"] = round(host["python-can"], 3)
    if "player" in host:  # the events' keys are their first words: player start, player end
        ends = [rel for rel, line in events if line.startswith("ABS-VM: player end")]
        if ends:
            summary["player_wall_s"] = round(ends[0] - host["player"], 3)
    for mode in conf["MODES"].split():
        if "start_" + mode in host and "end_" + mode in host:
            summary["runs"][mode] = {"wall_s": round(host["end_" + mode] - host["start_" + mode], 3)}
    if smoke and (out / "smoke" / "ping.json").exists():
        try:
            summary["ping"] = json.loads((out / "smoke" / "ping.json").read_text())
        except ValueError:
            pass
    (out / "vm.json").write_text(json.dumps(summary, indent=2) + "\n")
    runs = ", ".join("%s %.1f s" % (k, v["wall_s"]) for k, v in summary["runs"].items())
    log("VM %s: boot to init %.1f s, %s, VM %.1f s, total %.1f s (%s)" % (
        end, summary["boot_to_init_s"], runs or ("smoke" if smoke else "no run finished"),
        wall, summary["total_s"], out / "vm.json"))
    if end != "ok":
        for f in fails:
            log("error: " + f[len("ABS-VM-FAIL: "):])
        return 1
    return 0


def main():
    ap = argparse.ArgumentParser(prog="abs_vm.py", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p):
        p.add_argument("--build", default=str(REPO / "build" / "host"), help="build tree with abs-bcu, abs-plant, abs-vm-tool")
        p.add_argument("--cache", default=str(REPO / "build" / "vm-cache"), help="kernel cache (reused between runs)")
        p.add_argument("--tool", default="", help="the static abs-vm-tool (default: BUILD/hil/vm, then build/host/hil/vm)")
        p.add_argument("--out", required=True)
        p.add_argument("--iface", default="vcan0")
        p.add_argument("--memory", default="512M")
        p.add_argument("--smp", type=int, default=1, help="vCPUs (1 measured best for real time, SPEC section 4)")
        p.add_argument("--cpu", default="max", help="QEMU CPU model (max: the host's FMA/AVX2, as libm picks them)")
        p.add_argument("--clock", choices=("icount", "host"), default="icount",
                       help="guest time: icount (default: the instruction count, 2^SHIFT ns each, idle skipped; "
                            "immune to host load) or host (the host's clock: real time only on an idle host fast "
                            "enough for TCG, docs/hil.md)")
        p.add_argument("--icount-shift", type=int, default=0, metavar="SHIFT",
                       help="with --clock icount: 2^SHIFT ns per guest instruction (0: a 1 GIPS guest)")
        p.add_argument("--kernel-args", default="", help="extra kernel command line")
        p.add_argument("--timeout", type=float, default=170.0, help="seconds for the whole VM run")
        p.add_argument("--refresh-kernel", action="store_true", help="fetch the kernel package again")
        p.add_argument("--keep", action="store_true", help="keep the initramfs and results disk in OUT/.vm")
        p.add_argument("--exec", default="", help="a shell command to run in the VM before the runs (debugging)")
        p.add_argument("--verbose", "-v", action="store_true", help="echo the whole console")

    r = sub.add_parser("run", help="the scenario over SocketCAN in the VM")
    common(r)
    r.add_argument("--scenario", default=str(REPO / "hil" / "scenarios" / "dry.toml"))
    r.add_argument("--modes", default="lockstep,realtime",
                   help="comma-separated: lockstep, realtime, free_running (abs-bcu --no-harness against "
                        "abs-plant --free-running)")
    r.add_argument("--python-can", action="store_true",
                   help="also log each mode with python-can's socketcan interface to MODE/pycan.blf and "
                        "MODE/pycan.asc, run by the host's python (--python) over a read-only 9p share of /")
    r.add_argument("--player-periods", type=int, default=0, metavar="N",
                   help="with --python-can and lockstep: after the runs, python -m can.player plays the plant-side "
                        "frames of the first N periods into a fresh abs-bcu (OUT/player/bus.log, bcu.err)")
    r.add_argument("--python", default=str(REPO / "build" / "pyvenv" / "bin" / "python"),
                   help="with --python-can: the interpreter, a host path (the project venv's)")
    r.add_argument("--algorithm", default="")
    r.add_argument("--trace-every", type=int, default=10,
                   help="trace one period in N (abs-hil --trace-every): writing the CSV every period costs "
                        "the guest more than the physics")
    s = sub.add_parser("smoke", help="CAN_RAW ping-pong over vcan0 in the VM")
    common(s)
    s.add_argument("--count", type=int, default=2000)
    k = sub.add_parser("kernel", help="fetch the kernel into the cache and print it (release, vmlinuz, "
                                      "modules, the image QEMU boots)")
    k.add_argument("--cache", default=str(REPO / "build" / "vm-cache"))
    k.add_argument("--refresh-kernel", action="store_true")
    args = ap.parse_args()
    try:
        if args.cmd == "kernel":
            vmlinuz, moddir, release = fetch_kernel(pathlib.Path(args.cache).resolve(), args.refresh_kernel)
            print("%s\n%s\n%s\n%s" % (release, vmlinuz, moddir, boot_image(vmlinuz)))
            return 0
        return cmd_vm(args, smoke=args.cmd == "smoke")
    except UsageError as e:
        log("error: %s" % e)
        return 2
    except VmError as e:
        log("error: %s" % e)
        return 3
    except KeyboardInterrupt:
        log("interrupted")
        return 130


if __name__ == "__main__":
    sys.exit(main())
