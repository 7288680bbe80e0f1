"""One set of CVODES options for every integration (simulate, batches, OCP re-simulation)."""
import pytest

from aerotraj.model import ModelInputError
from aerotraj.simulate import cvodes_options


def test_the_options_are_the_ones_asked_for():
    opts = cvodes_options(1e-9, 1e-11)
    assert opts["reltol"] == 1e-9 and opts["abstol"] == 1e-11
    assert opts["linear_multistep_method"] == "adams" and opts["quad_err_con"] is True
    assert cvodes_options(1e-6, 1e-8, max_steps=7, method="bdf", foo=1)["max_num_steps"] == 7
    assert cvodes_options(1e-6, 1e-8, method="bdf", foo=1)["foo"] == 1


@pytest.mark.parametrize("kwargs, name", [({"rtol": -1.0}, "rtol"), ({"atol": float("nan")}, "atol"),
                                          ({"max_steps": 0}, "max_steps"), ({"method": "rk4"}, "method")])
def test_bad_settings_name_the_argument(kwargs, name):
    args = {"rtol": 1e-8, "atol": 1e-10, **kwargs}
    with pytest.raises(ModelInputError, match=name):
        cvodes_options(**args)
