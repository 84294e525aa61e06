#!/usr/bin/python3
"""exchange_cost.py: the exchange sampler's error against its cost, over rung counts and run lengths.

Usage:
  exchange_cost.py run   [--edwards BIN] [--work DIR] [--rows 18 28] [--rounds 30000 60000] [--cells R:N ...]
                         [--runs 6] [--set K=V]
  exchange_cost.py table [--work DIR] [--reuse ROWS:ROUNDS:DIR ...]

run: for every (rows, rounds) cell, `--runs` reruns of protocols/exchange_quick.toml (seeds 1 + 1000 k, as
calibrate_errors.py exchange) with --set exchange.rows=ROWS exchange.rounds=ROUNDS exchange.threads=1
exchange.reference_quenches=0 (no count: its cost is not the sampler's), each under nice -n 19, one at a
time, into DIR/r{ROWS}_n{ROUNDS}/seed_S; a run whose summary.json exists is not repeated. Its CPU seconds
(user + system, os.wait4) go to seed_S.cpu.
table: per cell, for the MBAR curve's middle point (T* = 1.18e-3 in exchange_quick; curve[4]), raw and flat:
  sigma_rep     sqrt(mean e_k^2), the error a run reports (rms over the K runs), +- its standard error
  sigma_spread  SD of the K values, +- sigma_spread / sqrt(2 (K - 1))
  cost          CPU seconds per run (mean +- SD), atom-steps (rungs x (equilibration + rounds) x
                steps_per_round x N), round trips per replica (min over the runs of the run's minimum)
and the fits log sigma = b + a log cost (weighted by the relative errors above; a +- its standard error,
scaled by sqrt(chi2/dof) where that exceeds 1; two cells: the slope between them), over all cells and per
rung count. Runs in which a replica made no round trip carry no curve: a cell says how many were withheld,
and a cell with fewer than 3 usable runs is left out.
--reuse ROWS:ROUNDS:DIR takes a finished campaign of calibrate_errors.py exchange (same scene and seeds, with
the count, which does not change the curve) as the cell ROWS:ROUNDS, replacing a measured one; its CPU
seconds are those of the measured cell, else estimated from the CPU per atom-step of the cells with the
same ROWS.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from error_cost import linfit  # noqa: E402  (the weighted least squares of the accuracy study)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(REPO, "protocols", "exchange_quick.toml")
POINT = 4  # the curve's middle point (of 9)


def run_one(edwards, work, rows, rounds, k, runs, extra):
    """Rerun k (seed 1 + 1000 k) of the cell (rows, rounds), unless its summary.json exists."""
    cell = os.path.join(work, f"r{rows}_n{rounds}")
    os.makedirs(cell, exist_ok=True)
    seed = 1 + 1000 * k
    out = os.path.join(cell, f"seed_{seed:05d}")
    if os.path.exists(os.path.join(out, "summary.json")):
        return
    cmd = ["nice", "-n", "19", edwards, "run", SCENE, "--out", out, "--overwrite", "--quiet", "--set", f"seed={seed}",
           "--set", f"exchange.rows={rows}", "--set", f"exchange.rounds={rounds}", "--set", "exchange.threads=1",
           "--set", "exchange.reference_quenches=0"]
    for s in extra:
        cmd += ["--set", s]
    t0 = time.time()
    with open(out + ".log", "w") as log:
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
        _, status, ru = os.wait4(p.pid, 0)
    rc = os.waitstatus_to_exitcode(status)
    cpu = ru.ru_utime + ru.ru_stime
    with open(out + ".cpu", "w") as f:
        f.write(f"{cpu}\n")
    print(f"rows {rows} rounds {rounds} run {k + 1}/{runs} seed {seed}: rc {rc}, {time.time() - t0:.1f} s wall, "
          f"{cpu:.1f} s CPU", flush=True)
    if rc != 0:
        print(open(out + ".log").read()[-2000:], file=sys.stderr)
        sys.exit(1)


def mean_sd(v):
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan"))


def cell_stats(rows, rounds, cell):
    runs = []
    for name in sorted(os.listdir(cell)):
        p = os.path.join(cell, name, "summary.json")
        if name.startswith("seed_") and os.path.exists(p):
            s = json.load(open(p))
            c = os.path.join(cell, name + ".cpu")
            runs.append((s["results"], float(open(c).read()) if os.path.exists(c) else None,
                         s["scene"]["exchange"]["equilibration_rounds"]))
    withheld = sum(1 for r, _, _ in runs if len(r.get("curve", [])) <= POINT)  # a replica made no round trip
    cpu_all = [c for _, c, _ in runs if c is not None]
    runs = [x for x in runs if len(x[0].get("curve", [])) > POINT]
    if len(runs) < 3:
        return {"rows": rows, "rounds": rounds, "K": len(runs), "withheld": withheld, "short": True,
                "cpu": mean_sd(cpu_all) if len(cpu_all) > 1 else (None, None)}
    r0 = runs[0][0]
    n_atoms, rungs = r0["n"], r0["ladder"]["rows"] * r0["ladder"]["columns"]
    equil = runs[0][2]
    out = {"rows": rows, "rounds": rounds, "K": len(runs), "withheld": withheld, "rungs": rungs,
           "atom_steps": rungs * (equil + rounds) * r0["steps_per_round"] * n_atoms,
           "min_round_trips": min(r["diagnostics"]["min_round_trips"] for r, _, _ in runs),
           "mean_round_trips": sum(r["diagnostics"]["mean_round_trips"] for r, _, _ in runs) / len(runs),
           "T_star": r0["curve"][POINT]["T_star"]}
    out["cpu"] = mean_sd(cpu_all) if len(cpu_all) > 1 else (None, None)
    for kind in ("raw", "flat"):
        x = [r["curve"][POINT][f"E_{kind}"] for r, _, _ in runs]
        e = [r["curve"][POINT][f"E_{kind}_err"] for r, _, _ in runs]
        if any(v is None for v in x + e):
            out[kind] = None
            continue
        K = len(x)
        sd = mean_sd(x)[1]
        e2 = [v * v for v in e]
        m2 = sum(e2) / K
        var_e2 = sum((v - m2) ** 2 for v in e2) / (K - 1)
        out[kind] = {"mean": sum(x) / K, "spread": sd, "spread_rel_err": 1 / math.sqrt(2 * (K - 1)),
                     "rep": math.sqrt(m2), "rep_rel_err": 0.5 * math.sqrt(var_e2 / K) / m2}
    return out


def fit(cells, kind, which, cost):
    """log sigma = b + a log cost over the cells: a, its error, chi2/dof."""
    x, y, w = [], [], []
    for c in cells:
        q = c[kind]
        if q is None or cost(c) is None:
            continue
        x.append(math.log(cost(c)))
        y.append(math.log(q[which]))
        w.append(1 / q[which + "_rel_err"] ** 2)
    if len(x) < 2 or len(set(x)) < 2:  # two cells: the slope between them, its error from their weights
        return None
    b, a, sb, sa = linfit(x, y, w)
    chi2 = sum(wi * (yi - b - a * xi) ** 2 for xi, yi, wi in zip(x, y, w))
    dof = len(x) - 2
    scale = math.sqrt(chi2 / dof) if dof > 0 and chi2 > dof else 1.0
    if len(x) == 2:
        b, a = y[0] - (y[1] - y[0]) / (x[1] - x[0]) * x[0], (y[1] - y[0]) / (x[1] - x[0])
        sa = math.sqrt(1 / w[0] + 1 / w[1]) / abs(x[1] - x[0])
    return a, sa * scale, chi2, dof


def table(work, reuse):
    cells = []
    for name in sorted(os.listdir(work)) if os.path.isdir(work) else []:
        if name.startswith("r") and "_n" in name and os.path.isdir(os.path.join(work, name)):
            rows, rounds = name[1:].split("_n")
            c = cell_stats(int(rows), int(rounds), os.path.join(work, name))
            if c:
                cells.append(c)
    for spec in reuse:  # a reused campaign replaces a measured cell of the same setting, keeping its CPU
        rows, rounds, d = spec.split(":", 2)
        c = cell_stats(int(rows), int(rounds), d)
        if c:
            c["reused"] = d
            same = [m for m in cells if (m["rows"], m["rounds"]) == (c["rows"], c["rounds"])]
            if same and same[0]["cpu"][0] is not None:
                c["cpu"] = same[0]["cpu"]
            cells = [m for m in cells if m not in same] + [c]
    short = [c for c in cells if c.get("short")]
    cells = [c for c in cells if not c.get("short")]
    for c in (c for c in short if c["withheld"] + c["K"] > 0):
        print(f"rows {c['rows']}, rounds {c['rounds']}: {c['withheld']} of {c['withheld'] + c['K']} runs give no "
              f"numbers (a replica made no round trip), left out")
    # CPU seconds per atom-step at each rung count (cells with measured CPU), for reused cells
    per_step = {}
    for c in cells:
        if c["cpu"][0] is not None:
            per_step.setdefault(c["rows"], []).append(c["cpu"][0] / c["atom_steps"])
    for c in cells:
        if c["cpu"][0] is None and c["rows"] in per_step:
            c["cpu_estimated"] = sum(per_step[c["rows"]]) / len(per_step[c["rows"]]) * c["atom_steps"]
    cells.sort(key=lambda c: (c["rows"], c["rounds"]))
    T = cells[0]["T_star"] if cells else float("nan")
    print(f"exchange_quick.toml, MBAR curve at T* = {T:.4g} G d_L^3 (curve[{POINT}]), errors in G d_L^3; "
          "reported = rms of the runs' errors, spread = SD over the reruns")
    print("| rows | rounds | K | CPU s per run | atom-steps | min round trips | <E>_raw reported | spread | ratio "
          "| <E>_flat reported | spread | ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for c in cells:
        cpu = (f"{c['cpu'][0]:.1f} +- {c['cpu'][1]:.1f}" if c["cpu"][0] is not None else
               f"({c['cpu_estimated']:.0f}, from CPU/atom-step)" if "cpu_estimated" in c else "-")
        row = f"| {c['rows']} | {c['rounds']} | {c['K']}{' (+%d withheld)' % c['withheld'] if c['withheld'] else ''} | {cpu} | {c['atom_steps']:.3g} | {c['min_round_trips']} |"
        for kind in ("raw", "flat"):
            q = c[kind]
            if q is None:
                row += " - | - | - |"
                continue
            ratio = q["rep"] / q["spread"]
            rerr = ratio * math.hypot(q["rep_rel_err"], q["spread_rel_err"])
            row += (f" {q['rep']:.2e} +- {q['rep'] * q['rep_rel_err']:.1e} | {q['spread']:.2e} +- "
                    f"{q['spread'] * q['spread_rel_err']:.1e} | {ratio:.2f} +- {rerr:.2f} |")
        print(row + (" (reused)" if "reused" in c else ""))
    costs = {"CPU s": lambda c: c["cpu"][0] if c["cpu"][0] is not None else c.get("cpu_estimated"),
             "atom-steps": lambda c: c["atom_steps"]}
    print("\nfits sigma ~ cost^a (weighted least squares on the logs; a +- its standard error):")
    for label, cost in costs.items():
        for kind in ("raw", "flat"):
            for which in ("rep", "spread"):
                groups = [("all cells", cells)] + [(f"rows {r}", [c for c in cells if c["rows"] == r])
                                                   for r in sorted({c["rows"] for c in cells})]
                parts = []
                for gname, g in groups:
                    f = fit(g, kind, which, cost)
                    if f:
                        parts.append(f"{gname}: a = {f[0]:+.2f} +- {f[1]:.2f} (chi2 {f[2]:.1f}/{f[3]})")
                if parts:
                    print(f"  vs {label}, <E>_{kind} {'reported' if which == 'rep' else 'spread'}: " + "; ".join(parts))
    with open(os.path.join(work, "exchange_cost.json"), "w") as f:
        json.dump(cells, f, indent=1)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="what", required=True)
    r = sub.add_parser("run")
    r.add_argument("--edwards", default=os.path.join(REPO, "build", "edwards"))
    r.add_argument("--work", default="out/exchange_cost")
    r.add_argument("--rows", type=int, nargs="+", default=[18, 28])
    r.add_argument("--rounds", type=int, nargs="+", default=[30000, 60000])
    r.add_argument("--cells", nargs="+", default=None, help="ROWS:ROUNDS ... instead of every --rows x --rounds")
    r.add_argument("--runs", type=int, default=6)
    r.add_argument("--set", action="append", default=[], help="extra scene overrides KEY=VALUE")
    t = sub.add_parser("table")
    t.add_argument("--work", default="out/exchange_cost")
    t.add_argument("--reuse", action="append", default=[], help="ROWS:ROUNDS:DIR of a calibrate_errors.py campaign")
    a = p.parse_args(argv)
    if a.what == "run":
        cells = ([tuple(int(v) for v in c.split(":")) for c in a.cells] if a.cells else
                 [(rows, rounds) for rows in a.rows for rounds in a.rounds])
        for k in range(a.runs):  # rerun k of every cell before rerun k + 1: a campaign cut short stays balanced
            for rows, rounds in cells:
                run_one(a.edwards, a.work, rows, rounds, k, a.runs, a.set)
        table(a.work, [])
    else:
        table(a.work, a.reuse)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
