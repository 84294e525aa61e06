"""The verify protocol's inverse search: the annealed end energy <E> against T*, with the target band
(E_target +- its error, and +- the spread of the target distribution), T_eff and X_E when found.

Evaluations: summary.json results.search_history (every replica's end energy at each T* the run
annealed to, the path test at T* = T_eff included); the search's own points with their errors from
run.h5 verify/search when present. Reduced units (G d_L^3)."""
import numpy as np

from .common import E_REDUCED, E_UNIT, Skip, array, figure, finish, num


def figures(run):
    yield "verify_search", lambda: inverse_search(run)


def inverse_search(run):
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
