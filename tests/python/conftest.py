"""Shared set-up of the Python module's tests: the module from the build tree (PYTHONPATH,
set by ctest), the repository's scenes, and the buoy command beside it."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("BUOY_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SMALL_DAM = SOURCE / "tests" / "scenes" / "small_dam.json"
SMALL_BODIES = SOURCE / "tests" / "scenes" / "small_bodies.json"


@pytest.fixture
def buoy_cli():
    path = os.environ.get("BUOY_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("the buoy command is not built (BUOY_CLI)")
    return path
