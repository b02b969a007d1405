# The module under test comes from the build tree (ctest sets PYTHONPATH); the worlds from
# the source tree (FORMATION_WORLDS, set by ctest, or the worlds folder beside tests/).
import os
import pathlib

import pytest

WORLDS = pathlib.Path(os.environ.get("FORMATION_WORLDS", pathlib.Path(__file__).resolve().parents[2] / "worlds"))


@pytest.fixture
def worlds():
    return WORLDS


def pytest_sessionfinish(session, exitstatus):
    """A file whose every test was skipped (a module-level skip mark, say) exits 77, which
    ctest reports as Skipped; pytest's own 0 would read as Passed."""
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if exitstatus != 0 or reporter is None:
        return
    ran = sum(len(reporter.stats.get(k, [])) for k in ("passed", "failed", "error", "xfailed", "xpassed"))
    if ran == 0 and reporter.stats.get("skipped"):
        session.exitstatus = 77
