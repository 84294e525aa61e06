"""The seed's figures from an edwards run directory (summary.json + run.h5); see scripts/edwards_plot.py.

figures_for(run) lists (name, draw) for the run's protocol; draw() returns a matplotlib Figure or
raises Skip with the reason its data are absent. One module per figure family."""
from . import anneal, exchange, prepare, search, shear, states
from .common import InputProblem, RunData, Skip, get

__all__ = ["InputProblem", "RunData", "Skip", "figures_for", "PROTOCOLS"]


def _verify(run):
    yield from shear.figures(run, get(run.results, "stages", "shear") or {}, prefix="verify_shear")
    yield from search.figures(run)
    # Each route's own figures, skipped for the others: verify.measure = "anneal" (run.h5's anneal series),
    # "count" (results.count, the enumerate layout), "exchange" (results.exchange, the exchange layout).
    yield from anneal.figures(run, name="verify_anneal_paths")
    yield from states.figures(run, run.results.get("count"), prefix="verify_count")
    yield from exchange.figures(run, run.results.get("exchange"), name="verify_exchange_curve")


PROTOCOLS = {
    "prepare": prepare.figures,
    "shear": lambda run: shear.figures(run, run.results),
    "anneal": anneal.figures,
    "verify": _verify,
    "enumerate": lambda run: states.figures(run, run.results),
    "exchange": lambda run: exchange.figures(run, run.results),
}


def figures_for(run):
    if run.protocol not in PROTOCOLS:
        raise InputProblem(f"{run.dir}/summary.json: protocol '{run.protocol}' has no figures; "
                           f"known: {', '.join(PROTOCOLS)}")
    return PROTOCOLS[run.protocol](run)
