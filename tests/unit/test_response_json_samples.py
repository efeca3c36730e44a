"""The samples the response's JSON keeps (``report/response_json.stored_samples``,
docs/results.md): at most 401, every k-th from the first,
``k = ceil((T - 1) / 400)``."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.report.response_json import MAX_JSON_SAMPLES, stored_samples


@pytest.mark.parametrize(
    ("count", "stride", "kept"),
    [(1, 1, 1), (3, 1, 3), (401, 1, 401), (402, 2, 201), (801, 2, 401), (802, 3, 268),
     (20721, 52, 399)],
)  # fmt: skip
def test_every_k_th_sample_at_most_401(count, stride, kept):
    keep = stored_samples(count)
    assert MAX_JSON_SAMPLES == 401
    np.testing.assert_array_equal(keep, np.arange(0, count, stride))
    assert keep.size == kept <= 401
    assert count - 1 - keep[-1] < stride  # the last stored sample is within k of the end
