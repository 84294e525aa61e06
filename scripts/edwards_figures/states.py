"""The state count (enumerate protocol): S(E) = ln Sigma(E) of the counted jammed states with the fit
that gives X_E = 1/S'(E), and the canonical averages <E>_X of the flat, basin and 1/|det' H| measures.

results.entropy: bin_edges, Sigma and S per bin, states_per_bin, sparse_bins, and X_E (with its band)
on a grid of the fitted range; results.states[].E; results.canonical. Reduced units (G d_L^3)."""
import numpy as np

from .common import E_REDUCED, E_UNIT, Skip, array, figure, finish, get, num

MIN_STATES = 3  # EntropyCurveParams::min_states_per_bin: bins with fewer states are too sparse to fit


def figures(run, count, prefix="enumerate"):
    """`count`: an object with the enumerate protocol's `results` layout (its own, or verify's results.count)."""
    yield prefix + "_entropy", lambda: entropy(run, count)
    yield prefix + "_canonical", lambda: canonical(run, count)


def entropy_fit(ent):
    """S(E) refitted as EntropyCurve does (weighted least squares of ln Sigma at the bin centres over the
    bins with at least MIN_STATES states, weights = states, in u = (E - mid) / half): (E, S) on the
    fitted range, or None. Its 1/S' reproduces results.entropy.X_E (checked by the CI test)."""
    edges, sigma, n = array(ent.get("bin_edges", [])), array(ent.get("Sigma", [])), array(ent.get("states_per_bin", []))
    if not ent.get("fitted") or len(edges) != len(sigma) + 1 or len(n) != len(sigma):
        return None
    centre = 0.5 * (edges[:-1] + edges[1:])
    use = (n >= MIN_STATES) & (sigma > 0)
    x, y, w = centre[use], np.log(sigma[use]), n[use]
    degree = int(ent.get("fit_degree") or (2 if len(x) >= 3 else 1))
    if len(x) <= degree:
        return None
    mid, half = 0.5 * (x[0] + x[-1]), max(0.5 * (x[-1] - x[0]), 1e-300)
    c = np.polynomial.polynomial.polyfit((x - mid) / half, y, degree, w=np.sqrt(w))
    E = np.linspace(x[0], x[-1], 200)
    S = np.polynomial.polynomial.polyval((E - mid) / half, c)
    dS = np.polynomial.polynomial.polyval((array(ent.get("E", [])) - mid) / half,
                                          np.polynomial.polynomial.polyder(c)) / half
    return E, S, 1.0 / dS


def entropy(run, count):
    if not isinstance(count, dict):
        raise Skip("no state count in summary.json")
    ent = count.get("entropy")
    if not isinstance(ent, dict) or not ent.get("bin_edges"):
        raise Skip("no binned state count (results.entropy)")
    edges, S, n = array(ent["bin_edges"]), array(ent.get("S", [])), array(ent.get("states_per_bin", []))
    centre, half = 0.5 * (edges[:-1] + edges[1:]), 0.5 * np.diff(edges)
    dense = n >= MIN_STATES
    fig, (a_S, a_X) = figure(1, 2, width=8.4, height=3.6)
    a_S.errorbar(centre[dense], S[dense], xerr=half[dense], fmt="o", color="C0", ms=5, capsize=2,
                 label=rf"$\geq {MIN_STATES}$ states in the bin")
    if (~dense).any():
        a_S.errorbar(centre[~dense], S[~dense], xerr=half[~dense], fmt="o", color="C0", mfc="white", ms=5,
                     capsize=2, label="too sparse for the fit")
    fit = entropy_fit(ent)
    if fit is not None:
        a_S.plot(fit[0], fit[1], "-", color="C1", lw=1.2, label=f"fit (degree {ent.get('fit_degree')})")
    E_states = array([s.get("E") for s in count.get("states") or [] if isinstance(s, dict)])
    if len(E_states):
        a_S.plot(E_states, np.full(len(E_states), 0.02), "|", color="0.3", ms=8,
                 transform=a_S.get_xaxis_transform(), label=f"the {len(E_states)} states")
    a_S.set_xlabel(E_REDUCED)
    a_S.set_ylabel(r"$S(E) = \ln \Sigma(E)$ (flat weights $1/|\mathrm{Aut}|$)")
    a_S.legend(fontsize=6.5)
    E, X = array(ent.get("E", [])), array(ent.get("X_E", []))
    if len(E) and np.isfinite(X).any():
        lo, hi = array(ent.get("X_E_lo", [])), array(ent.get("X_E_hi", []))
        # X_E passes through infinity at the maximum of S: the line is broken where it changes sign.
        a_X.plot(E, np.where(X > 0, X, np.nan), "-", color="C1", label=r"$X_E = 1/S'(E)$")
        a_X.plot(E, np.where(X < 0, X, np.nan), "-", color="C1")
        if len(lo) == len(E):
            a_X.fill_between(E, lo, hi, color="C1", alpha=0.25, label="bootstrap band (16-84%)")
            unbounded = ~np.isfinite(lo) | ~np.isfinite(hi)
            if unbounded.any():
                a_X.plot(E[unbounded], X[unbounded], "x", color="C3", ms=4, label="band unbounded")
        shown = np.concatenate([X, lo, hi]) if len(lo) == len(E) else X
        if np.all(shown[np.isfinite(shown)] > 0):
            a_X.set_yscale("log")  # the band spans decades near the maximum of S
        a_X.legend(fontsize=6.5)
    else:
        a_X.text(0.5, 0.5, "no X_E: too few usable bins", transform=a_X.transAxes, ha="center", fontsize=8)
    a_X.set_xlabel(E_REDUCED)
    a_X.set_ylabel(r"$X_E$ " + E_UNIT)
    title = f"State count: N = {count.get('n', '?')}, {count.get('n_states', '?')} states"
    return finish(fig, run, title)


def canonical(run, count):
    if not isinstance(count, dict):
        raise Skip("no state count in summary.json")
    rows = [c for c in count.get("canonical") or [] if isinstance(c, dict) and c.get("X") is not None]
    if not rows:
        raise Skip("no canonical averages (results.canonical)")
    rows.sort(key=lambda c: num(c["X"]))
    X = array([c["X"] for c in rows])
    fig, ax = figure()
    for k, (key, label) in enumerate([("E_flat", r"flat ($48/|\mathrm{Aut}|$)"), ("E_basin", "basin (quench frequency)"),
                                      ("E_detH", r"$1/|\det' H|$")]):
        E, Ee = array([c.get(key) for c in rows]), array([c.get(key + "_err") for c in rows])
        ax.plot(X, E, "-", color=f"C{k}", label=label)
        ax.fill_between(X, E - Ee, E + Ee, color=f"C{k}", alpha=0.25)
    ax.set_xscale("log")
    ax.set_xlabel(r"compactivity $X$ " + E_UNIT)
    ax.set_ylabel(r"$\langle E\rangle_X$ " + E_UNIT)
    ax.legend(fontsize=7)
    cov = get(count, "coverage")
    return finish(fig, run, "Canonical averages over the counted states" +
                  (f" (coverage {num(cov):.4f})" if cov is not None else ""))
