"""Which coefficients a turning circle depends on, and how sure it is
==================================================================

The KVLCC2's 35° starboard turn: the exact derivatives of its tactical diameter and advance with respect to
the hull's yaw coefficients, the rudder and the propeller (forward AD through the run, the event time
included), normalised and ranked; then a 5 % uncertainty of N'_v and N'_r (correlated) propagated to the
tactical diameter, to first order and by a Monte Carlo of 500 turns integrated together by the batch.

    python scenarios/examples/sensitivity.py
"""
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

import shipsym
from shipsym.analysis.uncertainty import covariance

# sphinx_gallery_start_ignore
try:
    HERE = Path(__file__).resolve().parent
except NameError:  # run by the documentation's gallery, which runs each example in its own folder
    HERE = Path.cwd()
# sphinx_gallery_end_ignore
SCENARIOS = HERE.parent

sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
sc = sc.replace(simulation=sc.simulation.replace(t_end=700.0))  # past the 180° heading change
wrt = ["mmg_hull.N_v", "mmg_hull.N_r", "rudder.area", "rudder.epsilon", "propeller.speed", "mmg_hull.Y_v"]
s = shipsym.sensitivities(sc, ["tactical_diameter", "advance"], wrt)
print(s.table())
for name, value in s.ranking("tactical_diameter"):
    print(f"tactical diameter: {name:<16} {value:+.3f}")

names = ["mmg_hull.N_v", "mmg_hull.N_r"]
mean = s.parameter_values[:2]
cov = covariance(0.05 * np.abs(mean), np.array([[1.0, -0.6], [-0.6, 1.0]]))
p = shipsym.propagate(sc, ["tactical_diameter"], names, mean, cov, samples=500, seed=1, integrator="batch")
low, high = p.monte_carlo_interval()[0]
print(f"tactical diameter {p.nominal[0]:.3f} Lpp: sigma {p.first_order_std[0]:.4f} (first order), "
      f"{p.monte_carlo_std()[0]:.4f} (Monte Carlo); 95 % interval [{low:.3f}, {high:.3f}] Lpp")

# the normalised sensitivities as bars, and the Monte Carlo's tactical diameters
fig = Figure(figsize=(9, 3.6))
ax, hist = fig.subplots(1, 2)
order = [name for name, _ in s.ranking("tactical_diameter")]
ax.barh(order[::-1], [s.normalised[0, s.wrt.index(n)] for n in order[::-1]])
ax.set(xlabel="d ln(tactical diameter) / d ln(parameter)", title="35° turn, KVLCC2")
hist.hist(p.samples[:, 0], bins=30)
hist.axvline(p.nominal[0], color="k")
hist.set(xlabel="tactical diameter / Lpp", title="N'_v, N'_r ± 5 %: 500 turns")
fig.tight_layout()
