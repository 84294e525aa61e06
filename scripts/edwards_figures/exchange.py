"""The flat sampler's <E>(T*) (replica exchange in (T*, T_aux)): results.curve, raw and flat-reweighted
with their errors, results.exact_test's points, and the exact values of the in-process state count
when present (E_raw_exact, E_flat_exact). Reduced units (G d_L^3).

`exchange` is an object with the exchange protocol's `results` layout: the exchange protocol's own
results, or the verify protocol's results.exchange."""
import numpy as np

from .common import E_UNIT, Skip, array, figure, finish, get, num


def figures(run, exchange, name="exchange_curve"):
    yield name, lambda: curve(run, exchange)


def _column(rows, key):
    return array([r.get(key) for r in rows])


def curve(run, ex):
    if not isinstance(ex, dict):
        raise Skip("no exchange results (the summary has no exchange curve object)")
    rows = [r for r in ex.get("curve") or [] if isinstance(r, dict) and r.get("T_star") is not None]
    tests = [r for r in ex.get("exact_test") or [] if isinstance(r, dict) and r.get("T_star") is not None]
    if not rows and not tests:
        raise Skip("no exchange curve and no exact-test points (results.curve, results.exact_test are empty)")
    fig, ax = figure()
    if rows:
        rows.sort(key=lambda r: num(r["T_star"]))
        T = _column(rows, "T_star")
        for k, (key, label) in enumerate([("E_raw", "sampled (raw)"),
                                         ("E_flat", "reweighted to the flat measure")]):
            E, Ee = _column(rows, key), _column(rows, key + "_err")
            ax.plot(T, E, "-", color=f"C{k}", lw=1.2, label=label)
            ax.fill_between(T, E - Ee, E + Ee, color=f"C{k}", alpha=0.25)
            exact = _column(rows, key + "_exact")
            if np.isfinite(exact).any():
                ax.plot(T, exact, "--", color=f"C{k}", lw=1, label=f"exact ({key[2:]}, from the state count)")
    if tests:
        T = _column(tests, "T_star")
        for k, key in enumerate(["E_raw", "E_flat"]):
            E, Ee = _column(tests, key), _column(tests, key + "_err")
            ok = np.isfinite(E)  # null: the run gave no equilibrium number there
            ax.errorbar(T[ok], E[ok], yerr=np.nan_to_num(Ee[ok]), fmt="o", ms=4, capsize=3, color=f"C{k}",
                        mfc="white", label="exact-test column" if k == 0 and ok.any() else None)
            exact = _column(tests, key + "_exact")
            if np.isfinite(exact).any():
                ax.plot(T, exact, "x", color="k", ms=6, label="exact value" if k == 0 else None)
    if len(set(_column(rows or tests, "T_star"))) > 1:
        span = np.nanmax(_column(rows or tests, "T_star")) / np.nanmin(_column(rows or tests, "T_star"))
        if span > 10:
            ax.set_xscale("log")
    sampled = [_column(rows, "E_flat"), _column(tests, "E_flat")]
    if not any(np.isfinite(v).any() for v in sampled if len(v)):
        ax.text(0.5, 0.5, "no sampled values: " + str(ex.get("verdict", "")).split(";")[0][:90], fontsize=7,
                transform=ax.transAxes, ha="center", wrap=True)
    passed = ex.get("exact_passed")
    if passed is not None:
        ax.text(0.02, 0.97, f"exact test {'passed' if passed else 'FAILED'}", transform=ax.transAxes,
                fontsize=7, va="top")
    ax.set_xlabel(rf"$T^*$ {E_UNIT}")
    ax.set_ylabel(r"$\langle E\rangle$ " + E_UNIT)
    ax.legend(fontsize=6.5, loc="best")
    n = get(ex, "n")
    return finish(fig, run, r"Flat sampler (replica exchange): $\langle E\rangle(T^*)$" + (f", N = {n}" if n else ""))
