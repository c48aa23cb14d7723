#!/usr/bin/env python3
"""Cost sheet of the full-resolution cutting model (benchmarks/README.md): the founding study's
rock disc (radius 1 m, thickness 0.5 m) filled with the study's balls (radii 0.5-0.83 mm), cut
by rockdem at a stated rank count, priced from measured figures only. Runs nothing.

It reads, and names as the source of every figure in the sheet:
  the study     the disc, the ball diameters and the cutter (/work/shared/data/pan2024_tables.json),
                the citation (data/pan2024_reference.toml)
  the demo      the main job's cut (validation/cut_small/summary.json and the resolved.toml beside
                it): porosity target, bonds per ball, time step, mass scale, cutting speed
  W4            the newest benchmarks/results/w4_*.json (benchmarks/run_w4.py): particle-steps per
                second on 1 rank, the 2-rank efficiency, phase shares, peak RSS per rank
  W2            the newest benchmarks/results/w2_*.json (benchmarks/run_w2.py): rockdem's bytes per
                particle on 1 rank, on W2's bonded packing
  halo counts   benchmarks/results/scaling_counts.json (benchmarks/scaling_counts.py): ghosts per
                rank c (N/P)^(2/3) and bytes per ghost per step
and prints, at each rank count, the particles and bonds per rank, the halo, the memory per rank
against a node's memory per core, the step time, the steps, wall time and core-hours per cut, at
the study's physical density (mass scale 1, or --mass-scale) and at the demo's mass scale.

    python3 benchmarks/disc_cost.py                           # the newest results, ranks 64-4096
    python3 benchmarks/disc_cost.py --ranks 512,2048 --track-length 0.5 --no-write

Writes benchmarks/results/disc_cost.md and disc_cost.json (--results DIR, --no-write).
Standard library only; builds and runs nothing. Never part of the test suite.
"""
import argparse
import datetime
import json
import math
import re
import sys
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
STUDY = Path("/work/shared/data/pan2024_tables.json")
REFERENCE = ROOT / "data" / "pan2024_reference.toml"
SUMMARY = ROOT / "validation" / "cut_small" / "summary.json"
RESULTS = HERE / "results"
PHASES = ("Neigh", "Contact+Bond", "Walls", "Heat", "Integrate", "Comm", "Control", "Output", "Other")
GB = 1e9
MIB = 1024.0 ** 2


def fail(msg):
    sys.exit(f"disc_cost: {msg}")


def shown(path):
    """A path as the sheet names it: relative to the repository when inside it."""
    p = Path(path).resolve()
    try:
        return str(p.relative_to(ROOT))
    except ValueError:
        return str(p)


def read_json(path, what):
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        fail(f"{what}: {path} does not exist")
    except json.JSONDecodeError as e:
        fail(f"{what}: {path} is not JSON ({e})")


def read_toml(path, what):
    try:
        return tomllib.loads(Path(path).read_text())
    except FileNotFoundError:
        fail(f"{what}: {path} does not exist")


def dig(doc, keys, path):
    """doc[k1][k2]...; a missing key stops the sheet with the file and the key it lacked."""
    v = doc
    for k in keys.split("."):
        if not isinstance(v, dict) or k not in v:
            fail(f"{path} has no '{keys}'")
        v = v[k]
    return v


def newest(pattern, driver):
    """The results file of the latest invocation of a driver: by its meta.date, then by the
    -2, -3 ... suffix write_results gives a second file of the same minute."""
    files = sorted(RESULTS.glob(pattern))
    if not files:
        fail(f"no {RESULTS / pattern}: run benchmarks/{driver} first, or name a results file")

    def key(p):
        m = re.search(r"-(\d+)$", p.stem)
        date = json.loads(p.read_text()).get("meta", {}).get("date", "")
        return (date, int(m.group(1)) if m else 1)
    return max(files, key=key)


def mean_ball_volume(r_min, r_max):
    """E[4/3 pi r^3] for radii uniform by number on [r_min, r_max] (ParticleSpec::mean_volume)."""
    r3 = (r_max ** 4 - r_min ** 4) / (4.0 * (r_max - r_min)) if r_max > r_min else r_min ** 3
    return 4.0 / 3.0 * math.pi * r3


def gather_inputs(a):
    """Every input figure as {value, source}: nothing below is typed in, only read."""
    inp = {}

    def put(name, value, path, key, note=None):
        inp[name] = {"value": value, "source": f"{shown(path)}: {key}"}
        if note:
            inp[name]["note"] = note
        return value

    study = read_json(a.study, "the study's tables")
    put("disc_shape", dig(study, "rock_breaking_model.shape", a.study), a.study, "rock_breaking_model.shape")
    put("disc_radius_m", dig(study, "rock_breaking_model.radius_m", a.study), a.study, "rock_breaking_model.radius_m")
    put("disc_thickness_m", dig(study, "rock_breaking_model.thickness_m", a.study), a.study,
        "rock_breaking_model.thickness_m")
    put("ball_radius_min_m", dig(study, "model_setup.particle_diameter_mm.min", a.study) / 2e3, a.study,
        "model_setup.particle_diameter_mm.min / 2")
    put("ball_radius_max_m", dig(study, "model_setup.particle_diameter_mm.max", a.study) / 2e3, a.study,
        "model_setup.particle_diameter_mm.max / 2")
    put("cutter", f"{dig(study, 'cutter.type', a.study)}, ring diameter {dig(study, 'cutter.outer_ring_diameter_mm', a.study)} mm",
        a.study, "cutter.type, cutter.outer_ring_diameter_mm", "context only: the cutter enters no formula")
    ref = read_toml(a.reference, "the study's reference data")
    put("citation", f"{dig(ref, 'source.citation', a.reference)}, doi:{dig(ref, 'source.doi', a.reference)}",
        a.reference, "source.citation, source.doi")

    demo = read_json(a.summary, "the demo's summary")
    resolved_path = a.resolved or Path(a.summary).with_name("resolved.toml")
    res = read_toml(resolved_path, "the demo's resolved configuration")
    s = a.summary
    put("porosity", dig(res, "pack.porosity", resolved_path), resolved_path, "pack.porosity",
        "the genesis target that Container::generate counts balls from")
    put("demo_particles", dig(demo, "particles", s), s, "particles")
    put("demo_bonds", dig(demo, "bonds_installed", s), s, "bonds_installed")
    rad = dig(demo, "ball_radius_m", s)
    put("demo_ball_radius_min_m", rad[0], s, "ball_radius_m[0]")
    put("demo_ball_radius_max_m", rad[1], s, "ball_radius_m[1]")
    put("demo_dt_s", dig(demo, "dt_s", s), s, "dt_s")
    put("demo_mass_scale", dig(demo, "mass_scale", s), s, "mass_scale")
    put("demo_block_m", dig(res, "specimen.size", resolved_path), resolved_path, "specimen.size")
    put("demo_contact_emod_Pa", dig(res, "contact.emod", resolved_path), resolved_path, "contact.emod")
    put("demo_bond_emod_Pa", dig(res, "bond.emod", resolved_path), resolved_path, "bond.emod")
    put("demo_density_kg_m3", dig(res, "particles.density", resolved_path), resolved_path, "particles.density")
    if a.speed is None:
        put("speed_m_s", dig(demo, "speed_m_s", s), s, "speed_m_s", "the demo's; the study's tables state no cutting speed")
    else:
        inp["speed_m_s"] = {"value": a.speed, "source": "command line: --speed"}
    inp["track_length_m"] = {"value": a.track_length,
                             "source": "command line: --track-length" if a.track_length_given else
                             "this sheet's default (--track-length), a stated length, not a measurement"}
    inp["mass_scale"] = {"value": a.mass_scale,
                         "source": "command line: --mass-scale" if a.mass_scale_given else
                         "this sheet's default (--mass-scale): the study's physical density"}
    inp["mem_per_core_GB"] = {"value": a.mem_per_core_gb, "source": "this sheet's option --mem-per-core-gb"}

    w4_path = a.w4 or newest("w4_*.json", "run_w4.py")
    w4 = read_json(w4_path, "the W4 results (benchmarks/run_w4.py)")
    rows = {r.get("ranks"): r for r in dig(w4, "summary", w4_path)}
    if 1 not in rows:
        fail(f"{w4_path} has no 1-rank row: run benchmarks/run_w4.py --ranks 1,2")
    eff = w4.get("efficiency_2_ranks")
    if eff is None or 2 not in rows:
        fail(f"{w4_path} has no 2-rank efficiency: run benchmarks/run_w4.py --ranks 1,2")
    meta = dig(w4, "meta", w4_path)
    put("w4_run", f"{meta.get('date')}, {meta.get('machine')}, {meta.get('workload')}, "
        f"{meta.get('particles')} particles, {meta.get('repeats')} repeats", w4_path, "meta")
    put("rate_per_core_p_steps_s", dig(rows[1], "mpsteps_s", w4_path) * 1e6, w4_path,
        "summary[ranks = 1].mpsteps_s x 1e6")
    put("efficiency", eff, w4_path, "efficiency_2_ranks",
        "rate(2) / (2 rate(1)), measured at 2 ranks and applied unchanged at every rank count")
    put("w4_rss_per_rank_B", dig(rows[1], "rss_mb", w4_path) * MIB, w4_path, "summary[ranks = 1].rss_mb x 2^20",
        "peak RSS of the demo's whole cutting process on 1 rank")
    for n in (1, 2):
        put(f"phase_pct_{n}_rank", {p: rows[n].get(f"pct_{p}") for p in PHASES}, w4_path, f"summary[ranks = {n}].pct_*")

    w2_path = a.w2 or newest("w2_*.json", "run_w2.py")
    w2 = read_json(w2_path, "the W2 results (benchmarks/run_w2.py)")
    w2row = [r for r in dig(w2, "summary", w2_path) if r.get("code") == "rockdem" and r.get("ranks") == 1]
    if not w2row or w2row[0].get("bytes_per_particle") is None:
        fail(f"{w2_path} has no rockdem 1-rank bytes_per_particle: run benchmarks/run_w2.py")
    put("bytes_per_ball", w2row[0]["bytes_per_particle"], w2_path, "summary[rockdem, ranks = 1].bytes_per_particle",
        "W2's bonded packing, unscaled")
    put("w2_bond_ends_per_ball", dig(w2, "meta.bond_info.bonds_per_particle", w2_path), w2_path,
        "meta.bond_info.bonds_per_particle", "2 x bonds / balls: every bond counted at both its balls")
    put("w2_date", dig(w2, "meta.date", w2_path), w2_path, "meta.date")

    sc = read_json(a.scaling, "the halo counts (benchmarks/scaling_counts.py)")
    fitted = sorted(r["ranks"] for r in dig(sc, "rows", a.scaling) if r.get("ranks", 1) > 1)
    if not fitted:
        fail(f"{a.scaling} has no row above 1 rank: run benchmarks/scaling_counts.py")
    put("ghost_fit_ranks", f"{fitted[0]}-{fitted[-1]}", a.scaling, "rows[ranks > 1].ranks")
    put("ghost_coeff", dig(sc, "ghost_coeff", a.scaling), a.scaling, "ghost_coeff",
        "ghosts per rank = c (N/P)^(2/3), fitted on W1's packing, the study's ball sizes (benchmarks/README.md)")
    put("imbalance_max", max(r["owned"]["max"] / r["owned"]["avg"] for r in sc["rows"]), a.scaling,
        "max over rows of owned.max / owned.avg")
    put("bytes_per_ghost_step", dig(sc, "bytes_per_ghost", a.scaling), a.scaling, "bytes_per_ghost",
        "W1's halo payload per ghost per step")
    return inp


def v(inp, name):
    return inp[name]["value"]


def compute(inp, ranks):
    r_min, r_max = v(inp, "ball_radius_min_m"), v(inp, "ball_radius_max_m")
    vball = mean_ball_volume(r_min, r_max)
    vol = math.pi * v(inp, "disc_radius_m") ** 2 * v(inp, "disc_thickness_m")
    phi = v(inp, "porosity")
    n = round((1.0 - phi) * vol / vball)
    bonds_per_ball = v(inp, "demo_bonds") / v(inp, "demo_particles")
    bonds = round(n * bonds_per_ball)
    # The same rule on the demo's block: it must give the demo's ball count.
    bx, by, bz = v(inp, "demo_block_m")
    n_demo = round((1.0 - phi) * bx * by * bz / mean_ball_volume(v(inp, "demo_ball_radius_min_m"),
                                                                  v(inp, "demo_ball_radius_max_m")))
    r_ratio = r_min / v(inp, "demo_ball_radius_min_m")
    r_ratio_max = r_max / v(inp, "demo_ball_radius_max_m")

    def dt_at(ms):
        return v(inp, "demo_dt_s") * r_ratio * math.sqrt(ms / v(inp, "demo_mass_scale"))

    model = {"disc_volume_m3": vol, "mean_ball_volume_m3": vball, "particles": n, "bonds_per_ball": bonds_per_ball,
             "bonds": bonds, "demo_particles_by_the_rule": n_demo, "radius_ratio": r_ratio,
             "radius_ratio_max": r_ratio_max}
    rate, eff = v(inp, "rate_per_core_p_steps_s"), v(inp, "efficiency")
    length, speed = v(inp, "track_length_m"), v(inp, "speed_m_s")

    def cut(p, ms):
        dt = dt_at(ms)
        step_s = n / (p * rate * eff)
        steps = length / (speed * dt)
        wall_h = steps * step_s / 3600.0
        return {"mass_scale": ms, "dt_s": dt, "step_time_s": step_s, "steps_per_cut": steps,
                "wall_time_per_cut_h": wall_h, "core_hours_per_cut": wall_h * p}

    rows = []
    for p in ranks:
        owned = n / p
        ghosts = v(inp, "ghost_coeff") * owned ** (2.0 / 3.0)
        mem = v(inp, "w4_rss_per_rank_B") + (owned + ghosts) * v(inp, "bytes_per_ball")
        row = {"ranks": p, "particles": n, "bonds": bonds, "particles_per_rank": owned,
               "bonds_per_rank": bonds / p, "ghosts_per_rank": ghosts, "ghost_owned_ratio": ghosts / owned,
               "halo_MB_per_step_per_rank": ghosts * v(inp, "bytes_per_ghost_step") / 1e6,
               "memory_per_rank_GB": mem / GB, "fits_mem_per_core": mem <= v(inp, "mem_per_core_GB") * GB}
        row.update(cut(p, v(inp, "mass_scale")))
        row["at_demo_mass_scale"] = cut(p, v(inp, "demo_mass_scale"))
        rows.append(row)
    return model, rows


def g(x, d=3):
    return f"{x:.{d}g}"


def big(x):
    return f"{x:,.0f}"


def num(x):
    """Three significant digits, thousands written out."""
    return big(float(g(x))) if abs(x) >= 1000 else g(x)


def markdown(inp, model, rows, when):
    ms, ms_demo = v(inp, "mass_scale"), v(inp, "demo_mass_scale")
    mem_cap = v(inp, "mem_per_core_GB")
    n = model["particles"]
    out = [f"# Cost of the full-resolution cutting model: the study's 1 m disc ({when})", "",
           f"The study's {v(inp, 'disc_shape')} of rock, radius {g(v(inp, 'disc_radius_m'))} m and thickness "
           f"{g(v(inp, 'disc_thickness_m'))} m ({g(model['disc_volume_m3'], 4)} m^3), filled at porosity "
           f"{g(v(inp, 'porosity'))} with balls of radii {g(v(inp, 'ball_radius_min_m') * 1e3)}-"
           f"{g(v(inp, 'ball_radius_max_m') * 1e3)} mm uniform by number (mean ball volume "
           f"{g(model['mean_ball_volume_m3'], 4)} m^3): **{big(n)} particles** and **{big(model['bonds'])} bonds** "
           f"({g(model['bonds_per_ball'])} bonds per ball, the demo's). One cut: {g(v(inp, 'track_length_m'))} m of "
           f"track at {g(v(inp, 'speed_m_s'))} m/s. Every figure below comes from a measurement named under "
           f"*Sources*; the W4 run is {v(inp, 'w4_run')}.", "",
           f"## Per cut, mass scale {g(ms)}: dt = {g(rows[0]['dt_s'])} s, {big(rows[0]['steps_per_cut'])} steps per cut", "",
           "| ranks | particles per rank | bonds per rank | ghosts per rank | ghost / owned | halo MB per step per rank | "
           f"memory per rank (GB) | fits {g(mem_cap)} GB per core | step time (s) | wall time per cut (h) | core-hours per cut |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['ranks']} | {big(r['particles_per_rank'])} | {big(r['bonds_per_rank'])} | "
                   f"{big(r['ghosts_per_rank'])} | {r['ghost_owned_ratio']:.3f} | {g(r['halo_MB_per_step_per_rank'])} | "
                   f"{g(r['memory_per_rank_GB'])} | {'yes' if r['fits_mem_per_core'] else 'NO'} | "
                   f"{num(r['step_time_s'])} | {num(r['wall_time_per_cut_h'])} | {num(r['core_hours_per_cut'])} |")
    d0 = rows[0]["at_demo_mass_scale"]
    out += ["", f"## Per cut at the demo's mass scale {g(ms_demo)}: dt = {g(d0['dt_s'])} s, "
                f"{big(d0['steps_per_cut'])} steps per cut", "",
            "| ranks | step time (s) | wall time per cut (h) | core-hours per cut |", "|---|---|---|---|"]
    for r in rows:
        d = r["at_demo_mass_scale"]
        out.append(f"| {r['ranks']} | {num(d['step_time_s'])} | {num(d['wall_time_per_cut_h'])} | {num(d['core_hours_per_cut'])} |")
    p1, p2 = v(inp, "phase_pct_1_rank"), v(inp, "phase_pct_2_rank")
    out += ["", "## Phase shares of the demo's cutting step (W4, % of the loop)", "",
            "| ranks | " + " | ".join(PHASES) + " |", "|---" * (len(PHASES) + 1) + "|"]
    for k, ph in ((1, p1), (2, p2)):
        out.append(f"| {k} | " + " | ".join("-" if ph[p] is None else g(ph[p]) for p in PHASES) + " |")
    ratio_note = ("" if abs(model["radius_ratio_max"] / model["radius_ratio"] - 1) < 0.01 else
                  f" (the largest radii are in the ratio {g(model['radius_ratio_max'])}: the smallest set the step)")
    out += ["", "## How this is computed", "",
            f"Particles N = (1 - porosity) V / E[4/3 pi r^3], with E[r^3] = (b^4 - a^4) / (4 (b - a)) for radii "
            f"uniform on [a, b]: the rule of Container::generate and ParticleSpec::mean_volume, which gives "
            f"{big(model['demo_particles_by_the_rule'])} balls for the demo's block (its summary: "
            f"{big(v(inp, 'demo_particles'))}). Bonds = N x the demo's bonds_installed / particles. "
            f"Time step dt = dt_demo (r_min / r_min,demo) sqrt(mass_scale / mass_scale_demo): with contact and "
            f"bond stiffness from a modulus, k ~ E r and m ~ rho r^3, so dt ~ r sqrt(rho / E); the radius ratio is "
            f"{g(model['radius_ratio'])}{ratio_note}, and the full model is taken at the demo's moduli (contact "
            f"{g(v(inp, 'demo_contact_emod_Pa'))} Pa, bond {g(v(inp, 'demo_bond_emod_Pa'))} Pa) and density "
            f"({g(v(inp, 'demo_density_kg_m3'))} kg/m^3); other moduli E' multiply dt by sqrt(E / E'). "
            f"Step time = N / (P rate eff), with rate = W4's particle-steps per second on 1 rank "
            f"({g(v(inp, 'rate_per_core_p_steps_s'))}) and eff = W4's 2-rank efficiency "
            f"({g(v(inp, 'efficiency'))}), a 2-rank measurement applied unchanged at every P: no measurement "
            f"exists above 2 ranks, and the ghost / owned column shows how the halo's share grows. Steps per cut "
            f"= track length / (speed dt); wall time per cut = steps x step time; core-hours = wall time x P. "
            f"Ghosts per rank = c (N/P)^(2/3) with c = {g(v(inp, 'ghost_coeff'))}, and halo bytes per step per rank "
            f"= ghosts x {g(v(inp, 'bytes_per_ghost_step'))} B, both fitted on W1's granular halo at "
            f"{v(inp, 'ghost_fit_ranks')} ranks "
            f"(the cut's temperatures and bond data add to it). Memory per rank = W4's peak RSS of the demo's whole "
            f"cutting process on 1 rank ({g(v(inp, 'w4_rss_per_rank_B') / MIB)} MiB: MPI, the cutter meshes, its "
            f"{big(v(inp, 'demo_particles'))} balls) + (owned + ghosts) x W2's {g(v(inp, 'bytes_per_ball'), 4)} B "
            f"per ball. W2's figure is its bonded packing's ({g(v(inp, 'w2_bond_ends_per_ball'))} bond ends per ball "
            f"against the demo's {g(2 * model['bonds_per_ball'])}) and a ghost is counted as a whole ball, both "
            f"unscaled and on the high side; MPI's own buffers at large P are not measured here. GB = 1e9 B. Not "
            f"included: load imbalance (owned max / avg at most {v(inp, 'imbalance_max'):.3f} in the halo counts), "
            f"the cost of heat "
            f"conduction beyond W4's Heat phase, I/O and checkpoints, and genesis of the packing before the cut.",
            "", "## Sources", ""]
    for name, f in inp.items():
        val = f["value"]
        if isinstance(val, dict):
            val = ", ".join(f"{k} {'-' if x is None else g(x)}" for k, x in val.items())
        elif isinstance(val, float):
            val = g(val, 4)
        out.append(f"- {name} = {val}: {f['source']}" + (f" ({f['note']})" if f.get("note") else ""))
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ranks", default="64,256,1024,4096", help="rank counts of the sheet")
    ap.add_argument("--w4", type=Path, default=None, help="W4 results (default: the newest results/w4_*.json)")
    ap.add_argument("--w2", type=Path, default=None, help="W2 results (default: the newest results/w2_*.json)")
    ap.add_argument("--scaling", type=Path, default=RESULTS / "scaling_counts.json", help="halo counts")
    ap.add_argument("--summary", type=Path, default=SUMMARY, help="the demo's summary.json")
    ap.add_argument("--resolved", type=Path, default=None, help="the demo's resolved.toml (default: beside --summary)")
    ap.add_argument("--study", type=Path, default=STUDY, help="the study's tables (JSON)")
    ap.add_argument("--reference", type=Path, default=REFERENCE, help="the study's reference data (TOML)")
    ap.add_argument("--mass-scale", type=float, default=None, help="mass scale of the full model (default 1)")
    ap.add_argument("--speed", type=float, default=None, help="cutting speed [m/s] (default: the demo's)")
    ap.add_argument("--track-length", type=float, default=None, help="track length of one cut [m] (default 1.0)")
    ap.add_argument("--mem-per-core-gb", type=float, default=4.0, help="a node's memory per core [GB]")
    ap.add_argument("--results", type=Path, default=RESULTS, help="where disc_cost.md and .json go")
    ap.add_argument("--no-write", action="store_true", help="print the sheet only")
    a = ap.parse_args()
    a.mass_scale_given, a.track_length_given = a.mass_scale is not None, a.track_length is not None
    a.mass_scale = 1.0 if a.mass_scale is None else a.mass_scale
    a.track_length = 1.0 if a.track_length is None else a.track_length
    ranks = [int(x) for x in a.ranks.split(",")]
    if min(ranks) < 1 or a.mass_scale <= 0 or a.track_length <= 0 or (a.speed is not None and a.speed <= 0):
        fail("ranks, --mass-scale, --speed and --track-length must be positive")
    inp = gather_inputs(a)
    model, rows = compute(inp, ranks)
    when = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    md = markdown(inp, model, rows, when)
    print(md)
    if not a.no_write:
        a.results.mkdir(parents=True, exist_ok=True)
        (a.results / "disc_cost.md").write_text(md)
        (a.results / "disc_cost.json").write_text(json.dumps(
            {"date": when, "inputs": inp, "model": model, "rows": rows}, indent=1) + "\n")
        print(f"wrote {a.results / 'disc_cost.md'} and {a.results / 'disc_cost.json'}", file=sys.stderr)


if __name__ == "__main__":
    main()
