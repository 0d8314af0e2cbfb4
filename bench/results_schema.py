"""The one schema of bench/results/*.json, shared by bench/results_table.py and the check.

A file holds one machine's measurements at one commit (or a session's commits, named in
"commit"):

    {"schema": "buoy-bench-results/1",
     "machine": "2-vCPU AMD EPYC VM (KVM), AVX-512",   # the machine, in words
     "cpu": "AMD EPYC",                                # as the bench reports it
     "commit": "bcdf435",                              # the commit(s) measured
     "date": "2026-12-24",
     "command": "build/buoy bench --scaling ...",     # what produced the figures
     "note": "...",                                    # optional: what the runs compare
     "runs": [{"case": "seed20k", "method": "wcsph", "threads": 2, "simd": "avx3",
               "particles": 19440, "steps_per_s": 650.1, ...}],
     "original": {...}}                                # optional: a file's older layout, kept

Each run has "case" (a scene or a label), and the figures it measured under FIGURES' keys;
"method", "threads", "simd", "particles" and "settings" (the solver keys changed) where known.
"""

SCHEMA = "buoy-bench-results/1"
TOP_KEYS = {"schema", "machine", "cpu", "commit", "date", "command", "runs"}
OPTIONAL_TOP_KEYS = {"note", "original"}
FIGURES = {
    "steps_per_s": "steps per second (the median of the repeats)",
    "sim_seconds_per_wall_second": "simulated seconds per wall second",
    "ns_per_particle_step": "wall nanoseconds per fluid particle and step",
    "bytes_per_particle": "memory per fluid particle [bytes]",
    "ms_per_frame": "the renderer's wall milliseconds per frame",
    "wall_seconds": "wall seconds of a whole run",
    "speedup": "one figure of the run over another's (named in the case)",
}
RUN_KEYS = {"case", "method", "threads", "simd", "particles", "settings", "note"} | set(FIGURES)


def problems_of(document):
    """What is wrong with one file's document under the schema (an empty list if nothing)."""
    found = []
    if not isinstance(document, dict):
        return ["not a JSON object"]
    if document.get("schema") != SCHEMA:
        found.append(f"schema is not {SCHEMA!r}")
    for key in TOP_KEYS - document.keys():
        found.append(f"no {key!r}")
    for key in document.keys() - TOP_KEYS - OPTIONAL_TOP_KEYS:
        found.append(f"unknown key {key!r}")
    for key in ("machine", "cpu", "commit", "date", "command"):
        if key in document and not (isinstance(document[key], str) and document[key]):
            found.append(f"{key!r} is not a non-empty string")
    runs = document.get("runs", [])
    if not isinstance(runs, list) or not runs:
        found.append("'runs' is not a non-empty list")
        return found
    for k, run in enumerate(runs):
        if not isinstance(run, dict) or not isinstance(run.get("case"), str):
            found.append(f"runs[{k}]: no 'case'")
            continue
        for key in run.keys() - RUN_KEYS:
            found.append(f"runs[{k}]: unknown key {key!r}")
        if not any(isinstance(run.get(f), (int, float)) for f in FIGURES):
            found.append(f"runs[{k}]: no figure (one of {', '.join(FIGURES)})")
    return found
