"""Integrators: CVODES against RK4; a forcing that becomes singular during the run is stopped."""
import numpy as np
import pytest

from shipsym.errors import ForcingError
from shipsym.simulate import simulate

from .conftest import scenario_with


def test_cvodes_matches_rk4_on_the_towed_box(towed_box):
    a = simulate(towed_box, t_end=30.0, progress=False)
    b = simulate(towed_box, t_end=30.0, solver="cvodes", progress=False)
    np.testing.assert_allclose(b.t, a.t)
    np.testing.assert_allclose(b.states, a.states, rtol=0, atol=1e-6)


def test_forcing_that_becomes_singular_during_the_run_is_stopped():
    # pitch forced up to 90 deg: cos(theta) -> 0 and the Eq. 31 matrix loses rank on the way
    def edit(text):
        text = text.replace("    phi: {motion: constant, value: 0 deg}\n", "")
        text = text.replace("psi: {motion: constant, value: 15 deg}",
                            "theta: {motion: smooth_step, from: 0 deg, to: 90 deg, start: 1 s, duration: 10 s}")
        return text.replace("[force_x, force_y, moment_k, moment_n]", "[force_x, force_y, moment_m]")

    model = scenario_with("towed_box.yaml", edit)
    with pytest.raises(ForcingError, match=r"forcing became singular at t = [0-9.]+ s: the motion of forced DOF\(s\) theta"):
        simulate(model, progress=False)
