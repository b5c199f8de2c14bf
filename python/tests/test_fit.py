"""ehss.fit against ehss-cli fit --json: a recording of a known plant (ehss-cli run --record with
the bulk modulus and the valve flow gain off their nominal values) fitted from the nominal model
returns the truth (inside each 95 % interval once the recording carries measurement noise), the
same document as the CLI, and the CLI's messages for bad input."""
import _thread
import json
import threading
import time

import numpy as np
import pytest

import ehss
from test_run import cli_error

TRUTH = {"plant.bulk_modulus": 0.8e9, "valve.flow_gain": 1.05e-6}  # nominal 1e9 (-20 %), 8.8e-7 (+19 %)
TIMING = ("wall_s", "simulation_thread_s", "optimizer_s", "simulations_per_s")


def without_timing(doc):
    return {k: v for k, v in doc.items() if k not in TIMING}


@pytest.fixture(scope="module")
def recording(cli, tmp_path_factory):
    path = tmp_path_factory.mktemp("fit") / "multistep-vspc.csv"
    sets = [a for k, v in TRUTH.items() for a in ("--set", "%s=%r" % (k, v))]
    cli("run", "multistep", "--supply", "vspc", "--record", str(path), *sets)
    return str(path)


@pytest.fixture(scope="module")
def fitted(recording):
    return ehss.fit(recording, fit=list(TRUTH), start="nominal")


def add_noise(src, dst, seed):
    """A copy of a recording CSV with seeded white noise on x (5 um) and p1, p2, ps (0.05 bar):
    a rig-like measurement, so that the 95 % intervals have something to cover."""
    rng = np.random.default_rng(seed)
    sd = {"x_m": 5e-6, "p1_Pa": 5e3, "p2_Pa": 5e3, "ps_Pa": 5e3}
    lines = open(src).read().splitlines()
    head = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    cols = lines[head].split(",")
    noisy = {i: sd[c.split(".", 1)[1]] for i, c in enumerate(cols) if c.split(".", 1)[-1] in sd and "." in c}
    assert len(noisy) == 4, cols
    out = lines[:head + 1]
    for line in lines[head + 1:]:
        if line.startswith("#"):  # the trailer ("# end: N rows")
            out.append(line)
            continue
        v = line.split(",")
        for i, scale in noisy.items():
            v[i] = "%.9g" % (float(v[i]) + rng.normal(0.0, scale))
        out.append(",".join(v))
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


def test_fit_recovers_the_known_plant(fitted):
    # The noise-free recording is the model itself: each value comes back to the optimiser's
    # stopping tolerance (xtol 1e-4 of the scaled bounds nominal/3..3 nominal, up to 3e-4
    # relative; 3e-6 measured); the interval, from integrator-level residuals, is narrower than
    # that tolerance, so it is checked on the noisy recording below.
    assert fitted.converged, fitted.reason
    assert fitted.cost_after < 1e-6 * fitted.cost_before
    for key, truth in TRUTH.items():
        assert fitted.identifiable[key], fitted.parameters
        assert fitted.values[key] == pytest.approx(truth, rel=1e-4), key
    assert fitted.parameter_file == fitted.values
    (res,) = fitted.residuals
    assert res["lane"] == "vspc"
    assert res["rms_before"]["p1"] > 1e4 and res["rms_after"]["p1"] < 100.0  # bar-level -> below a millibar


def test_noisy_recording_truth_inside_the_interval(recording, tmp_path):
    # With measurement noise the interval means something: the truth lies inside it (seed 1;
    # seeds 2 and 3 too, checked when this test was written), the intervals are a fraction of a
    # per cent wide, and the residuals after the fit fall to the noise (0.05 bar).
    noisy = str(tmp_path / "noisy.csv")
    add_noise(recording, noisy, seed=1)
    r = ehss.fit(noisy, fit=list(TRUTH), start="nominal")
    assert r.converged, r.reason
    for key, truth in TRUTH.items():
        lo, hi = r.intervals[key]
        assert r.identifiable[key]
        assert lo <= truth <= hi, (key, r.values[key], lo, hi)
        assert 0 < (hi - lo) / truth < 0.02, (key, lo, hi)
        assert r.values[key] == pytest.approx(truth, rel=0.01)
    after = r.residuals[0]["rms_after"]
    assert 4.5e3 < after["p1"] < 5.5e3 and 4.5e3 < after["ps"] < 5.5e3, after


def test_fit_document_equals_cli(cli, recording, fitted):
    out = cli("fit", recording, *[a for k in TRUTH for a in ("--fit", k)], "--start", "nominal", "--json")
    assert without_timing(fitted.document) == without_timing(json.loads(out.stdout))


def test_fit_options_equal_cli(cli, recording, tmp_path):
    # Bounds, signals, weights, window, method and evaluations reach the core as the CLI's options.
    out = cli("fit", recording, "--fit", "plant.bulk_modulus=5e8:2e9", "--signals", "x,p1,p2", "--weights",
              "p1=2,x=0.5", "--window", "0.4", "--max-evals", "15", "--jobs", "1", "--set",
              "valve.flow_gain=1.05e-6", "--json", check=False)
    assert out.returncode in (0, 1), out.stderr
    r = ehss.fit([recording], fit={"plant.bulk_modulus": (5e8, 2e9)}, signals=("x", "p1", "p2"),
                 weights={"p1": 2, "x": 0.5}, window_s=0.4, max_evals=15, jobs=1,
                 params={"valve.flow_gain": 1.05e-6})
    assert without_timing(r.document) == without_timing(json.loads(out.stdout))
    r.save(tmp_path / "fitted.json")
    assert json.loads((tmp_path / "fitted.json").read_text()) == r.parameter_file


@pytest.mark.parametrize("cli_args,kwargs", [
    (["--fit", "no.such_key"], {"fit": "no.such_key"}),
    (["--fit", "plant.mass=-1:5"], {"fit": {"plant.mass": (-1, 5)}}),
    (["--fit", "plant.bulk_modulus=2e9:1e9"], {"fit": {"plant.bulk_modulus": (2e9, 1e9)}}),
    (["--fit", "supply.kind"], {"fit": ["supply.kind"]}),
    (["--fit", "plant.mass", "--lane", "fixed"], {"fit": "plant.mass", "lanes": "fixed"}),
    (["--fit", "plant.mass", "--signals", "x,q"], {"fit": "plant.mass", "signals": "x,q"}),
    (["--fit", "plant.mass", "--set", "plant.mass=-3"], {"fit": "plant.mass", "params": {"plant.mass": -3}}),
])
def test_bad_input_raises_value_error_with_cli_message(cli, recording, cli_args, kwargs):
    expected = cli_error(cli, "fit", recording, *cli_args)
    with pytest.raises(ValueError) as err:
        ehss.fit(recording, **kwargs)
    assert str(err.value) == expected


def test_missing_recording_message_equals_cli(cli, tmp_path):
    path = str(tmp_path / "none.mat")
    expected = cli_error(cli, "fit", path, "--fit", "plant.mass")
    with pytest.raises(ValueError) as err:
        ehss.fit(path, fit="plant.mass")
    assert str(err.value) == expected


@pytest.mark.parametrize("kwargs,words", [
    ({"window_s": 100.0}, ["window_s", "100", "s", "0.01", "60"]),
    ({"command_delay_ms": -1.0}, ["command_delay_ms", "-1", "ms", "10"]),
    ({"weights": {"p1": -2}}, ["weights p1", "-2", "1e+06"]),
    ({"method": "newton"}, ["method", "newton", "local, global"]),
    ({"start": "middle"}, ["start", "middle", "recording, nominal"]),
    ({"max_evals": -5}, ["max_evals", "-5", "1000000"]),
    ({"integrator": "euler"}, ["euler"]),
])
def test_bad_option_names_field_value_and_range(recording, kwargs, words):
    # The CLI names these by their options (--window, ...); the Python message by the argument.
    with pytest.raises(ValueError) as err:
        ehss.fit(recording, fit="plant.mass", **kwargs)
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_keyboard_interrupt_stops_a_fit(recording):
    # A global fit of 40000 evaluations takes far longer than a minute; Ctrl-C (interrupt_main)
    # after 0.5 s stops it at the next evaluation and raises KeyboardInterrupt. The bound is not
    # a speed requirement: a fit Ctrl-C did not stop would run all its evaluations.
    timer = threading.Timer(0.5, _thread.interrupt_main)
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ehss.fit(recording, fit=list(TRUTH), method="global", max_evals=40000, jobs=1)
    elapsed = time.perf_counter() - t0
    timer.join()
    assert elapsed < 60.0, "the fit was not stopped (%.1f s)" % elapsed
