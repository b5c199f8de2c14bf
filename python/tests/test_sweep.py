"""ehss.sweep against ehss-cli sweep --json: the same points, Pareto summary and header, a
Monte Carlo sample independent of jobs, the CLI's errors, and Ctrl-C stopping a sweep."""
import _thread
import threading
import time

import numpy as np
import pytest

import ehss
from test_run import cli_error, without_wall_time


def test_sweep_three_alphas_equals_cli(cli_json):
    expected = cli_json("sweep", "harmonic", "--param", "vspc.alpha=0.6,0.7,0.8", "--jobs", "1")
    s = ehss.sweep("harmonic", grid={"vspc.alpha": np.array([0.6, 0.7, 0.8])}, jobs=2)
    assert len(s.points) == 3
    assert [p["values"]["vspc.alpha"] for p in s.points] == [0.6, 0.7, 0.8]
    assert without_wall_time(s.points) == without_wall_time(expected["points"])
    assert without_wall_time(s.document) == without_wall_time(expected)
    assert s.pareto is not None and s.pareto == expected["pareto"]


def test_sweep_point_equals_a_run(cli_json):
    s = ehss.sweep("harmonic", grid={"vspc.alpha": [0.7]}, supplies=("vspc",))
    r = ehss.run("harmonic", params={"vspc.alpha": 0.7}, supplies=("vspc",))
    assert s.points[0]["supplies"]["vspc"]["energy_J"] == r.metrics["supplies"]["vspc"]["energy_J"]
    assert s.points[0]["supplies"]["vspc"]["rms_error_m"] == r.metrics["supplies"]["vspc"]["rms_error_m"]


def test_monte_carlo_equals_cli_and_does_not_depend_on_jobs(cli_json):
    expected = cli_json("sweep", "multistep", "--param", "vspc.alpha=uniform(0.6,0.95)", "--samples", "6",
                        "--seed", "7", "--supply", "vspc", "--jobs", "2")
    one = ehss.sweep("multistep", grid={"vspc.alpha": "uniform(0.6,0.95)"}, samples=6, seed=7,
                     supplies="vspc", jobs=1)
    two = ehss.sweep("multistep", grid={"vspc.alpha": "uniform(0.6,0.95)"}, samples=6, seed=7,
                     supplies="vspc", jobs=2)
    assert without_wall_time(one.document) == without_wall_time(expected)
    assert without_wall_time(two.document) == without_wall_time(one.document)


def test_sweep_dataframe():
    pd = pytest.importorskip("pandas")
    s = ehss.sweep("multistep", grid={"vspc.alpha": [0.6, 0.9]}, supplies=("fixed", "vspc"))
    df = s.to_dataframe()
    assert isinstance(df, pd.DataFrame)
    assert len(df) == 4  # 2 points x 2 supplies
    assert set(df["supply"]) == {"fixed", "vspc"}
    vspc = df[df["supply"] == "vspc"].sort_values("vspc.alpha")
    assert list(vspc["vspc.alpha"]) == [0.6, 0.9]
    assert list(vspc["energy_J"]) == [p["supplies"]["vspc"]["energy_J"] for p in s.points]


@pytest.mark.parametrize("spec", ["0.6,7", "1.0:0.5:0.1", "normal(0.8"])
def test_bad_axis_raises_value_error_with_cli_message(cli, spec):
    expected = cli_error(cli, "sweep", "harmonic", "--param", "vspc.alpha=" + spec)
    with pytest.raises(ValueError) as err:
        ehss.sweep("harmonic", grid={"vspc.alpha": spec})
    assert str(err.value) == expected


def test_sweep_shard():
    full = ehss.sweep("multistep", grid={"vspc.alpha": [0.6, 0.7, 0.8, 0.9]}, supplies="vspc")
    half = ehss.sweep("multistep", grid={"vspc.alpha": [0.6, 0.7, 0.8, 0.9]}, supplies="vspc", shard=(2, 2))
    assert [p["index"] for p in half.points] == [1, 3]
    assert half.points == [full.points[1], full.points[3]]


def test_keyboard_interrupt_stops_a_sweep():
    # 4990 points take minutes on 2 cores; Ctrl-C (simulated by interrupt_main) after 0.3 s
    # stops the sweep (no new point starts) and raises KeyboardInterrupt. The bound below is not a
    # speed requirement: a Ctrl-C that did not stop the sweep would run it to its end.
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ehss.sweep("harmonic", grid={"vspc.alpha": "0.5:0.999:0.0001"}, jobs=2)
    elapsed = time.perf_counter() - t0
    timer.join()
    assert elapsed < 60.0, "the sweep was not stopped (%.1f s)" % elapsed
    # The module is usable afterwards.
    assert ehss.sweep("multistep", grid={"vspc.alpha": [0.8]}, supplies="vspc").points[0]["ok"]
