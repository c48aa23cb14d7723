#!/usr/bin/env python3
"""Checkpoint write and read time and bandwidth for ~1M particles at 1 and 2 ranks, against
the raw sequential write (and read) speed of the same disk measured with dd in the same run.

    python3 benchmarks/checkpoint_bench.py                 # 1M particles, ranks 1,2, 3 dd repeats
    python3 benchmarks/checkpoint_bench.py --diameter 0.03 # ~20k particles: a quick smoke test

For each rank count: one `rockdem run benchmarks/checkpoint_bench.toml` writes 4 checkpoints
(after steps 1, 2, 3 and at the end; every write = gather by gid + collective HDF5 write +
re-open and verify every CRC-32 + fsync + rename), then `--restart` of the final checkpoint
is run `--reads` times (each reads and checks every dataset, rebuilds the partition and
stops: the run is finished). Figures are parsed from rockdem's own log lines. dd writes a
file of the checkpoint's size with conv=fdatasync (like the checkpoint's fsync) and reads it
back; when the page cache can be dropped (root, /proc/sys/vm/drop_caches) reads are cold,
otherwise they are labelled warm. Standard-library Python 3 only.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
WRITE_RE = re.compile(r"checkpoint \((\w+)\): step (\d+) .* \(([\d.]+) MB in ([\d.]+) s = [\d.]+ MB/s; gather ([\d.]+), "
                      r"write ([\d.]+), verify ([\d.]+), sync ([\d.]+) s\)")
READ_RE = re.compile(r"restarted from .* \(step \d+, .*, (\d+) particles, written on (\d+) ranks.*\): read ([\d.]+) MB "
                     r"in ([\d.]+) s")


def busy_fraction(seconds=1.0):
    """Fraction of all CPU time spent busy over `seconds` (from /proc/stat)."""
    def sample():
        v = [int(x) for x in open("/proc/stat").readline().split()[1:]]
        return sum(v), v[3] + v[4]  # total, idle + iowait
    t0, i0 = sample()
    time.sleep(seconds)
    t1, i1 = sample()
    return 1.0 - (i1 - i0) / max(1, t1 - t0)


def wait_idle(max_wait, threshold):
    """Wait (up to max_wait s) until other processes use less than `threshold` of the CPUs."""
    t = time.time()
    while True:
        b = busy_fraction()
        if b < threshold or time.time() - t > max_wait:
            return b
        time.sleep(5)


def sh(cmd, **kw):
    return subprocess.run(cmd, check=True, text=True, capture_output=True, **kw)


def drop_caches():
    try:
        os.sync()
        with open("/proc/sys/vm/drop_caches", "w") as f:
            f.write("3\n")
        return True
    except OSError:
        return False


def dd_write(path, mb):
    out = sh(["dd", "if=/dev/zero", f"of={path}", "bs=1M", f"count={mb}", "conv=fdatasync"]).stderr
    return parse_dd(out)


def dd_read(path):
    cold = drop_caches()
    out = sh(["dd", f"if={path}", "of=/dev/null", "bs=1M"]).stderr
    return parse_dd(out), cold


def parse_dd(text):
    m = re.search(r"(\d+) bytes .* copied, ([\d.]+) s", text)
    return int(m.group(1)) / 1e6 / float(m.group(2))


def mpirun(n, args, log):
    cmd = ["mpiexec", "-n", str(n), "--oversubscribe", "--allow-run-as-root", "--bind-to", "none", args[0]] + args[1:]
    t = time.time()
    with open(log, "w") as f:
        rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT).returncode
    if rc != 0:
        sys.exit(f"{' '.join(cmd)} failed ({rc}); see {log}")
    return open(log).read(), time.time() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--reads", type=int, default=3)
    ap.add_argument("--dd-repeats", type=int, default=3)
    ap.add_argument("--diameter", type=float, default=None, help="cylinder diameter [m] (height = 2 x); 0.11 = 1M")
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "out", "checkpoint_bench"))
    ap.add_argument("--rockdem", default=os.path.join(ROOT, "build", "rockdem"))
    ap.add_argument("--keep", action="store_true", help="keep the run folders (checkpoints, packing, snapshot)")
    ap.add_argument("--wait-idle", type=float, default=600, help="wait up to S s for an idle machine before each run")
    ap.add_argument("--idle-threshold", type=float, default=0.1, help="busy CPU fraction that counts as idle")
    a = ap.parse_args()
    cfg = os.path.join(HERE, "checkpoint_bench.toml")
    os.makedirs(a.out, exist_ok=True)
    extra = []
    if a.diameter:
        extra = ["--set", f"specimen.diameter={a.diameter}", "--set", f"specimen.height={2 * a.diameter}"]
    results = {"machine": os.uname().nodename, "cpus": os.cpu_count(), "disk_dir": a.out, "runs": []}
    for n in [int(x) for x in a.ranks.split(",")]:
        run_dir = os.path.join(a.out, f"np{n}")
        shutil.rmtree(run_dir, ignore_errors=True)
        ck_dir = os.path.join(run_dir, "checkpoints")
        busy = [wait_idle(a.wait_idle, a.idle_threshold)]
        text, wall = mpirun(n, [a.rockdem, "run", cfg, "-o", run_dir, "--set", f"checkpoint.dir={ck_dir}"] + extra,
                            os.path.join(a.out, f"write_np{n}.log"))
        writes = [m.groups() for m in WRITE_RE.finditer(text)]
        if not writes:
            sys.exit(f"no checkpoint lines in write_np{n}.log")
        final = sorted(f for f in os.listdir(ck_dir) if f.endswith(".h5"))[-1]
        path = os.path.join(ck_dir, final)
        size_mb = os.path.getsize(path) / 1e6
        info = sh([a.rockdem, "info", "--no-verify", path]).stdout
        counts = re.search(r"particles (\d+), contacts (\d+), bonds (\d+)", info).groups()
        reads, cold = [], []
        for k in range(a.reads):
            busy.append(wait_idle(a.wait_idle, a.idle_threshold))
            cold.append(drop_caches())
            rtext, _ = mpirun(n, [a.rockdem, "run", cfg, "-o", run_dir, "--set", f"checkpoint.dir={ck_dir}",
                                  "--restart", path] + extra, os.path.join(a.out, f"read_np{n}_{k}.log"))
            m = READ_RE.search(rtext)
            if not m:
                sys.exit(f"no restart line in read_np{n}_{k}.log")
            reads.append(float(m.group(4)))
        # dd on the same disk, same size, around the rockdem runs.
        dd_file = os.path.join(a.out, "dd.tmp")
        ddw, ddr, ddr_cold = [], [], []
        for _ in range(a.dd_repeats):
            ddw.append(dd_write(dd_file, max(1, int(round(size_mb)))))
            r, c = dd_read(dd_file)
            ddr.append(r)
            ddr_cold.append(c)
        os.remove(dd_file)
        w = [dict(kind=g[0], step=int(g[1]), mb=float(g[2]), seconds=float(g[3]), gather=float(g[4]),
                  write=float(g[5]), verify=float(g[6]), sync=float(g[7])) for g in writes]
        wsec = statistics.median(x["seconds"] for x in w)
        rsec = statistics.median(reads)
        run = dict(ranks=n, particles=int(counts[0]), contacts=int(counts[1]), bonds=int(counts[2]), file_mb=size_mb,
                   writes=w, write_s_median=wsec, write_mb_s=size_mb / wsec,
                   write_phases_median={k: statistics.median(x[k] for x in w) for k in ("gather", "write", "verify", "sync")},
                   reads_s=reads, read_s_median=rsec, read_mb_s=size_mb / rsec, read_cold=all(cold),
                   dd_write_mb_s=statistics.median(ddw), dd_read_mb_s=statistics.median(ddr), dd_read_cold=all(ddr_cold),
                   run_wall_s=wall, busy_before=busy)
        results["runs"].append(run)
        print(json.dumps(run, indent=1), flush=True)
        if not a.keep:  # the checkpoints, the 1M-particle packing and snapshot
            shutil.rmtree(run_dir, ignore_errors=True)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    with open(os.path.join(a.out, f"checkpoint_bench_{stamp}.json"), "w") as f:
        json.dump(results, f, indent=1)
    print("\n| ranks | particles | contacts | file MB | write s (gather/write/verify/sync) | write MB/s | "
          "read s | read MB/s | dd write MB/s | dd read MB/s | other load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results["runs"]:
        ph = r["write_phases_median"]
        print(f"| {r['ranks']} | {r['particles']:,} | {r['contacts']:,} | {r['file_mb']:.0f} | {r['write_s_median']:.2f} "
              f"({ph['gather']:.2f}/{ph['write']:.2f}/{ph['verify']:.2f}/{ph['sync']:.2f}) | {r['write_mb_s']:.0f} | "
              f"{r['read_s_median']:.2f}{'' if r['read_cold'] else ' (warm)'} | {r['read_mb_s']:.0f} | "
              f"{r['dd_write_mb_s']:.0f} | {r['dd_read_mb_s']:.0f}{'' if r['dd_read_cold'] else ' (warm)'} | "
              f"{100 * max(r['busy_before']):.0f} % |")


if __name__ == "__main__":
    main()
