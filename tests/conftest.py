"""Shared fixtures (the example geometries, seeded random workspace states) and the slow tests.

``python3 -m pytest -m "not slow"`` is the fast subset for the edit-test loop: every module is
still exercised, the tests listed in :data:`SLOW` (each of them several seconds, most of them
whole 20 s scenarios, compiler runs or subprocesses) are left out. The full suite stays the
command that counts.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ansmc import Geometry
from ansmc.kinematics import sample_workspace
from ansmc.runtime import cache_dir

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples" / "geometries"


def share_firmware_caches(cache: Path) -> None:
    """Make the firmware's caches in the private ansmc cache ``cache`` the session's (``$ANSMC_CACHE``,
    else ``~/.cache/ansmc``): newlib's libm and the objects of the generated C and the plant, compiled
    once per compiler, flags (and source) (the firmware Makefile's ``LIBM_CACHE`` and ``OBJ_CACHE``);
    a private cache compiled the host's and a target's libm again, 1.5 CPU s each."""
    cache.mkdir(parents=True, exist_ok=True)
    for name in ("newlib", "objects"):
        session = cache_dir() / name
        session.mkdir(parents=True, exist_ok=True)
        (cache / name).symlink_to(session, target_is_directory=True)


@pytest.fixture(scope="session")
def table_i() -> Geometry:
    return Geometry.table_i()


@pytest.fixture(scope="session", params=["table_i", "asymmetric"])
def geom(request: pytest.FixtureRequest) -> Geometry:
    """Each example robot: the paper's, and an asymmetric one with a mixed branch."""
    return Geometry.from_toml(EXAMPLES / f"{request.param}.toml")


@pytest.fixture(scope="session")
def states(geom: Geometry) -> tuple[np.ndarray, np.ndarray]:
    """120 random poses (m, m, rad) clear of singularities, and joint rates (rad/s)."""
    rng = np.random.default_rng(12345)
    X = sample_workspace(geom, 120, rng, half_width=(0.04, 0.04, 0.3))
    return X, rng.normal(0.0, 1.0, (120, 3))


#: Test ids (file::name, without parameters: every parametrisation) marked ``slow``.
SLOW: frozenset[str] = frozenset({
    "test_dynamics.py::test_the_stored_simplifications_are_what_sympy_gives",
    # the slowest of the fast subset (measured 2026-12-16, loaded machine: 10-60 s each)
    "test_certificate.py::test_certificate_markdown",
    "test_certificate.py::test_custom_claim_is_checked",
    "test_backends_agree.py::test_every_backend_raises_the_same",
    "test_backends_agree.py::test_valid_inputs_agree",
    "test_runtime.py::test_metadata_matches_casadi_and_library",
    "test_interop.py::test_closed_loop_response_matches_ode5",
    "test_regressor.py::test_regressor_times_parameters_is_the_model",
    "test_properties.py::test_mass_matrix_is_symmetric_positive_definite",
    "test_properties.py::test_free_motion_conserves_energy",
    "test_properties.py::test_dM_minus_2C_is_skew_symmetric",
    # test_bench.py
    "test_bench.py::test_bench_json_structure",
    # test_certificate.py
    "test_certificate.py::test_variant_certificate_holds",
    "test_certificate.py::test_paper_claim_fails_negative_control",
    "test_certificate.py::test_variant_costs_little",
    "test_certificate.py::test_firmware_check_agrees_with_the_monitor",
    # test_cli_errors.py
    "test_cli_errors.py::test_fuzz_1000_malformed_files",
    "test_cli_errors.py::test_fuzz_as_real_processes",
    # test_codegen.py
    "test_codegen.py::test_strict_compile",
    "test_codegen.py::test_makefile_builds_both_libraries_and_the_example_runs",
    "test_codegen.py::test_cmake_snippet_builds_with_add_subdirectory",
    "test_codegen.py::test_regeneration_is_byte_identical_across_processes",
    # test_component.py
    "test_component.py::test_hostile_inputs_on_the_host",            # a C build per controller and precision
    "test_component.py::test_hostile_inputs_on_the_emulated_m4f",
    "test_component.py::test_consumer_cmake_project_builds_against_the_installed_package",
    "test_component.py::test_generate_writes_the_component_of_a_non_paper_robot",
    # test_figures.py
    "test_figures.py::test_save_figures",
    "test_figures.py::test_save_figures_smc_only",
    "test_figures.py::test_figure_object",
    "test_figures.py::test_neural_figures_without_smc",
    "test_figures.py::test_no_pyplot_state",
    "test_figures.py::test_consistent_colours",
    # test_fuzz.py
    "test_fuzz.py::test_fuzz_the_compiled_functions",
    # test_generate.py
    "test_generate.py::test_every_example_regenerates_and_agrees_with_pinocchio",
    "test_generate.py::test_unchanged_robot_is_cached_and_a_changed_one_is_rederived",
    "test_generate.py::test_float_build_of_a_mixed_branch_robot",
    "test_generate.py::test_a_late_failure_is_a_fail_row_not_a_traceback",
    # test_hardening.py
    "test_hardening.py::test_closed_loop_rejects_a_nonfinite_start",
    "test_hardening.py::test_firmware_step_returns_the_status_of_a_rejected_input",
    "test_hardening.py::test_closed_loop_reports_the_step_that_diverged",
    # test_identify.py
    "test_identify.py::test_short_log_identifies_the_inertial_base_parameters",
    "test_identify.py::test_consistent_estimate_is_feasible_where_ols_is_not",
    "test_identify.py::test_cli_identifies_from_a_log_file_and_writes_the_robot_file",
    "test_identify.py::test_mujoco_plant_takes_the_controllers_model_from_another_robot_file",
    "test_trajectory_file.py::test_firmware_follows_a_trajectory_file",
    "test_trajectory_file.py::test_sweep_follows_a_trajectory_file",
    # test_interop.py
    "test_interop.py::test_mujoco_ordering_and_model_plant",
    "test_interop.py::test_mujoco_loop_closure",
    "test_interop.py::test_mujoco_result_layout",
    "test_interop.py::test_mujoco_asymmetric_geometry",
    "test_interop.py::test_draw_mujoco_run",
    # test_interrupts.py
    "test_interrupts.py::test_interrupt_midway",
    "test_interrupts.py::test_an_interrupted_sweep_keeps_its_finished_runs",
    "test_interrupts.py::test_an_interrupted_dask_sweep_closes_its_cluster",
    "test_interrupts.py::test_random_interrupts",
    # test_lyapunov.py
    "test_lyapunov.py::test_vdot_nonpositive_when_the_assumptions_hold",
    "test_lyapunov.py::test_paper_case_reports_where_vdot_is_positive",
    "test_lyapunov.py::test_smc_monitor_is_the_sliding_energy",
    "test_lyapunov.py::test_skew_term_vanishes_along_the_run",
    "test_lyapunov.py::test_ad_rate_equals_eq27",
    "test_lyapunov.py::test_monitor_functions_along_a_run",
    "test_lyapunov.py::test_write_lyapunov",
    "test_lyapunov.py::test_figure_panels",
    "test_lyapunov.py::test_markdown",
    # test_lyapunov_map.py
    "test_lyapunov_map.py::test_a_row_is_the_monitor_of_the_run",
    "test_lyapunov_map.py::test_small_map_command",
    # test_mcu_install.py
    "test_mcu_install.py::test_mcu_runs_from_an_installed_wheel",
    # test_mcu_libm.py
    "test_mcu_libm.py::test_picolibc_libm_differs_from_newlib_only_in_double_exp",
    # test_mcu_targets.py
    "test_mcu_targets.py::test_target_agrees_with_host",
    "test_mcu_targets.py::test_figures_are_measured",
    "test_mcu_targets.py::test_firmware_loop_is_the_python_scenario",
    "test_mcu_targets.py::test_cli_json_has_the_figures",
    "test_mcu_targets.py::test_another_robot_runs_through_the_same_firmware",
    # test_notebooks.py
    "test_notebooks.py::test_notebook_runs_from_a_clean_kernel",
    # test_outputs.py
    "test_outputs.py::test_generate_into_an_earlier_output_changes_only_that_folder",
    "test_outputs.py::test_generate_never_touches_the_project",
    # test_record.py
    "test_record.py::test_committed_record_is_fresh",
    "test_record.py::test_record_content",                             # the whole derivation record, 6 s
    "test_record.py::test_cli_derive_writes_record_for_a_geometry_file",
    "test_record.py::test_cli_verify_exit_status",
    "test_record.py::test_python_dash_m_works",
    # test_runtime.py
    "test_runtime.py::test_double_c_equals_casadi",
    "test_runtime.py::test_float_c_within_1e5_of_casadi",
    "test_runtime.py::test_parallel_processes_share_the_cache",
    "test_runtime.py::test_a_truncated_closed_loop_is_rebuilt_and_runs",
    "test_runtime.py::test_a_cached_closed_loop_is_loaded_without_building_the_graph",
    # test_sim.py
    "test_sim.py::test_ordering_of_the_controllers_on_every_joint",
    "test_sim.py::test_committed_reproduction_is_fresh",
    "test_sim.py::test_numpy_reference_loop_agrees_with_the_compiled_step",
    "test_sim.py::test_c_backend_reproduces_table_iii",
    # test_sweep.py
    "test_sweep.py::test_local_and_dask_give_identical_tables",
    "test_sweep.py::test_cli_writes_table_and_summary",
})


#: Files whose tests build in a folder of the checkout that other files' tests build in too
#: (``ansmc mcu`` builds the paper's robot in firmware/ itself): one xdist group, so one process
#: at a time. Every other file is its own group (``--dist loadgroup`` in pyproject.toml).
SHARED_FOLDERS = {file: "firmware" for file in ("test_mcu.py", "test_mcu_targets.py", "test_mcu_libm.py")}
#: Files whose tests share no fixture and no folder: each test is a group of its own, so that their
#: long tests (the notebooks, 10-90 s each) run side by side.
INDEPENDENT = {"test_notebooks.py"}
#: The longest xdist groups, longest first, with their seconds (the sum of their tests' setup, call
#: and teardown) in a fresh-cache run of the full suite on a fresh clone (2 cores, 2026-12-16 16:00,
#: 845 passed in 5:42 with the machine otherwise idle; firmware: its first build, newlib's libm for
#: 8 platforms included).
#: They are handed to the workers first (longest processing time first; ``--no-loadscope-reorder``
#: in pyproject.toml keeps this order):
#: xdist's own order, by number of tests, started the one-test groups (notebook 04, 85 s) last, so
#: that one worker ran them alone at the end. The other groups follow in collection order (in which
#: pytest's grouping of the session's parametrised fixtures, ``geom``, sets a few short groups among
#: these). test_mcu_install (22 s) and test_trajectory_file (29 s) left the list when their
#: firmware builds took the session's compiled objects (8 and 6 s), test_cli_errors (17 s) when the
#: figures' process started only after a command's input is read (9 s).
LONGEST: dict[str, float] = {
    "firmware": 108.0,
    "test_interrupts.py": 80.0,
    "test_codegen.py": 66.0,
    "test_runtime.py": 49.0,
    "test_component.py": 44.0,
    "test_generate.py": 38.0,
    "test_interop.py": 29.0,
    # 84 s before its emulated Cortex-M4F step ran one controller in one precision (its text's)
    "test_notebooks.py::test_notebook_runs_from_a_clean_kernel[04_geometry_to_mcu]": 24.0,
    "test_identify_accept.py": 23.0,
    "test_notebooks.py::test_notebook_runs_from_a_clean_kernel[03_reproduction]": 21.0,
    "test_figures.py": 20.0,
    "test_sim.py": 18.0,
}


def xdist_group(item: pytest.Item) -> str:
    """The xdist group of a test: its file's, ``firmware`` for :data:`SHARED_FOLDERS`, or its own
    (``file::name[params]``) in an :data:`INDEPENDENT` file."""
    file = Path(item.fspath).name
    return f"{file}::{item.name}" if file in INDEPENDENT else SHARED_FOLDERS.get(file, file)


@pytest.hookimpl(tryfirst=True)          # before -m deselects
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark the tests of :data:`SLOW`, put each test in its xdist group and the groups of :data:`LONGEST`
    first; an entry of either naming no test function of its file is an error (a stale list)."""
    stale = []
    for key in sorted(SLOW | {key for key in LONGEST if "::" in key}):
        file, name = key.split("::")
        path = Path(__file__).parent / file
        if not path.is_file() or f"def {name.split('[')[0]}(" not in path.read_text(encoding="utf-8"):
            stale.append(key)
    stale += [key for key in LONGEST if "::" not in key and key not in SHARED_FOLDERS.values()
              and not (Path(__file__).parent / key).is_file()]
    if stale:
        raise pytest.UsageError(f"tests/conftest.py SLOW or LONGEST names tests that do not exist: {', '.join(stale)}")
    for item in items:
        file = Path(item.fspath).name
        if f"{file}::{item.originalname}" in SLOW:
            item.add_marker(pytest.mark.slow)
        item.add_marker(pytest.mark.xdist_group(xdist_group(item)))
    items.sort(key=lambda item: -LONGEST.get(xdist_group(item), 0.0))      # stable: the rest keep their order
