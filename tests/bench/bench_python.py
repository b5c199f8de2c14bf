#!/usr/bin/python3
"""Benchmark of the Python package ehss against ehss-cli (a benchmark, not a timed test).

1. Calling overhead: ehss.run of the 3-supply harmonic (median wall time of the Python call,
   with its signals kept, and with signals=False, which runs as the CLI does) against the CLI's in-process time (wall_time_s of `ehss-cli run harmonic
   --json`: the batch run, without process start and JSON printing) and the engine time the
   Python run itself reports (its metrics' wall_time_s).
2. Monte Carlo throughput: points per second of an N-point sweep (default 1000, vspc.alpha
   uniform(0.6,0.95)) through ehss.sweep(jobs=J) against `ehss-cli sweep --jobs J` (its
   "N points, J jobs, S s wall" line on stderr).
3. Dask (with --dask-samples M > 0, default 200): points per second of an M-point Monte Carlo
   through ehss.sweep(client=...) on a LocalCluster of 2 worker processes (1 thread each)
   against ehss.sweep(jobs=2), the cluster's start-up timed apart; the points must be identical.

Usage (from the source root, after building the ci preset):
  PYTHONPATH=build/ci/python /usr/bin/python3 tests/bench/bench_python.py \
      [--cli build/ci/app/cli/ehss-cli] [--repeat 15] [--samples 1000] [--jobs 2] [--experiment harmonic] [--dask-samples 200]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.path.join(here, "..", "..", "build", "ci", "app", "cli", "ehss-cli"))
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--experiment", default="harmonic", help="experiment of the Monte Carlo sweep")
    ap.add_argument("--dask-samples", type=int, default=200, help="points of the Dask comparison (0: skip it)")
    args = ap.parse_args()
    import ehss

    ehss.run("harmonic", supplies="vspc")  # warm-up: numpy import, page faults
    py_call, py_engine, py_bare, cli_engine = [], [], [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        r = ehss.run("harmonic")
        py_call.append(time.perf_counter() - t0)
        py_engine.append(r.metrics["wall_time_s"])
        t0 = time.perf_counter()
        ehss.run("harmonic", signals=False)
        py_bare.append(time.perf_counter() - t0)
        out = subprocess.run([args.cli, "run", "harmonic", "--json"], capture_output=True, text=True, check=True)
        cli_engine.append(json.loads(out.stdout)["wall_time_s"])
    med = statistics.median
    print("run harmonic, 3 supplies, %d ticks, median of %d:" % (r.ticks, args.repeat))
    print("  ehss.run (Python call, signals as numpy) %8.1f ms" % (1e3 * med(py_call)))
    print("  ehss.run engine (metrics wall_time_s)    %8.1f ms" % (1e3 * med(py_engine)))
    print("  ehss.run(signals=False) (Python call)    %8.1f ms" % (1e3 * med(py_bare)))
    print("  ehss-cli run in-process (wall_time_s)    %8.1f ms" % (1e3 * med(cli_engine)))
    print("  Python call vs the CLI in-process time: %+.1f %% with signals, %+.1f %% with signals=False"
          % (100.0 * (med(py_call) / med(cli_engine) - 1.0), 100.0 * (med(py_bare) / med(cli_engine) - 1.0)))

    spec = "uniform(0.6,0.95)"
    t0 = time.perf_counter()
    s = ehss.sweep(args.experiment, grid={"vspc.alpha": spec}, samples=args.samples, seed=1, jobs=args.jobs)
    py_s = time.perf_counter() - t0
    proc = subprocess.run([args.cli, "sweep", args.experiment, "--param", "vspc.alpha=" + spec, "--samples",
                           str(args.samples), "--seed", "1", "--jobs", str(args.jobs), "--json"],
                          capture_output=True, text=True, check=True)
    m = re.search(r"sweep: (\d+) points, (\d+) jobs, ([0-9.]+) s wall", proc.stderr)
    if not m:
        sys.exit("no timing line in the CLI's stderr: " + proc.stderr)
    cli_s = float(m.group(3))
    same = json.loads(proc.stdout)["points"] == s.points
    print("Monte Carlo %s, %d points, jobs=%d:" % (args.experiment, len(s.points), args.jobs))
    print("  ehss.sweep  %7.2f s  %7.2f points/s" % (py_s, len(s.points) / py_s))
    print("  ehss-cli    %7.2f s  %7.2f points/s" % (cli_s, int(m.group(1)) / cli_s))
    print("  points identical to the CLI's: %s" % same)
    if args.dask_samples > 0:
        same = bench_dask(ehss, args) and same
    return 0 if same else 1


def bench_dask(ehss, args):
    """ehss.sweep on a 2-worker LocalCluster against ehss.sweep(jobs=2); True if the points agree."""
    import distributed

    spec = dict(grid={"vspc.alpha": "uniform(0.6,0.95)"}, samples=args.dask_samples, seed=2)
    t0 = time.perf_counter()
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=40)
    client = distributed.Client(cluster)
    client.wait_for_workers(2)
    start_s = time.perf_counter() - t0
    try:
        ehss.sweep(args.experiment, grid={"vspc.alpha": [0.8]}, client=client)  # warm-up: workers import ehss
        t0 = time.perf_counter()
        d = ehss.sweep(args.experiment, client=client, **spec)
        dask_s = time.perf_counter() - t0
    finally:
        client.close()
        cluster.close()
    t0 = time.perf_counter()
    local = ehss.sweep(args.experiment, jobs=2, **spec)
    local_s = time.perf_counter() - t0
    same = d.points == local.points
    print("Monte Carlo %s, %d points, Dask LocalCluster (2 processes x 1 thread, %d shards) vs jobs=2:"
          % (args.experiment, len(d.points), d.document["shard"]["merged_files"]))
    print("  cluster start-up %7.2f s (not counted)" % start_s)
    print("  ehss.sweep(client=...)  %7.2f s  %7.2f points/s" % (dask_s, len(d.points) / dask_s))
    print("  ehss.sweep(jobs=2)      %7.2f s  %7.2f points/s" % (local_s, len(local.points) / local_s))
    print("  points identical: %s" % same)
    return same


if __name__ == "__main__":
    sys.exit(main())
