find_package(GTest 1.12 REQUIRED CONFIG)
include(GoogleTest)

add_executable(rbc_tests
  main.cpp
  test_barrier.cpp
  test_laws.cpp
  test_coefficients.cpp
  test_mesh.cpp
  test_mesh_io.cpp
  test_measures.cpp
  test_gradients.cpp
  test_invariance.cpp
  test_sphere.cpp
  test_config.cpp
  test_solvers.cpp
  test_hessians.cpp
  test_parallel.cpp
  test_shape_class.cpp
  test_gauss_newton.cpp
  test_load.cpp
  test_sweep_plan.cpp
  test_multilevel.cpp
  test_kink.cpp
  test_fluid.cpp
  test_contact.cpp
  test_stability.cpp
  test_simd.cpp
  test_triangular_solve.cpp
  test_factor_pattern.cpp
  test_memory_bound.cpp
)
target_link_libraries(rbc_tests PRIVATE rbc_sweep GTest::gtest rbc_warnings)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSECONFIG_LIBRARY)  # the allocator's test
  target_include_directories(rbc_tests PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(rbc_tests PRIVATE ${SUITESPARSECONFIG_LIBRARY})
  target_compile_definitions(rbc_tests PRIVATE RBC_HAVE_CHOLMOD)
endif()
option(RBC_TRAP_FP "Tests trap floating-point exceptions (invalid, divide-by-zero, overflow)" OFF)
if(RBC_TRAP_FP)
  target_compile_definitions(rbc_tests PRIVATE RBC_TRAP_FP)
endif()
target_compile_definitions(rbc_tests PRIVATE RBC_EXPECTED_SIMD="${RBC_SIMD_LEVEL}" RBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RBC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(rbc_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

# Command-line contract: exit codes and messages of the real executable.
set(RBC $<TARGET_FILE:rbcshape>)
# A command that must exit with exactly `code` and say so: its output must match `regex`.
function(rbc_cli_exits name code regex)
  string(REPLACE ";" "|" cmd "${ARGN}")
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" "-DREGEX=${regex}" -DCODE=${code}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
endfunction()
# Success (exit code 0) with the expected message.
function(rbc_cli_test name regex)
  rbc_cli_exits(${name} 0 "${regex}" ${ARGN})
endfunction()
# Bad input: exit code 2.
function(rbc_cli_refuses name regex)
  rbc_cli_exits(${name} 2 "${regex}" ${ARGN})
endfunction()

set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(C ${CMAKE_SOURCE_DIR}/configs)
rbc_cli_test(table2 "all 21 Table II entries within" "${CMAKE_CURRENT_SOURCE_DIR}/check_table2.sh|${RBC}|${C}/table2.toml")
rbc_cli_test(energy_default "total +[0-9]" "${RBC}|energy|${C}/discocyte.toml")
rbc_cli_test(check_gradient_default "all terms pass" "${RBC}|check-gradient|${C}/discocyte.toml|--set|mesh.level=3")
rbc_cli_test(check_gradient_classic "all terms pass" "${RBC}|check-gradient|${C}/discocyte.toml|--set|mesh.level=3|--set|model.form=\"classic\"")
# A start outside a barrier limit: the pure-law energy is infinite (exit 1) and names the element.
rbc_cli_exits(energy_infeasible 1 "INFEASIBLE: spring element [0-9]+ has δ = " "${RBC}|energy|${C}/discocyte.toml|--set|model.references=uniform|--set|model.element_sizes=given|--set|model.l0=0.1")
rbc_cli_test(run_interrupted "interrupted cleanly after" "${CMAKE_CURRENT_SOURCE_DIR}/check_interrupt.sh|${RBC}|${C}/discocyte.toml")
rbc_cli_test(run_resumed "resumed: verlet energy equal" "${CMAKE_CURRENT_SOURCE_DIR}/check_resume.sh|${RBC}|${C}/discocyte.toml")
rbc_cli_refuses(run_start_outside_limit "the start mesh is outside the limits of term 'spring' at element" "${RBC}|run|${C}/discocyte.toml|--set|model.references=uniform|--set|model.element_sizes=given|--set|model.l0=0.1|--out|${CMAKE_CURRENT_BINARY_DIR}/refused")
# A start outside the final targets' DDAD limits (ΔA = 0.17 below βL ΔA0 = 0.27) is refused when the
# run goes straight there, and staged by default (solver.target_stages = −1), its first stage holding
# it (the budget stops it: exit 3).
rbc_cli_refuses(run_start_outside_ade_limit "the start mesh is outside the limits of term 'ddad'" "${RBC}|run|${C}/discocyte.toml|--no-plot|--set|mesh.level=3|--set|limits.beta_L=0.3|--set|targets.dA0=0.9|--set|solver.target_stages=0|--out|${CMAKE_CURRENT_BINARY_DIR}/ade_refused")
rbc_cli_exits(run_start_inside_first_stage 3 "NOT CONVERGED \\(max_evaluations\\).*targets reached in [0-9]+ stages from V = [0-9.]+, ΔA = 0\\.17" "${RBC}|run|${C}/discocyte.toml|--no-plot|--set|mesh.level=3|--set|limits.beta_L=0.3|--set|targets.dA0=0.9|--set|solver.max_evaluations=400|--set|solver.stability=off|--out|${CMAKE_CURRENT_BINARY_DIR}/ade_staged")
# Truncated Newton from the command line: converged, with its Hessian products counted; out of
# budget, exit 3.
rbc_cli_test(run_newton "newton: converged \\(gradient\\) after [0-9]+ iterations.*[0-9]+ Hessian–vector products" "${RBC}|run|${C}/discocyte.toml|--solver|newton|--set|mesh.level=3|--set|solver.stability=off|--no-plot|--out|${CMAKE_CURRENT_BINARY_DIR}/newton")
rbc_cli_exits(run_newton_budget 3 "newton: NOT CONVERGED \\(max_evaluations\\)" "${RBC}|run|${C}/discocyte.toml|--solver|newton|--set|mesh.level=3|--set|solver.max_evaluations=50|--no-plot|--out|${CMAKE_CURRENT_BINARY_DIR}/newton_budget")
# Verlet on the coarse level-3 SFS holds a spring at its barrier: reported, exit 3 (not converged).
rbc_cli_exits(verlet_stuck_at_limit 3 "NOT CONVERGED \\(stuck_at_limit\\).*term 'spring' is held at its barrier" "${RBC}|run|${C}/discocyte.toml|--solver|verlet|--set|mesh.level=3|--set|model.element_sizes=given|--no-plot|--out|${CMAKE_CURRENT_BINARY_DIR}/stuck")
# The stretch: a level-3 discocyte pulled with 50 pN converges and reports both diameters.
rbc_cli_test(run_stretched "load: F = 50 pN on 13 \\+ 13 patch vertices; D_A = 1[0-9]\\.[0-9]+ µm, D_T = [4-7]\\.[0-9]+ µm.*time: prepare [0-9.]+ s, solve [0-9.]+ s, certificate [0-9.]+ s, write [0-9.]+ s" "${RBC}|run|${C}/discocyte.toml|--no-plot|--set|mesh.level=3|--set|load.force=\"50 pN\"|--out|${CMAKE_CURRENT_BINARY_DIR}/stretched")
# The DIAD kink (ks = 6000, level 3: the extremes matrix's first stalled case): converged by the
# subgradient rule after the corner continuation; with the continuation off, stalled (exit 3).
rbc_cli_test(run_kink "lbfgs: converged \\(gradient\\).*stopped at the \\|θ\\| kink \\(stalled after [0-9]+ evaluations, [0-9]+ hinges at θ = 0\\); corner smoothing" "${RBC}|run|${C}/discocyte.toml|--no-plot|--set|mesh.level=3|--set|moduli.ks=6000|--out|${CMAKE_CURRENT_BINARY_DIR}/kink")
rbc_cli_exits(run_kink_off 3 "NOT CONVERGED \\(stalled\\)" "${RBC}|run|${C}/discocyte.toml|--no-plot|--set|mesh.level=3|--set|moduli.ks=6000|--set|solver.kink_continuation=false|--out|${CMAKE_CURRENT_BINARY_DIR}/kink_off")
rbc_cli_test(run_vesicle "lbfgs: converged \\(gradient\\).*fluid membrane: [0-9]+ lbfgs cycles on normal frames, [0-9]+ edge flips; smallest triangle angle ([2-9][0-9]|1[0-9][0-9])\\.[0-9]°" "${RBC}|run|${C}/vesicle/oblate_v060.toml|--no-plot|--set|targets.reduced_volume=0.92|--out|${CMAKE_CURRENT_BINARY_DIR}/vesicle")
# The stomatocyte vesicle from its cup start, with self-avoidance: converges on the regularised mesh.
rbc_cli_test(run_stomatocyte "lbfgs: converged \\(gradient\\).*fluid membrane: [0-9]+ lbfgs cycles" "${RBC}|run|${C}/vesicle/stomatocyte_v055.toml|--no-plot|--out|${CMAKE_CURRENT_BINARY_DIR}/stomatocyte")
rbc_cli_test(config_defaults "kad_prime = 180" "${RBC}|config|--defaults")
rbc_cli_test(version_names_simd "^0\\.[0-9.]+ \\([^;]+; simd ${RBC_SIMD_LEVEL}\\)" "${RBC}|--version")
rbc_cli_refuses(unknown_key "bad_unknown_key.toml:4: key 'moduli.kss': unknown key" "${RBC}|energy|${D}/bad_unknown_key.toml")
rbc_cli_refuses(wrong_type "bad_wrong_type.toml:3: key 'moduli.kb': expected a number or a number with one of the units ε, eps, J, pJ" "${RBC}|energy|${D}/bad_wrong_type.toml")
rbc_cli_refuses(alpha_L "bad_alpha_L.toml:3: key 'limits.alpha_L'.*must lie in \\(0, 1\\)" "${RBC}|energy|${D}/bad_alpha_L.toml")
rbc_cli_refuses(alpha_U "--set limits.alpha_U: key 'limits.alpha_U'.*must be > 1" "${RBC}|energy|${C}/discocyte.toml|--set|limits.alpha_U=0.9")
rbc_cli_refuses(parse_error "bad_syntax.toml:2" "${RBC}|energy|${D}/bad_syntax.toml")
rbc_cli_refuses(open_mesh "open.off.*open mesh: boundary edge" "${RBC}|mesh;check|${D}/open.off")
rbc_cli_refuses(flipped_mesh "flipped.off.*traversed twice in the same direction" "${RBC}|mesh;check|${D}/flipped.off")
rbc_cli_refuses(nonmanifold_mesh "nonmanifold.off.*non-manifold" "${RBC}|mesh;check|${D}/nonmanifold.off")
rbc_cli_refuses(nan_mesh "nan.off:4: non-finite vertex coordinate" "${RBC}|mesh;check|${D}/nan.off")
rbc_cli_refuses(degenerate_mesh "degenerate.off.*degenerate triangle" "${RBC}|mesh;check|${D}/degenerate.off")
rbc_cli_refuses(energy_bad_mesh "open.off.*open mesh" "${RBC}|energy|${C}/discocyte.toml;--mesh|${D}/open.off")

# The stability certificate: in run's outputs, recomputed by `rbcshape stability`, a bad folder refused.
rbc_cli_test(run_multilevel "multilevel: level 3 \\(642 vertices\\) converged in [0-9]+ evaluations.*lbfgs: converged \\(gradient\\)" "${RBC}|run|${C}/discocyte.toml|--no-plot|--set|mesh.level=4|--set|solver.multilevel=true|--set|solver.stability=\"off\"|--out|${CMAKE_CURRENT_BINARY_DIR}/multilevel")
rbc_cli_refuses(run_multilevel_cup "solver.multilevel needs a mesh generated on the icosphere" "${RBC}|run|${C}/discocyte.toml|--no-plot|--set|start.shape=\"cup\"|--set|solver.multilevel=true|--out|${CMAKE_CURRENT_BINARY_DIR}/multilevel_cup")
rbc_cli_test(threads "thread choices recorded" "${CMAKE_CURRENT_SOURCE_DIR}/check_threads.sh|${RBC}|${C}/discocyte.toml")
rbc_cli_test(heap_pages "heap pages (asked for|not available)" "${CMAKE_CURRENT_SOURCE_DIR}/check_heap_pages.sh|${RBC}|${C}/discocyte.toml")
# The certificate's progress: its factorisation, then each LOBPCG iteration (--verbose: every line).
rbc_cli_test(run_certificate_progress "certificate: factorising the full Gauss–Newton matrix \\(486 rows\\).*certificate: LOBPCG iteration 1, λ₁ [-0-9.e]+ ε/µm², residual [0-9.e+]+ × its bound.*stability: minimum" "${RBC}|run|${C}/discocyte.toml|--no-plot|--verbose|--set|mesh.level=2|--out|${CMAKE_CURRENT_BINARY_DIR}/certificate_progress")
rbc_cli_test(stability "stability certified twice, refused once" "${CMAKE_CURRENT_SOURCE_DIR}/check_stability.sh|${RBC}|${C}/discocyte.toml")

# Two SDE stage configs cold as shipped (level 4): the sphero-echinocyte, and S III with self-avoidance.
rbc_cli_test(sde_stage_e4 "stage E IV: converged, classified E IV, no crossing face pair" "${CMAKE_CURRENT_SOURCE_DIR}/check_sde_stage.sh|${RBC}|${C}/sde/E4.toml|E IV")
rbc_cli_test(sde_stage_s3 "stage S III: converged, classified S III, no crossing face pair" "${CMAKE_CURRENT_SOURCE_DIR}/check_sde_stage.sh|${RBC}|${C}/sde/S3.toml|S III")
# Short cases of the extremes matrix (tools/studies/extremes), under their own label.
rbc_cli_exits(extremes.short 0 "14 cases ended as required" "${CMAKE_CURRENT_SOURCE_DIR}/check_extremes_short.sh|${RBC}|${C}/discocyte.toml")
set_tests_properties(cli.extremes.short PROPERTIES LABELS "extremes")

# Sweeps: resumable after a kill, one complete row per case; a bad case is refused before any runs.
rbc_cli_test(sweep_resumed "sweep resumed: 4 complete rows" "${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.sh|${RBC}|${C}/discocyte.toml")
rbc_cli_test(sweep_split "split sweeps: shards and array tasks equal the serial sweep; the killed task resumed" "${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_split.sh|${RBC}|${C}/discocyte.toml")
rbc_cli_refuses(sweep_index_past_end "--index 12: the study has 4 cases, so with --per-task 1 the last index is 3" "${RBC}|sweep|${D}/study_four.toml|--index|12")
rbc_cli_refuses(sweep_bad_shard "--shard 3/3: K must lie in 0 … N−1" "${RBC}|sweep|${D}/study_four.toml|--shard|3/3")
if(RBC_HAVE_MPI)
  rbc_cli_test(sweep_mpi "6 cases agree" "${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_mpi.sh|${RBC}|${C}/discocyte.toml|${RBC_MPIEXEC}")
endif()
if(RBC_HAVE_PYTHON)
  rbc_cli_test(python_module "python module: all checks pass" "/usr/bin/python3|${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py|${RBC}|${CMAKE_SOURCE_DIR}")
  set_tests_properties(cli.python_module PROPERTIES ENVIRONMENT "PYTHONPATH=${RBC_PYTHON_DIR}")
endif()
rbc_cli_refuses(sweep_bad_case "bad_study.toml:7: case '000_kss=600.0_dA0=0.1': .*key 'moduli.kss': unknown key" "${RBC}|sweep|${D}/bad_study.toml")
rbc_cli_refuses(sweep_start_order "bad_study_order.toml:3: key 'start_from': case 'E1' starts from 'D', which is not a case listed before it" "${RBC}|sweep|${D}/bad_study_order.toml")
rbc_cli_refuses(sweep_too_many_cases "bad_study_huge.toml:2: key 'grid': 10100 combinations \\(at most 10000 cases" "${RBC}|sweep|${D}/bad_study_huge.toml")
# Fuzz findings (tools/fuzz/run), kept as regression inputs: each must be refused with its line.
rbc_cli_refuses(fuzz_oom_vertex_count "oom_vertex_count.off:3: bad vertex coordinate" "${RBC}|mesh;check|${D}/fuzz/oom_vertex_count.off")
# Golden summaries (tests/golden/*.json): observables of small scenes must not move.
# Regenerate after an accepted change: tests/check_golden.py build/src/rbcshape configs --regenerate
rbc_cli_test(golden "golden: 4 passed, 0 failed" "/usr/bin/python3|${CMAKE_CURRENT_SOURCE_DIR}/check_golden.py|${RBC}|${C}")
