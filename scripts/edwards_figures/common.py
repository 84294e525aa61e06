"""What every figure family shares: the run directory (summary.json + run.h5), units, Skip, the style."""
import json
import os

import numpy as np


class Skip(Exception):
    """A figure whose data are absent: its reason is printed as one line, nothing is drawn."""


class InputProblem(Exception):
    """The directory is not a run directory (no or unreadable summary.json): exit code 2."""


# H5MD unit strings of run.h5 (SI) -> the factor that turns the SI value into the reduced unit
# (d_L, t0, G), expressed through the summary's SI scales.
def _si_to_reduced(length, time, stress):
    energy = stress * length**3
    return {
        "J": 1 / energy, "J-1": energy, "m": 1 / length, "m2": 1 / length**2, "s": 1 / time,
        "s-1": time, "m s-1": time / length, "Pa": 1 / stress, "N m-1": 1 / (stress * length),
    }


class RunData:
    """One run directory: `summary` (the parsed summary.json), `results`, `protocol`, the reduced
    scales, and lazy access to run.h5 (None when it is absent or h5py is missing)."""

    def __init__(self, directory):
        self.dir = directory
        path = os.path.join(directory, "summary.json")
        if not os.path.isfile(path):
            raise InputProblem(f"{path}: no such file (expected a run directory written by `edwards run`)")
        try:
            with open(path) as f:
                self.summary = json.load(f)
        except (OSError, ValueError) as e:
            raise InputProblem(f"{path}: not readable as JSON ({e})")
        if not isinstance(self.summary, dict) or not isinstance(self.summary.get("results"), dict):
            raise InputProblem(f"{path}: no `results` object (not a summary.json of `edwards run`)")
        self.results = self.summary["results"]
        self.protocol = self.summary.get("protocol", "?")
        u = self.summary.get("units", {})
        self.length = _scale(u, "length", 2e-4)
        self.time = _scale(u, "time", 1.0)
        self.stress = _scale(u, "stress", 1.0)
        self._factor = _si_to_reduced(self.length, self.time, self.stress)
        self._h5 = None
        self._h5_opened = False
        self.h5_problem = None

    @property
    def name(self):
        return os.path.basename(os.path.normpath(self.dir))

    @property
    def h5(self):
        """run.h5 opened read-only, or None (the reason in h5_problem)."""
        if not self._h5_opened:
            self._h5_opened = True
            path = os.path.join(self.dir, "run.h5")
            try:
                import h5py
            except ImportError:
                self.h5_problem = "h5py is not installed (apt-get install python3-h5py)"
                return None
            if not os.path.isfile(path):
                self.h5_problem = f"{path} is absent"
                return None
            try:
                self._h5 = h5py.File(path, "r")
            except OSError as e:
                self.h5_problem = f"{path} is not readable ({e})"
        return self._h5

    def need_h5(self):
        if self.h5 is None:
            raise Skip(self.h5_problem)
        return self.h5

    def reduced(self, dataset):
        """An run.h5 dataset in reduced units (d_L, t0, G), from its SI `unit` attribute."""
        values = np.asarray(dataset[()], dtype=float)
        unit = dataset.attrs.get("unit", "")
        if isinstance(unit, bytes):
            unit = unit.decode()
        if unit and unit not in self._factor:
            raise ValueError(f"{dataset.name}: unit '{unit}' has no reduced form here")
        return values * self._factor.get(unit, 1.0)

    def scale_note(self):
        """One line naming the run and the reduced units' SI values, for the figure's foot."""
        return (f"{self.name} ({self.protocol})   d_L = {self.length * 1e3:.4g} mm, "
                f"t0 = {self.time:.4g} s, G = {self.stress:.4g} Pa, G d_L^3 = {self.stress * self.length**3:.4g} J")


def _scale(units, key, default):
    entry = units.get(key)
    if isinstance(entry, dict) and isinstance(entry.get("value"), (int, float)) and entry["value"] > 0:
        return float(entry["value"])
    return default


def get(obj, *keys):
    """obj[k0][k1]... or None if any step is missing (a list index is an int key)."""
    for k in keys:
        if isinstance(obj, dict) and k in obj:
            obj = obj[k]
        elif isinstance(obj, list) and isinstance(k, int) and -len(obj) <= k < len(obj):
            obj = obj[k]
        else:
            return None
    return obj


def num(x):
    """A JSON number as float; None (JSON null) as NaN."""
    return float("nan") if x is None else float(x)


def array(values):
    return np.array([num(v) for v in values], dtype=float)


def figure(rows=1, cols=1, width=6.4, height=4.2, **kw):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(rows, cols, figsize=(width, height), **kw)
    return fig, axes


def finish(fig, run, title=None):
    """The title, the foot line with the scales, and a tight layout."""
    if title:
        fig.suptitle(title, fontsize=10)
    fig.text(0.005, 0.005, run.scale_note(), fontsize=5.5, color="0.4", ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.025, 1, 1))
    return fig


# Labels shared by several families (mathtext).
E_UNIT = r"[$G\,d_L^3$]"
E_REDUCED = r"$E$ " + E_UNIT
