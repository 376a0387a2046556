"""Rudder design study: both methods agree on the angle needed; process pool and Dask give the same."""
import pytest
import yaml

from ocp.design import rudder_design, smallest_area
from shipsym.scenario.edit import edit_mapping
from shipsym.scenario.yamlfile import read_yaml

from ..conftest import SCENARIOS


@pytest.fixture(scope="module")
def short_spec(tmp_path_factory):
    d = tmp_path_factory.mktemp("design")
    data = read_yaml((SCENARIOS / "ocp_heading_wind.yaml").read_text())
    data = edit_mapping(data, {"ocp.horizon": "60 s", "ship": str(SCENARIOS / data["ship"]),
                               "compare": [str(SCENARIOS / c) for c in data["compare"]]})
    path = d / "ocp.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_rudder_design_on_a_dask_local_cluster_matches_the_process_pool(short_spec):
    distributed = pytest.importorskip("distributed")
    areas = [10.0, 112.5]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask = rudder_design(short_spec, areas, dask_address=cluster.scheduler_address)
    local = rudder_design(short_spec, areas)
    for a, b in zip(on_dask, local):
        assert a.area == b.area
        assert a.forcing_max_delta == pytest.approx(b.forcing_max_delta, rel=1e-9)
        assert a.ocp_max_delta == pytest.approx(b.ocp_max_delta, rel=1e-6)
    # a smaller rudder needs a larger angle, by both methods, and they agree
    assert local[0].forcing_max_delta > 5 * local[1].forcing_max_delta
    # over this short horizon the forcing holds psi exactly through the start-up transient (its peak sets the
    # max), while the optimal rudder lets psi err by hundredths of a degree there: agreement within 25 %
    for r in local:
        assert r.ocp_max_delta == pytest.approx(r.forcing_max_delta, rel=0.25)
    assert smallest_area(local) == 10.0
