# The module under test comes from the build tree (ctest sets PYTHONPATH); the worlds from
# the source tree (FORMATION_WORLDS, set by ctest, or the worlds folder beside tests/).
import os
import pathlib

import pytest

WORLDS = pathlib.Path(os.environ.get("FORMATION_WORLDS", pathlib.Path(__file__).resolve().parents[2] / "worlds"))


@pytest.fixture
def worlds():
    return WORLDS
