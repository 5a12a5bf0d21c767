#!/usr/bin/env python3
"""The chip's run against the host's (embedded/run.sh): u to the bit, the costs on the chip.

Reads DIR/host.csv (ehsctl replay), DIR/outputs.bin (the chip's: per row u, fault, states),
DIR/qemu.log (the program's line of costs) and the image's link map; writes DIR/chip.csv and
DIR/report.json, and prints a summary. Exit 1 when the chip's output is missing or short, when
u differs from the host's by more than the tolerance (relative), or the faults differ."""
import argparse
import json
import math
import os
import re
import struct
import sys


def read_host(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(x) for x in line.split(",")] for line in f if line.strip()]
    return header, rows


def costs(log):
    m = re.search(r"ehs_mcu: (.*)", log)
    if not m:
        return None
    words = m.group(1).split()
    out = {}
    for i in range(0, len(words) - 1, 2):
        try:
            out[words[i]] = int(words[i + 1])
        except ValueError:
            pass
    return out


HARNESS = ("startup.c.obj", "replay_main.c.obj")


def sizes(map_path):
    """Bytes of .text (code and constants), .data and .bss of the controller (every input section
    not from the test program's own objects: the law, ehs_mcu, ehs_params, libm, libc, libgcc)
    and of the test program."""
    out = {"controller": {"text": 0, "data": 0, "bss": 0}, "harness": {"text": 0, "data": 0, "bss": 0}}
    out_section = None
    pending = None
    with open(map_path) as f:
        lines = f.read().split("\n")
    start = next((i for i, l in enumerate(lines) if l.startswith("Linker script and memory map")), 0)
    for line in lines[start:]:
        top = re.match(r"^(\.\S+)\s", line) or re.match(r"^(\.\S+)$", line)
        if top:
            out_section = top.group(1)
        m = re.match(r"^ (\.\S+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)", line)
        if not m:
            m2 = re.match(r"^ (\.\S+)$", line)
            if m2:
                pending = m2.group(1)
                continue
            m3 = re.match(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)", line)
            if m3 and pending:
                size, obj = int(m3.group(2), 16), m3.group(3)
                pending = None
            else:
                pending = None
                continue
        else:
            size, obj = int(m.group(3), 16), m.group(4)
        if size == 0 or out_section is None:
            continue
        kind = {".text": "text", ".vectors": "text", ".ARM.exidx": "text", ".data": "data", ".bss": "bss"}.get(out_section)
        if kind is None and out_section == "COMMON":
            kind = "bss"
        if kind is None:
            continue
        who = "harness" if obj.endswith(HARNESS) else "controller"
        out[who][kind] += size
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--chip", required=True)
    ap.add_argument("--dir", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--map", required=True)
    ap.add_argument("--tolerance", type=float, default=None,
                    help="the largest relative difference of u accepted (default: 1e-12 for a law in double, "
                         "1e-6 in float, as ehs_params.h says)")
    a = ap.parse_args()
    tol = a.tolerance
    if tol is None:
        header = os.path.join(a.dir, "params", "ehs_params.h")
        single = os.path.exists(header) and "#define EHS_PARAMS_SINGLE 1 " in open(header).read()
        tol = 1e-6 if single else 1e-12
    header, host = read_host(f"{a.dir}/host.csv")
    ncols = len(header) - 1  # u, fault, states (t is the host's)
    with open(f"{a.dir}/outputs.bin", "rb") as f:
        raw = f.read()
    n = len(raw) // (8 * ncols)
    chip = [struct.unpack_from(f"<{ncols}d", raw, i * 8 * ncols) for i in range(n)]
    if n != len(host):
        print(f"embedded/report.py: the chip wrote {n} rows, the host {len(host)}", file=sys.stderr)
        return 1
    with open(f"{a.dir}/chip.csv", "w") as f:
        f.write(",".join(header) + "\n")
        for h, c in zip(host, chip):
            f.write(",".join([repr(h[0])] + [repr(x) if i != 1 else str(int(x)) for i, x in enumerate(c)]) + "\n")
    bits_equal = sum(1 for h, c in zip(host, chip) if struct.pack("<d", h[1]) == struct.pack("<d", c[0]))
    max_abs = max(abs(h[1] - c[0]) for h, c in zip(host, chip))
    scale = max(abs(h[1]) for h in host) or 1.0
    max_rel = max(abs(h[1] - c[0]) / max(abs(h[1]), 1e-300) if h[1] != c[0] else 0.0 for h, c in zip(host, chip))
    faults_equal = all(int(h[2]) == int(c[1]) for h, c in zip(host, chip))
    states_equal = sum(1 for h, c in zip(host, chip) if all(struct.pack("<d", x) == struct.pack("<d", y)
                                                             for x, y in zip(h[3:], c[2:])))
    with open(f"{a.dir}/qemu.log") as f:
        c = costs(f.read()) or {}
    ipkt = c.get("instructions_per_kilotick", 0)
    total = c.get("update_ticks_total_lo", 0) + (c.get("update_ticks_total_hi", 0) << 32)
    per_update = total * ipkt / 1000.0 / max(n, 1)
    worst = c.get("update_ticks_max", 0) * ipkt / 1000.0
    sz = sizes(a.map)
    storage = c.get("storage_bytes", 0)
    mhz = {"m7": 216.0, "m4f": 168.0}[a.chip]
    report = {
        "chip": a.chip,
        "rows": n,
        "u_bit_equal_rows": bits_equal,
        "u_max_abs_diff_m": max_abs,
        "u_max_rel_diff": max_rel,
        "u_max_abs_diff_rel_to_max_u": max_abs / scale,
        "faults_equal": faults_equal,
        "states_bit_equal_rows": states_equal,
        "instructions_per_update_mean": per_update,
        "instructions_per_update_max": worst,
        "instructions_resolution": ipkt / 1000.0,
        "instructions_init": c.get("init_ticks", 0) * ipkt / 1000.0,
        "cycles_estimate_note": "at one cycle per instruction (an estimate: FP divides and square roots take more)",
        "update_us_estimate": per_update / mhz,
        "clock_mhz": mhz,
        "text_bytes": sz["controller"]["text"],
        "data_bytes": sz["controller"]["data"],
        "bss_bytes": sz["controller"]["bss"],
        "storage_bytes": storage,
        "ram_bytes": sz["controller"]["data"] + sz["controller"]["bss"] + storage,
        "stack_init_bytes": c.get("init_stack_bytes", 0),
        "stack_update_bytes": c.get("update_stack_bytes", 0),
        "harness": sz["harness"],
    }
    with open(f"{a.dir}/report.json", "w") as f:
        json.dump(report, f, indent=2)
    print(f"{a.chip}: {n} rows, u equal to the bit on {bits_equal} (max |du| {max_abs:.3g} m, "
          f"max rel {max_rel:.3g}); {per_update:.0f} instructions an update (max {worst:.0f}, "
          f"+-{ipkt / 1000.0:.0f}), ~{per_update / mhz:.2f} us at {mhz:.0f} MHz; .text {report['text_bytes']} B, "
          f"RAM {report['ram_bytes']} B (storage {storage}), stack {report['stack_update_bytes']} B "
          f"(init {report['stack_init_bytes']} B)")
    if max_rel > tol or not faults_equal:
        print(f"embedded/report.py: the chip's u is not the host's: max rel {max_rel:.3g} > {tol:g}"
              if max_rel > tol else "embedded/report.py: the chip's faults are not the host's", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
