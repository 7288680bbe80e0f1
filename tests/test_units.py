"""Tests of aerotraj.units: exact conversions at the edges, and errors that help."""

import math

import numpy as np
import pytest

from aerotraj import units
from aerotraj.units import UnitError, convert


def test_lengths_exact():
    assert convert(100.0, "yd", "ft") == 300.0
    assert convert(300.0, "ft", "in") == 3600.0
    assert convert(100.0, "yd", "in") == 3600.0
    assert convert(1.0, "ft", "in") == 12.0
    assert convert(1.0, "ft", "m") == 0.3048
    assert convert(1.0, "nmi", "m") == 1852.0
    assert convert(1.0, "mi", "ft") == 5280.0
    assert convert(2.5, "km", "m") == 2500.0


def test_angles():
    assert convert(180.0, "deg", "rad") == math.pi
    assert convert(math.pi, "rad", "deg") == 180.0
    assert convert(90.0, "deg/s", "rad/s") == pytest.approx(math.pi / 2, rel=1e-15)


def test_speeds_time_mass_force_density():
    assert convert(1.0, "kn", "m/s") == 1852.0 / 3600.0
    assert convert(3600.0, "km/h", "m/s") == 1000.0
    assert convert(60.0, "mph", "ft/s") == 88.0
    assert convert(1.0, "h", "min") == 60.0
    assert convert(1.0, "lbf", "N") == pytest.approx(4.4482216152605, rel=1e-15)
    # slug = lbf s^2/ft; 1 slug/ft^3 = 515.3788184 kg/m^3
    assert convert(1.0, "slug", "kg") == pytest.approx(4.4482216152605 / 0.3048, rel=1e-15)
    assert convert(0.0023769, "slug/ft^3", "kg/m^3") == pytest.approx(1.22500, rel=1e-4)


def test_dimensionless_and_same_unit():
    assert convert(0.25, "", "-") == 0.25
    assert convert(7.0, "ft", "ft") == 7.0


def test_arrays_and_sequences():
    x = np.array([0.0, 90.0, 180.0])
    y = convert(x, "deg", "rad")
    assert isinstance(y, np.ndarray)
    np.testing.assert_allclose(y, [0.0, math.pi / 2, math.pi], rtol=1e-15)
    np.testing.assert_array_equal(x, [0.0, 90.0, 180.0])  # input not modified
    np.testing.assert_array_equal(convert([1, 2], "yd", "ft"), [3.0, 6.0])


def test_unknown_unit_lists_units_of_same_dimension():
    with pytest.raises(UnitError) as info:
        convert(1.0, "ft", "feet")
    message = str(info.value)
    assert "'feet'" in message and "to_unit" in message
    assert "length" in message and "'yd'" in message and "'nmi'" in message
    assert "'deg'" not in message  # only units of the same dimension
    assert isinstance(info.value, ValueError)


def test_unknown_both_units_lists_all():
    with pytest.raises(UnitError, match="'furlong'.*angle.*length"):
        convert(1.0, "furlong", "fortnight")


def test_dimension_mismatch():
    with pytest.raises(UnitError, match=r"'ft' \(length\) to 's' \(time\)"):
        convert(1.0, "ft", "s")
    with pytest.raises(UnitError, match="dimensionless"):
        convert(1.0, "", "deg")


def test_constants():
    assert units.G_ENGLISH == 32.174
    assert units.G_SI == 9.80665
    assert units.FT == 0.3048
    assert units.YD == 3.0
    assert units.IN * 12 == 1.0
    assert units.DEG == math.pi / 180
    # the table agrees with the constants
    assert convert(1.0, "yd", "ft") == units.YD
    assert convert(1.0, "in", "ft") == units.IN
    assert convert(1.0, "deg", "rad") == units.DEG


def test_table_is_read_only():
    with pytest.raises(TypeError):
        units.UNITS["furlong"] = ("length", 201.168)
