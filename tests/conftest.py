"""Shared fixtures: the example script, the golden files, a derived project2 model."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"
PROJECT2 = ROOT / "examples" / "project2.al"
#: What every run of project2.al warns: its UNITS give q1 two units (issue 15, item 5).
PROJECT2_WARNING = (f"warning: {PROJECT2}:56:65: UNITS q1=rad/sec replaces q1=deg given "
                    "before; q1 is in rad/sec (the last unit holds, as in Autolev)\n")


@pytest.fixture(autouse=True, scope="session")
def private_cache(tmp_path_factory):
    """The tests never read or fill the user's model cache (see alrun/cache.py)."""
    folder = tmp_path_factory.mktemp("alrun-cache")
    patch = pytest.MonkeyPatch()
    patch.setenv("ALRUN_CACHE_DIR", str(folder))
    yield folder
    patch.undo()


@pytest.fixture(scope="session")
def project2():
    """PROJECT2.AL parsed, evaluated and built once for the whole session."""
    import alrun

    return alrun.load(PROJECT2)
