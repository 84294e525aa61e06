#!/usr/bin/python3
"""calibrate_errors.py: are the engine's error bars right? Independent reruns against reported errors.

Usage:
  calibrate_errors.py shear    [--edwards BIN] [--runs 20] [--n 200] [--strain 4] [--replicas 2] [--first-run 0] [--work DIR]
  calibrate_errors.py exchange [--edwards BIN] [--runs 20] [--first-run 0] [--work DIR]
  calibrate_errors.py xe       [--edwards BIN] [--runs 20] [--first-run 0] [--work DIR]
  calibrate_errors.py table DIR [DIR ...] [--keys exchange] [--pool]   (the table again, from finished
                                        campaigns; --pool: one table over all their runs, printed only)

exchange reports the two columns' <E> (raw and flat), the MBAR curve at its 9 points ("curve raw [i]", T* =
1.0e-3 to 1.4e-3 log-spaced) and the flat weights ln g of the five visited states (found by their energy),
each against the count's exact value too. xe runs protocols/exchange_xe.toml and reports X_E at its three
energies on the flat and raw measures ("X_E flat E[k]"), each against the count's X_E for the same energy, and
its four columns' <E>, the curve and the states' ln g as exchange does.

Each campaign runs `nice -n 19 edwards run SCENE --set seed=S ...` once per seed, one process at a time,
one thread (shear.threads = 1, exchange.threads = 1), into DIR/seed_S (a run whose summary.json exists is not repeated, so an
interrupted campaign continues). Seeds are spaced by more than the replicas of one run (a run's replica
r uses seed + r for its packing and shear), so no two runs share a replica.

For each reported quantity x with its error e over the K runs it prints
  sigma_rep    sqrt(mean e_i^2): the error one run claims (rms over the runs)
  sigma_spread the standard deviation of the K values x_i (1/(K-1)): what the error should be
  ratio        sigma_rep / sigma_spread, +- its one-sigma uncertainty: the spread of K Gaussian values is
               itself uncertain by 1/sqrt(2 (K-1)) relative (16% at K = 20), combined with the scatter
               of the e_i^2 (their standard error over K); the issue asks for ratio in [0.8, 1.25]
  cov 1.96     the fraction of runs whose interval x_i +- 1.96 e_i contains the pooled mean of all K
               (binomial: 95% of 20 is 19 +- 1 runs, so coverage alone is a weak test)
  exact        where the count gives each run its exact value x_i*: the coverage of x_i*, the mean's bias in
               standard errors, and sigma_rep / sqrt(mean (x_i - x_i*)^2), the ratio against the truth (its
               uncertainty from K rather than K - 1 degrees of freedom); for ln g, normalised over the
               states each run visited, the truth differs between runs and only this ratio is a fair test
  cov t        the same with the engine's 95% interval, x_i +- t_{R-1, 0.975} e_i for a run of R >= 2
               replicas (its error may be the replicas' spread, R - 1 degrees of freedom: ReplicaError.hpp)
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

sys.dont_write_bytecode = True

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name -> path in summary.json of (value, error)
SHEAR_KEYS = [
    ("T_eff", ("T_eff",), ("T_eff_err",)),
    ("T_eff_parametric", ("T_eff_parametric",), ("T_eff_parametric_err",)),
    ("D", ("D",), ("D_err",)),
    ("chi", ("chi",), ("chi_err",)),
    ("<E> sheared", ("E_mean",), ("E_mean_err",)),
    ("<E> quenched", ("inherent_structures", "E_mean"), ("inherent_structures", "E_mean_err")),
    ("pressure", ("pressure",), ("pressure_err",)),
]


def get(d, path):
    if callable(path):
        return path(d)
    for k in path:
        if isinstance(k, int):
            if not isinstance(d, list) or k >= len(d):
                return None
        elif not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
        if d is None:
            return None
    return d


T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228}


def t95(replicas):
    """The 95% interval factor of an error from `replicas` replicas (1.96 for one)."""
    if not replicas or replicas < 2:
        return 1.96
    return T975.get(replicas - 1, 1.96 + 2.5 / (replicas - 1))


def stats(values, errors, replicas):
    """sigma_rep, sigma_spread, ratio, ratio_err, coverage (count, K) of K runs."""
    K = len(values)
    mean = sum(values) / K
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (K - 1))
    e2 = [e * e for e in errors]
    m2 = sum(e2) / K
    rep = math.sqrt(m2)
    var_e2 = sum((x - m2) ** 2 for x in e2) / (K - 1) if K > 1 else 0.0
    # relative errors: of sd (Gaussian values), of rep = sqrt(mean e^2) (half that of the mean of e^2)
    rel_sd = 1.0 / math.sqrt(2 * (K - 1))
    rel_rep = 0.5 * math.sqrt(var_e2 / K) / m2 if m2 > 0 else 0.0
    ratio = rep / sd if sd > 0 else float("nan")
    covered = sum(1 for v, e in zip(values, errors) if abs(v - mean) <= 1.96 * e)
    covered_t = sum(1 for v, e, R in zip(values, errors, replicas) if abs(v - mean) <= t95(R) * e)
    return {"K": K, "mean": mean, "sigma_rep": rep, "sigma_spread": sd, "ratio": ratio,
            "ratio_err": ratio * math.sqrt(rel_sd ** 2 + rel_rep ** 2), "rel_rep": rel_rep,
            "covered": covered, "covered_t": covered_t,
            "rel_spread": sd / abs(mean) if mean else float("nan")}


def collect(works):
    """The finished runs' summaries of one or more campaign directories (a seed in two of them is refused:
    pooled campaigns must be independent)."""
    runs, seen = [], {}
    for work in works:
        for name in sorted(os.listdir(work)):
            p = os.path.join(work, name, "summary.json")
            if name.startswith("seed_") and os.path.exists(p):
                if name in seen:
                    sys.exit(f"calibrate_errors.py: {name} is in both {seen[name]} and {work}: pooled campaigns "
                             "must not share seeds")
                seen[name] = work
                with open(p) as f:
                    runs.append(json.load(f))
    return runs


def table(works, keys):
    """The calibration table over the runs of `works` (one campaign directory, or several pooled)."""
    runs = collect(works)
    meta_path = os.path.join(works[0], "campaign.json")
    meta = json.load(open(meta_path)) if os.path.exists(meta_path) else {}
    lines = [f"campaign {' + '.join(works)}: {len(runs)} runs  {json.dumps(meta.get('settings', {}))}",
             f"  {'quantity':<18} {'K':>3} {'mean':>11} {'rel.spread':>10} {'sigma_rep':>11} {'sigma_spread':>12} "
             f"{'ratio':>14} {'cov 1.96':>9} {'cov t':>7}"]
    rows = {}
    for name, vpath, epath, *truth in keys:
        vals, errs, reps, exact = [], [], [], []
        for r in runs:
            res = r.get("results", r)
            v, e = get(res, vpath), get(res, epath)
            if truth and isinstance(get(res, truth[0]), (int, float)):
                exact.append(float(get(res, truth[0])))
            if isinstance(v, (int, float)) and isinstance(e, (int, float)) and math.isfinite(v) and math.isfinite(e):
                vals.append(float(v))
                errs.append(float(e))
                reps.append(res.get("replicas", 1))
        if len(vals) < 3:
            continue
        s = stats(vals, errs, reps)
        if len(exact) == len(vals):
            s["covered_exact"] = sum(1 for v, e, x in zip(vals, errs, exact) if abs(v - x) <= 1.96 * e)
            s["bias_over_sem"] = (s["mean"] - exact[0]) / (s["sigma_spread"] / math.sqrt(len(vals)))
            # against each run's own exact value: rms deviation from the truth (K degrees of freedom),
            # the test that survives a truth that differs between runs (ln g normalised over the
            # states a run visited)
            dev = math.sqrt(sum((v - x) ** 2 for v, x in zip(vals, exact)) / len(vals))
            if dev > 0:
                s["ratio_exact"] = s["sigma_rep"] / dev
                s["ratio_exact_err"] = s["ratio_exact"] * math.sqrt(1.0 / (2 * len(vals)) + s["rel_rep"] ** 2)
        rows[name] = s
        flag = "" if 0.8 <= s["ratio"] <= 1.25 else "  <- outside [0.8, 1.25]"
        lines.append(f"  {name:<18} {s['K']:>3} {s['mean']:>11.4g} {s['rel_spread']:>10.3f} {s['sigma_rep']:>11.3g} "
                     f"{s['sigma_spread']:>12.3g} {s['ratio']:>6.2f} +- {s['ratio_err']:<5.2f} "
                     f"{s['covered']:>5}/{s['K']:<3} {s['covered_t']:>3}/{s['K']:<3}"
                     + (f" exact: cov {s['covered_exact']}/{s['K']}, (mean - exact)/sem {s['bias_over_sem']:+.1f}"
                        if "covered_exact" in s else "")
                     + (f", rms e / rms(x - exact) {s['ratio_exact']:.2f} +- {s['ratio_exact_err']:.2f}"
                        if "ratio_exact" in s else "") + flag)
    cpu = [get(r.get("results", r), ("wall_seconds_cpu",)) for r in runs]
    cpu = [c for c in cpu if isinstance(c, (int, float))]
    if cpu:
        lines.append(f"  shear CPU seconds per run: {sum(cpu) / len(cpu):.1f} (total {sum(cpu) / 60:.1f} min)")
    if len(works) == 1:  # a pooled table is printed only: no campaign's own calibration.json is replaced
        with open(os.path.join(works[0], "calibration.json"), "w") as f:
            json.dump({"settings": meta.get("settings", {}), "rows": rows}, f, indent=1)
    return "\n".join(lines)


def run_campaign(args, scene, sets, seed_step, keys):
    os.makedirs(args.work, exist_ok=True)
    with open(os.path.join(args.work, "campaign.json"), "w") as f:
        json.dump({"scene": scene, "settings": dict(s.split("=", 1) for s in sets), "edwards": args.edwards}, f)
    for k in range(args.runs):
        seed = 1 + seed_step * (args.first_run + k)
        out = os.path.join(args.work, f"seed_{seed:05d}")
        if os.path.exists(os.path.join(out, "summary.json")):
            continue
        cmd = ["nice", "-n", "19", args.edwards, "run", scene, "--out", out, "--overwrite", "--quiet",
               "--set", f"seed={seed}"]
        for s in sets:
            cmd += ["--set", s]
        t0 = time.time()
        with open(out + ".log", "w") as log:
            rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
        print(f"run {k + 1}/{args.runs} seed {seed}: rc {rc}, {time.time() - t0:.1f} s", flush=True)
        if rc != 0:
            print(open(out + ".log").read()[-2000:], file=sys.stderr)
            sys.exit(1)
    print(table([args.work], keys))


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="what", required=True)
    for name in ("shear", "exchange", "xe"):
        q = sub.add_parser(name)
        q.add_argument("--edwards", default=os.path.join(REPO, "build", "edwards"))
        q.add_argument("--runs", type=int, default=20)
        q.add_argument("--first-run", type=int, default=0,
                       help="the campaign's runs are k = FIRST_RUN .. FIRST_RUN + RUNS - 1 (seed 1 + step k): "
                            "fresh seeds for a repeat of an earlier campaign")
        q.add_argument("--work", default=None)
        q.add_argument("--set", action="append", default=[], help="extra scene overrides KEY=VALUE")
        if name == "shear":
            q.add_argument("--n", type=int, default=200)
            q.add_argument("--strain", type=float, default=4.0)
            q.add_argument("--samples", type=int, default=0, help="0: 200 per strain unit (the scene's density)")
            q.add_argument("--replicas", type=int, default=2)
    t = sub.add_parser("table")
    t.add_argument("dirs", nargs="+")
    t.add_argument("--keys", choices=("shear", "exchange", "xe"), default="shear")
    t.add_argument("--pool", action="store_true", help="one table over the runs of all DIRs (same settings, "
                   "different seeds)")
    a = p.parse_args(argv)
    if a.what == "table":
        keys = {"shear": SHEAR_KEYS, "exchange": EXCHANGE_KEYS, "xe": XE_KEYS}[a.keys]
        for works in ([a.dirs] if a.pool else [[d] for d in a.dirs]):
            print(table(works, keys))
        return 0
    if a.what == "shear":
        samples = a.samples or int(round(200 * a.strain))
        a.work = a.work or f"out/calibration/shear_N{a.n}_strain{a.strain:g}"
        sets = [f"shear.n={a.n}", f"shear.measure_strain={a.strain:g}", f"shear.samples={samples}",
                f"shear.replicas={a.replicas}", "shear.threads=1"] + a.set
        run_campaign(a, os.path.join(REPO, "protocols", "shear_200.toml"), sets, max(a.replicas, 1) * 1000, SHEAR_KEYS)
    elif a.what == "xe":
        a.work = a.work or "out/calibration/exchange_xe"
        run_campaign(a, os.path.join(REPO, "protocols", "exchange_xe.toml"), ["exchange.threads=1"] + a.set, 1000,
                     XE_KEYS)
    else:
        a.work = a.work or "out/calibration/exchange_quick"
        run_campaign(a, os.path.join(REPO, "protocols", "exchange_quick.toml"), ["exchange.threads=1"] + a.set, 1000,
                     EXCHANGE_KEYS)
    return 0


# the sampler's <E>(T*) per column (raw Boltzmann and flat-measure reweighted), exchange_quick's two T*
# (and the count's exact value, a truth the 95% intervals are also checked against: "cov exact")
EXCHANGE_KEYS = [(f"<E>_{kind} T*[{m}]", ("exact_test", m, f"E_{kind}"), ("exact_test", m, f"E_{kind}_err"),
                  ("exact_test", m, f"E_{kind}_exact")) for m in range(2) for kind in ("raw", "flat")]
# the MBAR curve <E>(T*) at its 9 points (T* = 1.0e-3 .. 1.4e-3, log-spaced), raw and flat, against the count
EXCHANGE_KEYS += [(f"curve {kind} [{i}]", ("curve", i, f"E_{kind}"), ("curve", i, f"E_{kind}_err"),
                   ("curve", i, f"E_{kind}_exact")) for kind in ("raw", "flat") for i in range(9)]


def state_key(E, field):
    """A visited state's field in results.states, found by its energy (the states are numbered in the
    order a run first visited them, which differs between runs): within 1e-6 relative of E, else None."""
    def look(res):
        for st in res.get("states", []):
            if abs(st.get("E", math.inf) - E) <= 1e-6 * abs(E):
                return st.get(field)
        return None
    return look


# the flat weights ln g of the five states exchange_quick.toml weighs (E in G d_L^3; README "Flat weights state
# by state"), against the count's (normalised over the states a run visited)
EXCHANGE_KEYS += [(f"ln g E={E:.6g}", state_key(E, "ln_flat_weight"), state_key(E, "ln_flat_weight_err"),
                   state_key(E, "ln_flat_weight_exact"))
                  for E in (0.01859771, 0.01862638, 0.01867523, 0.01936346, 0.01954890)]

# X_E at exchange_xe.toml's three energies (results.compactivity: per energy flat, then raw), against the count's,
# then its four columns' <E>, the MBAR curve and the five states' ln g as for exchange_quick
XE_KEYS = [(f"X_E {kind} E[{k}]", ("compactivity", 2 * k + j, "X_E"), ("compactivity", 2 * k + j, "X_E_err"),
            ("compactivity", 2 * k + j, "exact", "X_E")) for k in range(3) for j, kind in enumerate(("flat", "raw"))]
XE_KEYS += [(f"<E>_{kind} T*[{m}]", ("exact_test", m, f"E_{kind}"), ("exact_test", m, f"E_{kind}_err"),
             ("exact_test", m, f"E_{kind}_exact")) for m in range(4) for kind in ("raw", "flat")]
XE_KEYS += [k for k in EXCHANGE_KEYS if k[0].startswith(("curve", "ln g"))]

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
