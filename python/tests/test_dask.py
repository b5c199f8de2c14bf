"""ehss.sweep(client=...) on a Dask LocalCluster (2 worker processes, loopback): the points equal
a local ehss.sweep and ehss-cli sweep --json exactly; a bad client is refused; Ctrl-C cancels
the tasks; ehss.merge equals ehss-cli merge."""
import _thread
import json
import threading
import time

import distributed  # Debian python3-distributed; missing, the suite fails (never skips)
import pytest

import ehss
from test_run import cli_error, without_wall_time

ALPHAS = [0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]


@pytest.fixture(scope="module")
def client():
    # Workers are processes importing ehss from this process's PYTHONPATH (set by ctest).
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=40)
    c = distributed.Client(cluster, timeout=60)
    try:
        c.wait_for_workers(2, timeout=60)
        yield c
    finally:
        c.close(timeout=30)
        cluster.close(timeout=30)


def sweep_doc_without_shard(doc):
    d = dict(without_wall_time(doc))
    d.pop("shard")
    return d


def test_dask_sweep_equals_local_and_cli(client, cli_json):
    args = dict(grid={"vspc.alpha": ALPHAS})  # the three supplies
    dask = ehss.sweep("harmonic", client=client, **args)
    local = ehss.sweep("harmonic", jobs=2, **args)
    cli = cli_json("sweep", "harmonic", "--param", "vspc.alpha=" + ",".join(repr(a) for a in ALPHAS), "--jobs", "2")
    assert [p["index"] for p in dask.points] == list(range(len(ALPHAS)))
    assert dask.points == local.points  # exactly: every float bit for bit
    assert dask.points == cli["points"]
    assert dask.missing == [] and dask.pareto == local.pareto == cli["pareto"]
    assert sweep_doc_without_shard(dask.document) == sweep_doc_without_shard(local.document)
    # 9 points over 2 single-thread workers: min(9, 4 x 2) = 8 shards, merged.
    assert dask.document["shard"] == {"index": 1, "count": 1, "merged_files": 8}


def test_dask_monte_carlo_equals_local(client):
    args = dict(grid={"vspc.alpha": "uniform(0.6,0.95)"}, samples=3, seed=5, supplies="vspc",
                experiment="multistep")
    assert ehss.sweep(client=client, **args).points == ehss.sweep(jobs=1, **args).points


@pytest.mark.parametrize("bad", ["tcp://127.0.0.1:8786", 2, object()])
def test_client_of_a_wrong_type_is_refused(bad):
    with pytest.raises(TypeError, match="client must be a dask.distributed.Client.*got " + type(bad).__name__):
        ehss.sweep("harmonic", grid={"vspc.alpha": [0.7]}, client=bad)


def test_closed_client_is_refused(client):
    c = distributed.Client(client.cluster)  # a second client of the test's cluster, then closed
    c.close()
    with pytest.raises(ValueError, match="not running"):
        ehss.sweep("harmonic", grid={"vspc.alpha": [0.7]}, client=c)


def test_bad_input_is_refused_before_any_task(client, cli):
    expected = cli_error(cli, "sweep", "harmonic", "--param", "vspc.alpha=0.6,7")
    with pytest.raises(ValueError) as err:
        ehss.sweep("harmonic", grid={"vspc.alpha": [0.6, 7]}, client=client)
    assert str(err.value) == expected
    with pytest.raises(ValueError, match="shard and client"):
        ehss.sweep("harmonic", grid={"vspc.alpha": [0.7]}, client=client, shard=(1, 2))


def test_merge_equals_cli_merge(cli, tmp_path):
    files = []
    for i in (1, 2, 3):
        path = tmp_path / ("shard%d.json" % i)
        out = cli("sweep", "multistep", "--param", "vspc.alpha=0.6,0.7,0.8,0.9", "--supply", "vspc",
                  "--shard", "%d/3" % i, "--json")
        path.write_text(out.stdout)
        files.append(str(path))
    expected = json.loads(cli("merge", *files, "--json").stdout)
    assert ehss.merge(files).document == expected
    # Documents (dicts and SweepResults) merge as their files do.
    shards = [ehss.sweep("multistep", grid={"vspc.alpha": [0.6, 0.7, 0.8, 0.9]}, supplies="vspc", shard=(i, 3))
              for i in (1, 2, 3)]
    assert ehss.merge(shards).points == expected["points"]
    assert ehss.merge([s.document for s in shards[:2]]).missing == [2]
    with pytest.raises(ValueError, match="different study"):
        other = ehss.sweep("multistep", grid={"vspc.alpha": [0.6, 0.7]}, supplies="vspc", shard=(2, 2))
        ehss.merge([shards[0], other])
    with pytest.raises(TypeError, match="a dict, a SweepResult or a path"):
        ehss.merge([42])


def test_keyboard_interrupt_cancels_the_tasks(client):
    # 500 points of 3 lanes (~15 s on 2 idle workers, minutes on a busy machine); Ctrl-C
    # (interrupt_main) after 1 s raises KeyboardInterrupt at once (the wait polls every 50 ms)
    # and leaves the scheduler with no task of the study: the queued shards are cancelled, the one
    # running on each worker finishes there and is dropped. No speed is asserted: the interrupt
    # is seen by the scheduler's task count below.
    timer = threading.Timer(1.0, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ehss.sweep("harmonic", grid={"vspc.alpha": "0.5:0.999:0.001"}, client=client)
    timer.join()

    def tasks(dask_scheduler):
        return len(dask_scheduler.tasks)

    deadline = time.monotonic() + 120  # a running shard (63 points) finishes on a busy machine
    while client.run_on_scheduler(tasks) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert client.run_on_scheduler(tasks) == 0
    # The client works afterwards.
    assert ehss.sweep("multistep", grid={"vspc.alpha": [0.8]}, supplies="vspc", client=client).points[0]["ok"]
