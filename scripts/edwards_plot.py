#!/usr/bin/python3
"""edwards_plot.py: the seed's figures of one edwards run directory, as PNG and PDF (matplotlib, Agg).

Usage: edwards_plot.py DIR [--out FIGDIR] [--format png,pdf]     (`edwards plot DIR` calls this script)

DIR is a directory written by `edwards run` (summary.json, run.h5). The figures depend on its protocol:
  shear      shear_displacement_<run>  <dz^2>_c and <dz> against the lag t, per tracer set, with the fits
             shear_parametric_<run>    <dz^2>_c against <dz>/F, with the line of slope 2 T_eff
             shear_energy_histogram_<run>  the sheared and the quenched E
             shear_teff_rate           T_eff against the shear rate (one point per rate run), error bars
  verify     verify_shear_* (the same, of its shear stage), verify_search (<E> of the counted states, of
             the sampler or of the anneals against X or T*, with the target bands and X_E), and the route's
             own: verify_count_entropy, verify_count_canonical, verify_exchange_curve, verify_anneal_paths
  anneal     anneal_paths              (T*, T_aux) paths on log axes, E along them, final E against the
                                       sheared distribution
  enumerate  enumerate_entropy (S(E) and X_E = 1/S'), enumerate_canonical (<E>_X of the three measures)
  exchange   exchange_curve            <E>(T*) raw and flat with errors, the exact-test points and values
  prepare    prepare_compression       P against phi during the compressions
(<run> = <model>_I<inertial number>.) A figure whose data are absent is skipped with a one-line reason.
Every figure is written as FIGDIR/NAME.png and FIGDIR/NAME.pdf (FIGDIR defaults to DIR/figures), and
FIGDIR/figures.json lists what was written and what was skipped, and why.

Exit codes: 0 done (some figures may be skipped); 1 a figure failed to draw or could not be written;
2 bad input (DIR is not a run directory, bad options); 4 numpy or matplotlib is not installed
(Debian: apt-get install python3-matplotlib python3-h5py; run.h5's figures need h5py).
"""
import argparse
import json
import os
import sys
import traceback

sys.dont_write_bytecode = True  # no __pycache__ in the source or install tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # edwards_figures/ beside this file


def main(argv):
    p = argparse.ArgumentParser(prog="edwards plot", description="The seed's figures of an edwards run directory.")
    p.add_argument("dir", metavar="DIR", help="run directory (summary.json, run.h5)")
    p.add_argument("--out", metavar="FIGDIR", help="where the figures go (default: DIR/figures)")
    p.add_argument("--format", default="png,pdf", help="comma-separated file types (default: png,pdf)")
    try:
        args = p.parse_args(argv)
    except SystemExit as e:
        return 0 if e.code == 0 else 2
    formats = [f.strip() for f in args.format.split(",") if f.strip()]
    if not formats or any(f not in ("png", "pdf", "svg") for f in formats):
        print(f"edwards plot: --format must list png, pdf or svg, got '{args.format}'", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")  # headless: no display needed
        import matplotlib.pyplot as plt
        import numpy  # noqa: F401
    except ImportError as e:
        print(f"edwards plot: {e} (Debian: apt-get install python3-matplotlib python3-numpy)", file=sys.stderr)
        return 4
    from edwards_figures import InputProblem, RunData, Skip, figures_for

    try:
        run = RunData(args.dir)
        plan = list(figures_for(run))
    except InputProblem as e:
        print(f"edwards plot: {e}", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.dir, "figures")
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        print(f"edwards plot: cannot create {out}: {e.strerror}", file=sys.stderr)
        return 1
    matplotlib.rcParams.update({"font.size": 8, "savefig.dpi": 110, "axes.grid": True, "grid.alpha": 0.3})
    report = {"run": os.path.abspath(args.dir), "script": os.path.abspath(__file__), "protocol": run.protocol, "written": [], "skipped": {}, "failed": {}}
    for name, draw in plan:
        try:
            fig = draw()
        except Skip as e:
            report["skipped"][name] = str(e)
            print(f"skipped {name}: {e}")
            continue
        except Exception as e:  # a layout this script does not know: say so, draw the others
            report["failed"][name] = f"{type(e).__name__}: {e}"
            print(f"FAILED {name}: {type(e).__name__}: {e}", file=sys.stderr)
            traceback.print_exc(limit=3)
            continue
        try:
            for f in formats:
                # No creation date: the same run gives the same PDF.
                fig.savefig(os.path.join(out, f"{name}.{f}"), metadata={"CreationDate": None} if f == "pdf" else None)
            report["written"].append(name)
            print(f"wrote {os.path.join(out, name)}.{{{','.join(formats)}}}")
        except OSError as e:
            report["failed"][name] = f"cannot write: {e}"
            print(f"FAILED {name}: cannot write in {out}: {e.strerror}", file=sys.stderr)
        finally:
            plt.close(fig)
    with open(os.path.join(out, "figures.json"), "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")
    return 1 if report["failed"] else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
