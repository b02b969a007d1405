"""The loader's warnings (docs/cli.md "Warnings") reach Python: in World.warnings and as
UserWarnings, once per load."""
import pathlib
import warnings

import formation

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_loader_warnings_reach_python():
    tight = str(ROOT / "worlds" / "lab" / "tight_wedge.yaml")
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        w = formation.load(tight)
        formation.load(w)  # a World given again is not warned about twice
    assert len(seen) == 1 and "tight_wedge.yaml:16:12: warning: formation: the slots of 'leader' and 'g1'" in str(seen[0].message)
    assert w.warnings == [str(seen[0].message)]
    assert formation.load(tight, set={"formation.spacing": 0.15}).warnings == []
