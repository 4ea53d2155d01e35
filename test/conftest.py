"""The ``slow`` marker on long-running tests of modules that do not carry it themselves.

``make test-fast`` (``pytest -m "not slow and not ros"``) leaves them out.  Tests in
test_film.py, test_tilting_pad.py, test_damper.py, test_integrators.py and
test_film_derivatives.py are marked where they are defined; the ones below, each over 2 s on
two shared cores, are marked here by node id (a parametrised test by its function, or by one
parameter set).  A listed test that no longer exists is an error, so the list cannot go stale.
"""

import pytest

SLOW = (
    "test/test_simulation.py::test_cached_kernels_equal_fresh_compilation_and_python",  # 150 s
    "test/test_plots.py::test_plot_command_writes_non_blank_pngs",
    "test/test_cli_linear.py::test_modes_json_equals_core",
    "test/test_cli_simulate.py::test_sigint_leaves_a_valid_bag",
    "test/test_colcon.py::test_colcon_build_installs_executables_and_share_files",
    "test/test_shaft.py::test_pinned_pinned_mesh_convergence_rate[5.0-meshes1-2.0]",
    "test/test_simulation.py::test_small_unbalance_orbit_matches_linear_response_from_coefficients",
    "test/test_simulation.py::test_core_imports_nothing_from_ros",
    "test/test_simulation.py::test_jeffcott_rk4_step_is_converged_by_halving",
)


def pytest_collection_modifyitems(config, items):
    found = set()
    for item in items:
        for name in (item.nodeid, item.nodeid.split("[")[0]):
            if name in SLOW:
                item.add_marker(pytest.mark.slow)
                found.add(name)
    collected = {item.nodeid.split("::")[0] for item in items}
    stale = [n for n in SLOW if n.split("::")[0] in collected and n not in found]
    if stale:
        raise pytest.UsageError(f"conftest.py marks tests that do not exist: {stale}")
