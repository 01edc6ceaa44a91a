"""swarmsearch: Monte Carlo simulation of fleets of small autonomous search vehicles.

Example::

    import swarmsearch as ss
    scenario = ss.scenarios.load("surf-zone-thesis").set("fleet.vehicles", 50)
    result = ss.run(scenario, replications=200, seed=7)
    print(result.stats()["end_min"])   # mean and 95% CI half-width of the mission end time
    sw = ss.sweep("surf-zone-thesis", {"fleet.vehicles": [10, 25], "search.tbhc_s": [5, 9]}, replications=100)
    sw.table, sw.cells, sw.plot("t95_min", x="fleet.vehicles", hue="search.tbhc_s")

The engine is Rust (crates/swarmsearch-core), reached through the compiled module
``swarmsearch._core`` (imported only by ``_native.py``); this package reads scenarios, runs
replications in chunks (``simulate.py``), turns the engine's arrays into tables, figures and
files through each model kind's adapter (``models/``), and runs studies (``study/``).
"""

from . import scenarios, theory
from ._version import __version__
from .land_result import LandResult
from .lateral import lateral_range
from .result import Result
from .scenario import Scenario, ScenarioError
from .simulate import run
from .layouts import LayoutSpread, layout_spread
from .sweep import Sweep, open_study, sweep

__all__ = ["run", "sweep", "Sweep", "open_study", "layout_spread", "LayoutSpread", "lateral_range", "Scenario", "ScenarioError", "Result", "LandResult", "scenarios", "theory", "__version__"]
