#!/usr/bin/env python3
"""W2 bonded benchmark (benchmarks/README.md): rockdem against LAMMPS.

Reuses the W1 packing that benchmarks/run_w1.py caches under benchmarks/out/w1_cache/ (makes
it if missing, with run_w1's own code), bonds every ball-ball pair within 1.05 (r_i + r_j) and
moves the top wall down at 0.05 m/s, then for each repeat and each rank count runs, round-robin:
  rockdem  granular_bench with bench.bonded (benchmarks/w2_bench.toml): the full PFC parallel
           bond (force, twisting and bending moment, both break criteria every step)
  LAMMPS   benchmarks/w2_lammps.in: gran/hooke/history contacts plus bond_style harmonic on the
           same pairs, read from a data file this script writes from the packing (central
           springs only: less work per bond than rockdem's)
and reports the median particle-steps/s of the stepping loop, the loop's CPU time per step,
the peak memory per particle above an empty process (as run_w1.py), ratios, parallel
efficiency, and that both codes hold the same bonds and rockdem breaks none.

    python3 benchmarks/run_w2.py                          # ~100k spheres, ranks 1 and 2, 5 repeats
    python3 benchmarks/run_w2.py --repeats 1 --steps 50 --ranks 1   # smoke test

Standard library only; builds nothing (expects build/rockdem). Never part of the test suite.
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import re
import sys
import time
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import run_w1 as w1  # noqa: E402  (the W1 driver: packing cache, timed runs, summaries, results files)

BENCH_TOML = HERE / "w2_bench.toml"
LAMMPS_IN = HERE / "w2_lammps.in"
CODES = ("rockdem", "LAMMPS")
FLOAT = w1.FLOAT
R0_BIN = 1.0e-7  # LAMMPS bond types: one per 0.1 um of rest length (a harmonic r0 is per type)
log = w1.log


# ------------------------------------------------------------------------------ the bonds

def bond_settings():
    """The install rule and bond modulus of w2_bench.toml: one source for both codes."""
    b = tomllib.loads(BENCH_TOML.read_text())["bond"]
    return {"ratio": float(b["install_gap_ratio"]), "emod": float(b["emod"]),
            "rmul": float(b.get("radius_multiplier", 1.0))}


def read_packing(path):
    """rockdem's packing.txt: gid x y z r per line [m]."""
    balls = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            g, x, y, z, r = line.split()
            balls.append((int(g), float(x), float(y), float(z), float(r)))
    return balls


def find_bonds(balls, ratio):
    """Every pair (i, j) whose gap |x_j - x_i| - r_i - r_j is <= ratio (r_i + r_j): rockdem's
    rule (core/bond_install.cpp) in the same floating-point form. A uniform cell grid of the
    widest bonded distance; each pair is visited once, from the cell that comes first."""
    rmax = max(b[4] for b in balls)
    h = (1.0 + ratio) * 2.0 * rmax
    cells = {}
    for k, (_, x, y, z, _) in enumerate(balls):
        cells.setdefault((math.floor(x / h), math.floor(y / h), math.floor(z / h)), []).append(k)
    # Half of the 26 neighbour cells (the other half finds the same pairs from the other end).
    half = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1) if (dx, dy, dz) > (0, 0, 0)]
    pairs = []
    for c, members in cells.items():
        for a_i, a in enumerate(members):
            _, xa, ya, za, ra = balls[a]
            cand = members[a_i + 1:]
            for d in half:
                cand = cand + cells.get((c[0] + d[0], c[1] + d[1], c[2] + d[2]), [])
            for b in cand:
                _, xb, yb, zb, rb = balls[b]
                dist = math.sqrt((xb - xa) ** 2 + (yb - ya) ** 2 + (zb - za) ** 2)
                if dist - ra - rb <= ratio * (ra + rb):
                    pairs.append((a, b, dist))
    return pairs


def bond_stiffness(ra, rb, s):
    """Normal stiffness kn_b A of rockdem's bond on this pair [N/m] (core/bond_params.cpp)."""
    rad = s["rmul"] * min(ra, rb)
    return s["emod"] / (ra + rb) * math.pi * rad * rad


def write_lammps_bonded(path, balls, pairs, side, k_half):
    """atom_style hybrid sphere bond data file: Atoms `id type x y z diameter density molecule`,
    ids gid + 1 as in rockdem's packing.lammps, one bond type per R0_BIN of rest length."""
    dmin = min((d for _, _, d in pairs), default=0.0)
    types = [int(round((d - dmin) / R0_BIN)) + 1 for _, _, d in pairs]
    ntypes = max(types, default=1)
    with open(path, "w") as f:
        f.write(f"W2 bonded packing ({len(balls)} spheres, {len(pairs)} bonds)\n\n")
        f.write(f"{len(balls)} atoms\n1 atom types\n{len(pairs)} bonds\n{ntypes} bond types\n\n")
        f.write(f"{-side / 2!r} {side / 2!r} xlo xhi\n{-side / 2!r} {side / 2!r} ylo yhi\n0 {side!r} zlo zhi\n\n")
        # Per-type masses are required by the hybrid style but unused (per-atom masses win).
        f.write("Masses\n\n1 1.0\n\nAtoms # hybrid\n\n")
        for g, x, y, z, r in balls:
            f.write(f"{g + 1} 1 {x!r} {y!r} {z!r} {2 * r!r} 2650 1\n")
        f.write("\nBond Coeffs # harmonic\n\n")
        for t in range(1, ntypes + 1):
            f.write(f"{t} {k_half!r} {dmin + (t - 1) * R0_BIN!r}\n")
        if pairs:
            f.write("\nBonds\n\n")
            for n_, ((a, b, _), t) in enumerate(zip(pairs, types), start=1):
                f.write(f"{n_} {t} {balls[a][0] + 1} {balls[b][0] + 1}\n")
    return ntypes


def make_bonded_data(pack_dir, side, settings, name="w2_bonded"):
    """Cached beside the packing: <name>_<hash>.lammps and its .json (bond count, stiffness)."""
    h = hashlib.sha1(f"{settings}|{R0_BIN}|".encode())
    h.update((pack_dir / "packing.txt").read_bytes())  # the content: run_w1 rewrites the tiny input every run
    key = h.hexdigest()[:10]
    data, stamp = pack_dir / f"{name}_{key}.lammps", pack_dir / f"{name}_{key}.json"
    if data.exists() and stamp.exists():
        return data, json.loads(stamp.read_text())
    t0 = time.time()
    balls = read_packing(pack_dir / "packing.txt")
    pairs = find_bonds(balls, settings["ratio"])
    ks = sorted(bond_stiffness(balls[a][4], balls[b][4], settings) for a, b, _ in pairs)
    k_med = ks[len(ks) // 2] if ks else 1.0
    ntypes = write_lammps_bonded(data, balls, pairs, side, 0.5 * k_med)
    info = {"particles": len(balls), "bonds": len(pairs), "bonds_per_particle": 2.0 * len(pairs) / max(1, len(balls)),
            "bond_types": ntypes, "median_bond_stiffness_N_per_m": k_med,
            "bond_stiffness_range_N_per_m": [ks[0], ks[-1]] if ks else None, "harmonic_K": 0.5 * k_med,
            "r0_bin_m": R0_BIN, "settings": settings, "seconds": round(time.time() - t0, 1)}
    stamp.write_text(json.dumps(info, indent=1) + "\n")
    return data, info


# ------------------------------------------------------------------------------------ runs

def build_cmd(code, pack_dir, data, side, steps, outdir, rockdem):
    if code == "rockdem":
        return [rockdem, "run", BENCH_TOML, "--set", f"bench.packing={pack_dir / 'packing.txt'}",
                "--set", f"specimen.size=[{side},{side},{side}]", "--set", f"bench.steps={steps}", "-o", outdir]
    return [w1.LMP, "-in", LAMMPS_IN, "-var", "data", data, "-var", "steps", str(steps), "-log", "none"]


# bench.json's bond and CPU figures, beside those run_w1.parse_rockdem takes.
BENCH_JSON_FIELDS = {"cpu_s_loop": "cpu_seconds", "bonds": "bonds_installed", "bonds_end": "bonds_intact",
                     "broken": "bonds_broken", "skin": "skin", "ke_J": "kinetic_J"}


def parse_rockdem(out, outdir, ranks):
    r = w1.parse_rockdem(out, outdir, ranks, extra=BENCH_JSON_FIELDS)
    if r is not None:
        m = re.search(rf"critical timestep ({FLOAT}) s", out)
        r["critical_dt"] = float(m.group(1)) if m else None
    return r


def parse_lammps(out, n, steps):
    m = re.search(rf"Loop time of ({FLOAT}) on (\d+) procs for (\d+) steps with (\d+) atoms", out)
    if not m:
        return None
    r = {"seconds": float(m.group(1)), "atoms_end": int(m.group(4))}
    r["rate"] = n * steps / r["seconds"]
    procs = int(m.group(2))
    m = re.search(rf"({FLOAT})% CPU use with (\d+) MPI tasks", out)
    # LAMMPS's own loop CPU share (CPU / wall of the loop, averaged over the ranks).
    r["cpu_s_loop"] = r["seconds"] * float(m.group(1)) / 100.0 * procs if m else None
    for key, pat in (("neighs", r"Total # of neighbors = (\d+)"), ("rebuilds", r"Neighbor list builds = (\d+)"),
                     ("dangerous", r"Dangerous builds = (\d+)"), ("bonds", r"^\s*(\d+) bonds\s*$")):
        m = re.search(pat, out, re.M)
        r[key] = int(m.group(1)) if m else None
    rows = re.findall(rf"^\s*(\d+)\s+(\d+)\s+(\d+)\s+({FLOAT})\s+({FLOAT})\s+({FLOAT})\s*$", out, re.M)
    last = [x for x in rows if int(x[0]) == steps]
    if last:
        _, _, bonds, ke, rke, _ = last[-1]
        r["bonds_end"], r["ke_J"] = int(bonds), float(ke) + float(rke)
    r["broken"] = (r["bonds"] - r["bonds_end"]) if r.get("bonds") is not None and r.get("bonds_end") is not None else None
    return r


def one_run(code, ranks, pack_dir, data, side, n, steps, runs_dir, tag, timeout, ncpu, rockdem):
    outdir = runs_dir / f"w2_{code}_r{ranks}_{tag}"
    parse = ((lambda out: parse_rockdem(out, outdir, ranks)) if code == "rockdem"
             else (lambda out: parse_lammps(out, n, steps)))
    res = w1.timed_run({"code": code, "ranks": ranks, "tag": tag},
                       build_cmd(code, pack_dir, data, side, steps, outdir, rockdem), outdir, ranks, timeout, ncpu,
                       parse, cpu_s=True)
    if res["ok"] and res.get("cpu_s_loop") is not None:
        res["cpu_ms_per_step"] = 1e3 * res["cpu_s_loop"] / steps
    return res


# ---------------------------------------------------------------------------------- report

# The figures of a summary row, in their order (run_w1.summary_rows computes them).
W2_FIELDS = ("median", "min", "max", "per_core", "quiet_runs", "quiet_median", "rss_kb", "baseline_kb",
             "bytes_per_particle", "internal_bytes_per_particle", "cpu_ms_per_step", "bonds", "broken", "neighs",
             "rebuilds", "dangerous", "atoms_end", "ke_J", "foreign_cpu_share")


def cpu_ratio(a, b):
    """CPU time per step, LAMMPS / rockdem."""
    return {"cpu_ratio": b["cpu_ms_per_step"] / a["cpu_ms_per_step"]
            if a.get("cpu_ms_per_step") and b.get("cpu_ms_per_step") else None}


def summarize(results, baselines, n, codes, ranks_list, quiet):
    return w1.summarize(results, baselines, n, codes, ranks_list, quiet, fields=W2_FIELDS, ratio_extra=cpu_ratio)


def check_notes(rows, n, expected_bonds, discarded, quiet, elapsed):
    notes = [f"bonds expected from the packing (pairs within 1.05 (r_i + r_j), counted by run_w2.py): "
             f"{expected_bonds:,}"]
    for x in rows:
        if not x["runs"]:
            notes.append(f"{x['code']} {x['ranks']} ranks: all {x['failed']} run(s) failed")
            continue
        if x["bonds"] != [expected_bonds]:
            notes.append(f"{x['code']} {x['ranks']} ranks: bonds {x['bonds']} != {expected_bonds:,} expected")
        if any(b for b in x["broken"]):
            notes.append(f"{x['code']} {x['ranks']} ranks: bonds broke during the timed steps: {x['broken']}")
        notes += w1.row_notes(x, n)
    ke = ", ".join(f"{x['code']} {x['ranks']} rank(s) {x['ke_J']:.4g} J" for x in rows if x.get("ke_J") is not None)
    if ke:
        # Same packing, same contacts and load: the same order, not the same value (the bond laws differ).
        notes.append(f"kinetic energy (translation + rotation) after the timed steps: {ke}")
    notes += w1.retry_notes(discarded, quiet)
    notes.append("LAMMPS's bonds are central harmonic springs (no shear, twisting or bending, no break test): "
                 "less work per bond than rockdem's PFC parallel bond")
    notes.append(f"wall time of the whole comparison {elapsed / 60:.1f} min")
    return notes


def markdown(meta, rows, ratios, eff, notes, quiet):
    f = w1.fmt
    L = [f"# W2 bonded benchmark, {meta['date']}\n",
         f"{meta['particles']:,} spheres ({meta['packing']}), every pair within 1.05 (r_i + r_j) bonded "
         f"({meta['bond_info']['bonds']:,} bonds, {meta['bond_info']['bonds_per_particle']:.2f} per particle), top wall "
         f"down at 0.05 m/s, {meta['steps']} steps, {meta['repeats']} interleaved repeats, median of the stepping-loop "
         f"rate. Machine: {meta['machine']['cpu']}, {meta['machine']['cores']} cores. Command: `{meta['command']}`\n",
         "| code | ranks | median M p-steps/s | per core | min | max | quiet median (runs) | CPU ms/step | B/particle | "
         "bonds | broken | neighbours | rebuilds | other load |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for x in rows:
        if not x["runs"]:
            L.append(f"| {x['code']} | {x['ranks']} | failed ({x['failed']} runs) |" + " |" * 11)
            continue
        bp = f(x["bytes_per_particle"], ".0f")
        if x.get("internal_bytes_per_particle") is not None:
            bp += f" ({x['internal_bytes_per_particle']:.0f} own)"
        qm = x.get("quiet_median")
        fc = x.get("foreign_cpu_share")
        L.append(f"| {x['code']} | {x['ranks']} | {x['median'] / 1e6:.2f} | {x['per_core'] / 1e6:.2f} | "
                 f"{x['min'] / 1e6:.2f} | {x['max'] / 1e6:.2f} | {f(qm / 1e6 if qm else None, '.2f')} ({x['quiet_runs']}) | "
                 f"{f(x.get('cpu_ms_per_step'), '.2f')} | {bp} | {','.join(str(v) for v in x['bonds'])} | "
                 f"{','.join(str(v) for v in x['broken'])} | {f(x['neighs'], '.0f')} | "
                 f"{','.join(str(v) for v in x['rebuilds'])} | {f(100 * fc if fc is not None else None, '.0f')} % |")
    L.append("")
    if ratios:
        L += w1.md_table(["ranks", "rockdem / LAMMPS", "ratio of medians", "ratio of quiet medians",
                          "CPU time per step, LAMMPS / rockdem"],
                         [[x["ranks"], f"rockdem / {x['vs']}", f"{x['ratio']:.2f}", f(x.get("quiet_ratio"), ".2f"),
                           f(x.get("cpu_ratio"), ".2f")] for x in ratios])
    if eff:
        L += w1.efficiency_table(eff)
    L.append("CPU ms/step: CPU time of the stepping loop summed over the ranks, per step (rockdem: its process CPU "
             "clock around the loop; LAMMPS: loop time x its '% CPU use'); less sensitive to other jobs than the "
             "rate, but MPI's busy waiting counts. B/particle: sum over ranks of the peak RSS (GNU time %M) minus the "
             "same code's 1-step run on a 64-sphere input, divided by the particle count; 'own' is rockdem's "
             "bench.json figure. 'quiet': only the runs in which other processes used at most "
             f"{100 * quiet:.0f} % of the machine. 'broken': bonds lost in the timed steps (LAMMPS: bonds read minus "
             "bonds at the last step).\n")
    L += [f"- {n_}" for n_ in notes]
    return "\n".join(L) + "\n"


def report(path, quiet, res_dir, no_write):
    j = json.loads(path.read_text())
    m = j["meta"]
    rows, ratios, eff = summarize(j["runs"], j["baselines"], m["particles"], m["codes"], m["ranks"], quiet)
    notes = check_notes(rows, m["particles"], m["bond_info"]["bonds"], j.get("discarded_runs", []), quiet,
                        m["elapsed_s"])
    m["quiet_threshold"] = quiet
    j.update(meta=m, summary=rows, ratios=ratios, efficiency=eff, notes=notes)
    return w1.rewrite_report(path, j, markdown(m, rows, ratios, eff, notes, quiet), res_dir / "w2_latest.md", no_write,
                             say=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    w1.add_common_args(ap, "w2", "ranks for the packing genesis if not cached (2)",
                       "wait up to this many s for a quiet machine (0: never)", "... at most this many times (1)")
    ap.add_argument("--report", metavar="JSON", help="only re-analyse a results file and rewrite w2_latest.md")
    a = ap.parse_args()
    if a.report:
        return report(Path(a.report), a.max_other_load, Path(a.results), a.no_write)
    if not w1.ROCKDEM.exists():
        sys.exit(f"{w1.ROCKDEM} not found: build it first (cmake --build build)")
    if not Path(w1.GNU_TIME).exists():
        sys.exit(f"{w1.GNU_TIME} not found: needed for the peak-memory figures")
    codes = ["rockdem"] if a.skip_peers else list(CODES)
    if "LAMMPS" in codes and not Path(w1.LMP).exists():
        log(f"warning: {w1.LMP} not found, skipping LAMMPS")
        codes.remove("LAMMPS")
    cache, sha, rockdem = w1.snapshot_rockdem(a.cache)  # one binary throughout, as run_w1.py
    ranks_list = [int(x) for x in a.ranks.split(",") if x.strip()]
    side, porosity = w1.SIZES["small" if a.small else "default"]
    pack_dir, pinfo = w1.make_packing(cache, side, porosity, a.pack_ranks, a.timeout)
    n = pinfo["particles"]
    settings = bond_settings()
    data, binfo = make_bonded_data(pack_dir, side, settings)
    log(f"bonds: {binfo['bonds']:,} pairs within {1 + settings['ratio']:g} (r_i + r_j) ({binfo['bonds_per_particle']:.2f} "
        f"per particle), {binfo['bond_types']} LAMMPS bond types, harmonic K {binfo['harmonic_K']:.4g} N/m "
        f"(rockdem kn_b A median {binfo['median_bond_stiffness_N_per_m']:.4g} N/m), data file {data}")
    tiny_dir, tiny_side = w1.make_tiny(cache)
    tiny_data, _ = make_bonded_data(tiny_dir, tiny_side, settings)
    runs_dir = cache / "runs"
    runs_dir.mkdir(exist_ok=True)
    ncpu = os.cpu_count() or 1

    results, baselines, discarded = [], [], []
    t0 = time.time()
    for k, total, rep, r, code in w1.interleaved(a.repeats, ranks_list, codes):
        res = w1.run_with_retries(a, rep, f"{code} {r} rank(s) rep {rep}", lambda: one_run(
            code, r, pack_dir, data, side, n, a.steps, runs_dir, f"rep{rep}", a.timeout, ncpu, rockdem), discarded)
        results.append(res)
        if res["ok"]:
            log(f"[{k}/{total}] {code:8s} {r} rank(s) rep {rep}: {res['rate'] / 1e6:7.3f} M p-steps/s, "
                f"{res['seconds']:.2f} s, CPU {w1.fmt(res.get('cpu_ms_per_step'), '.2f')} ms/step, RSS "
                f"{sum(res.get('rss_kb', [0])) / 1024:.0f} MiB, bonds {res.get('bonds')} (broken "
                f"{res.get('broken')}), neighs {res.get('neighs')}, rebuilds {res.get('rebuilds')}, atoms "
                f"{res.get('atoms_end')}, other load {100 * res.get('foreign_cpu_share', 0):.0f} %")
        else:
            log(f"[{k}/{total}] {code} {r} rank(s) rep {rep}: FAILED rc {res['rc']}\n{res.get('error', '')}")
        # The empty-process baseline: same code, same ranks, 1 step on 64 (unbonded) spheres.
        baselines.append(one_run(code, r, tiny_dir, tiny_data, tiny_side, 64, 1, runs_dir, f"base{rep}", 120,
                                 ncpu, rockdem))
    elapsed = time.time() - t0
    rows, ratios, eff = summarize(results, baselines, n, codes, ranks_list, a.max_other_load)
    notes = check_notes(rows, n, binfo["bonds"], discarded, a.max_other_load, elapsed)
    now = datetime.datetime.now()
    meta = {"date": now.strftime("%Y-%m-%d %H:%M"), "particles": n, "steps": a.steps, "repeats": a.repeats,
            "ranks": ranks_list, "codes": codes, "packing": f"{side * 1e3:.3f} mm cube, {pack_dir.name}",
            "packing_info": pinfo, "bond_info": binfo, "lammps_data": str(data),
            "command": "python3 benchmarks/run_w2.py " + " ".join(sys.argv[1:]), "machine": w1.machine_info(),
            "rockdem_sha1": sha, "elapsed_s": round(elapsed, 1), "quiet_threshold": a.max_other_load}
    md = markdown(meta, rows, ratios, eff, notes, a.max_other_load)
    print()
    print(md)
    if not a.no_write:
        w1.write_results(a.results, f"w2_{now.strftime('%Y-%m-%d')}" + ("_small" if a.small else ""), "w2_latest.md",
                         {"meta": meta, "summary": rows, "ratios": ratios, "efficiency": eff, "notes": notes,
                          "runs": results, "discarded_runs": discarded, "baselines": baselines}, md)
    return 0 if all(x["runs"] for x in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
