#!/usr/bin/python3
"""quasi_static.py: T_eff(I), the sheared-minus-quenched <E> gap and P(I) from the quasi-static study.

Usage (the runs: docs/quasi_static_runs.txt, README "Quasi-static shear"):
  /usr/bin/python3 scripts/error_cost.py run out/quasi_static docs/quasi_static_runs.txt --edwards build/edwards --jobs 1
  /usr/bin/python3 scripts/quasi_static.py out/quasi_static [--figure docs/figures/quasi_static.png]

For the pressure-controlled series (qs_P10_I*) it prints per rate T_eff, <E> sheared, <E> of the inherent
structures (FIRE quenches of the sheared states), their gap, phi and the CPU seconds of the run; then the
chi-square test that T_eff is one value over the lowest 2, 3 and 4 rates and over all, and the same for
the gap. For each fixed-phi series (qs_phi<phi>_I*) P(I). Errors: the engine's (replica spread where larger);
the gap's error combines the two in quadrature (they come from the same replicas, so it is an upper bound).
"""
import argparse
import json
import math
import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_jobs import user_seconds  # noqa: E402  (the studies' job runner and fit, one directory)
from study_stats import linfit  # noqa: E402


def chi2_q(chi2, dof):
    """P(X >= chi2) for a chi-square variable with dof degrees of freedom (regularised upper gamma)."""
    a, x = dof / 2.0, chi2 / 2.0
    if x <= 0:
        return 1.0
    if x < a + 1:  # series for the lower gamma
        term = s = 1.0 / a
        k = a
        while term > s * 1e-15:
            k += 1
            term *= x / k
            s += term
        return 1.0 - s * math.exp(-x + a * math.log(x) - math.lgamma(a))
    b, c, d = x + 1 - a, 1e300, 1.0 / (x + 1 - a)  # continued fraction (Lentz) for the upper gamma
    h = d
    for i in range(1, 1000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1.0 / (d if abs(d) > 1e-300 else 1e-300)
        c = b + an / c
        c = c if abs(c) > 1e-300 else 1e-300
        h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return math.exp(-x + a * math.log(x) - math.lgamma(a)) * h


def consistency(v, e):
    w = [1 / x ** 2 for x in e]
    m = sum(wi * vi for wi, vi in zip(w, v)) / sum(w)
    chi2 = sum(wi * (vi - m) ** 2 for wi, vi in zip(w, v))
    dof = len(v) - 1
    return m, 1 / math.sqrt(sum(w)), chi2, dof, chi2_q(chi2, dof)


def cpu_seconds(study, name):
    t = user_seconds(name, os.path.join(study, "logs"))
    return float("nan") if t is None else t


def load(study, prefix):
    rows = []
    runs = os.path.join(study, "runs")
    for name in sorted(os.listdir(runs)) if os.path.isdir(runs) else []:
        f = os.path.join(runs, name, "summary.json")
        if not name.startswith(prefix) or not os.path.isfile(f):
            continue
        r = json.load(open(f))["results"]
        rows.append((r["inertial_number"], name, r))
    return sorted(rows, key=lambda t: -t[0])


def pressure_series(study, pc):
    print("| I | T_eff [G d^3] | rel. err | <E> sheared | <E> quenched | gap | gap / <E> | phi | P [MPa] | replicas x strain | CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    T, Te, G, Ge, I = [], [], [], [], []
    for i, name, r in pc:
        E, Ee = r["E_mean"], r["E_mean_err"]
        q = r["inherent_structures"]
        Q, Qe = q["E_mean"], q["E_mean_err"]
        gap, gape = E - Q, math.hypot(Ee, Qe)
        sd_phi = (sum((p - r["phi_mean"]) ** 2 for p in r["phi_replicas"]) / max(1, len(r["phi_replicas"]) - 1)) ** 0.5
        print(f"| {i:g} | ({r['T_eff'] * 1e5:.2f} +- {r['T_eff_err'] * 1e5:.2f}) e-5 | {r['T_eff_err'] / r['T_eff']:.1%} "
              f"| ({E * 1e4:.2f} +- {Ee * 1e4:.2f}) e-4 | ({Q * 1e4:.2f} +- {Qe * 1e4:.2f}) e-4 "
              f"| ({gap * 1e4:.2f} +- {gape * 1e4:.2f}) e-4 | {gap / E:.2f} | {r['phi_mean']:.4f} +- "
              f"{sd_phi / math.sqrt(len(r['phi_replicas'])):.4f} | {r['pressure'] / 1e6:.2f} +- {r['pressure_err'] / 1e6:.2f} "
              f"| {r['replicas']} x {r['strain']:.2f} | {cpu_seconds(study, name):.0f} |")
        T.append(r["T_eff"]), Te.append(r["T_eff_err"]), G.append(gap), Ge.append(gape), I.append(i)
    print()
    x = [math.log(i) for i, g in zip(I, G) if g > 0]
    y = [math.log(g) for g in G if g > 0]
    w = [(g / e) ** 2 for g, e in zip(G, Ge) if g > 0]
    if len(x) >= 3:  # gap ~ I^b: weighted least squares of ln gap against ln I (errors e / gap)
        a0, b, _, sb = linfit(x, y, w)
        chi2 = sum(wi * (yi - a0 - b * xi) ** 2 for wi, xi, yi in zip(w, x, y))
        print(f"gap ~ I^b: b = {b:.2f} +- {sb:.2f} (chi2 {chi2:.2f} / {len(x) - 2} dof)")
    for label, v, e in (("T_eff", T, Te), ("gap", G, Ge)):
        for k in sorted({2, 3, 4, len(v)}):
            if 2 <= k <= len(v):
                m, me, chi2, dof, p = consistency(v[-k:], e[-k:])
                verdict = "one value within errors" if p > 0.05 else "depends on I beyond errors"
                print(f"{label} over the lowest {k} rates (I = {I[-1]:g} .. {I[-k]:g}): weighted mean {m:.3e} +- {me:.1e}, "
                      f"chi2 = {chi2:.2f} / {dof} dof, p = {p:.3f}: {verdict}")


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("--figure", default=None)
    a = ap.parse_args(argv)
    series = {}
    for P in (10, 100):
        pc = load(a.study, f"qs_P{P}_")
        if pc:
            series[P] = pc
            print(f"\n{P} MPa:\n")
            pressure_series(a.study, pc)
    fixed = {}  # one fixed-phi series per prefix qs_phi<phi>_ (0.647 at 10 MPa, 0.6879 at 100 MPa)
    for _, name, r in load(a.study, "qs_phi"):
        fixed.setdefault(name[:name.index("_I")], [])
    prepared = {}  # the preparation pressure of each series [MPa] (its scene's shear.pressure_MPa)
    for prefix in sorted(fixed):
        fp = fixed[prefix] = load(a.study, prefix + "_")
        with open(os.path.join(a.study, "runs", fp[0][1], "summary.json")) as f:
            prepared[prefix] = json.load(f)["scene"]["shear"]["pressure_MPa"]
        print(f"\n{prefix}: P(I) at phi = {fp[0][2]['phi_mean']:.4f}, prepared at {prepared[prefix]:g} MPa")
        print("\n| I (fixed phi) | P [MPa] | <E> [G d^3] | phi | CPU s |\n|---|---|---|---|---|")
        for i, name, r in fp:
            print(f"| {i:g} | {r['pressure'] / 1e6:.2f} +- {r['pressure_err'] / 1e6:.2f} | ({r['E_mean'] * 1e4:.2f} +- "
                  f"{r['E_mean_err'] * 1e4:.2f}) e-4 | {r['phi_mean']:.4f} | {cpu_seconds(a.study, name):.0f} |")
        Pf = [r["pressure"] for _, _, r in fp]
        Pfe = [r["pressure_err"] for _, _, r in fp]
        for k in sorted({2, 3, len(Pf)}):
            if 2 <= k <= len(Pf):
                m, me, chi2, dof, p = consistency(Pf[-k:], Pfe[-k:])
                print(f"P over the lowest {k} rates: {m / 1e6:.2f} +- {me / 1e6:.2f} MPa, chi2 = {chi2:.2f} / {dof}, p = {p:.3f}")
    if a.figure and series:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 3 if fixed else 2, figsize=(13 if fixed else 9, 3.6))
        for P, pc in series.items():
            I = [i for i, _, _ in pc]
            ax[0].errorbar(I, [r["T_eff"] / (P * 1e6 / 29e9) for _, _, r in pc],
                           [r["T_eff_err"] / (P * 1e6 / 29e9) for _, _, r in pc], fmt="o-", capsize=3, label=f"{P} MPa")
            ax[1].errorbar(I, [r["E_mean"] for _, _, r in pc], [r["E_mean_err"] for _, _, r in pc], fmt="o-",
                           capsize=3, label=f"sheared, {P} MPa")
            ax[1].errorbar(I, [r["inherent_structures"]["E_mean"] for _, _, r in pc],
                           [r["inherent_structures"]["E_mean_err"] for _, _, r in pc], fmt="s--", capsize=3,
                           label=f"quenched, {P} MPa")
        ax[0].set(xscale="log", xlabel="I", ylabel="T_eff / (P d^3)", title="T_eff, N = 1000 frictionless")
        ax[0].legend()
        ax[1].set(xscale="log", yscale="log", xlabel="I", ylabel="<E> [G d^3]", title="<E> sheared and quenched")
        ax[1].legend(fontsize=7)
        for prefix, fp in sorted(fixed.items()):
            P0 = prepared[prefix]
            ax[2].errorbar([i for i, _, _ in fp], [r["pressure"] / 1e6 / P0 for _, _, r in fp],
                           [r["pressure_err"] / 1e6 / P0 for _, _, r in fp], fmt="o-", capsize=3,
                           label=f"phi = {fp[0][2]['phi_mean']:.4f} (prepared at {P0:g} MPa)")
        if fixed:
            ax[2].set(xscale="log", xlabel="I", ylabel="P / P_prepared", title="P at a fixed phi")
            ax[2].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=110)
        print(f"\nwrote {a.figure}")


if __name__ == "__main__":
    main(sys.argv[1:])
