"""The prepare protocol's compressions: pressure against volume fraction, cycle by cycle, per packing
(run.h5 observables <packing>_compression_phi and _pressure), with the target pressures."""
import re

import numpy as np

from .common import Skip, figure, finish, get, num

SERIES = re.compile(r"^(.+)_compression_phi$")


def figures(run):
    yield "prepare_compression", lambda: compression(run)


def compression(run):
    h5 = run.need_h5()
    obs = h5.get("observables") or {}
    names = sorted(m.group(1) for m in (SERIES.match(k) for k in obs) if m and f"{m.group(1)}_compression_pressure" in obs)
    if not names:
        raise Skip("run.h5 has no compression series (observables/<packing>_compression_phi)")
    fig, ax = figure()
    groups = {}
    for name in names:
        group = name.rsplit("_r", 1)[0]  # <model>_<P>MPa: the replicas of one target share a colour
        color = groups.setdefault(group, f"C{len(groups) % 10}")
        phi = np.asarray(obs[f"{name}_compression_phi/value"][()], dtype=float)
        P = np.asarray(obs[f"{name}_compression_pressure/value"][()], dtype=float)
        ok = P > 0  # unjammed cycles have P = 0: not on a log axis
        ax.plot(phi[ok], P[ok] / 1e6, ".-", ms=3, lw=0.7, color=color, label=group if name.endswith("_r0") else None)
    for p in get(run.summary, "scene", "prepare", "pressures_MPa") or []:
        ax.axhline(num(p), color="0.6", ls=":", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel(r"volume fraction $\phi$")
    ax.set_ylabel("pressure P [MPa]")
    ax.legend(fontsize=7)
    return finish(fig, run, "Pressure-controlled compression to jamming (one point per cycle)")
