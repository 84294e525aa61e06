"""run.h5 read back by the field's readers: a shear trajectory and a prepare file opened with h5py and MDAnalysis.

Usage: test_h5md_readers.py EDWARDS_BINARY SOURCE_DIR SCRATCH_DIR
Exits 77 (ctest: skipped) if h5py, numpy or MDAnalysis cannot be imported.
"""
import os
import sys
import warnings

try:
    import h5py
    import numpy as np
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # MDAnalysis 2.4 on Python 3.11: xdrlib deprecation
        import MDAnalysis as mda
        from MDAnalysis.lib.mdamath import triclinic_vectors
except ImportError as e:
    print(f"SKIPPED: {e} (apt-get install python3-h5py python3-mdanalysis python3-numpy)")
    sys.exit(77)

binary, source, scratch = sys.argv[1:4]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_runs import SceneRuns  # noqa: E402

runs = SceneRuns(binary, source, scratch)
failures, check = runs.failures, runs.check


def run(name, scene, *sets):
    out, summary = runs.run(name, scene, *sets)
    return os.path.join(out, "run.h5"), summary


def load(path, n_atoms):
    """The exact MDAnalysis call the README gives: units converted to its own (Angstrom, ps)."""
    u = mda.Universe.empty(n_atoms, trajectory=True)
    u.load_new(path, format="H5MD")
    return u


def check_h5md_root(f, path):
    check(list(f["h5md"].attrs["version"]) == [1, 1], f"{path}: h5md version [1, 1]")
    check(f["h5md/creator"].attrs["name"] == "edwards", f"{path}: h5md/creator name")
    check("name" in f["h5md/author"].attrs, f"{path}: h5md/author name")
    units = f["parameters/units"].attrs
    check(units["d_L"] > 0 and units["t0"] > 0 and units["G"] > 0, f"{path}: parameters/units scale")
    check("scene" in f["parameters"] and "json" in f["parameters/scene"].attrs, f"{path}: parameters/scene")
    for name, obs in f["observables"].items():
        check(set(obs) >= {"step", "value"}, f"{path}: observables/{name} has step and value")
        check(obs["step"].dtype.kind == "i", f"{path}: observables/{name}/step is integer")
        check(obs["step"].shape == obs["value"].shape[:1], f"{path}: observables/{name} step and value lengths")
        if "time" in obs:
            check(obs["time"].attrs["unit"] == "s", f"{path}: observables/{name}/time in s")


def check_particles(g, where, n):
    check(g["position/value"].attrs["unit"] == "nm", f"{where}: position in nm")
    check(g["position/time"].attrs["unit"] == "ps", f"{where}: time in ps")
    check(g["position/step"].dtype.kind == "i" and g["position/step"].dtype.itemsize == 8,
          f"{where}: step is int64")
    check(g["box/edges/value"].attrs["unit"] == "nm", f"{where}: box edges in nm")
    check(g["box"].attrs["dimension"] == 3, f"{where}: box dimension 3")
    check(list(g["box"].attrs["boundary"]) == ["periodic"] * 3, f"{where}: periodic box")
    check(g["species"].dtype.kind == "i" and g["species"].shape == (n,), f"{where}: integer species (N,)")
    check(g["radius"].shape == (n,) and g["radius"].attrs["unit"] == "nm", f"{where}: radius (N,) in nm")
    check(np.all(g["radius"][()] > 0), f"{where}: radii > 0")


# --- A shear trajectory: Lees-Edwards box, 10 frames. ---
# Pre-shear 0.5 and equilibration 0.25 put the offset near 0.75 L_x as the measurement (strain 0.5)
# begins, so it wraps modulo L_x between two frames.
n = 200
shear_h5, shear = run("shear", "shear_200.toml", "shear.measure_strain=0.5", "shear.samples=200",
                      "shear.equilibration_strain=0.25", "shear.replicas=1", "output.trajectory_every=20")
with h5py.File(shear_h5, "r") as f:
    check_h5md_root(f, "shear")
    groups = list(f["particles"])
    check(len(groups) == 1, f"shear: one particle group, got {groups}")
    g = f["particles"][groups[0]]
    check_particles(g, "shear", n)
    x_nm = g["position/value"][()]
    edges_nm = g["box/edges/value"][()]
    t_ps = g["position/time"][()]
    steps = g["position/step"][()]
    v_nm_ps = g["velocity/value"][()]
    image = g["image/value"][()]
    check(image.dtype.kind == "i" and image.shape == (10, n, 3), f"shear: integer image {image.shape}")
    check(x_nm.shape == (10, n, 3), f"shear: position shape {x_nm.shape}")
    check(np.all(np.diff(steps) > 0), "shear: steps increase")
    energy = f[f"observables/shear_{groups[0]}_energy"]
    check(energy["value"].attrs["unit"] == "J", "shear: energy observable in J")
    check(energy["step"].shape == (200,), "shear: 200 energy samples")
    # The frame steps are among the samples' steps, and their times agree.
    at = np.searchsorted(energy["step"][()], steps)
    check(np.array_equal(energy["step"][()][at], steps), "shear: frame steps are sample steps")
    check(np.allclose(energy["time"][()][at] * 1e12, t_ps, rtol=1e-12), "shear: frame and sample clocks agree")

# The Lees-Edwards offset advances by rate * dt * L_y (modulo L_x) between frames, and the box is
# otherwise fixed (constant volume): the tilt written must be that offset.
rate = shear["results"]["shear_rate_SI"]["value"]  # [1/s]
Lx, Ly = edges_nm[0, 0, 0], edges_nm[0, 1, 1]
check(np.allclose(edges_nm[:, 0], [Lx, 0, 0]) and np.allclose(edges_nm[:, 2], [0, 0, edges_nm[0, 2, 2]]),
      "shear: a = (Lx, 0, 0), c = (0, 0, Lz) every frame")
check(np.allclose(edges_nm[:, 1, 1], Ly) and np.allclose(edges_nm[:, 1, 2], 0), "shear: b = (tilt, Ly, 0)")
tilt = edges_nm[:, 1, 0]
check(np.all((tilt >= 0) & (tilt < Lx)), "shear: the offset is kept in [0, Lx)")
advance = rate * (t_ps - t_ps[0]) * 1e-12 * Ly
miss = (tilt - tilt[0] - advance + Lx / 2) % Lx - Lx / 2
# 1e-10 Lx: the offset is advanced step by step, about 1e4 steps of round-off (1e-16) on a number
# of order Lx, and the times are rounded twice (t0 to s to ps).
check(np.max(np.abs(miss)) < 1e-10 * Lx, f"shear: tilt = Lees-Edwards offset, worst miss {np.max(np.abs(miss)) / Lx:.2e} Lx")
check(advance[-1] > 0.4 * Ly, "shear: the frames span a strain of about 0.5")
check(np.any(np.diff(tilt) < 0), "shear: the offset wraps modulo Lx between two frames")

# The image unwraps the trajectory (H5MD: position + image . edges): between two frames (a strain of
# 0.05) a particle moves with the affine flow, dx = d_gamma y, plus a non-affine part (measured: median
# 0.09 d_L, largest 0.44 d_L over the 9 x 200 steps). A wrong x image (e.g. one that ignored the
# offset's wrap above) is off by Lx = 5 d_L, a missing one by Lx, Ly, Lz or the offset; 0.2 Lx (one
# diameter) separates the two.
unwrapped = x_nm + np.einsum("fij,fjk->fik", image.astype(float), edges_nm)
d_gamma = rate * np.diff(t_ps) * 1e-12
y_mid = 0.5 * (unwrapped[1:, :, 1] + unwrapped[:-1, :, 1])
step_u = np.diff(unwrapped, axis=0)
step_u[:, :, 0] -= d_gamma[:, None] * y_mid
worst = np.max(np.linalg.norm(step_u, axis=2))
check(worst < 0.2 * Lx, f"shear: unwrapped displacements continuous, worst non-affine step {worst / Lx:.3f} Lx")
raw_step = np.diff(x_nm, axis=0)
raw_step[:, :, 0] -= d_gamma[:, None] * 0.5 * (x_nm[1:, :, 1] + x_nm[:-1, :, 1])
check(np.max(np.linalg.norm(raw_step, axis=2)) > 0.2 * Lx, "shear: the wrapped positions do jump (the check can fail)")
check(np.any(image[:, :, 1] != 0), "shear: some particle crossed a y face (its x image depends on the offset)")

u = load(shear_h5, n)
check(u.trajectory.n_frames == 10, f"MDAnalysis: shear frame count {u.trajectory.n_frames}")
check(u.trajectory.units["length"] == "nm" and u.trajectory.units["time"] == "ps", "MDAnalysis: nm and ps read")
for ts in u.trajectory:
    k = ts.frame
    # MDAnalysis stores float32 in Angstrom: 1e-6 relative to the box is 10 float32 ulp.
    check(np.allclose(ts.positions, x_nm[k] * 10, rtol=0, atol=1e-6 * Lx * 10), f"MDAnalysis: shear positions frame {k}")
    check(np.allclose(ts.velocities, v_nm_ps[k] * 10, rtol=1e-6, atol=1e-6 * np.abs(v_nm_ps[k]).max() * 10),
          f"MDAnalysis: shear velocities frame {k}")
    check(abs(ts.time - t_ps[k]) <= 1e-9 * t_ps[k], f"MDAnalysis: time of frame {k}")
    check(ts.data["step"] == steps[k], f"MDAnalysis: step of frame {k}")
    box = triclinic_vectors(ts.dimensions)  # rows: the box vectors, Angstrom
    check(np.allclose(box, edges_nm[k] * 10, rtol=0, atol=1e-6 * Lx * 10), f"MDAnalysis: triclinic box frame {k}")
    check(abs(box[1, 0] - tilt[k] * 10) <= 1e-6 * Lx * 10, f"MDAnalysis: tilt = offset at frame {k}")

# The call, without unit conversion: the file's own nm and ps.
raw = mda.Universe.empty(n, trajectory=True)
raw.load_new(shear_h5, format="H5MD", convert_units=False)
raw.trajectory[3]
check(np.allclose(raw.trajectory.ts.positions, x_nm[3], rtol=0, atol=1e-6 * Lx), "MDAnalysis: nm kept with convert_units=False")
check(abs(raw.trajectory.ts.time - t_ps[3]) <= 1e-9 * t_ps[3], "MDAnalysis: ps kept with convert_units=False")

# --- A prepare file: one frame per packing, several particle groups. ---
m = 64
prep_h5, _ = run("prepare", "prepare.toml", f"prepare.n={m}", "prepare.pressures_MPa=[10]",
                 "prepare.frictional=false", "prepare.replicas=2", "output.packings=false")
expected = ["frictionless_10MPa_r0", "frictionless_10MPa_r1"]
with h5py.File(prep_h5, "r") as f:
    check_h5md_root(f, "prepare")
    check(list(f["particles"]) == expected, f"prepare: groups {list(f['particles'])}")
    first = {}
    for name in expected:
        g = f["particles"][name]
        check_particles(g, f"prepare {name}", m)
        check(g["position/value"].shape == (1, m, 3), f"prepare {name}: one frame")
        check(g["image/value"].dtype.kind == "i" and g["image/value"].shape == (1, m, 3), f"prepare {name}: image")
        L = np.diag(g["box/edges/value"][0])
        x = g["position/value"][0]
        check(np.all((x >= 0) & (x < L)), f"prepare {name}: wrapped positions")
        r = g["radius"][()]
        check(np.allclose(sorted(set(np.round(r / r.max(), 6))), [0.818, 1.0]), f"prepare {name}: two radii 0.818:1")
        check(set(g["species"][()]) == {0, 1}, f"prepare {name}: species 0 and 1")
        first[name] = (x, g["box/edges/value"][0])
    check(f[f"observables/{expected[0]}_compression_pressure/value"].attrs["unit"] == "Pa",
          "prepare: compression pressure in Pa")

# MDAnalysis reads the first group in name order; another is read through a file whose only
# particle group is an external link to it (README, Outputs).
u = load(prep_h5, m)
check(u.trajectory.n_frames == 1, "MDAnalysis: prepare frame count")
check(np.allclose(u.trajectory.ts.positions, first[expected[0]][0] * 10, rtol=1e-6), "MDAnalysis: first group")
selector = os.path.join(scratch, "prepare", "select_r1.h5")
with h5py.File(selector, "w") as s:
    s["particles/chosen"] = h5py.ExternalLink(os.path.abspath(prep_h5), f"/particles/{expected[1]}")
u = load(selector, m)
check(np.allclose(u.trajectory.ts.positions, first[expected[1]][0] * 10, rtol=1e-6), "MDAnalysis: selected group")
check(np.allclose(triclinic_vectors(u.trajectory.ts.dimensions), first[expected[1]][1] * 10, rtol=1e-6),
      "MDAnalysis: selected group's box")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("h5py and MDAnalysis read the shear trajectory and the prepare file")
