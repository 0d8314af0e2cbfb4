#!/usr/bin/env python3
"""A run killed with SIGKILL at ten moments drawn from a fixed seed, resumed with --resume after
each, ends with the frames, CSVs and VTK files of a run never interrupted, bit for bit
(summary.json and the checkpoint, which hold wall-clock times, aside). The scene has two
nozzles and a floating body clear of the walls (tests/scenes/nozzle_float.json).

Usage: kill_resume.py BUOY"""
import filecmp
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

SCENE = "tests/scenes/nozzle_float.json"
KILLS = 10


def fail(why):
    print("FAIL:", why)
    sys.exit(1)


def compared_files(folder):
    return sorted(f for f in os.listdir(folder) if f.endswith((".vtu", ".pvd", ".csv")))


def main():
    buoy = sys.argv[1]
    work = tempfile.mkdtemp()
    whole, killed = os.path.join(work, "whole"), os.path.join(work, "killed")
    start = time.monotonic()
    subprocess.run([buoy, "run", SCENE, "--out", whole, "--quiet"], check=True)
    whole_seconds = time.monotonic() - start
    frames = len([f for f in os.listdir(whole) if f.startswith("particles_")])
    frame_seconds = whole_seconds / frames
    # The moments, from a fixed seed: attempt k is killed once frame f_k is on disk, after a
    # further fraction of a frame's wall time, so that the kills land all through a frame's
    # work (the step, the files, the checkpoint) whatever else loads the machine.
    rng = random.Random(20261224)
    targets = sorted(rng.sample(range(2, frames - 8), KILLS))
    delays = [rng.uniform(0.0, 0.9) for _ in range(KILLS)]
    landed = 0
    for k, (target, delay) in enumerate(zip(targets, delays)):
        resume = os.path.exists(os.path.join(killed, "checkpoint.bin"))
        run = subprocess.Popen([buoy, "run", SCENE, "--out", killed, "--quiet"] +
                               (["--resume"] if resume else []))
        frame_file = os.path.join(killed, f"particles_{target:05d}.vtu")
        while not os.path.exists(frame_file) and run.poll() is None:
            time.sleep(0.001)
        time.sleep(delay * frame_seconds)
        if run.poll() is not None:
            fail(f"attempt {k} ended (exit {run.returncode}) before its kill after frame {target}")
        run.send_signal(signal.SIGKILL)
        run.wait()
        landed += 1
        on_disk = len([f for f in os.listdir(killed) if f.startswith("particles_")])
        print(f"killed attempt {k} ({'resumed' if resume else 'fresh'}) {delay:.2f} frames "
              f"after frame {target}: {on_disk} frames on disk")
    resume = os.path.exists(os.path.join(killed, "checkpoint.bin"))
    subprocess.run([buoy, "run", SCENE, "--out", killed, "--quiet"] +
                   (["--resume"] if resume else []), check=True)
    names = compared_files(whole)
    if compared_files(killed) != names:
        fail(f"the killed run has files {sorted(set(compared_files(killed)) ^ set(names))} "
             "that the whole run has not, or lacks them")
    if len([n for n in names if n.startswith("particles_")]) < 20:
        fail(f"only {len(names)} files compared")
    for name in names:
        if not filecmp.cmp(os.path.join(whole, name), os.path.join(killed, name), shallow=False):
            fail(f"{name} differs after {landed} kills")
    leftovers = [f for f in os.listdir(killed) if f not in names and
                 f not in ("summary.json", "checkpoint.bin", "container.vtu")]
    print(f"ok: {landed} SIGKILLs at moments from a fixed seed ({whole_seconds:.1f} s whole "
          f"run, {frames} frames): {len(names)} files identical; other files left: "
          f"{leftovers or 'none'}")


main()
