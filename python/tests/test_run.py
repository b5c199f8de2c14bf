"""ehss.parameters / ehss.run against ehss-cli list / run: same metadata, bit-identical metrics,
signals equal to the CLI's recording of the same run, the CLI's error messages."""
import json
import os
import threading
import time

import numpy as np
import pytest

import ehss


def without_wall_time(obj):
    """The run's JSON less its wall-clock figures (the only keys that differ between two runs)."""
    if isinstance(obj, dict):
        return {k: without_wall_time(v) for k, v in obj.items() if "wall" not in k}
    if isinstance(obj, list):
        return [without_wall_time(v) for v in obj]
    return obj


def test_parameters_equal_cli_list(cli_json):
    listed = cli_json("list")["parameters"]
    mine = {p["key"]: p for p in ehss.parameters()}
    assert len(mine) == len(listed)
    for p in listed:
        assert p["key"] in mine, p["key"]
        for field in ("default", "unit", "min", "max", "description"):
            assert mine[p["key"]][field] == p[field], (p["key"], field)


def test_experiments_are_the_builtins(cli_json):
    assert ehss.experiments() == cli_json("list")["experiments"]


def test_run_harmonic_metrics_equal_cli_bit_for_bit(cli_json, harmonic_run):
    expected = without_wall_time(cli_json("run", "harmonic"))
    got = without_wall_time(harmonic_run.metrics)
    # Python floats from the CLI's JSON text (17 significant digits) equal the engine's doubles.
    assert got == expected
    assert harmonic_run.metrics["wall_time_s"] > 0


def test_run_with_params_controller_and_supply_equals_cli(cli_json):
    expected = cli_json("run", "multistep", "--set", "vspc.alpha=0.8", "--controller", "smc",
                        "--supply", "vspc", "--profile", "nonideal")
    r = ehss.run("multistep", params={"vspc.alpha": 0.8}, controller="smc", supplies=("vspc",),
                 profile="nonideal")
    assert without_wall_time(r.metrics) == without_wall_time(expected)
    assert r.supplies == ["vspc"]


def test_experiment_file_path(cli_json):
    path = os.path.join(os.path.dirname(__file__), "..", "..", "resources", "experiments", "harmonic-alpha-0.7.json")
    expected = cli_json("run", path, "--supply", "load_sensing")
    r = ehss.run(path, supplies="load_sensing")
    assert without_wall_time(r.metrics) == without_wall_time(expected)
    assert r.metrics["alpha"] == 0.7


def test_signal_shapes_are_ticks(harmonic_run):
    ticks = harmonic_run.ticks
    duration = harmonic_run.metrics["duration_s"]
    # 1 kHz control rate: one sample per tick of the 15 s experiment (and the tick at its end).
    assert abs(ticks - duration * 1000) <= 1
    for supply in ("fixed", "vspc", "load_sensing"):
        lane = harmonic_run.signals[supply]
        for name, a in lane.items():
            assert a.dtype == np.float64, name
            assert a.shape == (ticks,), (supply, name)
    assert harmonic_run.units["p1_Pa"] == "Pa"
    assert harmonic_run.units["x_m"] == "m"
    e = harmonic_run.signals["vspc"]["e_m"]
    np.testing.assert_array_equal(e, harmonic_run.signals["vspc"]["x_m"] - harmonic_run.signals["vspc"]["xd_m"])


def test_signals_equal_cli_recording(harmonic_cli_recording, harmonic_run):
    _, path = harmonic_cli_recording
    rec = ehss.load_recording(path)
    assert rec["complete"]
    assert len(rec["columns"]["t_s"]) == harmonic_run.ticks
    # The CSV writes %.9g: 9 significant digits, a relative error below 5e-9.
    for supply in ("fixed", "vspc", "load_sensing"):
        for name in ("x_m", "p1_Pa", "ps_Pa"):
            np.testing.assert_allclose(harmonic_run.signals[supply][name], rec["columns"][supply + "." + name],
                                       rtol=1e-8, atol=1e-15, err_msg=supply + "." + name)
    np.testing.assert_allclose(harmonic_run.signals["fixed"]["t_s"], rec["columns"]["t_s"], rtol=1e-8, atol=1e-15)
    assert rec["units"]["vspc.p1_Pa"] == "Pa"
    assert rec["header"]["experiment"] == "harmonic"


def test_dataframe_has_the_recording_columns(harmonic_cli_recording, harmonic_run):
    pd = pytest.importorskip("pandas")
    _, path = harmonic_cli_recording
    df = harmonic_run.to_dataframe()
    assert isinstance(df, pd.DataFrame)
    rec = ehss.load_recording(path)
    assert list(df.columns) == list(rec["columns"])
    assert len(df) == harmonic_run.ticks
    np.testing.assert_array_equal(df["load_sensing.x_m"].to_numpy(), harmonic_run.signals["load_sensing"]["x_m"])


def test_replay_equals_cli(cli_json, harmonic_cli_recording):
    _, path = harmonic_cli_recording
    assert ehss.replay(path) == cli_json("replay", str(path))


def cli_error(cli, *args):
    proc = cli(*args, check=False)
    assert proc.returncode == 2, proc.stderr
    line = proc.stderr.strip().splitlines()[-1]
    assert line.startswith("ehss-cli: ")
    return line[len("ehss-cli: "):]


@pytest.mark.parametrize("key,value", [("vspc.alpha", 5), ("plant.mass", -1.5), ("no.such_key", 1)])
def test_bad_param_raises_value_error_with_cli_message(cli, key, value):
    expected = cli_error(cli, "run", "harmonic", "--set", "%s=%r" % (key, value))
    with pytest.raises(ValueError) as err:
        ehss.run("harmonic", params={key: value})
    assert str(err.value) == expected
    assert key in str(err.value)


def test_out_of_range_message_names_key_value_unit_range():
    spec = {p["key"]: p for p in ehss.parameters()}["vspc.alpha"]
    with pytest.raises(ValueError) as err:
        ehss.run("harmonic", params={"vspc.alpha": 5})
    msg = str(err.value)
    assert "vspc.alpha" in msg and "5" in msg
    assert spec["unit"] in msg
    assert ("%g" % spec["max"]) in msg


@pytest.mark.parametrize("kwargs,cli_args", [
    ({"controller": "lqr"}, ["--controller", "lqr"]),
    ({"supplies": ("fixed", "electric")}, ["--supply", "electric"]),
    ({"experiment": "no-such-experiment"}, []),
])
def test_bad_choice_raises_value_error_with_cli_message(cli, kwargs, cli_args):
    experiment = kwargs.pop("experiment", "harmonic")
    expected = cli_error(cli, "run", experiment, *cli_args)
    with pytest.raises(ValueError) as err:
        ehss.run(experiment, **kwargs)
    assert str(err.value) == expected


@pytest.fixture(scope="module")
def long_harmonic(tmp_path_factory):
    """The harmonic reference for 150 s: one run of about half a second (one engine call)."""
    path = tmp_path_factory.mktemp("long") / "harmonic-150s.json"
    path.write_text(json.dumps({"id": "harmonic-150s", "title": "harmonic, 150 s", "duration_s": 150,
                                "reference": {"type": "builtin", "id": "harmonic"}}))
    return str(path)


def middle_half(a, b):
    return a + 0.25 * (b - a), b - 0.25 * (b - a)


def test_run_releases_the_gil(long_harmonic):
    # While another thread is inside one ehss.run call, this thread keeps executing Python
    # bytecode. With the GIL held for the call it could not: none of its time stamps would fall
    # in the middle half of the call. An ordering check, not a speed one (no rate is asserted).
    box = {}
    entered = threading.Event()

    def work():
        entered.set()
        box["in"] = time.perf_counter()
        box["r"] = ehss.run(long_harmonic, signals=False)
        box["out"] = time.perf_counter()

    t = threading.Thread(target=work)
    t.start()
    entered.wait()
    stamps = []
    while t.is_alive():
        stamps.append(time.perf_counter())
        for _ in range(1000):  # some bytecode between stamps
            pass
    t.join()
    assert box["r"].ok
    lo, hi = middle_half(box["in"], box["out"])
    assert any(lo < s < hi for s in stamps), "no bytecode ran in the middle half of the call: the GIL was held"


def test_two_threads_run_in_parallel(long_harmonic):
    # Two Python threads in ehss.run at once: the second starts its call before the first's
    # ends, and the first ends before the second: the calls overlap. While a call held the GIL
    # they could not: the second thread could run bytecode only outside the first's call (before
    # it, or after it returned; then its own call would hold the first's return stamp until it
    # ended). Both give the results of one thread alone.
    box = {}
    first_in = threading.Event()

    def first():
        first_in.set()
        box["a_in"] = time.perf_counter()
        box["a"] = ehss.run(long_harmonic, signals=False)
        box["a_out"] = time.perf_counter()

    def second():
        first_in.wait()
        time.sleep(0.2)  # into the first call (about 0.5 s on this machine, longer when busy)
        box["b_in"] = time.perf_counter()
        box["b"] = ehss.run(long_harmonic, signals=False)
        box["b_out"] = time.perf_counter()

    threads = [threading.Thread(target=first), threading.Thread(target=second)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert box["b_in"] < box["a_out"] < box["b_out"], box
    alone = without_wall_time(ehss.run(long_harmonic, signals=False).metrics)
    assert without_wall_time(box["a"].metrics) == alone
    assert without_wall_time(box["b"].metrics) == alone


def test_run_without_signals_keeps_metrics(harmonic_run):
    r = ehss.run("harmonic", signals=False)
    assert without_wall_time(r.metrics) == without_wall_time(harmonic_run.metrics)
    assert r.supplies == ["fixed", "vspc", "load_sensing"]
    with pytest.raises(RuntimeError):
        r.signals


def test_supply_given_twice_is_refused():
    with pytest.raises(ValueError, match="vspc.*twice"):
        ehss.run("harmonic", supplies=("vspc", "vspc"))


def test_run_state_is_the_machine_s(harmonic_run):
    # The run state machine's verdict, as ehss-cli run --json gives it: a whole run is complete,
    # its events go from the start to the finish on the experiment clock.
    assert harmonic_run.complete
    assert harmonic_run.state == "finished_complete"
    kinds = [e["kind"] for e in harmonic_run.events]
    assert kinds[0] == "start" and kinds[-1] == "finish"
    assert harmonic_run.events[-1]["t_s"] == harmonic_run.metrics["duration_s"]
    assert harmonic_run.events[-1]["clock"] == "experiment"
    assert harmonic_run.metrics["planned_duration_s"] == 15.0
