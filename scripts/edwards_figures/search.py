"""The verify protocol's inverse search for X_E, against the target band (E_target +- its error, and
+- the spread of the target distribution), with T_eff and X_E.

verify.measure = "anneal": the annealed end energy against T* (summary.json results.search_history, every
replica's end energy at each T* annealed to, the path test at T* = T_eff included; the search's points
with their errors from run.h5 verify/search when present). "count" and "exchange": the canonical
<E>_X of the counted states (results.count.canonical) or the sampler's <E>(T*) (results.exchange.curve)
on the flat, raw (1/|det' H|) and basin measures, both targets (quenched, sheared), and every X_E of
results.estimates (and of reference_estimates, the exchange's reference count). Reduced units (G d_L^3)."""
import numpy as np

from .common import E_REDUCED, E_UNIT, Skip, array, figure, finish, get, num

MEASURES = {"flat": ("C0", "flat"), "raw": ("C1", r"raw ($1/|\det' H|$)"), "basin": ("C2", "basin")}
TARGETS = {"quenched": ("C3", "o"), "sheared": ("C4", "s")}


def figures(run):
    yield "verify_search", lambda: inverse_search(run)


def inverse_search(run):
    measure = run.results.get("measure", "anneal")
    if measure in ("count", "exchange"):
        return states_search(run, measure)
    return anneal_search(run)


def states_search(run, measure):
    res = run.results
    sub = res.get(measure)
    if measure == "count":
        rows, x_key, keys = get(sub, "canonical") or [], "X", {"flat": "E_flat", "raw": "E_detH", "basin": "E_basin"}
    else:
        rows, x_key, keys = get(sub, "curve") or [], "T_star", {"flat": "E_flat", "raw": "E_raw"}
    rows = sorted((r for r in rows if isinstance(r, dict) and r.get(x_key) is not None), key=lambda r: num(r[x_key]))
    if not rows:
        why = get(sub, "verdict") or get(res, "diagnostics") or ""
        raise Skip(f"no <E> curve to invert (results.{measure}.{'canonical' if measure == 'count' else 'curve'} is "
                   f"empty{': ' + str(why)[:120] if why else ''})")
    fig, ax = figure()
    X = array([r[x_key] for r in rows])
    for m, key in keys.items():
        color, label = MEASURES[m]
        E, Ee = array([r.get(key) for r in rows]), array([r.get(key + "_err") for r in rows])
        ax.plot(X, E, "-", color=color, lw=1.2, label=f"{label} " + (r"$\langle E\rangle_X$" if measure == "count"
                                                                       else r"$\langle E\rangle(T^*)$"))
        ax.fill_between(X, E - Ee, E + Ee, color=color, alpha=0.2)
    main = res.get("target", "quenched")
    for t, (color, _) in TARGETS.items():
        E_t, E_te = num(res.get(f"E_{t}")), num(res.get(f"E_{t}_err"))
        if not np.isfinite(E_t):
            continue
        if t == main and np.isfinite(num(res.get("E_target_std"))):
            std = num(res["E_target_std"])
            ax.axhspan(E_t - std, E_t + std, color=color, alpha=0.08, label=rf"{t} target $\pm$ std (main)")
        ax.axhspan(E_t - E_te, E_t + E_te, color=color, alpha=0.35 if t == main else 0.2)
        ax.axhline(E_t, color=color, lw=1, ls="-" if t == main else "--", label=rf"{t} target $\pm$ error")
    for est, marker_edge in ((res.get("estimates") or [], None), (res.get("reference_estimates") or [], "k")):
        for e in est:
            x = num(e.get("X_E"))
            if not np.isfinite(x):
                continue
            color = MEASURES.get(e.get("measure"), ("k", ""))[0]
            ax.errorbar([x], [num(e.get("E_target"))], xerr=[num(e.get("X_E_err"))], capsize=3,
                        fmt=TARGETS.get(e.get("target"), ("k", "o"))[1], color=color, ms=6,
                        mec=marker_edge or color, mfc="white" if marker_edge else color)
    ax.plot([], [], "o", color="0.4", label=r"$X_E$ (o quenched, s sheared target; filled: " +
            ("count" if measure == "count" else "sampler") +
            ("; open: reference count)" if res.get("reference_estimates") else ")"))
    _t_eff(ax, res)
    ax.set_xscale("log")
    ax.set_xlabel((r"compactivity $X$ " if measure == "count" else r"$T^*$ ") + E_UNIT)
    ax.set_ylabel(r"$\langle E\rangle$ " + E_UNIT)
    ax.legend(fontsize=6, loc="best")
    verdict = str(res.get("verdict", ""))
    ax.text(0.99, 0.02, verdict[:80], transform=ax.transAxes, fontsize=6.5, ha="right")
    source = "the counted states" if measure == "count" else "the exchange sampler"
    return finish(fig, run, rf"$X_E$: $\langle E\rangle$ of {source} against the target")


def _t_eff(ax, res):
    T_eff, T_eff_e = num(res.get("T_eff")), num(res.get("T_eff_err"))
    if np.isfinite(T_eff):
        ax.axvspan(T_eff - T_eff_e, T_eff + T_eff_e, color="C5", alpha=0.25)
        ax.axvline(T_eff, color="C5", lw=1, label=r"$T_{eff}$ (shear)")


def anneal_search(run):
    res = run.results
    history = [h for h in res.get("search_history") or [] if isinstance(h, dict) and h.get("T_star")]
    if not history:
        raise Skip("no search evaluations (results.search_history is empty)")
    fig, ax = figure()
    E_t, E_te, E_ts = num(res.get("E_target")), num(res.get("E_target_err")), num(res.get("E_target_std"))
    target = res.get("target", "")
    if np.isfinite(E_t):
        if np.isfinite(E_ts):
            ax.axhspan(E_t - E_ts, E_t + E_ts, color="C2", alpha=0.12, label=r"target $\pm$ std of its distribution")
        ax.axhspan(E_t - E_te, E_t + E_te, color="C2", alpha=0.35, label=rf"target ({target}) $\pm$ error")
        ax.axhline(E_t, color="C2", lw=1)
    for k, h in enumerate(history):
        E = array(h.get("E_end") or [])
        ax.plot(np.full(len(E), num(h["T_star"])), E, ".", color="0.55", ms=4,
                label="end energy of each replica" if k == 0 else None)
    T, E, Ee = _search_points(run, history)
    ax.errorbar(T, E, yerr=Ee, fmt="o", color="C0", ms=5, capsize=3, label=r"search: $\langle E\rangle$ (replicas)")
    T_eff, T_eff_e = num(res.get("T_eff")), num(res.get("T_eff_err"))
    if np.isfinite(T_eff):
        ax.axvspan(T_eff - T_eff_e, T_eff + T_eff_e, color="C1", alpha=0.25)
        ax.axvline(T_eff, color="C1", lw=1, label=r"$T_{eff}$ (shear)")
        if res.get("path1_E") is not None:
            ax.errorbar([T_eff], [num(res["path1_E"])], yerr=[num(res.get("path1_E_err"))], fmt="s", color="C1",
                        ms=5, capsize=3, label=r"path 1 ($T^* = T_{eff}$)")
    X, Xe = num(res.get("X_E")), num(res.get("X_E_err"))
    if np.isfinite(X):
        ax.errorbar([X], [E_t], xerr=[Xe], fmt="*", color="C3", ms=10, capsize=3, label=r"$X_E$")
    else:
        ax.text(0.02, 0.02, f"no X_E: {res.get('search_outcome', '')}", transform=ax.transAxes, fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel(rf"$T^*$ {E_UNIT}")
    ax.set_ylabel(r"annealed end energy " + E_REDUCED)
    ax.legend(fontsize=6.5, loc="best")
    return finish(fig, run, r"Inverse search for $X_E$: $\langle E\rangle(T^*)$ against the target")


def _search_points(run, history):
    """(T*, <E>, error) of the search's evaluations: run.h5 verify/search, else the history's mean and
    standard error over replicas."""
    h5 = run.h5
    if h5 is not None and "verify/search/T_star" in h5:
        g = h5["verify/search"]
        return run.reduced(g["T_star"]), run.reduced(g["E_mean"]), run.reduced(g["E_err"])
    T, E, Ee = [], [], []
    for h in history:
        e = array(h.get("E_end") or [])
        T.append(num(h["T_star"]))
        E.append(e.mean() if len(e) else np.nan)
        Ee.append(e.std(ddof=1) / np.sqrt(len(e)) if len(e) > 1 else np.nan)
    return np.array(T), np.array(E), np.array(Ee)
