#!/usr/bin/env python3
"""Runs an optctl sweep as N Ray tasks and merges their shards.

Each task runs ``optctl sweep SWEEP --shard I/N --out TMP --jobs J --quiet`` (the I-th of N
disjoint slices of the runs, see docs/sweeps.md) in a temporary folder on its node and
returns the folder's files; the driver writes them to ``OUT.shards/I`` and runs ``optctl
sweep merge`` on them, which writes into OUT exactly the files of the unsharded run
(runs.csv and traces.csv byte for byte, summary.json, sweep.json and the figures recomputed
from the merged rows). No shared file system is needed for the results; the sweep file, the
files it names (base scenario, URDF) and the optctl binary must exist at the same absolute
paths on every node (a shared checkout, or an image).

Usage::

    python examples/python/ray_sweep.py fixtures/sweeps/two-link-lhs.toml --out result \\
        --shards 8                              # a local Ray cluster with 2 CPUs
    python examples/python/ray_sweep.py SWEEP --out DIR --shards 64 --address auto \\
        --optctl /opt/optctl/bin/optctl         # join a running cluster

Exit status: 0 on success, 1 when a shard or the merge fails (its stderr is printed), 2 on
bad arguments.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import ray

Files = Dict[str, bytes]


def read_tree(root: Path) -> Files:
    """The files under ``root`` by relative path."""
    out: Files = {}
    for p in sorted(root.rglob("*")):
        if p.is_file():
            out[p.relative_to(root).as_posix()] = p.read_bytes()
    return out


def write_tree(root: Path, files: Files) -> None:
    """Writes ``files`` (relative path -> bytes) under ``root``."""
    for rel, data in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data)


def run_shard(optctl: str, sweep: str, i: int, n: int, jobs: int) -> Tuple[int, str, Files]:
    """Runs shard ``i`` of ``n``: (exit code, stderr, the files of its folder)."""
    with tempfile.TemporaryDirectory(prefix=f"optctl-shard{i}-") as tmp:
        out = Path(tmp) / "shard"
        cmd = [optctl, "sweep", sweep, "--out", str(out), "--jobs", str(jobs),
               "--shard", f"{i}/{n}", "--quiet"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        files = read_tree(out) if p.returncode == 0 else {}
        return p.returncode, p.stderr, files


def parse_args(argv: Optional[List[str]]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(
        description="Run an optctl sweep as Ray tasks (one per shard) and merge the shards.")
    ap.add_argument("sweep", help="the sweep file (docs/sweeps.md)")
    ap.add_argument("--out", required=True, help="output folder of the merged sweep (created)")
    ap.add_argument("--shards", type=int, default=4, help="number of shards = Ray tasks (4)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="threads per shard (--jobs of optctl sweep), also the task's num_cpus (1)")
    ap.add_argument("--address", default=None,
                    help="Ray cluster to join ('auto' or host:port); default: start a local "
                         "cluster with --num-cpus CPUs")
    ap.add_argument("--num-cpus", type=int, default=2, help="CPUs of the local cluster (2)")
    ap.add_argument("--optctl", default=None,
                    help="path of the optctl binary (default: optctl on PATH)")
    a = ap.parse_args(argv)
    if a.shards < 1 or a.jobs < 1 or a.num_cpus < 1:
        ap.error("--shards, --jobs and --num-cpus must be at least 1")
    exe = a.optctl or shutil.which("optctl")
    if exe is None or not os.access(exe, os.X_OK):
        ap.error(f"optctl binary not found or not executable: {exe or 'optctl on PATH'}")
    a.optctl = str(Path(exe).resolve())
    if not Path(a.sweep).is_file():
        ap.error(f"{a.sweep}: no such sweep file")
    a.sweep = str(Path(a.sweep).resolve())
    return a


def main(argv: Optional[List[str]] = None) -> int:
    a = parse_args(argv)
    out = Path(a.out)
    shard_root = out.with_name(out.name + ".shards")
    if shard_root.exists():
        shutil.rmtree(shard_root)
    start = time.monotonic()
    if a.address is None:
        ray.init(num_cpus=a.num_cpus, include_dashboard=False, log_to_driver=False)
    else:
        ray.init(address=a.address, log_to_driver=False)
    try:
        task = ray.remote(num_cpus=a.jobs)(run_shard)
        refs = [task.remote(a.optctl, a.sweep, i, a.shards, a.jobs) for i in range(a.shards)]
        results = ray.get(refs)
    finally:
        ray.shutdown()
    failed = [(i, rc, err) for i, (rc, err, _) in enumerate(results) if rc != 0]
    for i, rc, err in failed:
        print(f"ray_sweep: shard {i}/{a.shards} exited {rc}:\n{err}", file=sys.stderr)
    if failed:
        return 1
    dirs = []
    for i, (_, _, files) in enumerate(results):
        d = shard_root / str(i)
        write_tree(d, files)
        dirs.append(str(d))
    p = subprocess.run([a.optctl, "sweep", "merge", *dirs, "--out", str(out)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        print(f"ray_sweep: optctl sweep merge exited {p.returncode}:\n{p.stderr}",
              file=sys.stderr)
        return 1
    sys.stdout.write(p.stdout)
    print(f"ray_sweep: {a.shards} shards on Ray in {time.monotonic() - start:.1f} s, "
          f"merged into {out} (shards in {shard_root})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
