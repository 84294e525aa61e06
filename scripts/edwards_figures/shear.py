"""Shear figures: <dz^2> and <dz> against t, the parametric plot with its slope 2 T_eff, T_eff against
the shear rate, and the histogram of the sheared and quenched E (seed: Figs. teff, teff-fric, para-plot).

`shear` is the shear protocol's `results` object (the verify protocol's `results.stages.shear` has the
same layout); every quantity is in the summary's reduced units (d_L, t0, G) unless read from run.h5."""
import numpy as np

from .common import E_REDUCED, Skip, array, figure, finish, get, num

MSD_C = r"$\langle\Delta z^2\rangle - \langle\Delta z\rangle^2$ [$d_L^2$]"
MEAN = r"$\langle\Delta z\rangle$ [$d_L$]"
TIME = r"lag $t$ [$t_0$]"


def run_tag(r):
    """The run's name in run.h5 (shear/<model>_I<I>) and in the figure file names."""
    return f"{r.get('model', 'run')}_I{num(r.get('inertial_number', 0)):g}"


def curve_sets(r):
    """(label, estimate) for the pooled tracers and each tracer set, those with curves only."""
    sets = []
    if get(r, "estimate", "curves", "t"):
        sets.append(("all forced tracers", r["estimate"]))
    for name, est in (r.get("tracer_sets") or {}).items():
        if get(est, "curves", "t"):
            sets.append((f"set '{name}'", est))
    return sets


def fit_window(est):
    w = est.get("fit_window") or {}
    return num(w.get("t_first")), num(w.get("t_last"))


def in_window(t, est):
    lo, hi = fit_window(est)
    tol = 1e-9 * max(abs(hi), 1.0)  # the window's ends are lags of the same grid, printed to 17 digits
    return (t >= lo - tol) & (t <= hi + tol)


def figures(run, shear, prefix="shear"):
    runs = shear.get("runs") if isinstance(shear, dict) else None
    if not runs:
        yield prefix + "_displacement", _skip("no shear runs in summary.json (results.runs)")
        return
    for r in runs:
        tag = run_tag(r)
        yield f"{prefix}_displacement_{tag}", lambda r=r: displacement(run, r)
        yield f"{prefix}_parametric_{tag}", lambda r=r: parametric(run, r)
        yield f"{prefix}_energy_histogram_{tag}", lambda r=r: energy_histogram(run, r)
    yield f"{prefix}_teff_rate", lambda: teff_rate(run, runs, shear.get("rate_sweep"))


def _skip(reason):
    def f():
        raise Skip(reason)
    return f


def displacement(run, r):
    sets = curve_sets(r)
    if not sets:
        raise Skip("no displacement curves (results.runs[].estimate.curves)")
    fig, (a_msd, a_mean) = figure(1, 2, width=8.0, height=3.6)
    for k, (label, est) in enumerate(sets):
        c = est["curves"]
        t, msd, msd_e = array(c["t"]), array(c["msd_connected"]), array(c["msd_connected_err"])
        mean, mean_e = array(c["mean"]), array(c["mean_err"])
        color = f"C{k}"
        a_msd.errorbar(t, msd, yerr=msd_e, fmt="o", ms=2.5, lw=0.8, color=color, label=label)
        a_mean.errorbar(t, mean, yerr=mean_e, fmt="o", ms=2.5, lw=0.8, color=color, label=label)
        lo, hi = fit_window(est)
        w = get(est, "fit_window") or {}
        tt = np.linspace(lo, hi, 2)
        if np.isfinite(lo) and w.get("msd_intercept") is not None:
            a_msd.plot(tt, num(w["msd_intercept"]) + 2 * num(est.get("D")) * tt, "--", color=color, lw=1)
        if np.isfinite(lo) and w.get("mean_intercept") is not None:
            a_mean.plot(tt, num(w["mean_intercept"]) + num(est.get("drift_velocity")) * tt, "--", color=color, lw=1)
    lo, hi = fit_window(sets[0][1])
    for ax in (a_msd, a_mean):
        if np.isfinite(lo):
            ax.axvspan(lo, hi, color="0.9", zorder=0, label="fit window")
        ax.set_xlabel(TIME)
    a_msd.set_ylabel(MSD_C)
    a_mean.set_ylabel(MEAN)
    a_msd.set_title(r"diffusion: slope $2D$", fontsize=9)
    a_mean.set_title(r"mobility: slope $\chi F$", fontsize=9)
    a_mean.legend(fontsize=7)
    return finish(fig, run, f"Tracer displacements along z, {run_tag(r)} (dashed: fits)")


def parametric(run, r):
    sets = [(label, est) for label, est in curve_sets(r) if num(est.get("F", 0)) != 0]
    if not sets:
        raise Skip("no forced tracers (F = 0): no mobility, no parametric plot")
    fig, ax = figure()
    for k, (label, est) in enumerate(sets):
        c, F = est["curves"], num(est["F"])
        x, y, ye = array(c["mean"]) / F, array(c["msd_connected"]), array(c["msd_connected_err"])
        xe = array(c["mean_err"]) / abs(F)
        T, Te = num(est.get("T_eff_parametric")), num(est.get("T_eff_parametric_err"))
        inside = in_window(array(c["t"]), est)
        color = f"C{k}"
        ax.errorbar(x[inside], y[inside], xerr=xe[inside], yerr=ye[inside], fmt="none", lw=0.6, color=color,
                    alpha=0.35)
        ax.plot(x[inside], y[inside], "o", ms=3, color=color,
                label=f"{label}: $T_{{eff}}$ = {T:.3g} $\\pm$ {Te:.2g} $G\\,d_L^3$")
        ax.plot(x[~inside], y[~inside], "o", ms=2.5, color=color, alpha=0.3)
        if np.isfinite(T) and inside.any():
            # The line of slope 2 T_eff through the fitted points (least-squares intercept at that slope).
            b = np.mean(y[inside] - 2 * T * x[inside])
            xx = np.linspace(min(0.0, x[inside].min()), x[inside].max() * 1.05, 2)
            ax.plot(xx, b + 2 * T * xx, "-", color=color, lw=1)
    ax.set_xlabel(r"$\langle\Delta z\rangle / F$ [$(G\,d_L)^{-1}$]")
    ax.set_ylabel(MSD_C)
    ax.legend(fontsize=7, title=r"lines: slope $2T_{eff}$; faint: outside the fit window; bars: errors",
              title_fontsize=7)
    return finish(fig, run, f"Parametric plot: diffusion against mobility, {run_tag(r)}")


def teff_rate(run, runs, sweep):
    models = {}
    for r in runs:
        rate = num(get(r, "shear_rate", "value"))
        if np.isfinite(rate) and r.get("T_eff") is not None:
            models.setdefault(r.get("model", "?"), []).append(r)
    if not models:
        raise Skip("no run has a shear rate and a T_eff")
    fig, ax = figure()
    for k, (model, rs) in enumerate(models.items()):
        rate = array([get(x, "shear_rate", "value") for x in rs])
        order = np.argsort(rate)
        T, Te = array([x.get("T_eff") for x in rs]), array([x.get("T_eff_err") for x in rs])
        Tp, Tpe = array([x.get("T_eff_parametric") for x in rs]), array([x.get("T_eff_parametric_err") for x in rs])
        test = get(sweep, model)  # the chi-square test of rate independence (2 rates or more)
        label = f"{model}: D/$\\chi$" + (f" (rate test p = {num(test.get('p_value')):.2g})" if test else "")
        ax.errorbar(rate[order], T[order], yerr=Te[order], fmt="o-", ms=4, capsize=3, color=f"C{k}", label=label)
        ax.errorbar(rate[order] * 1.04, Tp[order], yerr=Tpe[order], fmt="s", ms=3, capsize=2, mfc="none",
                    color=f"C{k}", label=f"{model}: parametric slope / 2")
    ax.set_xscale("log")
    ax.set_xlabel(r"shear rate $\dot\gamma$ [$t_0^{-1}$]")
    ax.set_ylabel(r"$T_{eff}$ [$G\,d_L^3$]")
    ratio = [num(get(r, "shear_rate", "value")) / num(r.get("inertial_number")) for r in runs
             if num(r.get("inertial_number", 0)) > 0]
    if ratio and np.allclose(ratio, ratio[0], rtol=1e-9):
        sec = ax.secondary_xaxis("top", functions=(lambda g: g / ratio[0], lambda i: i * ratio[0]))
        sec.set_xlabel(r"inertial number $I = \dot\gamma\, d_L \sqrt{\rho/P}$", fontsize=8)
    if len(runs) == 1:
        ax.text(0.02, 0.95, "one rate in this run", transform=ax.transAxes, fontsize=7, va="top")
    ax.legend(fontsize=7)
    return finish(fig, run, "Effective temperature against shear rate")


def energy_histogram(run, r):
    h5 = run.need_h5()
    g = h5.get(f"shear/{run_tag(r)}")
    if g is None or "energy_histogram_density" not in g:
        raise Skip(f"run.h5 has no shear/{run_tag(r)}/energy_histogram_*")
    density, edges = run.reduced(g["energy_histogram_density"]), run.reduced(g["energy_histogram_edges"])
    fig, ax = figure()
    ax.stairs(density, edges, fill=True, alpha=0.35, color="C0",
              label=f"sheared ({r.get('replicas', '?')} replicas)")
    ax.axvline(num(r.get("E_mean")), color="C0", ls="--", lw=1, label=f"sheared mean {num(r.get('E_mean')):.3g}")
    quenched, note = None, None
    if "inherent_structure_energy_all_replicas" in g:
        quenched = run.reduced(g["inherent_structure_energy_all_replicas"])
    elif "inherent_structure_energy" in g:
        quenched, note = run.reduced(g["inherent_structure_energy"]), "first replica only"
    if quenched is not None and len(quenched) >= 2:
        bins = np.linspace(quenched.min(), quenched.max(), max(5, int(np.sqrt(len(quenched)))) + 1)
        label = f"quenched to force balance ({len(quenched)}" + (f", {note})" if note else ")")
        ax.hist(quenched, bins=bins, density=True, histtype="step", lw=1.5, color="C3", label=label)
        ax.axvline(quenched.mean(), color="C3", ls="--", lw=1, label=f"quenched mean {quenched.mean():.3g}")
    else:
        ax.text(0.98, 0.95, "no quenched states\n(shear.quench_every = 0)", transform=ax.transAxes,
                ha="right", va="top", fontsize=7)
    ax.set_xlabel(E_REDUCED)
    ax.set_ylabel(r"probability density [$(G\,d_L^3)^{-1}$]")
    ax.legend(fontsize=7, loc="center right")
    return finish(fig, run, f"Elastic energy of the sheared states, {run_tag(r)}")
