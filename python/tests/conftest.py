"""Shared fixtures of the ehss package tests: the ehss-cli under test (EHSS_CLI, set by CMake)
and the CLI's JSON of the runs several tests compare against (run once per session)."""
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("EHSS_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("EHSS_CLI must name the ehss-cli executable (set by ctest), got %r" % path)

    def call(*args, check=True):
        proc = subprocess.run([path, *args], capture_output=True, text=True, timeout=300)
        if check and proc.returncode != 0:
            raise AssertionError("ehss-cli %s exited %d: %s" % (" ".join(args), proc.returncode, proc.stderr))
        return proc

    return call


@pytest.fixture(scope="session")
def cli_json(cli):
    def call(*args):
        return json.loads(cli(*args, "--json").stdout)

    return call


@pytest.fixture(scope="session")
def harmonic_cli_recording(cli, tmp_path_factory):
    """ehss-cli run harmonic --json --record FILE.csv: (its JSON, the CSV path)."""
    path = tmp_path_factory.mktemp("rec") / "harmonic.csv"
    out = cli("run", "harmonic", "--json", "--record", str(path))
    return json.loads(out.stdout), path


@pytest.fixture(scope="session")
def harmonic_run():
    import ehss

    return ehss.run("harmonic")
