"""scripts/calibrate_errors.py table on hand-made campaigns (no engine run): the ratio, the coverage counts
and the exact-value columns against values worked out by hand, `--pool` over two campaigns (one table of
all their runs, no calibration.json written or replaced), a single campaign (its calibration.json written),
and a seed present in two pooled campaigns refused with both directories named.

Usage: test_calibrate_errors.py SOURCE_DIR SCRATCH_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

source, scratch = sys.argv[1:3]
script = os.path.join(source, "scripts", "calibrate_errors.py")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def campaign(path, seeds, value, error, exact=None):
    """One run directory per seed with a summary.json holding T_eff (value(k), error(k)) for run k."""
    os.makedirs(path)
    with open(os.path.join(path, "campaign.json"), "w") as f:
        json.dump({"scene": "hand-made", "settings": {"shear.n": "200"}}, f)
    for k, seed in enumerate(seeds):
        run = os.path.join(path, f"seed_{seed:05d}")
        os.makedirs(run)
        results = {"T_eff": value(k), "T_eff_err": error(k), "replicas": 2}
        with open(os.path.join(run, "summary.json"), "w") as f:
            json.dump({"results": results}, f)
    # a run without summary.json (interrupted) is not counted
    os.makedirs(os.path.join(path, f"seed_{seeds[-1] + 1000:05d}"))


def table(*args):
    p = subprocess.run(["/usr/bin/python3", script, "table", *args], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def row(text, name):
    """The fields of the table row of `name`."""
    for line in text.splitlines():
        if line.split()[:1] == [name]:
            return line.split()
    return None


shutil.rmtree(scratch, ignore_errors=True)
a, b = os.path.join(scratch, "a"), os.path.join(scratch, "b")
# campaign a: 20 runs at +-1 alternately, error 1; campaign b: 20 runs at +-1, error 2, the last one at 9
campaign(a, [1 + 2000 * k for k in range(20)], lambda k: (-1.0) ** k, lambda k: 1.0)
campaign(b, [1 + 2000 * k for k in range(20, 40)], lambda k: 9.0 if k == 19 else (-1.0) ** k, lambda k: 2.0)

# one campaign: mean 0, SD sqrt(20/19), rms error 1 -> ratio sqrt(19/20); every run within 1.96 of 0;
# t_1 = 12.706 for 2 replicas covers them too
rc, out = table(a)
r = row(out, "T_eff")
check(rc == 0 and r is not None, f"table of one campaign runs (rc {rc})")
if r:
    check(r[1] == "20", f"one campaign: K = 20 (got {r[1]})")
    check(abs(float(r[6]) - math.sqrt(19 / 20)) < 5e-3, f"one campaign: ratio sqrt(19/20) = 0.975 (got {r[6]})")
    check(r[9] == "20/20" and r[10] == "20/20", f"one campaign: coverage 20/20 and 20/20 (got {r[9]} {r[10]})")
cal = os.path.join(a, "calibration.json")
check(os.path.exists(cal), "one campaign: calibration.json written")
if os.path.exists(cal):
    rows = json.load(open(cal))["rows"]
    check(abs(rows["T_eff"]["ratio"] - math.sqrt(19 / 20)) < 1e-12, "calibration.json: the same ratio")
    os.utime(cal, (0, 0))  # a pooled table must leave it as it is

# pooled: 40 runs, values 19 x (-1), 20 x (+1), one 9 -> mean 10/40 = 0.25
rc, out = table(a, b, "--pool")
vals = [(-1.0) ** k for k in range(20)] + [9.0 if k == 19 else (-1.0) ** k for k in range(20)]
errs = [1.0] * 20 + [2.0] * 20
mean = sum(vals) / 40
sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / 39)
ratio = math.sqrt(sum(e * e for e in errs) / 40) / sd
cov = sum(1 for v, e in zip(vals, errs) if abs(v - mean) <= 1.96 * e)
cov_t = sum(1 for v, e in zip(vals, errs) if abs(v - mean) <= 12.706 * e)
r = row(out, "T_eff")
check(rc == 0 and r is not None, f"pooled table runs (rc {rc})")
if r:
    check(r[1] == "40", f"pooled: K = 40, both campaigns' runs (got {r[1]})")
    check(abs(float(r[2]) - mean) < 1e-3, f"pooled: mean {mean} (got {r[2]})")
    check(abs(float(r[6]) - ratio) < 5e-3, f"pooled: ratio {ratio:.3f} (got {r[6]})")
    check(r[9] == f"{cov}/40" and r[10] == f"{cov_t}/40",
          f"pooled: coverage {cov}/40 (the run at 9 outside) and {cov_t}/40 (got {r[9]} {r[10]})")
check(not os.path.exists(os.path.join(b, "calibration.json")), "pooled: no calibration.json written")
check(os.path.getmtime(cal) == 0, "pooled: the first campaign's calibration.json left as it was")

# a seed in both campaigns is refused, naming both directories
c = os.path.join(scratch, "c")
campaign(c, [1 + 2000 * 39], lambda k: 0.0, lambda k: 1.0)
rc, out = table(b, c, "--pool")
check(rc != 0 and "seed_78001" in out and b in out and c in out,
      f"a shared seed is refused, naming it and both directories (rc {rc}: {out.strip()[-200:]})")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
