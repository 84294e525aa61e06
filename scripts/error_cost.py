#!/usr/bin/python3
"""error_cost.py: accuracy against cost (README "Accuracy versus cost").

Usage:
  error_cost.py run STUDY docs/accuracy_cost_runs.txt [--edwards BIN] [--bench BIN] [--jobs 2]
  error_cost.py collect STUDY --out docs/accuracy_cost.json
  error_cost.py report docs/accuracy_cost.json [--figure docs/figures/accuracy_cost.png]

STUDY holds runs/NAME/summary.json (edwards run ... --out STUDY/runs/NAME, shear runs with a target the
run cannot meet, so that it extends in blocks to shear.max_measure_strain), logs/NAME.err (the run's
stderr, each line prefixed by a Unix time: the stopping rule's line "error X times the target after
strain S" gives the relative error of T_eff after each block) and logs/NAME.out (stdout; for
edwards_bench the table it prints; for runs under /usr/bin/time -v, the "User time" line is in .err).

run executes the job file's lines (NAME SCENE ARGS... for `edwards run protocols/SCENE --out STUDY/runs/NAME
ARGS`, or `bench NAME SUBCOMMAND ARGS` for edwards_bench), each under nice -n 10, --jobs at a time; a job
whose summary.json (or bench output) exists is skipped.
collect writes the numbers (no HDF5) as one JSON; report fits and prints the README's tables:
  shear: per run, least squares of log(rel. error) on log(strain) and on log(atom-steps) over the
         looks; per setting the mean slope over independent runs (seeds) +- its standard error
         (SD / sqrt(K)); the strain to 10% and 3% from each run's fit, mean +- standard error.
  exchange: per dt_safety the deviation of <E>_raw from the count's exact value (per T*) and
         <E_jammed>/T_aux at the bottom rung; a fit dev = a + b dt^2 weighted by the errors.
  skin, nve: the bench tables as printed.
"""
import argparse
import json
import math
import sys

sys.dont_write_bytecode = True

from study_jobs import collect, run_jobs  # noqa: E402  (the study's job runner and collectors, one directory)
from study_stats import linfit, mean_se, median  # noqa: E402


def setting(r):
    return (r["N"], r["model"], r["I"], r["replicas"], r["common_phi"], round(r["looks"][-1][0]))


def label(key):
    N, model, I, R, cp, S = key
    return f"N = {N}, {model}, I = {I:g}, {R} replicas{', common phi' if cp else ''}, to strain {S}"


def shear_fits(runs, min_strain):
    """Runs by setting; each run with at least 3 looks at strain >= min_strain gets r["fit"]: the least-squares
    slopes of log(rel. error) on log(strain) and on log(atom-steps), with their formal errors."""
    out = {}
    for r in runs:
        out.setdefault(setting(r), []).append(r)
        lk = [p for p in r["looks"] if p[0] >= min_strain and p[1] > 0]
        if len(lk) < 3:
            continue
        _, b, _, sb = linfit([math.log(p[0]) for p in lk], [math.log(p[1]) for p in lk])
        _, bc, _, sbc = linfit([math.log(p[2]) for p in lk], [math.log(p[1]) for p in lk])
        r["fit"] = {"slope_strain": b, "slope_strain_ols_err": sb, "slope_cost": bc, "slope_cost_ols_err": sbc}
    return out


def order(kv):
    N, model, I, R, cp, S = kv[0]
    return (N, model, -I, R, cp, S)


def report_shear(data, min_strain):
    groups = shear_fits(data["shear"], min_strain)
    # CPU seconds per atom-step: every run's user time over its atom-steps, per N and model (preparation included)
    rate = {}
    for r in data["shear"]:
        if r.get("user_seconds"):
            rate.setdefault((r["N"], r["model"]), []).append(r["user_seconds"] / r["cost"]["atom_steps"])
    cpu = {k: sum(v) / len(v) for k, v in rate.items()}
    print(f"\nT_eff relative error (as each run reports it) against strain per replica: median over the K runs at "
          f"strain 2, 4, 8, 16; slope of log error on log strain and on log atom-steps over the looks at strain >= "
          f"{min_strain:g} (mean +- SE over the runs; one run: its least-squares error in brackets); the first look "
          "whose median error is <= 10% (3%), with its atom-steps and CPU seconds (all replicas)\n")
    print("| setting | K | median error at strain 2 / 4 / 8 / 16 | slope vs strain | slope vs atom-steps | "
          "10% reached at strain (atom-steps, CPU s) | 3% reached |")
    print("|---|---|---|---|---|---|---|")
    for key, rs in sorted(groups.items(), key=order):
        def med_at(S):
            return median([p[1] for r in rs for p in r["looks"] if abs(p[0] - S) < 0.05 * S])
        def ms(k):
            fits = [r["fit"] for r in rs if "fit" in r]
            m, se, K = mean_se([f[k] for f in fits])
            if K == 0:
                return "-"
            return f"{m:.2f} [{fits[0][k + '_ols_err']:.2f}]" if K == 1 else f"{m:.2f} +- {se:.2f}"
        def reached(t):
            strains = sorted({round(p[0]) for r in rs for p in r["looks"]})
            for S in strains:
                pts = [p for r in rs for p in r["looks"] if round(p[0]) == S]
                if median([p[1] for p in pts]) <= t:
                    a = sum(p[2] for p in pts) / len(pts)
                    return f"{S} ({a:.3g}, {a * cpu.get((key[0], key[1]), float('nan')):.3g} s)"
            return f"not by strain {strains[-1]}"
        errs = " / ".join(f"{med_at(S):.3f}" for S in (2, 4, 8, 16))
        print(f"| {label(key)} | {len(rs)} | {errs} | {ms('slope_strain')} | {ms('slope_cost')} | {reached(0.10)} | "
              f"{reached(0.03)} |")
    print("\nCPU seconds per atom-step (user time of the whole run, preparation included, over the shear's atom-steps):")
    for k, v in sorted(rate.items()):
        m, se, K = mean_se(v)
        print(f"  N = {k[0]}, {k[1]}: {m:.3g} +- {se:.2g} s (K = {K}), i.e. {1 / m:.3g} atom-steps per CPU second")
    print("\nFinal values per run:")
    print("| run | strain | T_eff [G d^3] | rel. error | <E>/N [G d^3] | phi | atom-steps | CPU s |")
    print("|---|---|---|---|---|---|---|---|")
    for key, rs in sorted(groups.items(), key=order):
        for r in rs:
            print(f"| {r['name']} | {r['looks'][-1][0]:.3g} | {r['T_eff']:.4g} +- {r['T_eff_err']:.2g} | "
                  f"{r['looks'][-1][1]:.3f} | {r['E_mean'] / r['N']:.4g} +- {r['E_mean_err'] / r['N']:.2g} | "
                  f"{r['phi_mean']:.4f} | {r['cost']['atom_steps']:.3g} | {r['user_seconds'] or float('nan'):.0f} |")
    print("\nThe reported error against the spread of independent runs (final values; ratio = rms reported / SD, "
          "its uncertainty 1/sqrt(2(K-1)) from the SD alone):")
    print("| setting | strain | K | atom-steps per run | mean T_eff [G d^3] | SD between runs (relative) | rms reported (relative) | ratio | SD x sqrt(atom-steps) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for key, rs in sorted(groups.items(), key=order):
        if len(rs) >= 3:
            v = [r["T_eff"] for r in rs]
            m, se, K = mean_se(v)
            sd = se * math.sqrt(K)
            rep = math.sqrt(sum(r["T_eff_err"] ** 2 for r in rs) / K)
            a = rs[0]["cost"]["atom_steps"]
            print(f"| {label(key)} | {rs[0]['looks'][-1][0]:.3g} | {K} | {a:.3g} | {m:.4g} +- {se:.2g} | {sd / m:.3f} | "
                  f"{rep / m:.3f} | {rep / sd:.2f} +- {rep / sd / math.sqrt(2 * (K - 1)):.2f} | "
                  f"{sd / m * math.sqrt(a):.3g} +- {sd / m * math.sqrt(a) / math.sqrt(2 * (K - 1)):.2g} |")
    pairs = {}
    for r in data["shear"]:  # the same seed and setting to two strains: one trajectory, the shorter a prefix
        pairs.setdefault(setting(r)[:5] + (r["seed"],), []).append(r)
    pairs = {k: sorted(v, key=lambda r: r["looks"][-1][0]) for k, v in pairs.items() if len(v) == 2}
    if pairs:
        print("\nOne trajectory at two strains (same seed; the shorter run is the longer one's prefix, bitwise):")
        print("| setting | seed | T_eff short [G d^3] | T_eff long [G d^3] | long / short |")
        print("|---|---|---|---|---|")
        ratios = []
        for k, (a, b) in sorted(pairs.items()):
            ratios.append(b["T_eff"] / a["T_eff"])
            print(f"| {label(setting(a)[:5] + (round(a['looks'][-1][0]),))} -> {b['looks'][-1][0]:.3g} | {k[5]} | "
                  f"{a['T_eff']:.4g} +- {a['T_eff_err']:.2g} | {b['T_eff']:.4g} +- {b['T_eff_err']:.2g} | {ratios[-1]:.3f} |")
        m, se, K = mean_se(ratios)
        print(f"  mean ratio long / short: {m:.3f} +- {se:.3f} (K = {K})")
    print("\nFinite size (frictionless, I = 0.01, replicas at their own volume): mean over the K runs, its error the "
          "larger of the SE from their spread (K >= 2) and sqrt(sum e_k^2) / K from their reported errors; a run that is "
          "another's prefix left out")
    print("| N | runs (replicas each) | T_eff [G d^3] | <E>/N [G d^3] | phi |")
    print("|---|---|---|---|---|")
    byN = {}
    prefixes = {id(v[0]) for v in pairs.values()}  # a run that is another's prefix is not independent of it
    for r in data["shear"]:
        if r["model"] == "frictionless" and abs(r["I"] - 0.01) < 1e-9 and not r["common_phi"] and id(r) not in prefixes:
            byN.setdefault(r["N"], []).append(r)
    for N, rs in sorted(byN.items()):
        def mse(vals, errs):
            m, se, K = mean_se(vals)
            rep = math.sqrt(sum(e * e for e in errs)) / len(errs)
            return m, (max(se, rep) if K >= 2 else rep)
        T = mse([r["T_eff"] for r in rs], [r["T_eff_err"] for r in rs])
        E = mse([r["E_mean"] / N for r in rs], [r["E_mean_err"] / N for r in rs])
        ph = mean_se([r["phi_mean"] for r in rs])
        reps = sorted({r["replicas"] for r in rs})
        print(f"| {N} | {len(rs)} ({', '.join(map(str, reps))}) | {T[0]:.4g} +- {T[1]:.2g} | {E[0]:.4g} +- {E[1]:.2g} | "
              f"{ph[0]:.4f}" + (f" +- {ph[1]:.4f}" if ph[2] > 1 else "") + " |")
    return groups


def usable_exchange(data):
    """Exchange runs of the equal-time series (names ex2_*) whose averages exist."""
    return [r for r in data["exchange"] if r["name"].startswith("ex2_") and r["exact_test"]
            and all(t["E_raw"] is not None for t in r["exact_test"])]


def report_exchange(data):
    ex = sorted(usable_exchange(data), key=lambda r: r["dt_safety"])
    for r in data["exchange"]:
        if r not in ex:
            print(f"\n{r['name']}: no equilibrium averages (a replica made no round trip), left out")
    if not ex:
        return
    print("\nSampler time step (exchange_quick.toml, exchange.dt_safety; dt = dt_safety x 2/omega_max per rung):")
    print("E_jammed/T_aux: its error is sqrt(harmonic / n_effective), n_effective of the bottom rung's E (an estimate)")
    print("| dt_safety | T* | <E>_raw - exact [G d^3] | (sigma) | <E>_flat - exact | (sigma) | E_jammed/T_aux bottom (harmonic) | CPU s |")
    print("|---|---|---|---|---|---|---|---|")
    for r in ex:
        for t, q in zip(r["exact_test"] or [], r["equipartition"]):
            dr = t["E_raw"] - t["E_raw_exact"]
            df = t["E_flat"] - t["E_flat_exact"]
            print(f"| {r['dt_safety']:g} | {t['T_star']:g} | {dr:+.2e} +- {t['E_raw_err']:.1e} | {dr / t['E_raw_err']:+.1f} | "
                  f"{df:+.2e} +- {t['E_flat_err']:.1e} | {df / t['E_flat_err']:+.1f} | {q['bottom']:.3f} +- {math.sqrt(q['harmonic'] / q['n_effective']):.3f} ({q['harmonic']:g}) | "
                  f"{r['user_seconds'] or float('nan'):.0f} |")
    for which in ("raw", "flat"):
        for k in range(len(ex[0]["exact_test"] or [])):
            x, y, w = [], [], []
            for r in ex:
                t = r["exact_test"][k]
                x.append(r["dt_safety"] ** 2)
                y.append(t[f"E_{which}"] - t[f"E_{which}_exact"])
                w.append(1 / t[f"E_{which}_err"] ** 2)
            if len(set(x)) < 3:
                continue
            a, b, sa, sb = linfit(x, y, w)
            chi2 = sum(wi * (yi - a - b * xi) ** 2 for xi, yi, wi in zip(x, y, w))
            print(f"  <E>_{which} - exact at T* = {ex[0]['exact_test'][k]['T_star']:g}: a + b dt_safety^2 with "
                  f"a = {a:.2e} +- {sa:.1e}, b = {b:.2e} +- {sb:.1e} G d^3 (chi2 {chi2:.1f} / {len(x) - 2} dof)")


def report_verify(data):
    print("\nThe main job's shear (verify_quick.toml, N = 10, phi = 0.80), by its replicas:")
    print("| replicas | strain per replica | T_eff [G d^3] | rel. error | shear stage s (summed over replicas) | CPU s of the whole job |")
    print("|---|---|---|---|---|---|")
    for r in sorted(data.get("verify", []), key=lambda r: r["replicas"]):
        print(f"| {r['replicas']} | {r['strain']:.3g} | {r['T_eff']:.4g} +- {r['T_eff_err']:.2g} | "
              f"{r['T_eff_err'] / r['T_eff']:.3f} | {r['shear_seconds']:.1f} | {r['user_seconds'] or float('nan'):.0f} |")
    v = data.get("verify", [])
    if len(v) >= 3:
        _, b, _, sb = linfit([math.log(r["replicas"]) for r in v], [math.log(r["T_eff_err"] / r["T_eff"]) for r in v])
        print(f"  relative error ~ replicas^k: k = {b:.2f} +- {sb:.2f} (least squares over {len(v)} runs)")


def report_bench(data):
    for b in data["bench"]:
        print(f"\n{b['name']}:")
        for h in b["header"]:
            print("  " + h)
        for r in b["rows"]:
            print("  " + " ".join(f"{x:.4g}" for x in r))
        if b["name"].startswith("bench_nve"):  # I dt steps rms max slope heating seconds s/t_c
            for I in sorted({r[0] for r in b["rows"]}):
                rows = [r for r in b["rows"] if r[0] == I]
                x = [math.log(r[1]) for r in rows]
                for col, what in ((3, "rms |dE|"), (5, "|drift slope|")):
                    a, k, _, sk = linfit(x, [math.log(abs(r[col])) for r in rows])
                    print(f"  I = {I:g}: {what} ~ dt^k, k = {k:.2f} +- {sk:.2f} (least squares over {len(rows)} dt)")


def figure(data, groups, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, axs = plt.subplots(2, 2, figsize=(12, 9))
    ax = axs.ravel()
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for c, (key, rs) in enumerate(sorted(groups.items())):
        col = colors[c % len(colors)]
        for j, r in enumerate(rs):
            lk = np.array(r["looks"])
            ax[0].plot(lk[:, 2], lk[:, 1], "-", color=col, alpha=0.35, lw=0.8)
        strains = sorted({round(p[0]) for r in rs for p in r["looks"]})
        xs, ys = [], []
        for S in strains:  # median over the runs at each strain, against their mean cost
            pts = [p for r in rs for p in r["looks"] if round(p[0]) == S]
            xs.append(np.mean([p[2] for p in pts]))
            ys.append(median([p[1] for p in pts]))
        ax[0].plot(xs, ys, "o-", color=col, lw=2, ms=4, label=f"{label(key)} (K = {len(rs)})")
    for t in (0.1, 0.03):
        ax[0].axhline(t, color="grey", lw=0.6, ls=":")
    x = np.logspace(7.3, 9.8, 10)
    ax[0].plot(x, 0.1 * (x / 2e8) ** -0.5, "k--", lw=1, label="slope -1/2")
    ax[0].set_xscale("log")
    ax[0].set_yscale("log")
    ax[0].set_ylim(0.004, 30)
    ax[0].set_xlabel("cost [atom-steps] (shear stages, summed over replicas)")
    ax[0].set_ylabel("T_eff relative error (as the run reports it)")
    ax[0].legend(fontsize=6, loc="upper right")
    ax[0].set_title("shear: T_eff error against cost (runs thin, median bold)")
    ex = sorted(usable_exchange(data), key=lambda r: r["dt_safety"])
    if ex:
        for k in range(len(ex[0]["exact_test"] or [])):
            dts = np.array([r["dt_safety"] for r in ex])
            for which, m in (("raw", "o"), ("flat", "s")):
                y = [r["exact_test"][k][f"E_{which}"] - r["exact_test"][k][f"E_{which}_exact"] for r in ex]
                e = [r["exact_test"][k][f"E_{which}_err"] for r in ex]
                ax[1].errorbar(dts + 0.004 * (2 * k + (which == "flat")), y, e, fmt=m + "-", ms=4, capsize=2,
                               label=f"<E>_{which} - exact, T* = {ex[0]['exact_test'][k]['T_star']:g}")
        ax[1].axhline(0, color="k", lw=0.5)
        ax[1].set_xlabel("exchange.dt_safety (dt = dt_safety x 2 / omega_max; production 0.2)")
        ax[1].set_ylabel("deviation from the exact count [G d^3]")
        ax[1].legend(fontsize=7)
        ax[1].set_title("sampler (BAOAB, exchange_quick): time-step bias")
    nve = [b for b in data["bench"] if b["name"].startswith("bench_nve")]
    if nve:
        rows = np.array([r for r in nve[0]["rows"] if len(r) == 9])
        for I in sorted(set(rows[:, 0])):
            s = rows[rows[:, 0] == I]
            ax[2].plot(s[:, 1], s[:, 3], "o-", label=f"rms |E - E_0| / U_0, I = {I:g}" + (" (E includes the shear work)" if I else ""))
        ax[2].plot(s[:, 1], 2e-5 * (s[:, 1] / 0.04) ** 2, "k--", lw=1, label="slope 2")
        ax[2].axvline(0.04, color="grey", lw=0.6, ls=":")
        ax[2].set_xscale("log")
        ax[2].set_yscale("log")
        ax[2].set_xlabel("dt / t_c (production 0.04)")
        ax[2].set_ylabel("energy error / U_0")
        ax[2].legend(fontsize=7)
        ax[2].set_title("undamped Verlet / SLLOD, N = 1000: energy error")
    for b in [b for b in data["bench"] if b["name"].startswith("bench_skin")]:
        rows = np.array([r for r in b["rows"] if len(r) == 7])
        for n in sorted(set(rows[:, 0])):
            s = rows[rows[:, 0] == n]
            ax[3].errorbar(s[:, 1], s[:, 3], s[:, 4], fmt="o-", capsize=2,
                           label=f"N = {int(n)}, {int(s[0, 2])} steps per timing ({b['name']})")
    if any(b["name"].startswith("bench_skin") for b in data["bench"]):
        ax[3].axvline(0.1, color="grey", lw=0.6, ls=":")
        ax[3].set_xlabel("neighbour skin [d_L] (production 0.1)")
        ax[3].set_ylabel("atom-steps / s (SLLOD, I = 0.01, one thread)")
        ax[3].legend(fontsize=7)
        ax[3].set_title("neighbour skin: speed (mean +- SD of the timings)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    print(f"\nfigure: {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    j = sub.add_parser("run")
    j.add_argument("study")
    j.add_argument("jobs_file")
    j.add_argument("--edwards", default="edwards")
    j.add_argument("--bench", default="edwards_bench")
    j.add_argument("--jobs", type=int, default=2)
    c = sub.add_parser("collect")
    c.add_argument("study")
    c.add_argument("--out", required=True)
    r = sub.add_parser("report")
    r.add_argument("json")
    r.add_argument("--figure")
    r.add_argument("--min-strain", type=float, default=3.0,
                   help="looks below this strain are left out of the fits (the first look at strain 2 is an outlier)")
    a = ap.parse_args()
    if a.cmd == "run":
        run_jobs(a.study, a.jobs_file, a.edwards, a.bench, a.jobs)
        return
    if a.cmd == "collect":
        collect(a.study, a.out)
        return
    data = json.load(open(a.json))
    groups = report_shear(data, a.min_strain)
    report_exchange(data)
    report_verify(data)
    report_bench(data)
    if a.figure:
        figure(data, groups, a.figure)


if __name__ == "__main__":
    main()
