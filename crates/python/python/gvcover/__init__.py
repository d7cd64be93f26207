"""gvcover: visual area coverage by UAV swarms under position uncertainty (Liu et al. 2022).

Load a scenario file, evaluate it, and step it with the paper's law or with your own controller,
with numpy arrays in and out, over the Rust core of the ``gvcover`` command::

    import gvcover

    sc = gvcover.Scenario.load("scenarios/planning-square.toml")
    ev = sc.evaluate()                # the numbers of `gvcover eval --json`
    sim = gvcover.Simulation(sc)      # the scenario's [control] table
    res = sim.run()                   # the steps of `gvcover run`
    res.timeseries["coverage"][-1]

Studies of many runs: ``gvcover.sweep("study.toml", client=None, out=None)`` (locally or on
Dask).

The whole API is documented in docs/python.md of the gvcover repository.
"""

from __future__ import annotations

from typing import Any

from ._sweep import sweep
from ._gvcover import (
    Evaluation,
    RunResults,
    Scenario,
    ScenarioError,
    Simulation,
    SweepError,
    __version__,
    get_threads,
    set_threads,
)

__all__ = [
    "Evaluation",
    "Geometry",
    "RunResults",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "SweepError",
    "__version__",
    "get_threads",
    "set_threads",
    "sweep",
]


class Geometry:
    """A polygon or multipolygon in the plane, with ``__geo_interface__``.

    ``__geo_interface__`` is the GeoJSON geometry (RFC 7946) as a dict, ``{"type": "Polygon" |
    "MultiPolygon", "coordinates": ...}``, with closed rings of ``(x, y)`` tuples in metres, so
    ``shapely.geometry.shape(g)`` and GeoPandas read it. An empty footprint is a Polygon with no
    rings.
    """

    __slots__ = ("_geo",)

    def __init__(self, geo_interface: dict[str, Any]) -> None:
        kind = geo_interface.get("type") if isinstance(geo_interface, dict) else None
        if kind not in ("Polygon", "MultiPolygon"):
            raise ValueError(
                "geo_interface: expected a GeoJSON Polygon or MultiPolygon dict, "
                f"got {geo_interface!r:.80}"
            )
        self._geo = {"type": kind, "coordinates": geo_interface.get("coordinates", [])}

    @property
    def __geo_interface__(self) -> dict[str, Any]:
        """The GeoJSON geometry dict."""
        return self._geo

    @property
    def type(self) -> str:
        """``"Polygon"`` or ``"MultiPolygon"``."""
        return self._geo["type"]

    @property
    def coordinates(self) -> list[Any]:
        """The GeoJSON coordinates: rings (Polygon) or polygons of rings (MultiPolygon)."""
        return self._geo["coordinates"]

    @property
    def is_empty(self) -> bool:
        """Whether the geometry has no ring."""
        return len(self._geo["coordinates"]) == 0

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Geometry):
            return NotImplemented
        return self._geo == other._geo

    __hash__ = None  # type: ignore[assignment]

    def __getstate__(self) -> dict[str, Any]:
        return self._geo

    def __setstate__(self, state: dict[str, Any]) -> None:
        self._geo = state

    def __repr__(self) -> str:
        rings = self._geo["coordinates"]
        if self.type == "Polygon":
            return f"<gvcover.Geometry Polygon with {len(rings)} rings>"
        return f"<gvcover.Geometry MultiPolygon with {len(rings)} polygons>"
