#!/usr/bin/env python3
"""W1 granular benchmark (benchmarks/README.md): rockdem against LAMMPS and LIGGGHTS.

Makes the W1 packing once with `rockdem run benchmarks/w1_pack.toml` (cached under
benchmarks/out/w1_cache/), then for each repeat and each rank count runs rockdem
(granular_bench), LAMMPS (w1_lammps.in) and LIGGGHTS (w1_liggghts.in) round-robin on the
same packing, and reports the median particle-steps/s of the stepping loop, the peak memory
per particle above an empty process, ratios and parallel efficiency.

Builds nothing: expects build/rockdem. Standard library only. Benchmarks are never part of
the test suite. See benchmarks/README.md.

    python3 benchmarks/run_w1.py                 # ~100k spheres, ranks 1 and 2, 5 repeats
    python3 benchmarks/run_w1.py --small         # the 50,653-sphere packing
    python3 benchmarks/run_w1.py --repeats 1 --steps 200 --ranks 1   # smoke test
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
ROCKDEM = ROOT / "build" / "rockdem"
ROCKDEM_RUN = ROCKDEM  # replaced by a snapshot copy in main(): the build folder may be rebuilt meanwhile
PACK_TOML = HERE / "w1_pack.toml"
BENCH_TOML = HERE / "w1_bench.toml"
LAMMPS_IN = HERE / "w1_lammps.in"
LIGGGHTS_IN = HERE / "w1_liggghts.in"
LMP = shutil.which("lmp") or "/usr/bin/lmp"
LIGGGHTS = shutil.which("liggghts") or "/usr/bin/liggghts"
GNU_TIME = "/usr/bin/time"

# Cube side [m] and the porosity target of the radius expansion. The default is the ~100k
# sphere packing; --small gives the reference 37^3 = 50,653 spheres exactly.
SIZES = {"default": (0.0595, 0.368), "small": (0.047198, 0.37001)}
CODES = ("rockdem", "LAMMPS", "LIGGGHTS")
FLOAT = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def log(msg):
    print(msg, flush=True)


def mpiexec(ranks):
    return ["mpiexec", "--oversubscribe", "--allow-run-as-root", "-n", str(ranks)]


def timed(prefix, cmd):
    """Wrap one MPI rank's command in GNU time: peak RSS [KB], wall, user, sys per rank."""
    script = 'exec ' + GNU_TIME + ' -f "%M %e %U %S" -o "$0.${OMPI_COMM_WORLD_RANK:-0}" "$@"'
    return ["sh", "-c", script, str(prefix)] + [str(c) for c in cmd]


def read_time_files(prefix, ranks):
    rows = []
    for r in range(ranks):
        p = Path(f"{prefix}.{r}")
        if not p.exists():
            return None
        # GNU time may prepend "Command exited with non-zero status N" lines.
        last = [l for l in p.read_text().splitlines() if l.strip()][-1].split()
        rows.append({"rss_kb": int(last[0]), "wall": float(last[1]), "user": float(last[2]), "sys": float(last[3])})
        p.unlink()
    return rows


def cpu_busy():
    """(busy, total) jiffies of the whole machine from /proc/stat."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    busy = v[0] + v[1] + v[2] + v[5] + v[6] + (v[7] if len(v) > 7 else 0)
    total = busy + v[3] + v[4]
    return busy, total


def wait_idle(max_wait, threshold):
    """Waits (up to max_wait s) until the machine is idle: busy fraction over 1 s below threshold.
    Returns the last busy fraction seen (the load of other processes just before a run)."""
    t0 = time.time()
    while True:
        b0, t0j = cpu_busy()
        time.sleep(1.0)
        b1, t1j = cpu_busy()
        frac = (b1 - b0) / max(1, t1j - t0j)
        if frac < threshold or time.time() - t0 >= max_wait:
            return frac
        time.sleep(2.0)


def run_cmd(cmd, cwd, timeout, logfile):
    """Runs cmd, returns (rc, output, wall seconds, busy CPU seconds of the whole machine)."""
    hz = os.sysconf("SC_CLK_TCK")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    b0, _ = cpu_busy()
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=timeout, env=env)
        rc, out = p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        rc, out = 124, (e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")) + "\nTIMEOUT\n"
    wall = time.perf_counter() - t0
    b1, _ = cpu_busy()
    Path(logfile).write_text(" ".join(str(c) for c in cmd) + "\n\n" + out)
    return rc, out, wall, (b1 - b0) / hz


# run_w2.py and run_w3.py import this module (import run_w1 as w1) for what the drivers share:
# the run helpers from here to "packing", the packing itself, parse_rockdem, med / summarize /
# row_notes / retry_notes, fmt / md_table / efficiency_table, write_results / rewrite_report,
# machine_info and add_common_args.

def timed_run(res, cmd, outdir, ranks, timeout, ncpu, parse, cpu_s=False):
    """Runs cmd on `ranks` MPI ranks, each under GNU time, in a fresh outdir (output in run.log).
    res: the run's own fields (code, ranks, tag, ...); adds rc, wall_s, ok, rss_kb per rank,
    cpu_s (the ranks' user + sys, if asked) and foreign_cpu_share, then what parse(output)
    returns; parse returns None, or a non-zero rc, leaves ok False and the output's tail in
    "error". Returns res."""
    if outdir.exists():
        shutil.rmtree(outdir)
    outdir.mkdir(parents=True)
    prefix = outdir / "time"
    full = mpiexec(ranks) + timed(prefix, cmd)
    rc, out, wall, busy_cpu = run_cmd([str(c) for c in full], outdir, timeout, outdir / "run.log")
    res.update(rc=rc, wall_s=round(wall, 3), ok=False)
    tf = read_time_files(prefix, ranks)
    if tf:
        own = sum(t["user"] + t["sys"] for t in tf)
        res["rss_kb"] = [t["rss_kb"] for t in tf]
        if cpu_s:
            res["cpu_s"] = round(own, 3)  # whole processes, set-up included
        # CPU time of other processes during the run, as a share of the machine (approximate:
        # mpiexec's own CPU counts as foreign).
        res["foreign_cpu_share"] = round(max(0.0, busy_cpu - own) / (wall * ncpu), 3)
    parsed = parse(out)
    if rc != 0 or parsed is None:
        res["error"] = out[-2000:]
        return res
    res.update(parsed)
    res["ok"] = True
    return res


def run_with_retries(a, rep, label, run, discarded):
    """One measurement: run() again (up to --retries times) while other processes took more than
    --max-other-load of the machine; the least disturbed attempt counts, the others are marked
    and go to `discarded` (they stay in the JSON). label names the run in the log."""
    attempts = []
    for attempt in range(1 + max(0, a.retries)):
        pre = wait_idle(a.wait_idle, a.idle_threshold) if a.wait_idle > 0 else None
        res = run()
        res["rep"], res["pre_busy"], res["attempt"] = rep, pre, attempt
        attempts.append(res)
        if not res["ok"] or res.get("foreign_cpu_share", 0.0) <= a.max_other_load or attempt == max(0, a.retries):
            break
        log(f"    {label}: other processes took {100 * res['foreign_cpu_share']:.0f} % of the machine, "
            f"running it again")
    ok = [x for x in attempts if x["ok"]]
    best = min(ok, key=lambda x: x.get("foreign_cpu_share", 0.0)) if ok else attempts[-1]
    for x in attempts:
        if x is not best:
            x["discarded"] = True
            discarded.append(x)
    return best


def interleaved(repeats, ranks_list, items):
    """(k, total, rep, ranks, item) for each run in turn: every repeat, every rank count, all
    items, their order rotated each repeat."""
    total = repeats * len(ranks_list) * len(items)
    k = 0
    for rep in range(repeats):
        for r in ranks_list:
            for item in items[rep % len(items):] + items[:rep % len(items)]:
                k += 1
                yield k, total, rep, r, item


def snapshot_rockdem(cache):
    """Creates the cache folder (--cache) and times one binary throughout: build/rockdem copied
    once to <cache>/rockdem-<sha1>, as ROCKDEM_RUN (others may rebuild build/ meanwhile).
    Returns (cache, sha1, the copy)."""
    global ROCKDEM_RUN
    cache = Path(cache).resolve()
    cache.mkdir(parents=True, exist_ok=True)
    sha = hashlib.sha1(ROCKDEM.read_bytes()).hexdigest()
    ROCKDEM_RUN = cache / f"rockdem-{sha[:12]}"
    if not ROCKDEM_RUN.exists():
        shutil.copy2(ROCKDEM, ROCKDEM_RUN)
    return cache, sha, ROCKDEM_RUN


# ----------------------------------------------------------------------------------- packing

def n_atoms(lammps_data):
    with open(lammps_data) as f:
        for line in f:
            m = re.match(r"\s*(\d+)\s+atoms", line)
            if m:
                return int(m.group(1))
    raise RuntimeError(f"{lammps_data}: no 'atoms' header line")


def make_packing(cache, side, porosity, pack_ranks, timeout):
    key_src = PACK_TOML.read_text() + f"|{side!r}|{porosity!r}"
    key = hashlib.sha1(key_src.encode()).hexdigest()[:10]
    d = cache / f"pack_{side * 1e3:.3f}mm_{key}"
    stamp = d / "cache.json"
    if stamp.exists() and (d / "packing.txt").exists() and (d / "packing.lammps").exists():
        info = json.loads(stamp.read_text())
        log(f"packing: cached {d} ({info['particles']} spheres)")
        return d, info
    d.mkdir(parents=True, exist_ok=True)
    cmd = mpiexec(pack_ranks) + [ROCKDEM_RUN, "run", PACK_TOML, "--set", f"specimen.size=[{side},{side},{side}]",
                                 "--set", f"pack.porosity={porosity}", "-o", d]
    log(f"packing: making {d} on {pack_ranks} ranks (side {side * 1e3:.3f} mm, porosity target {porosity}) ...")
    rc, out, wall, _ = run_cmd([str(c) for c in cmd], ROOT, timeout, d / "pack.log")
    if rc != 0 or not (d / "packing.lammps").exists():
        sys.exit(f"packing failed (rc {rc}); see {d / 'pack.log'}:\n" + out[-3000:])
    summary = json.loads((d / "summary.json").read_text())
    info = {"particles": n_atoms(d / "packing.lammps"), "side_m": side, "porosity_target": porosity,
            "genesis_wall_s": round(wall, 1), "pack_ranks": pack_ranks, "summary": summary}
    stamp.write_text(json.dumps(info, indent=1) + "\n")
    log(f"packing: {info['particles']} spheres, porosity {summary['porosity']:.4f}, coordination "
        f"{summary['coordination']:.2f}, mean stress {summary['mean_stress_Pa']:.3g} Pa, unbalanced ratio "
        f"{summary['unbalanced_ratio']:.2g}, {wall:.0f} s")
    return d, info


def make_tiny(cache):
    """A 4^3 lattice of 64 non-touching spheres in a 6 mm box: the 'empty process' input."""
    d = cache / "tiny"
    d.mkdir(parents=True, exist_ok=True)
    side, n, r = 0.006, 4, 0.6e-3
    a = side / n
    pts = [(-side / 2 + (i + .5) * a, -side / 2 + (j + .5) * a, (k + .5) * a)
           for k in range(n) for j in range(n) for i in range(n)]
    with open(d / "packing.txt", "w") as f:
        f.write("# tiny baseline packing: gid x y z r [m]\n")
        for g, (x, y, z) in enumerate(pts):
            f.write(f"{g} {x!r} {y!r} {z!r} {r!r}\n")
    with open(d / "packing.lammps", "w") as f:
        f.write(f"tiny baseline packing\n\n{len(pts)} atoms\n1 atom types\n\n{-side / 2!r} {side / 2!r} xlo xhi\n"
                f"{-side / 2!r} {side / 2!r} ylo yhi\n0 {side!r} zlo zhi\n\nAtoms # sphere\n\n")
        for g, (x, y, z) in enumerate(pts):
            f.write(f"{g + 1} 1 {2 * r!r} 2650 {x!r} {y!r} {z!r}\n")
    return d, side


# ------------------------------------------------------------------------------------ runs

def build_cmd(code, ranks, pack_dir, side, steps, outdir):
    if code == "rockdem":
        return [ROCKDEM_RUN, "run", BENCH_TOML, "--set", f"bench.packing={pack_dir / 'packing.txt'}",
                "--set", f"specimen.size=[{side},{side},{side}]", "--set", f"bench.steps={steps}", "-o", outdir]
    exe, script = (LMP, LAMMPS_IN) if code == "LAMMPS" else (LIGGGHTS, LIGGGHTS_IN)
    return [exe, "-in", script, "-var", "data", pack_dir / "packing.lammps", "-var", "steps", str(steps),
            "-log", "none"]


def parse_peer(out, steps):
    r = {}
    m = re.search(rf"Loop time of ({FLOAT}) on (\d+) procs for (\d+) steps with (\d+) atoms", out)
    if not m:
        return None
    r["seconds"], r["procs"], r["steps"], r["atoms_end"] = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    m = re.search(r"Total # of neighbors = (\d+)", out)
    r["neighs"] = int(m.group(1)) if m else None
    m = re.search(r"Neighbor list builds = (\d+)", out)
    r["rebuilds"] = int(m.group(1)) if m else None
    m = re.search(r"Dangerous builds = (\d+)", out)
    r["dangerous"] = int(m.group(1)) if m else None
    rows = re.findall(rf"^\s*(\d+)\s+(\d+)\s+({FLOAT})\s+({FLOAT})\s+({FLOAT})\s*$", out, re.M)
    last = [x for x in rows if int(x[0]) == steps]
    if last:
        _, atoms, ke, rke, mass = last[-1]
        r["thermo_atoms"], r["ke_J"], r["rke_J"], r["mass_kg"] = int(atoms), float(ke), float(rke), float(mass)
        r["v_rms"] = math.sqrt(2 * float(ke) / float(mass)) if float(mass) > 0 else None
    return r


def parse_rockdem(out, outdir, ranks, extra=None):
    """granular_bench's bench.json and log; extra: {result field: bench.json field} to take too."""
    p = Path(outdir) / "bench.json"
    if not p.exists():
        return None
    j = json.loads(p.read_text())
    r = {"seconds": j["seconds"], "rate": j["particle_steps_per_s"], "internal_bytes_per_particle": j["bytes_per_particle"],
         "rebuilds": j.get("rebuilds"), "atoms_end": j["particles"], **{k: j.get(v) for k, v in (extra or {}).items()}}
    m = re.search(rf"Neighs:\s+({FLOAT}) ave", out)
    r["neighs"] = round(float(m.group(1)) * ranks) if m else None
    m = re.search(r"dangerous builds = (\d+)", out)
    r["dangerous"] = int(m.group(1)) if m else None
    return r


def one_run(code, ranks, pack_dir, side, n, steps, runs_dir, tag, timeout, ncpu):
    outdir = runs_dir / f"{code}_r{ranks}_{tag}"
    parse = ((lambda out: parse_rockdem(out, outdir, ranks)) if code == "rockdem"
             else (lambda out: parse_peer(out, steps)))
    res = timed_run({"code": code, "ranks": ranks, "tag": tag}, build_cmd(code, ranks, pack_dir, side, steps, outdir),
                    outdir, ranks, timeout, ncpu, parse)
    if res["ok"] and code != "rockdem":
        res["rate"] = n * steps / res["seconds"]
    return res


# ---------------------------------------------------------------------------------- report

def med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


# The per-(code, ranks) figures of a summary row, in the order they take in the row (and the
# JSON): run_w2.py names its own. Every name not computed in summary_rows is the median over
# the runs of the field of that name, or, for SET_FIELDS, its distinct values.
W1_FIELDS = ("median", "min", "max", "per_core", "rss_kb", "baseline_kb", "bytes_per_particle",
             "internal_bytes_per_particle", "rebuilds", "dangerous", "neighs", "atoms_end", "v_rms",
             "foreign_cpu_share", "quiet_runs", "quiet_median")
SET_FIELDS = ("rebuilds", "dangerous", "bonds", "broken")


def summary_rows(results, baselines, n, codes, ranks_list, quiet, fields):
    rows = []
    for code in codes:
        for r in ranks_list:
            rs = [x for x in results if x["code"] == code and x["ranks"] == r and x["ok"]]
            bad = [x for x in results if x["code"] == code and x["ranks"] == r and not x["ok"]]
            row = {"code": code, "ranks": r, "runs": len(rs), "failed": len(bad)}
            if rs:
                rates = [x["rate"] for x in rs]
                base = med([sum(b["rss_kb"]) for b in baselines if b["code"] == code and b["ranks"] == r and b.get("rss_kb")])
                rss = med([sum(x["rss_kb"]) for x in rs if x.get("rss_kb")])
                # The runs other processes left (nearly) alone.
                qs = [x["rate"] for x in rs if x.get("foreign_cpu_share", 1.0) <= quiet]
                known = {"median": med(rates), "min": min(rates), "max": max(rates), "per_core": med(rates) / r,
                         "rss_kb": rss, "baseline_kb": base,
                         "bytes_per_particle": (rss - base) * 1024.0 / n if rss is not None and base is not None else None,
                         "atoms_end": sorted({x.get("atoms_end") for x in rs}), "quiet_runs": len(qs),
                         "quiet_median": med(qs)}
                for k in fields:
                    if k in known:
                        row[k] = known[k]
                    elif k in SET_FIELDS:
                        row[k] = sorted({x.get(k) for x in rs if x.get(k) is not None})
                    else:
                        row[k] = med([x.get(k) for x in rs])
            rows.append(row)
    return rows


def summarize(results, baselines, n, codes, ranks_list, quiet, fields=W1_FIELDS, ratio_extra=None):
    """Summary rows, rockdem / peer ratios (ratio_extra(rockdem's row, the peer's) adds fields to
    each) and parallel efficiencies."""
    rows = summary_rows(results, baselines, n, codes, ranks_list, quiet, fields)
    by = {(x["code"], x["ranks"]): x for x in rows}
    ratios = []
    for r in ranks_list:
        rd = by.get(("rockdem", r), {})
        for peer in codes:
            if peer == "rockdem":
                continue
            pm = by.get((peer, r), {})
            qd, qp = rd.get("quiet_median"), pm.get("quiet_median")
            if rd.get("median") and pm.get("median"):
                ratios.append({"ranks": r, "vs": peer, "ratio": rd["median"] / pm["median"],
                               "quiet_ratio": qd / qp if qd and qp else None,
                               **(ratio_extra(rd, pm) if ratio_extra else {})})
    eff = []
    for code in codes:
        one = by.get((code, 1), {}).get("median")
        for r in ranks_list:
            m = by.get((code, r), {}).get("median")
            q1, qm = by.get((code, 1), {}).get("quiet_median"), by.get((code, r), {}).get("quiet_median")
            if r > 1 and one and m:
                eff.append({"code": code, "ranks": r, "efficiency": m / (r * one),
                            "quiet_efficiency": qm / (r * q1) if q1 and qm else None})
    return rows, ratios, eff


def row_notes(x, n):
    """What a summary row has to say: atoms lost, dangerous neighbour builds, failed runs."""
    notes = []
    if x["runs"] and x["atoms_end"] != [n]:
        notes.append(f"{x['code']} {x['ranks']} ranks: atoms at the end {x['atoms_end']} != {n} (lost atoms)")
    if x["runs"] and any(d for d in x.get("dangerous", [])):
        notes.append(f"{x['code']} {x['ranks']} ranks: dangerous neighbour builds {x['dangerous']}")
    if x["failed"]:
        notes.append(f"{x['code']} {x['ranks']} ranks: {x['failed']} failed run(s)")
    return notes


def retry_notes(discarded, quiet):
    if not discarded:
        return []
    return [f"{len(discarded)} run(s) disturbed by other processes (> {100 * quiet:.0f} % of the "
            f"machine) were run again; the least disturbed attempt counts"]


def analyse(results, baselines, discarded, n, codes, ranks_list, quiet, elapsed):
    rows, ratios, eff = summarize(results, baselines, n, codes, ranks_list, quiet)
    notes = [note for x in rows for note in row_notes(x, n)]
    rn = {x["ranks"]: x.get("neighs") for x in rows if x["code"] == "rockdem" and x["runs"]}
    for x in rows:
        if x["code"] != "rockdem" and x["runs"] and rn.get(x["ranks"]) and x.get("neighs"):
            d = x["neighs"] / rn[x["ranks"]] - 1
            if abs(d) > 0.02:
                notes.append(f"{x['code']} {x['ranks']} ranks: neighbour count {x['neighs']:.0f} differs from "
                             f"rockdem's {rn[x['ranks']]:.0f} by {100 * d:+.1f} %")
    notes += retry_notes(discarded, quiet)
    notes.append(f"wall time of the whole comparison {elapsed / 60:.1f} min")
    return rows, ratios, eff, notes


def fmt(x, spec):
    return "n/a" if x is None else format(x, spec)


def md_table(header, rows):
    """Markdown lines of a table: the header's cells, one list of cells per row, a blank line."""
    return (["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
            + ["| " + " | ".join(str(c) for c in row) + " |" for row in rows] + [""])


def efficiency_table(eff):
    pct = lambda v: fmt(100 * v if v else None, ".0f") + (" %" if v else "")  # noqa: E731
    return md_table(["code", "ranks", "parallel efficiency median(P) / (P median(1))", "same from quiet medians"],
                    [[x["code"], x["ranks"], f"{100 * x['efficiency']:.0f} %", pct(x.get("quiet_efficiency"))]
                     for x in eff])


def markdown(meta, rows, ratios, eff, notes, quiet):
    L = []
    L.append(f"# W1 granular benchmark, {meta['date']}\n")
    L.append(f"{meta['particles']:,} spheres ({meta['packing']}), {meta['steps']} steps, {meta['repeats']} interleaved "
             f"repeats, median of the stepping-loop rate. Machine: {meta['machine']['cpu']}, "
             f"{meta['machine']['cores']} cores. Command: `{meta['command']}`\n")
    q = f"{100 * quiet:.0f}"
    L.append(f"| code | ranks | median M p-steps/s | per core | min | max | quiet median (runs) | B/particle | "
             f"rebuilds | neighbours | other load |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for x in rows:
        if not x["runs"]:
            L.append(f"| {x['code']} | {x['ranks']} | failed ({x['failed']} runs) | | | | | | | | |")
            continue
        bp = fmt(x["bytes_per_particle"], ".0f")
        if x.get("internal_bytes_per_particle") is not None:
            bp += f" ({x['internal_bytes_per_particle']:.0f} own)"
        L.append(f"| {x['code']} | {x['ranks']} | {x['median'] / 1e6:.2f} | {x['per_core'] / 1e6:.2f} | "
                 f"{x['min'] / 1e6:.2f} | {x['max'] / 1e6:.2f} | "
                 f"{fmt(x['quiet_median'] / 1e6 if x.get('quiet_median') else None, '.2f')} ({x.get('quiet_runs', 0)}) | {bp} | "
                 f"{','.join(str(v) for v in x['rebuilds'])} | {fmt(x['neighs'], '.0f')} | "
                 f"{fmt(100 * x['foreign_cpu_share'] if x['foreign_cpu_share'] is not None else None, '.0f')}"
                 f"{' %' if x['foreign_cpu_share'] is not None else ''} |")
    L.append("")
    if ratios:
        L += md_table(["ranks", "rockdem / peer", "ratio of medians", "ratio of quiet medians"],
                      [[x["ranks"], f"rockdem / {x['vs']}", f"{x['ratio']:.2f}", fmt(x.get("quiet_ratio"), ".2f")]
                       for x in ratios])
    if eff:
        L += efficiency_table(eff)
    L.append("B/particle: sum over ranks of the peak RSS (GNU time %M) minus the same code's 1-step run on a "
             "64-sphere input at the same rank count, divided by the particle count; 'own' is rockdem's "
             "bench.json figure (VmHWM growth inside the process). 'other load': median share of the "
             "machine's CPU used by other processes during the runs; 'quiet': only the runs in which other "
             f"processes used at most {q} % of the machine.\n")
    for n_ in notes:
        L.append(f"- {n_}")
    return "\n".join(L) + "\n"


def machine_info():
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = None
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = round(int(line.split()[1]) / 1024 / 1024, 1)
    except OSError:
        pass

    def first_line(cmd, pat=None):
        try:
            out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=30).stdout
        except Exception:
            return None
        for l in out.splitlines():
            if l.strip() and (pat is None or pat in l):
                return l.strip()
        return None

    git = first_line(["git", "-C", str(ROOT), "rev-parse", "HEAD"])
    dirty = first_line(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"])
    return {"cpu": cpu, "cores": os.cpu_count(), "mem_GiB": mem, "kernel": platform.release(),
            "lammps": first_line([LMP, "-h"], "Simulator"), "liggghts": first_line([LIGGGHTS, "-h"], "LIGGGHTS"),
            "mpi": first_line(["mpiexec", "--version"]), "rockdem": first_line([str(ROCKDEM_RUN), "--version"]),
            "git_head": git, "git_dirty": dirty is not None}


def write_results(res_dir, stem, latest, data, md):
    """<res_dir>/<stem>.json (or <stem>-2.json, -3, ... : never overwrites) and <res_dir>/<latest>."""
    res_dir = Path(res_dir)
    res_dir.mkdir(parents=True, exist_ok=True)
    path, i = res_dir / f"{stem}.json", 2
    while path.exists():
        path, i = res_dir / f"{stem}-{i}.json", i + 1
    path.write_text(json.dumps(data, indent=1) + "\n")
    (res_dir / latest).write_text(md)
    log(f"wrote {path} and {res_dir / latest}")
    return path


def rewrite_report(path, j, md, latest, no_write, say=True):
    """--report: prints the new table; unless --no-write, rewrites the results file and the latest table."""
    print(md)
    if not no_write:
        path.write_text(json.dumps(j, indent=1) + "\n")
        latest.write_text(md)
        if say:
            log(f"rewrote {path} and {latest}")
    return 0


def report(path, quiet, res_dir, no_write):
    j = json.loads(path.read_text())
    m = j["meta"]
    rows, ratios, eff, notes = analyse(j["runs"], j["baselines"], j.get("discarded_runs", []), m["particles"],
                                       m["codes"], m["ranks"], quiet, m["elapsed_s"])
    m["quiet_threshold"] = quiet
    j.update(meta=m, summary=rows, ratios=ratios, efficiency=eff, notes=notes)
    return rewrite_report(path, j, markdown(m, rows, ratios, eff, notes, quiet), res_dir / "w1_latest.md", no_write)


def add_common_args(ap, w, pack_ranks_help, wait_idle_help, retries_help):
    """The options run_w1.py and run_w2.py share, in their --help order (--report follows)."""
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repeats per code and rank count (5)")
    ap.add_argument("--steps", type=int, default=2000, help="timed steps per run (2000)")
    ap.add_argument("--ranks", default="1,2", help="comma-separated MPI rank counts (1,2)")
    ap.add_argument("--small", action="store_true", help="the 50,653-sphere packing (47.198 mm cube)")
    ap.add_argument("--skip-peers", action="store_true", help="run rockdem only")
    ap.add_argument("--pack-ranks", type=int, default=2, help=pack_ranks_help)
    ap.add_argument("--cache", default=str(HERE / "out" / "w1_cache"), help="packing cache and run folders")
    ap.add_argument("--results", default=str(HERE / "results"), help=f"where {w}_<date>.json and {w}_latest.md go")
    ap.add_argument("--no-write", action="store_true", help="print only, write no results files")
    ap.add_argument("--timeout", type=float, default=900, help="seconds per run before it counts as failed")
    ap.add_argument("--wait-idle", type=float, default=30, help=wait_idle_help)
    ap.add_argument("--idle-threshold", type=float, default=0.15, help="machine busy share counted as idle (0.15)")
    ap.add_argument("--max-other-load", type=float, default=0.25,
                    help="rerun a run whose other-process CPU share exceeded this (0.25) ...")
    ap.add_argument("--retries", type=int, default=1, help=retries_help)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_common_args(ap, "w1", "ranks for the packing genesis (2)",
                    "before each run wait up to this many s for other processes to go quiet (0: never)",
                    "... at most this many times (1); the least disturbed counts")
    ap.add_argument("--report", metavar="JSON", help="only re-analyse a results file (with --max-other-load as the "
                    "quiet threshold), rewrite its summary and w1_latest.md")
    a = ap.parse_args()
    if a.report:
        return report(Path(a.report), a.max_other_load, Path(a.results), a.no_write)

    if not ROCKDEM.exists():
        sys.exit(f"{ROCKDEM} not found: build it first (cd build && cmake .. && make -j2 rockdem)")
    if not Path(GNU_TIME).exists():
        sys.exit(f"{GNU_TIME} not found: needed for the peak-memory figures")
    codes = ["rockdem"] if a.skip_peers else list(CODES)
    for c, exe in (("LAMMPS", LMP), ("LIGGGHTS", LIGGGHTS)):
        if c in codes and not Path(exe).exists():
            log(f"warning: {exe} not found, skipping {c}")
            codes.remove(c)
    ranks_list = [int(x) for x in a.ranks.split(",") if x.strip()]
    cache, sha, rockdem = snapshot_rockdem(a.cache)
    built = time.ctime(ROCKDEM.stat().st_mtime)
    if subprocess.run([str(rockdem), "--version"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode:
        rockdem.unlink()
        sys.exit(f"{ROCKDEM} does not run (being rebuilt?): try again")
    log(f"rockdem: {ROCKDEM} (sha1 {sha[:12]}, built {built}), run as {rockdem}")
    side, porosity = SIZES["small" if a.small else "default"]
    ncpu = os.cpu_count() or 1

    pack_dir, pinfo = make_packing(cache, side, porosity, a.pack_ranks, a.timeout)
    n = pinfo["particles"]
    tiny_dir, tiny_side = make_tiny(cache)
    runs_dir = cache / "runs"
    runs_dir.mkdir(exist_ok=True)

    results, baselines, discarded = [], [], []
    t_start = time.time()
    for k, total, rep, r, code in interleaved(a.repeats, ranks_list, codes):
        res = run_with_retries(a, rep, f"{code} {r} rank(s) rep {rep}", lambda: one_run(
            code, r, pack_dir, side, n, a.steps, runs_dir, f"rep{rep}", a.timeout, ncpu), discarded)
        results.append(res)
        if res["ok"]:
            extra = ""
            if res.get("v_rms") is not None:
                extra = f", v_rms {res['v_rms']:.3g} m/s"
            log(f"[{k}/{total}] {code:8s} {r} rank(s) rep {rep}: {res['rate'] / 1e6:7.3f} M p-steps/s, "
                f"{res['seconds']:.2f} s, RSS {sum(res.get('rss_kb', [0])) / 1024:.0f} MiB, "
                f"neighs {res.get('neighs')}, rebuilds {res.get('rebuilds')}, atoms {res.get('atoms_end')}"
                f"{extra}, other load {100 * res.get('foreign_cpu_share', 0):.0f} %")
        else:
            log(f"[{k}/{total}] {code:8s} {r} rank(s) rep {rep}: FAILED rc {res['rc']}, see "
                f"{runs_dir / (code + '_r' + str(r) + '_rep' + str(rep)) / 'run.log'}")
        # The empty-process baseline, same code, same ranks, 1 step on 64 spheres.
        baselines.append(one_run(code, r, tiny_dir, tiny_side, 64, 1, runs_dir, f"base{rep}", 120, ncpu))
    elapsed = time.time() - t_start

    rows, ratios, eff, notes = analyse(results, baselines, discarded, n, codes, ranks_list, a.max_other_load,
                                       elapsed)

    now = datetime.datetime.now()
    meta = {"date": now.strftime("%Y-%m-%d %H:%M"), "particles": n, "steps": a.steps, "repeats": a.repeats,
            "ranks": ranks_list, "codes": codes, "packing": f"{side * 1e3:.3f} mm cube, {pack_dir.name}",
            "packing_info": pinfo, "command": "python3 benchmarks/run_w1.py " + " ".join(sys.argv[1:]),
            "machine": machine_info(), "rockdem_sha1": sha, "rockdem_built": built,
            "elapsed_s": round(elapsed, 1)}
    meta["quiet_threshold"] = a.max_other_load
    md = markdown(meta, rows, ratios, eff, notes, a.max_other_load)
    print()
    print(md)
    if not a.no_write:
        write_results(a.results, f"w1_{now.strftime('%Y-%m-%d')}" + ("_small" if a.small else ""), "w1_latest.md",
                      {"meta": meta, "summary": rows, "ratios": ratios, "efficiency": eff, "notes": notes,
                       "runs": results, "discarded_runs": discarded, "baselines": baselines}, md)
    return 0 if all(x["runs"] for x in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
