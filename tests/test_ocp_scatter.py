"""The sparse assembly of the NLP derivatives: entries placed (and duplicates summed) as numpy's add.at does."""

import casadi as ca
import numpy as np
import pytest

from aerotraj.ocp.blocks import _scatter


@pytest.mark.parametrize("duplicates", [False, True])
def test_scatter_places_every_entry_where_numpy_does(duplicates):
    rng = np.random.default_rng(3)
    shape = (7, 5)
    cells = rng.permutation(shape[0] * shape[1])[:20]
    if duplicates:
        cells = np.concatenate([cells, cells[:6]])
    rows, cols = cells % shape[0], cells // shape[0]
    values = rng.normal(size=cells.size)
    v = ca.MX.sym("v", cells.size)
    M = ca.Function("M", [v], [_scatter(rows, cols, v, shape)])(values)
    expected = np.zeros(shape)
    np.add.at(expected, (rows, cols), values)
    assert np.asarray(ca.densify(M)) == pytest.approx(expected, abs=1e-15)
    assert M.nnz() == np.unique(cells).size


def test_scatter_of_nothing_is_an_empty_matrix_of_the_shape():
    M = _scatter(np.zeros(0, int), np.zeros(0, int), ca.MX(0, 1), (3, 4))
    assert M.shape == (3, 4) and M.nnz() == 0
