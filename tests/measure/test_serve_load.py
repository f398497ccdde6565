"""The serve load benchmark's summary: counts by status, median and p95 of the checked requests only."""

from derivations.measure.serve_load import summary


def test_the_summary_counts_statuses_and_times_only_the_checked_requests():
    results = [(200, float(i)) for i in range(1, 101)] + [(413, 999.0), (503, 999.0)]
    found = summary(results)
    assert found["statuses"] == {200: 100, 413: 1, 503: 1}
    assert found["median"] == 50.5 and found["p95"] == 95.0
