"""Hypothesis: random arrays, shapes, numbers and strings into every entry point. Only the
documented exceptions come out (ValueError and its ScenarioError, TypeError for arguments of the
wrong type, OSError for paths); a Rust panic (pyo3_runtime.PanicException, a BaseException) or
anything else fails the test."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import gvcover
from conftest import CASE_5_2_1, SCENARIOS

DISKS = SCENARIOS / "gv-square.toml"
PTZ = gvcover.Scenario.load(CASE_5_2_1)
DISK = gvcover.Scenario.load(DISKS)
FAST = settings(
    max_examples=60,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
dtypes = st.sampled_from(
    [np.float64, np.float32, np.int64, np.int8, np.uint16, np.bool_, np.complex128, np.str_, object]
)


@st.composite
def arrays(draw, rows=6, dim=6):
    """Arrays of the right shape most of the time, of wrong shapes and dtypes otherwise."""
    shape = draw(
        st.one_of(
            st.just((rows, dim)),
            hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=7),
        )
    )
    dtype = draw(dtypes)
    if dtype in (np.float64, np.float32):
        return draw(hnp.arrays(dtype, shape, elements=st.floats(width=32 if dtype == np.float32 else 64)))
    if dtype == np.str_:
        return draw(hnp.arrays(dtype, shape, elements=st.text(max_size=3)))
    if dtype == object:
        return draw(hnp.arrays(dtype, shape, elements=st.one_of(st.none(), floats, st.text(max_size=2))))
    return draw(hnp.arrays(dtype, shape))


def near_state(draw, scenario):
    """The scenario's state with some entries replaced by random floats."""
    state = scenario.state
    k = draw(st.integers(0, state.size))
    flat = state.reshape(-1)
    for _ in range(k % 4):
        flat[draw(st.integers(0, state.size - 1))] = draw(floats)
    return flat.reshape(state.shape)


anything = st.one_of(
    st.none(),
    st.integers(),
    floats,
    st.text(max_size=20),
    st.lists(floats, max_size=8),
    st.lists(st.lists(floats, max_size=7), max_size=7),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


def only_documented(call):
    try:
        return call()
    except (ValueError, TypeError, OSError):
        return None


@FAST
@given(text=st.one_of(st.text(max_size=200), st.sampled_from([DISKS.read_text(), CASE_5_2_1.read_text()]).flatmap(
    lambda t: st.integers(0, len(t)).flatmap(lambda i: st.text(max_size=5).map(lambda s: t[:i] + s + t[i + len(s):]))
)))
def test_from_toml(text):
    try:
        sc = gvcover.Scenario.from_toml(text)
    except gvcover.ScenarioError as e:
        assert isinstance(e.problems, list) and e.problems
        assert all(isinstance(p["message"], str) for p in e.problems)
        return
    sc.evaluate()


@FAST
@given(path=st.one_of(st.text(max_size=40), st.binary(max_size=10), anything))
def test_load(path):
    only_documented(lambda: gvcover.Scenario.load(path))


@FAST
@given(data=st.data())
def test_with_state(data):
    scenario = data.draw(st.sampled_from([PTZ, DISK]))
    dim = 6 if scenario.sensor == "ptz" else 2
    value = data.draw(st.one_of(arrays(6, dim), anything, st.builds(lambda: None)))
    if data.draw(st.booleans()):
        value = near_state(data.draw, scenario)
    result = only_documented(lambda: scenario.with_state(value))
    if result is not None:
        ev = result.evaluate()
        assert np.isfinite(ev.H)


SIMS = {"ptz": gvcover.Simulation(PTZ), "disk": gvcover.Simulation(DISK)}


@FAST
@given(data=st.data())
def test_simulation_state_and_velocity(data):
    kind = data.draw(st.sampled_from(["ptz", "disk"]))
    sim = SIMS[kind]
    dim = 6 if kind == "ptz" else 2
    if data.draw(st.booleans()):
        value = data.draw(st.one_of(arrays(6, dim), anything))
        if data.draw(st.booleans()):
            value = near_state(data.draw, PTZ if kind == "ptz" else DISK)
        before = sim.state
        if only_documented(lambda: setattr(sim, "state", value)) is None and not np.array_equal(sim.state, before):
            # Refused: nothing changed. (Accepted: the state is the value.)
            assert np.array_equal(np.asarray(value, dtype=float), sim.state)
    else:
        v = data.draw(st.one_of(arrays(6, dim), anything))
        steps = sim.steps
        out = only_documented(lambda: sim.step(velocity=v))
        if out is None and v is not None:
            assert sim.steps in (steps, steps + 1)
    state = sim.state
    assert np.isfinite(state).all()
    # Whatever happened, the simulation still steps.
    sim.step()
    if np.abs(sim.state[:, :2]).max() > 1e5:
        sim.state = (PTZ if kind == "ptz" else DISK).state


@FAST
@given(duration=st.one_of(st.none(), floats, st.integers(-5, 10**15), anything))
def test_run_duration(duration):
    sim = SIMS["disk"]
    out = only_documented(lambda: sim.run(duration=duration, callback=lambda s: False))
    if out is not None:
        assert out.steps <= 1


@FAST
@given(n=st.one_of(st.none(), st.integers(-10, 10**6), anything))
def test_set_threads(n):
    try:
        only_documented(lambda: gvcover.set_threads(n))
        assert gvcover.get_threads() >= 1
    finally:
        gvcover.set_threads(None)


@FAST
@given(name=st.text(min_size=1, max_size=30).filter(lambda s: "/" not in s and s not in (".", "..")), force=anything)
def test_write(tmp_path_factory, name, force):
    res = RESULTS
    out = tmp_path_factory.mktemp("w") / name
    only_documented(lambda: res.write(out, force=force))


RESULTS = gvcover.Simulation(DISK).run(duration=0.2)


@FAST
@given(value=anything)
def test_constructors_refuse_what_they_cannot_use(value):
    only_documented(lambda: gvcover.Simulation(value))
    only_documented(lambda: gvcover.Geometry(value))
