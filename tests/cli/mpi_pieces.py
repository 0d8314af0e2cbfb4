#!/usr/bin/env python3
"""`parallel.output: "per_process"`: every process of a split run writes its own piece of each
frame (`particles_NNNNN_pK.vtu`, listed by rank 0's `particles_NNNNN.pvtu`) and of each
checkpoint (`checkpoint_pK_S.bin`, listed by rank 0's `checkpoint.bin`), on
tests/scenes/split_dam.json (1,800 particles over an obstacle onto a floating ball).

- The .pvtu frames read back with VTK's reader: every particle once, one piece per process,
  and on the scalar path the same particles, bit for bit (matched by id), as one process's
  frames; the probes, loads and bodies byte for byte as one process's.
- --resume from the pieces: 3 processes to t = 0.1 s, then 2 (rank 0 merges the pieces), and
  2 then 2 (each process reads its own): every frame as one uninterrupted process's. The pieces alternate between two sets, so a set damaged after its
  checkpoint was superseded (a run stopped while writing the next) does not matter, and a
  damaged piece of the current set is refused with one message naming it (exit 2). A single
  process is told to resume such a checkpoint with mpirun (exit 2).

Usage: mpi_pieces.py BUOY
"""
import glob
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import vtk

from mpi_checks import (bitwise, check, command, environment, finish, frame_fields, read_frame,
                        same_bytes)

SCENE = "tests/scenes/split_dam.json"
TIMEOUT = 300


def launch(buoy, processes, scene, out, extra=()):
    # The scalar reference path: the same sums on any number of processes.
    return subprocess.run(command(buoy, processes, [scene, "--out", out] + list(extra), "scalar"),
                          env=environment("scalar"), capture_output=True, text=True,
                          timeout=TIMEOUT)


def run(buoy, processes, scene, out, extra=()):
    p = launch(buoy, processes, scene, out, extra)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        raise SystemExit(f"FAIL: {processes} processes exited {p.returncode}")
    return out


def pvtu(path):
    """The frame's fields and its number of pieces."""
    r = vtk.vtkXMLPUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return frame_fields(r.GetOutput()), r.GetNumberOfPieces()


def frames_as_one(out, reference):
    """How many of the .pvtu frames in out hold one process's particles bit for bit."""
    written = sorted(glob.glob(f"{out}/particles_*.pvtu"))
    return sum(bitwise(pvtu(f)[0], r) for f, r in zip(written, reference)), len(written)


def main():
    buoy = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        scene = json.load(open(SCENE))
        scene["parallel"] = {"output": "per_process"}
        pieces_scene = f"{tmp}/pieces.json"
        json.dump(scene, open(pieces_scene, "w"))

        one = run(buoy, 1, SCENE, f"{tmp}/one")
        reference = [read_frame(f) for f in sorted(glob.glob(f"{one}/particles_*.vtu"))]
        particles = len(reference[0]["id"])
        csvs = ["probes.csv", "loads.csv", "bodies.csv"]

        for n in (2, 3):
            out = run(buoy, n, pieces_scene, f"{tmp}/split{n}")
            written = sorted(glob.glob(f"{out}/particles_*.pvtu"))
            read = [pvtu(f) for f in written]
            whole = all(len(f["id"]) == particles and len(np.unique(f["id"])) == particles and
                        count == n for f, count in read)
            check(len(written) == len(reference) and whole,
                  f"{n} processes: {len(written)} .pvtu frames of {n} pieces each, every "
                  f"particle once in each")
            same = sum(bitwise(f, r) for (f, _), r in zip(read, reference))
            check(same == len(reference),
                  f"{n} processes: {same} of {len(reference)} frames bit for bit as one "
                  f"process's")
            equal = [f for f in csvs if same_bytes(f"{one}/{f}", f"{out}/{f}")]
            check(len(equal) == len(csvs), f"{n} processes: {equal} byte for byte as one "
                  f"process's")
            listed = open(f"{out}/particles.pvd").read().count(".pvtu")
            summary = json.load(open(f"{out}/summary.json"))
            check(listed == len(written) and summary["partition"]["output"] == "per_process" and
                  not os.path.exists(f"{out}/particles_00000.vtu"),
                  f"{n} processes: particles.pvd lists {listed} .pvtu frames; no gathered frame")
            sets = sorted(os.path.basename(f) for f in glob.glob(f"{out}/checkpoint_p*.bin"))
            check(len(sets) == 2 * n, f"{n} processes: checkpoint pieces {sets}")

        # --resume from the pieces, on another number of processes and on the same.
        for first in (3, 2):
            out = run(buoy, first, pieces_scene, f"{tmp}/resumed{first}",
                      ["--duration", "0.1"])
            run(buoy, 2, pieces_scene, out, ["--resume"])
            same, count = frames_as_one(out, reference)
            equal = [f for f in csvs if same_bytes(f"{one}/{f}", f"{out}/{f}")]
            check(same == count == len(reference) and len(equal) == len(csvs),
                  f"{first} processes to t = 0.1 s, then --resume on 2: {same} of "
                  f"{len(reference)} frames bit for bit, {equal} byte for byte as one "
                  f"process's whole run")

        # The set of pieces a checkpoint does not list may be in any state (the next one,
        # half written when a run stopped): --resume reads only the listed set.
        stopped = run(buoy, 2, pieces_scene, f"{tmp}/stopped", ["--duration", "0.1"])
        frames = len(glob.glob(f"{stopped}/particles_*.pvtu"))
        other = 1 - frames % 2  # the set the checkpoint does not list
        for k in (0, 1):
            with open(f"{stopped}/checkpoint_p{k}_{other}.bin", "wb") as f:
                f.write(b"half written")
        p = launch(buoy, 1, pieces_scene, stopped, ["--resume"])
        check(p.returncode == 2 and "mpirun" in p.stderr,
              f"one process --resume from pieces: exit {p.returncode}, {p.stderr.strip()!r}")
        run(buoy, 2, pieces_scene, stopped, ["--resume"])
        same, count = frames_as_one(stopped, reference)
        check(same == count == len(reference),
              f"--resume with the other set of pieces damaged: {same} of {len(reference)} "
              f"frames as one process's")

        # A damaged piece of the listed set: one message naming it, exit 2 everywhere.
        damaged = run(buoy, 2, pieces_scene, f"{tmp}/damaged", ["--duration", "0.1"])
        frames = len(glob.glob(f"{damaged}/particles_*.pvtu"))
        piece = f"{damaged}/checkpoint_p1_{frames % 2}.bin"
        data = bytearray(open(piece, "rb").read())
        data[len(data) // 2] ^= 0xFF
        open(piece, "wb").write(data)
        p = launch(buoy, 2, pieces_scene, damaged, ["--resume"])
        messages = [l for l in p.stderr.splitlines() if l.startswith("buoy:")]
        check(p.returncode == 2 and len(messages) == 1 and piece in messages[0] and
              "checksum" in messages[0],
              f"--resume with a damaged piece: exit {p.returncode}, messages {messages}")

    return finish()


if __name__ == "__main__":
    sys.exit(main())
