"""Annealing figure (seed: Fig. annealing): the paths in the (T*, T_aux) plane on log axes, E along them,
and the final E of each path (after T_aux -> 0) against the sheared distribution of E.

The series are run.h5's observables anneal_r<replica>_<branch>_<column> (SI: J); they are drawn in the
scene's energy unit (parameters/anneal energy_unit, energy_unit_in_J), G d_L^3 when it is not given."""
import re

import numpy as np

from .common import Skip, figure, finish, get, num

SERIES = re.compile(r"^anneal_r(\d+)_(.+)_T_star$")


def energy_unit(run):
    """(label, J per unit) of the anneal's energies and temperatures."""
    h5 = run.h5
    attrs = h5["parameters/anneal"].attrs if h5 is not None and "parameters/anneal" in h5 else {}
    name = attrs.get("energy_unit", get(run.results, "energy_unit", "name"))
    in_J = attrs.get("energy_unit_in_J", get(run.results, "energy_unit", "in_J"))
    if isinstance(name, bytes):
        name = name.decode()
    if name and in_J:
        label = {"seed": "seed units", "G_d3": r"$G\,d_L^3$", "J": "J"}.get(name, name)
        return label, float(in_J)
    return r"$G\,d_L^3$", run.stress * run.length**3


def branches(h5):
    """{replica: [branch names in the order trunk, path1, path2, ...]} of the observables."""
    found = {}
    for key in h5.get("observables", {}):
        m = SERIES.match(key)
        if m:
            found.setdefault(int(m.group(1)), []).append(m.group(2))
    return {r: sorted(b, key=lambda n: (n != "trunk", n)) for r, b in sorted(found.items())}


def series(h5, replica, branch, column, in_J):
    return np.asarray(h5[f"observables/anneal_r{replica}_{branch}_{column}/value"][()], dtype=float) / in_J


def final_energies(run, branch):
    """Each replica's E after the T_aux -> 0 descent of `branch` (summary.json paths[]), in the scene unit."""
    for p in run.results.get("paths") or []:
        if isinstance(p, dict) and p.get("name") == branch:
            return [num(get(r, "E_final", "value")) for r in p.get("replicas") or []]
    return []


def sheared_distribution(run, in_J):
    """('hist', edges, density) from run.h5's shear runs (verify), ('normal', mean, std or None) from the
    anneal scene, or None; in the scene unit."""
    h5 = run.h5
    for g in (h5.get("shear") or {}).values() if h5 is not None else []:
        if "energy_histogram_density" in g:
            to_unit = run.stress * run.length**3 / in_J  # reduced -> scene unit
            return ("hist", run.reduced(g["energy_histogram_edges"]) * to_unit,
                    run.reduced(g["energy_histogram_density"]) / to_unit)
    for p in run.results.get("paths") or []:
        m = get(p, "vs_shear", "sheared_mean_energy", "value")
        if m is not None:
            return ("normal", float(m), get(run.summary, "scene", "anneal", "sheared_energy_std"))
    return None


def figures(run, name="anneal_paths"):
    yield name, lambda: paths(run)


def paths(run):
    h5 = run.need_h5()
    found = branches(h5)
    if not found:
        raise Skip("run.h5 has no annealing series (observables/anneal_r<replica>_<path>_T_star)")
    unit, in_J = energy_unit(run)
    fig, (a_plane, a_E, a_dist) = figure(1, 3, width=10.0, height=4.0,
                                         gridspec_kw={"width_ratios": [1.1, 1.1, 0.45]})
    colors, ends = {}, []
    for replica, names in found.items():
        for b in names:
            color = colors.setdefault(b, "0.45" if b == "trunk" else f"C{len(colors)}")
            T, Ta = series(h5, replica, b, "T_star", in_J), series(h5, replica, b, "T_aux", in_J)
            E = series(h5, replica, b, "E", in_J)
            label = b if replica == min(found) else None
            a_plane.plot(T, Ta, "-", color=color, lw=1.2 if b == "trunk" else 1.0, label=label)
            a_E.plot(Ta, E, "-", color=color, lw=0.8, alpha=0.8, label=label)
            if b != "trunk" and len(T):
                ends.append((T[-1], Ta[-1], color))
    trunk = next((r for r, n in found.items() if "trunk" in n), None)
    if trunk is not None:
        T, Ta = series(h5, trunk, "trunk", "T_star", in_J), series(h5, trunk, "trunk", "T_aux", in_J)
        a_plane.plot(T[0], Ta[0], "ko", ms=4)
        a_plane.annotate("A", (T[0], Ta[0]), textcoords="offset points", xytext=(4, 4))
        a_plane.plot(T[-1], Ta[-1], "ks", ms=4)
        a_plane.annotate("B", (T[-1], Ta[-1]), textcoords="offset points", xytext=(4, 4))
    a_plane.set_xscale("log")
    a_plane.set_yscale("log")
    if ends:  # each path ends with T_aux -> 0 exactly (the descent): an arrow down past the last point
        low = min(e[1] for e in ends)
        a_plane.set_ylim(bottom=low / 300)
        for T_end, Ta_end, color in ends:
            a_plane.annotate("", xy=(T_end, low / 200), xytext=(T_end, Ta_end),
                             arrowprops={"arrowstyle": "->", "color": color, "lw": 0.8})
    a_plane.set_xlabel(f"$T^*$ [{unit}]")
    a_plane.set_ylabel(f"$T_{{aux}}$ [{unit}]")
    a_plane.set_title(r"paths (arrows: then $T_{aux} \to 0$)", fontsize=8)
    a_plane.legend(fontsize=7)
    a_E.set_xscale("log")
    a_E.invert_xaxis()
    a_E.set_xlabel(f"$T_{{aux}}$ [{unit}]")
    a_E.set_ylabel(f"$E$ [{unit}]")
    a_E.set_title("elastic energy while annealing", fontsize=8)
    # Right: the final E of each path against the sheared distribution (E shared with the middle panel).
    dist = sheared_distribution(run, in_J)
    if dist and dist[0] == "hist":
        a_dist.stairs(dist[2], dist[1], orientation="horizontal", fill=True, alpha=0.35, color="0.5",
                      label="sheared")
    elif dist and dist[2]:
        y = np.linspace(dist[1] - 4 * dist[2], dist[1] + 4 * dist[2], 200)
        a_dist.fill_betweenx(y, np.exp(-0.5 * ((y - dist[1]) / dist[2]) ** 2) / (dist[2] * np.sqrt(2 * np.pi)),
                             color="0.5", alpha=0.35, label="sheared (normal)")
    if dist and dist[0] == "normal":
        for ax in (a_E, a_dist):
            ax.axhline(dist[1], color="0.3", ls="--", lw=1, label="sheared mean" if ax is a_dist else None)
    if not dist:
        a_dist.text(0.5, 0.98, "no sheared\ndistribution given", transform=a_dist.transAxes, ha="center",
                    va="top", fontsize=7)
    for k, b in enumerate(n for n in colors if n != "trunk"):
        Ef = [e for e in final_energies(run, b) if np.isfinite(e)]
        if Ef:
            a_dist.plot([0.15 + 0.1 * k] * len(Ef), Ef, "D", ms=4, color=colors[b],
                        transform=a_dist.get_yaxis_transform(), label=f"{b} final")
    lo = min(a_E.get_ylim()[0], a_dist.get_ylim()[0])
    hi = max(a_E.get_ylim()[1], a_dist.get_ylim()[1])
    for ax in (a_E, a_dist):
        ax.set_ylim(lo, hi)
    if dist and (dist[0] == "hist" or dist[2]):
        a_dist.set_xlabel(f"density [1/{unit}]", fontsize=8)
    else:
        a_dist.tick_params(labelbottom=False)
    a_dist.set_title(r"final $E$ ($T_{aux} = 0$)", fontsize=8)
    a_dist.tick_params(labelleft=False)
    a_dist.legend(fontsize=6, loc="upper right")
    return finish(fig, run, r"Annealing in the ($T^*$, $T_{aux}$) plane")
