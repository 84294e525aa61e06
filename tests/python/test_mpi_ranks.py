#!/usr/bin/python3
"""`mpiexec -n 2 edwards run SCENE` against the one-rank run of the same scene: summary.json (every
result and the resolved scene) and every dataset of run.h5 must be identical, clock fields aside.
Shear (replicas over ranks, with and without a target error), anneal (trunks and branches over ranks),
enumerate (quenches over ranks) and exchange (rungs over ranks). Also: rank 1 leaves no scratch directory behind, an input error stops
both ranks with exit code 2 and one message, and --resume is refused on two ranks.

usage: test_mpi_ranks.py MPIEXEC EDWARDS SOURCE_DIR SCRATCH_DIR
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_runs import SceneRuns  # noqa: E402

try:
    import h5py
except ImportError:
    h5py = None

# Clock readings and what is derived from them (the printed tables carry wall times; the exchange's
# overhead and assignment shares are time ratios).
CLOCK = ("wall", "seconds", "per_second", "time_s", "elapsed", "date", "started", "finished", "cpu_s", "host",
         "/table", "exchange_overhead", "assign_fraction")

SCENES = {
    "shear": ("shear_200.toml", "shear.n=64", "shear.measure_strain=1", "shear.samples=200"),
    "shear_target": ("shear_200.toml", "shear.n=64", "shear.measure_strain=0.5", "shear.samples=100",
                     "shear.target_rel_error=0.01", "shear.max_measure_strain=1.5"),
    "anneal": ("anneal_seed.toml", "prepare.n=64", "anneal.steps_scale=0.0005"),
    "enumerate": ("enumerate_quick.toml", "enumerate.quenches=400"),
    "exchange": ("exchange_quick.toml", "exchange.rounds=600", "exchange.equilibration_rounds=100",
                 "exchange.reference_quenches=200"),
}


def flat(x, p=""):
    if isinstance(x, dict):
        for k, v in x.items():
            yield from flat(v, f"{p}/{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from flat(v, f"{p}[{i}]")
    else:
        yield p, x


def clock(key):
    return any(c in key.lower() for c in CLOCK)


def summary_diffs(a, b):
    fa = {k: v for k, v in flat({"results": a["results"], "scene": a["scene"]}) if not clock(k)}
    fb = {k: v for k, v in flat({"results": b["results"], "scene": b["scene"]}) if not clock(k)}
    return [k for k in sorted(set(fa) | set(fb)) if fa.get(k, "<absent>") != fb.get(k, "<absent>")], len(fa)


def h5_diffs(a, b):
    out = []
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names_a, names_b = [], []
        fa.visit(names_a.append)
        fb.visit(names_b.append)
        if sorted(names_a) != sorted(names_b):
            return ["the object lists differ"], 0
        n = 0
        for name in names_a:
            if not isinstance(fa[name], h5py.Dataset) or clock(name):
                continue
            n += 1
            x, y = fa[name][()], fb[name][()]
            if isinstance(x, np.ndarray) and x.dtype.kind == "f":
                same = x.shape == y.shape and np.array_equal(x, y, equal_nan=True)
            else:
                same = np.array_equal(np.asarray(x), np.asarray(y))
            if not same:
                out.append(name)
        return out, n


def main():
    mpiexec, binary, source, scratch = sys.argv[1:5]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_btl_vader_single_copy_mechanism="none",
               TMPDIR=os.path.join(scratch, "tmp"))
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(env["TMPDIR"])
    runs = SceneRuns(binary, source, scratch)
    mpi = [mpiexec, "-n", "2", binary]

    for name, (scene, *sets) in SCENES.items():
        _, one = runs.run(name + "_1rank", scene, *sets)
        out2 = os.path.join(scratch, name + "_2ranks")
        cmd = mpi + ["run", os.path.join(source, "protocols", scene), "--out", out2, "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        r = subprocess.run(cmd, env=env, capture_output=True, text=True)
        runs.check(r.returncode == 0, f"{name}: mpiexec -n 2 exited {r.returncode}: {r.stderr[-2000:]}")
        if r.returncode != 0:
            continue
        with open(os.path.join(out2, "summary.json")) as f:
            two = json.load(f)
        diffs, n = summary_diffs(one, two)
        runs.check(not diffs, f"{name}: {len(diffs)} of {n} summary values differ, e.g. {diffs[:5]}")
        runs.check(two.get("execution", {}).get("ranks") == 2, f"{name}: the summary does not say it ran on 2 ranks")
        print(f"{name}: {n} summary values identical on 1 and 2 ranks; "
              f"rank 0 spent {two['execution']['rank0_comm_seconds']:.3g} s in {two['execution']['rank0_comm_calls']} "
              f"collectives")
        if h5py is not None:
            hd, hn = h5_diffs(os.path.join(scratch, name + "_1rank", "run.h5"), os.path.join(out2, "run.h5"))
            runs.check(not hd, f"{name}: run.h5 datasets differ: {hd[:5]}")
            print(f"{name}: {hn} run.h5 datasets identical")

    left = os.listdir(env["TMPDIR"])
    runs.check(not left, f"rank scratch directories left behind: {left}")

    # An input error: both ranks stop, exit code 2, the message printed once.
    bad = subprocess.run(mpi + ["run", os.path.join(source, "protocols", "shear_200.toml"), "--out",
                                os.path.join(scratch, "bad"), "--quiet", "--set", "shear.n=1"],
                         env=env, capture_output=True, text=True)
    runs.check(bad.returncode == 2, f"input error on 2 ranks: exit {bad.returncode}, expected 2")
    runs.check(bad.stderr.count("edwards run:") == 1, f"input error printed {bad.stderr.count('edwards run:')} times")
    # --resume runs on one rank.
    res = subprocess.run(mpi + ["run", os.path.join(source, "protocols", "anneal_seed.toml"), "--resume",
                                os.path.join(scratch, "anneal_1rank")], env=env, capture_output=True, text=True)
    runs.check(res.returncode == 2 and "one rank" in res.stderr,
               f"--resume on 2 ranks: exit {res.returncode}, {res.stderr[-500:]}")

    if runs.failures:
        print(f"{len(runs.failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
