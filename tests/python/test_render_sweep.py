import formation
import numpy as np
import pytest

pytestmark = pytest.mark.skipif(not formation.has_renderer, reason="built without the renderer")


def test_render_gives_an_rgb_array(worlds):
    img = formation.render(worlds / "paper.yaml", size=(320, 200))
    assert img.shape == (200, 320, 3) and img.dtype == np.uint8
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 10  # a picture, not a blank


def test_figure_writes_the_png_it_returns(worlds, tmp_path):
    from PIL import Image
    out = tmp_path / "fig.png"
    img = formation.figure(formation.load(worlds / "paper.yaml", set={"time.duration": 20}), out=out, at=[0, 10, 20],
                           size=(400, 300))
    assert np.array_equal(np.asarray(Image.open(out).convert("RGB")), img)


def test_sweep_returns_the_runs_table(worlds, tmp_path):
    sweep = tmp_path / "s.yaml"
    sweep.write_text("base: %s\nvary:\n  controller.beta: [0.5, 2]\ntrials: 2\n" % (worlds / "sweeps" / "random_field.yaml"))
    runs = formation.sweep(sweep, out=tmp_path / "out", jobs=2)
    assert list(runs["run"]) == [0, 1, 2, 3]
    assert list(runs["controller.beta"]) == [0.5, 0.5, 2, 2]
    assert len(runs["stats"]["point"]) == 2
    assert (tmp_path / "out" / "runs.csv").exists()


def test_import_maps_no_gl_until_something_is_drawn(worlds):
    import subprocess
    import sys
    code = ("import formation\n"
            "before = 'libOSMesa' in open('/proc/self/maps').read()\n"
            "formation.render(%r, size=(64, 64))\n"
            "after = 'libOSMesa' in open('/proc/self/maps').read()\n"
            "print(before, after)\n" % str(worlds / "paper.yaml"))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "True"]  # the second shows the check sees OSMesa when it is there
