#!/usr/bin/python3
"""study_jobs.py: the job runner and collectors of the accuracy studies (error_cost.py, quasi_static.py).

run_jobs executes a job file's lines (NAME SCENE ARGS... or `bench NAME SUBCOMMAND ARGS`) under nice -n 10,
`jobs` at a time, skipping finished ones; collect reads the runs' summaries and logs back as numbers (the
layout is described in error_cost.py's docstring).
"""
import glob
import json
import math
import os
import re

LOOK = re.compile(r"^(\d+\.\d+) shear: (\w+) I = ([0-9.e+-]+): error ([0-9.e+-]+) times the target after strain "
                  r"([0-9.e+-]+)")
USER = re.compile(r"User time \(seconds\): ([0-9.]+)")


def get(d, *path):
    for k in path:
        if d is None:
            return None
        d = d[k] if isinstance(k, int) else d.get(k)
    return d


def user_seconds(name, logs):
    for ext in ("err", "out"):
        p = os.path.join(logs, name + "." + ext)
        if os.path.exists(p):
            m = USER.findall(open(p).read())
            if m:
                return float(m[-1])
    return None


def run_jobs(study, jobs_file, edwards, bench, jobs):
    import subprocess
    import threading
    import time
    from concurrent.futures import ThreadPoolExecutor
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    logs = os.path.join(study, "logs")
    os.makedirs(logs, exist_ok=True)
    os.makedirs(os.path.join(study, "runs"), exist_ok=True)
    lines = [l.split() for l in open(jobs_file) if l.strip() and not l.startswith("#")]
    lock = threading.Lock()

    def one(f):
        if f[0] == "bench":
            name, cmd = f[1], ["nice", "-n", "10", bench] + f[2:]
            done = os.path.exists(os.path.join(logs, name + ".out")) and os.path.getsize(os.path.join(logs, name + ".out"))
        else:
            name, out = f[0], os.path.join(study, "runs", f[0])
            cmd = ["nice", "-n", "10", edwards, "run", os.path.join(repo, "protocols", f[1]), "--out", out,
                   "--overwrite"] + f[2:]
            done = os.path.exists(os.path.join(out, "summary.json"))
        if done:
            return
        with open(os.path.join(logs, name + ".out"), "w") as o, open(os.path.join(logs, name + ".err"), "w") as e:
            proc = subprocess.Popen(cmd, stdout=o, stderr=subprocess.PIPE, text=True)
            for line in proc.stderr:  # each stderr line with its Unix time (the stopping rule's looks)
                e.write(f"{time.time():.6f} {line}")
            _, status, ru = os.wait4(proc.pid, 0)
            e.write(f"User time (seconds): {ru.ru_utime:.2f}\nexit status {os.waitstatus_to_exitcode(status)}\n")
        with lock:
            print(f"{name}: exit {os.waitstatus_to_exitcode(status)}, {ru.ru_utime:.1f} s CPU", flush=True)

    with ThreadPoolExecutor(max_workers=jobs) as ex:
        list(ex.map(one, lines))


def collect_shear(name, summary, logs):
    res = summary["results"]
    scene = summary.get("scene", {}).get("shear", {})
    tgt = res["target"]
    R = res["replicas"]
    strain0 = scene.get("preshear_strain", 0.5) + scene.get("equilibration_strain", 0.5)
    S_end = tgt["measure_strain"]
    steps_per_strain = res["cost"]["steps"] / (R * (strain0 + S_end))  # per replica
    N = scene.get("n")
    looks = []
    for line in open(os.path.join(logs, name + ".err")):
        m = LOOK.match(line)
        if m:
            looks.append([float(m.group(5)), float(m.group(4)) * tgt["T_eff"]["target_rel_error"]])
    looks.append([S_end, tgt["T_eff"]["rel_error"]])
    for lk in looks:  # atom-steps spent to that look (steps are proportional to strain at one rate)
        lk.append(R * (strain0 + lk[0]) * steps_per_strain * N)
    return {"name": name, "N": N, "model": res["model"], "I": res["inertial_number"], "replicas": R,
            "common_phi": res["common_phi"], "seed": summary.get("scene", {}).get("seed"),
            "looks": looks, "T_eff": res["T_eff"], "T_eff_err": res["T_eff_err"],
            "E_mean": res["E_mean"], "E_mean_err": res["E_mean_err"], "phi_mean": res["phi_mean"],
            "pressure": res["pressure"], "pressure_err": res["pressure_err"],
            "cost": res["cost"], "user_seconds": user_seconds(name, logs), "strain_before_measurement": strain0}


def collect_exchange(name, summary, logs):
    res = summary["results"]
    cols = res.get("columns", [])
    return {"name": name, "dt_safety": summary["scene"]["exchange"]["dt_safety"],
            "seed": summary["scene"].get("seed"), "exact_test": res.get("exact_test"),
            "equipartition": [{"T_star": c["T_star"], "bottom": c["E_jammed_over_T_aux_bottom"],
                               "harmonic": c["E_jammed_over_T_aux_harmonic"], "n_effective": c.get("n_effective"),
                               "tau_int_samples": c.get("tau_int_samples")} for c in cols],
            "wall_seconds": summary.get("wall_seconds"), "user_seconds": user_seconds(name, logs)}


def collect_verify(name, summary, logs):
    sh = summary["results"]["stages"]["shear"]
    return {"name": name, "N": summary["scene"]["verify"]["n"], "replicas": sh["replicas"], "strain": sh["strain"],
            "I": sh["inertial_number"], "T_eff": sh["T_eff"], "T_eff_err": sh["T_eff_err"],
            "shear_seconds": sh["wall_seconds_cpu"], "user_seconds": user_seconds(name, logs)}


def collect_bench(name, logs):
    rows = []
    for line in open(os.path.join(logs, name + ".out")):
        f = line.split()
        try:
            rows.append([float(x) for x in f])
        except ValueError:
            continue
    return {"name": name, "header": open(os.path.join(logs, name + ".out")).read().splitlines()[:3], "rows": rows}


def collect(study, out):
    logs = os.path.join(study, "logs")
    data = {"shear": [], "exchange": [], "verify": [], "bench": []}
    for s in sorted(glob.glob(os.path.join(study, "runs", "*", "summary.json"))):
        name = os.path.basename(os.path.dirname(s))
        summary = json.load(open(s))
        proto = summary.get("protocol") or summary.get("scene", {}).get("protocol")
        if proto == "shear":
            data["shear"].append(collect_shear(name, summary, logs))
        elif proto == "exchange":
            data["exchange"].append(collect_exchange(name, summary, logs))
        elif proto == "verify":
            data["verify"].append(collect_verify(name, summary, logs))
    for o in sorted(glob.glob(os.path.join(logs, "bench_*.out"))):
        data["bench"].append(collect_bench(os.path.basename(o)[:-4], logs))
    with open(out, "w") as f:
        json.dump(data, f, indent=1)
    print(f"{out}: {len(data['shear'])} shear runs, {len(data['exchange'])} exchange runs, {len(data['bench'])} benches")
