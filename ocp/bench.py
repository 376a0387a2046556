"""The heading OCP's benchmark, run by `shipsym bench` through the `shipsym.benchmarks` entry point."""
from __future__ import annotations

#: what the reference machine measured (this project's 2-core machine, nothing else running): the 300 s OCP
REFERENCE_SOLVE_TIME = 0.5  # s


def run_ocp_benchmark() -> dict[str, float]:
    """The heading OCP, 300 s at 1 s intervals: solve time, iterations, time per iteration."""
    from shipsym import load_scenario
    from shipsym.extend import scenarios_dir, wait_for_background_builds

    from .heading import HeadingOCP, load_ocp_spec

    spec = load_ocp_spec(scenarios_dir() / "ocp_heading_wind.yaml")
    HeadingOCP(load_scenario(spec.ship), spec)
    wait_for_background_builds()  # the optimised interval map in the cache
    problem = HeadingOCP(load_scenario(spec.ship), spec)
    problem.solve()  # first solve builds CasADi's derivative functions
    res = problem.solve()
    per = res.solve_time / max(res.iterations, 1)
    print(f"\nheading OCP (KVLCC2, 6 DOF, {problem.N} intervals of {problem.h:g} s, {spec.substeps} RK4 steps each, "
          f"{spec.hessian} Hessian): IPOPT {res.status}, {res.iterations} iterations, {res.solve_time:.2f} s "
          f"({per:.2f} s/iteration; reference machine: {REFERENCE_SOLVE_TIME:g} s)")
    return {"ocp_s": res.solve_time}
