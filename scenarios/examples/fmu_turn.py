"""The 35° turn as an FMU, run by FMPy
====================================

The KVLCC2's 35° starboard turning circle exported as an FMI 2.0 FMU (Co-Simulation and Model Exchange, the
compiled model inside, no Python), then run by FMPy twice: in Co-Simulation, where the FMU's own RK4 takes
the scenario's 0.1 s steps, and in Model Exchange, where FMPy's CVode integrates the FMU's derivatives. Both
tracks are compared with `shipsym run` of the same scenario. The same file runs in any FMI importer: OSP's
libcosim, a bridge simulator, Simulink or Dymola.

    python scenarios/examples/fmu_turn.py
"""
import tempfile
from pathlib import Path

import fmpy
import numpy as np
from matplotlib.figure import Figure

import shipsym

# sphinx_gallery_start_ignore
try:
    HERE = Path(__file__).resolve().parent
except NameError:  # run by the documentation's gallery, which runs each example in its own folder
    HERE = Path.cwd()
# sphinx_gallery_end_ignore
SCENARIOS = HERE.parent

sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
sc = sc.replace(simulation=sc.simulation.replace(t_end=600.0, solver="rk4"))
res = shipsym.simulate(shipsym.ShipModel(sc))
L = sc.vessel.particular("lpp", "vessel")

with tempfile.TemporaryDirectory() as tmp:
    path = shipsym.export_fmu(sc, Path(tmp) / "turn.fmu")
    variables = fmpy.read_model_description(str(path)).modelVariables
    inputs = ", ".join(v.name for v in variables if v.causality == "input")
    print(f"{path.name}: {len(variables)} variables; inputs {inputs}")
    runs = {kind: fmpy.simulate_fmu(str(path), fmi_type=kind, stop_time=600.0, output_interval=0.5,
                                    relative_tolerance=1e-8, output=["x", "y", "psi", "propeller_thrust"])
            for kind in ("CoSimulation", "ModelExchange")}

for kind, out in runs.items():
    t = out["time"]
    # Model Exchange also reports the events (the rudder's kinks): keep the last row at each output time
    on_grid = np.r_[t[1:] != t[:-1], True] & np.isclose(t / 0.5, np.round(t / 0.5))
    dx = np.hypot(out["x"][on_grid] - res["x"], out["y"][on_grid] - res["y"]).max()
    print(f"{kind}: the track within {dx:.1e} m of shipsym run's (Lpp {L:.0f} m)")

# the two tracks on top of each other
fig = Figure(figsize=(5.5, 5.5))
ax = fig.add_subplot()
ax.plot(res["y"] / L, res["x"] / L, lw=4, alpha=0.35, label="shipsym run")
ax.plot(runs["CoSimulation"]["y"] / L, runs["CoSimulation"]["x"] / L, "--", label="FMU in FMPy (Co-Simulation)")
ax.plot(runs["ModelExchange"]["y"] / L, runs["ModelExchange"]["x"] / L, ":", label="FMU in FMPy (Model Exchange)")
ax.set(xlabel="y / Lpp (east)", ylabel="x / Lpp (north)", aspect="equal", title="KVLCC2, 35° to starboard")
ax.legend(loc="lower right")
