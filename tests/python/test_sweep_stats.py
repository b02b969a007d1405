"""stats.csv and sweep --compare against values computed here, independently, with
NumPy and SciPy: the mean, the standard deviation (ddof 1), the Student t interval
(scipy.stats.t), the range of the runs (numpy's linear quantiles), Wilson's interval by
its closed form, and McNemar's exact test as a binomial sum (scipy.stats.binom). The
controls: each check would fail with a z quantile for t, ddof 0, or the wrong pairs.
SciPy's t quantile (Cephes' stdtri) is good to about 3e-11 relative (t(0.975, 9):
2.2621571627409915 against Boost's 2.2621571627982053, whose last digits the printed
tables confirm), hence the 1e-9 on the intervals."""
import math
from pathlib import Path

import formation
import numpy as np
import pytest
import scipy.stats as scipy_stats  # python3-scipy: README's first command installs it

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


@pytest.fixture(scope="module")
def filters(tmp_path_factory):
    out = tmp_path_factory.mktemp("filters") / "sweep"
    result = formation.sweep(WORLDS / "sweeps" / "safety_filters.yaml", out=out, jobs=2)
    return out, result


def test_every_metric_of_stats_csv_equals_scipy(filters):
    out, r = filters
    st = r["stats"]
    kinds = list(st["safety.type"])
    assert kinds == ["none", "cbf", "orca"]
    checked = 0
    for p, kind in enumerate(kinds):
        mine = (r["safety.type"] == kind) & (r["status"] == "ok")
        for m in ("time_to_goal", "control_effort", "contacts", "min_clearance_robot_robot", "path_length_total"):
            v = r[m][mine]
            v = v[np.isfinite(v)]
            n = len(v)
            assert st[m + "_n"][p] == n
            if n == 0:
                continue
            assert st[m + "_mean"][p] == pytest.approx(np.mean(v), rel=1e-12, abs=1e-12)
            assert st[m + "_median"][p] == pytest.approx(np.median(v), rel=1e-12, abs=1e-12)
            assert st[m + "_range_low"][p] == pytest.approx(np.quantile(v, 0.025), rel=1e-12, abs=1e-12)
            assert st[m + "_range_high"][p] == pytest.approx(np.quantile(v, 0.975), rel=1e-12, abs=1e-12)
            if n < 2:
                continue
            sd = np.std(v, ddof=1)
            assert st[m + "_sd"][p] == pytest.approx(sd, rel=1e-9, abs=1e-12)
            half = scipy_stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n)
            assert st[m + "_mean_low"][p] == pytest.approx(np.mean(v) - half, rel=1e-9, abs=1e-12)
            assert st[m + "_mean_high"][p] == pytest.approx(np.mean(v) + half, rel=1e-9, abs=1e-12)
            if sd > 0:
                z_half = 1.959963984540054 * sd / math.sqrt(n)
                assert abs(half - z_half) > 1e-6 * half  # a z interval would be caught
                checked += 1
            lo, hi = st[m + "_median_low"][p], st[m + "_median_high"][p]
            assert v.min() <= lo <= np.median(v) <= hi <= v.max()
    assert checked >= 6

    def wilson(k, n):
        z = 1.959963984540054
        phat = k / n
        centre = (phat + z * z / (2 * n)) / (1 + z * z / n)
        half = z * math.sqrt(phat * (1 - phat) / n + z * z / (4 * n * n)) / (1 + z * z / n)
        return max(0.0, centre - half), min(1.0, centre + half)

    for p, kind in enumerate(kinds):
        mine = r["safety.type"] == kind
        for rate, column in (("success", "expect_passed"), ("collision_free", "collision_free")):
            k = int(np.nansum(r[column][mine]))
            n = int(mine.sum())
            lo, hi = wilson(k, n)
            key = "success" if rate == "success" else rate
            assert st[key + "_low"][p] == pytest.approx(lo, abs=1e-15)
            assert st[key + "_high"][p] == pytest.approx(hi, abs=1e-15)
    # The filters differ: without one the wedge touches in most runs, with either it does not.
    assert st["collision_free_rate"][0] < 0.5 and st["collision_free_rate"][1] == 1 and st["collision_free_rate"][2] == 1


def test_paired_comparison_equals_scipy(filters):
    out, r = filters
    c = formation.compare_sweep(out, "safety.type", "none", "orca")
    rows = {(k, m): i for i, (k, m) in enumerate(zip(c["kind"], c["metric"]))}
    trial = r["trial"]
    none = r["safety.type"] == "none"
    orca = r["safety.type"] == "orca"
    # The pairs: the same trial (and so the same seed) under each filter.
    for metric in ("control_effort", "contacts"):
        a = np.array([r[metric][none & (trial == t)][0] for t in range(10)])
        b = np.array([r[metric][orca & (trial == t)][0] for t in range(10)])
        d = b - a
        i = rows[("metric", metric)]
        assert c["pairs"][i] == 10
        assert c["difference_mean"][i] == pytest.approx(d.mean(), rel=1e-12, abs=1e-12)
        half = scipy_stats.t.ppf(0.975, 9) * d.std(ddof=1) / math.sqrt(10)
        assert c["difference_low"][i] == pytest.approx(d.mean() - half, rel=1e-9, abs=1e-12)
        assert c["difference_high"][i] == pytest.approx(d.mean() + half, rel=1e-9, abs=1e-12)
        # The control: pairing each run with another trial's partner changes the sd of the
        # differences where both sides vary (the effort does; orca's contacts are all 0).
        if metric == "control_effort":
            assert np.std(a) > 0 and np.std(b) > 0
            assert c["difference_sd"][i] != pytest.approx((b[::-1] - a).std(ddof=1), rel=1e-3)
    # McNemar: b = runs only 'none' passed, c = only 'orca'; p = 2 P(X <= min(b, c)), X ~ Bin(b + c, 1/2).
    a = np.array([r["collision_free"][none & (trial == t)][0] for t in range(10)])
    b = np.array([r["collision_free"][orca & (trial == t)][0] for t in range(10)])
    only_a, only_b = int(((a == 1) & (b == 0)).sum()), int(((a == 0) & (b == 1)).sum())
    i = rows[("rate", "collision_free")]
    assert (c["a_only"][i], c["b_only"][i]) == (only_a, only_b)
    want = min(1.0, 2 * scipy_stats.binom.cdf(min(only_a, only_b), only_a + only_b, 0.5))
    assert c["p_mcnemar"][i] == pytest.approx(want, rel=1e-12)
    assert want < 0.05


def test_tables_are_the_same_bytes_at_any_job_count(tmp_path):
    """The bootstrap draws from its documented seed: stats.csv is the same at -j 1 and 2."""
    one = tmp_path / "one"
    two = tmp_path / "two"
    formation.sweep(WORLDS / "sweeps" / "safety_filters.yaml", out=one, jobs=1)
    formation.sweep(WORLDS / "sweeps" / "safety_filters.yaml", out=two, jobs=2)
    for name in ("runs.csv", "stats.csv"):
        assert (one / name).read_bytes() == (two / name).read_bytes()
    table = formation.sweep_table(one, "md", ["collision_free", "control_effort"])
    assert table.splitlines()[0].startswith("| safety.type | n | success [95% CI] | collision_free | control_effort |")
