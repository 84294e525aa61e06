"""`edwards plot` on small runs of every protocol, headless: each expected figure is written (PNG and PDF,
non-empty) or, when its data are absent, reported as skipped in figures.json, never silently missing.
Also checks that the drawn quantities are the reported ones: the parametric plot's line has the slope
2 T_eff_parametric of summary.json, the refitted S(E) gives results.entropy.X_E, and run.h5's <dz^2>
series and pooled quenched energies are summary.json's.

Usage: test_plot.py EDWARDS_BINARY SOURCE_DIR SCRATCH_DIR
Exits 77 (ctest: skipped) if matplotlib, numpy or h5py cannot be imported.
"""
import json
import os
import shutil
import subprocess
import sys

try:
    import h5py
    import matplotlib  # noqa: F401
    import numpy as np
except ImportError as e:
    print(f"SKIPPED: {e} (apt-get install python3-matplotlib python3-h5py python3-numpy)")
    sys.exit(77)

binary, source, scratch = sys.argv[1:4]
sys.path.insert(0, os.path.join(source, "scripts"))
sys.dont_write_bytecode = True
from edwards_figures import states  # noqa: E402  (the module the figures use)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_runs import SceneRuns  # noqa: E402

runs = SceneRuns(binary, source, scratch)
failures, check, run = runs.failures, runs.check, runs.run


def plot(directory, expected_written, expected_skipped):
    """Run `edwards plot`; every name is written (both files, real PNG and PDF) or skipped as expected."""
    figdir = os.path.join(scratch, "figures", os.path.basename(directory))
    shutil.rmtree(figdir, ignore_errors=True)
    p = subprocess.run([binary, "plot", directory, "--out", figdir], capture_output=True, text=True)
    check(p.returncode == 0, f"edwards plot {directory}: exit {p.returncode}: {p.stderr.strip()}")
    with open(os.path.join(figdir, "figures.json")) as f:
        report = json.load(f)
    written, skipped = set(report["written"]), set(report["skipped"])
    check(not report["failed"], f"{directory}: figures failed: {report['failed']}")
    check(written == set(expected_written), f"{directory}: written {sorted(written)}, expected {sorted(expected_written)}")
    check(skipped == set(expected_skipped), f"{directory}: skipped {sorted(skipped)}, expected {sorted(expected_skipped)}")
    for name in written:
        for ext, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF")):
            path = os.path.join(figdir, f"{name}.{ext}")
            ok = os.path.isfile(path) and os.path.getsize(path) > 1000
            if ok:
                with open(path, "rb") as f:
                    ok = f.read(4) == magic
            check(ok, f"{path}: missing, empty or not a {ext}")
    for name in skipped:
        check(f"skipped {name}: " in p.stdout, f"{directory}: the skip of {name} is not printed")
        check(not os.path.exists(os.path.join(figdir, f"{name}.png")), f"{directory}: {name} skipped but drawn")
    return report


def shear_names(prefix, runs):
    names = [f"{prefix}_teff_rate"]
    for r in runs:
        tag = f"{r['model']}_I{r['inertial_number']:g}"
        names += [f"{prefix}_{k}_{tag}" for k in ("displacement", "parametric", "energy_histogram")]
    return names


def check_parametric_slope(results, where):
    """The line drawn has slope 2 T_eff_parametric; a free least-squares line through the plotted points
    of the fit window must give the same slope (the window and the points are the estimator's)."""
    for r in results["runs"]:
        for name, est in r["tracer_sets"].items():
            c, w = est["curves"], est["fit_window"]
            t = np.array(c["t"])
            inside = (t >= w["t_first"] * (1 - 1e-9)) & (t <= w["t_last"] * (1 + 1e-9))
            x, y = np.array(c["mean"])[inside] / est["F"], np.array(c["msd_connected"])[inside]
            slope = np.polyfit(x, y, 1)[0]
            # 1e-9: two least-squares solutions of the same 10-20 points in double precision
            check(abs(slope / 2 - est["T_eff_parametric"]) <= 1e-9 * abs(est["T_eff_parametric"]),
                  f"{where} set {name}: slope/2 {slope / 2} vs T_eff_parametric {est['T_eff_parametric']}")


def check_shear_h5(directory, results, length):
    """run.h5 shear/<run>/ holds summary.json's <dz^2> series (m2) and every replica's quenched E (J)."""
    with open(os.path.join(directory, "summary.json")) as f:
        energy = json.load(f)["units"]["energy"]["value"]  # G d_L^3 in J
    with h5py.File(os.path.join(directory, "run.h5"), "r") as f:
        for r in results["runs"]:
            g = f[f"shear/{r['model']}_I{r['inertial_number']:g}"]
            c = r["estimate"]["curves"]
            for ds, key in (("msd_dz", "msd"), ("msd_connected_dz", "msd_connected"),
                            ("msd_connected_dz_err", "msd_connected_err")):
                check(g[ds].attrs["unit"] == "m2", f"{g.name}/{ds}: unit m2")
                # 1e-12: a unit conversion (one multiplication by d_L^2) of the same doubles
                check(np.allclose(g[ds][()] / length**2, c[key], rtol=1e-12, atol=0), f"{g.name}/{ds} = curves.{key}")
            isr = r["inherent_structures"]
            if isr:
                E = g["inherent_structure_energy_all_replicas"][()] / energy
                check(len(E) == isr["count"], f"{g.name}: {len(E)} quenched energies, summary count {isr['count']}")
                check(abs(E.mean() - isr["E_mean"]) <= 1e-12 * abs(isr["E_mean"]), f"{g.name}: quenched mean")
                check(np.isclose(E.min(), isr["E_min"], rtol=1e-12) and np.isclose(E.max(), isr["E_max"], rtol=1e-12),
                      f"{g.name}: quenched min and max")


# Shear: two rates (the T_eff(rate) figure has two points), quenches for the histogram.
shear_dir, shear = run("shear", "shear_200.toml", "shear.measure_strain=0.5", "shear.inertial_numbers=[0.01,0.02]",
                       "shear.quasi_static_max_I=0.02", "shear.quench_every=50", "shear.samples=400")
check(len(shear["results"]["runs"]) == 2, "shear: two runs")
plot(shear_dir, shear_names("shear", shear["results"]["runs"]), [])
check_parametric_slope(shear["results"], "shear")
check_shear_h5(shear_dir, shear["results"], shear["units"]["length"]["value"])

# The same summary without run.h5: the figures that need run.h5 are skipped, the others drawn.
bare = os.path.join(scratch, "shear_without_h5")
shutil.rmtree(bare, ignore_errors=True)
os.makedirs(bare)
shutil.copy(os.path.join(shear_dir, "summary.json"), bare)
names = shear_names("shear", shear["results"]["runs"])
report = plot(bare, [n for n in names if "energy_histogram" not in n], [n for n in names if "energy_histogram" in n])
check(all("run.h5" in why for why in report["skipped"].values()), f"shear without run.h5: reasons {report['skipped']}")

# Verify, on each route: its shear stage and the search; each route's own figures (anneal paths, the
# count's S(E) and <E>_X, the exchange curve) drawn when the run wrote their data, else reported skipped.
def check_verify(name, scene, *sets):
    directory, summary = run(name, scene, *sets)
    res = summary["results"]
    with h5py.File(os.path.join(directory, "run.h5"), "r") as f:
        has_paths = any(k.startswith("anneal_r") for k in f.get("observables", {}))
    present = {"verify_anneal_paths": has_paths, "verify_count_entropy": "count" in res,
               "verify_count_canonical": "count" in res, "verify_exchange_curve": "exchange" in res}
    stage = res["stages"]["shear"]
    plot(directory, shear_names("verify_shear", stage["runs"]) + ["verify_search"] + [n for n, h in present.items() if h],
         [n for n, h in present.items() if not h])
    check_parametric_slope(stage, name)
    check_shear_h5(directory, stage, summary["units"]["length"]["value"])
    return res


res = check_verify("verify_anneal", "verify_anneal_quick.toml", "verify.n=50", "verify.shear.measure_strain=1",
                   "verify.shear.samples=400", "verify.shear.quench_every=20", "verify.anneal.steps_scale=1e-5",
                   "verify.anneal.replicas=2", "verify.search.max_evaluations=3")
check(len(res.get("search_history", [])) >= 2, "verify_anneal_quick: the search evaluations")
res = check_verify("verify_count", "verify_quick.toml", "verify.shear.replicas=4", "verify.shear.measure_strain=3",
                   "verify.shear.samples=600", "verify.count.quenches=2000")
check("count" in res, "verify_quick: results.count")
res = check_verify("verify_exchange", "verify_exchange.toml", "verify.shear.replicas=4", "verify.shear.measure_strain=3",
                   "verify.shear.samples=600", "verify.exchange.rounds=6000", "verify.exchange.equilibration_rounds=300",
                   "verify.exchange.reference_quenches=1000", "verify.exchange.T_aux_over_T_star=[1e-3,1.0]",
                   "verify.exchange.T_star_over_T_eff=[0.05,0.3]")
check(len(res.get("exchange", {}).get("curve", [])) > 1, "verify_exchange: results.exchange.curve")

anneal_dir, _ = run("anneal", "anneal_seed.toml", "anneal.steps_scale=0.0002", "prepare.n=60")
plot(anneal_dir, ["anneal_paths"], [])

enum_dir, enum = run("enumerate", "enumerate_quick.toml")
plot(enum_dir, ["enumerate_entropy", "enumerate_canonical"], [])
ent = enum["results"]["entropy"]
fit = states.entropy_fit(ent)
check(fit is not None, "enumerate: S(E) refitted")
if fit is not None:
    X = np.array([np.nan if x is None else x for x in ent["X_E"]])
    # 1e-9: the same weighted least-squares fit, solved by Eigen's QR and by numpy's lstsq
    check(np.allclose(fit[2], X, rtol=1e-9, atol=0), f"enumerate: 1/S' of the drawn fit {fit[2][:3]} vs X_E {X[:3]}")

exchange_dir, _ = run("exchange", "exchange_quick.toml", "exchange.rounds=6000", "exchange.equilibration_rounds=300",
                      "exchange.reference_quenches=2000", "exchange.T_aux_over_T_star=[1e-3,1.0]")
plot(exchange_dir, ["exchange_curve"], [])

prepare_dir, _ = run("prepare", "prepare.toml", "prepare.n=60", "prepare.pressures_MPa=[10.0]", "prepare.replicas=1")
plot(prepare_dir, ["prepare_compression"], [])

# Not a run directory: exit 2 and a message naming summary.json.
p = subprocess.run([binary, "plot", os.path.join(scratch, "no_such_run")], capture_output=True, text=True)
check(p.returncode == 2 and "summary.json" in p.stderr, f"plot of a missing directory: exit {p.returncode}, {p.stderr!r}")

print(f"{len(failures)} failures" if failures else "all figures checked")
sys.exit(1 if failures else 0)
