# Core: mesh, geometry, energy. Eigen only.
add_library(rbc_core STATIC
  mesh/tri_mesh.cpp
  mesh/shapes.cpp
  mesh/mesh_io.cpp
  mesh/mesh_quality.cpp
  mesh/equiangulation.cpp
  mesh/tangential_relaxation.cpp
  util/atomic_file.cpp
  util/units.cpp
  util/share_dir.cpp
  util/threads.cpp
  util/heap_pages.cpp
  util/simd.cpp
  geometry/geometry.cpp
  geometry/hinge_angle.cpp
  geometry/totals.cpp
  geometry/hessians.cpp
  geometry/point_triangle.cpp
  geometry/segment_segment.cpp
  analysis/shape_measures.cpp
  analysis/shape_class.cpp
  analysis/stretch_measures.cpp
  energy/barrier_integral.cpp
  energy/law.cpp
  energy/parameters.cpp
  energy/registry.cpp
  energy/vertex_bending.cpp
  energy/contact.cpp
  energy/load_patches.cpp
  energy/model.cpp
  energy/gradient_check.cpp
  ${RBC_VERSION_SOURCE}
)
add_dependencies(rbc_core rbc_git_describe)
# The hot loops: the geometry's (geometry.cpp), the barrier law's (barrier_integral.cpp,
# law.cpp: Φ and its force for a batch of elements) and the preconditioner's solves
# (triangular_solve.cpp: a factor row's columns in lanes). Their square roots never see a negative
# argument and nothing reads errno after them: without errno they need no branch, and the stages
# of the update run in SIMD lanes. RBC_SIMD widens those lanes from two (SSE2) to four (avx2) or
# eight (avx512), with the same results bit for bit: nothing is contracted into FMA (AVX-512 has
# FMA of its own, hence -ffp-contract=off) or reassociated. Only these files, which include no
# Eigen: the files that include Eigen must agree on its vector width.
set(simd_options -fno-math-errno -ffp-contract=off)
if(RBC_SIMD_LEVEL STREQUAL "avx512")
  list(APPEND simd_options -mavx512f -mavx512vl -mavx512dq -mprefer-vector-width=512)
elseif(RBC_SIMD_LEVEL STREQUAL "avx2")
  list(APPEND simd_options -mavx2)
endif()
set_source_files_properties(geometry/geometry.cpp energy/barrier_integral.cpp energy/law.cpp solver/triangular_solve.cpp PROPERTIES COMPILE_OPTIONS
                            "${simd_options}")
set_source_files_properties(util/simd.cpp PROPERTIES COMPILE_DEFINITIONS RBC_SIMD_NAME="${RBC_SIMD_LEVEL}")
target_include_directories(rbc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rbc_core PUBLIC Eigen3::Eigen PRIVATE rbc_warnings ${CMAKE_DL_LIBS})
if(RBC_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(rbc_core PUBLIC OpenMP::OpenMP_CXX)
endif()
# Eigen would run its dense products on OpenMP threads of its own whenever OpenMP is on. Ours are
# tall and skinny (LOBPCG's n × k blocks, k ≤ 10), where its threads synchronise by spinning: on
# this 2-core machine with one other busy process, the level-4 stability certificate took 1.2–3.6 s
# with them and 0.95 s without. Threads are the solver's own decision (the gradient loops).
target_compile_definitions(rbc_core PUBLIC EIGEN_DONT_PARALLELIZE)

# The one CGAL translation unit, behind a plain-array header (compile cost and licence contained here).
add_library(rbc_cgal STATIC mesh/cgal_tools.cpp)
target_link_libraries(rbc_cgal PUBLIC rbc_core PRIVATE CGAL::CGAL rbc_warnings)

# Scenes: TOML configs and the meshes they name.
add_library(rbc_config STATIC config/scene.cpp config/scene_mesh.cpp config/study.cpp)
target_link_libraries(rbc_config PUBLIC rbc_core rbc_cgal PRIVATE tomlplusplus::tomlplusplus rbc_warnings)

# Subcommands (no CLI library here) and the executable (the only CLI11 user).
add_library(rbc_app STATIC app/coefficients.cpp app/energy_report.cpp app/check_gradient.cpp app/mesh_tool.cpp
            app/run.cpp app/prepared_scene.cpp app/multilevel.cpp io/run_folder.cpp io/checkpoint_file.cpp app/classify.cpp app/stability_command.cpp)
target_compile_definitions(rbc_app PRIVATE RBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(rbc_app PUBLIC rbc_config rbc_solver nlohmann_json::nlohmann_json PRIVATE rbc_warnings)

# Sweeps: local, split across job-array tasks, or under MPI. MPI itself lives in a module loaded
# at run time (app/mpi_glue.cpp says why it cannot be linked into the executable).
add_library(rbc_sweep STATIC app/sweep.cpp app/sweep_plan.cpp app/sweep_mpi.cpp app/mpi_link.cpp io/results_csv.cpp)
target_link_libraries(rbc_sweep PUBLIC rbc_app PRIVATE rbc_warnings ${CMAKE_DL_LIBS})
if(RBC_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_library(rbcshape_mpi MODULE app/mpi_glue.cpp)
    set_target_properties(rbcshape_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/rbcshape)
    target_link_libraries(rbcshape_mpi PRIVATE MPI::MPI_CXX)
    set(RBC_HAVE_MPI ON PARENT_SCOPE)  # for the tests and the install rules
    set(RBC_MPIEXEC ${MPIEXEC_EXECUTABLE} PARENT_SCOPE)
  endif()
endif()

add_executable(rbcshape cli/main.cpp)
target_link_libraries(rbcshape PRIVATE rbc_sweep CLI11::CLI11 rbc_warnings)
if(TARGET rbcshape_mpi)
  add_dependencies(rbcshape rbcshape_mpi)
endif()

# The library for other C++ projects (find_package(rbcshape)): every static part in one shared
# object, so a consumer needs none of CGAL, NLopt, Ipopt or TOML, only Eigen and nlohmann_json.
add_library(rbcshape_library SHARED library_version.cpp)
set_target_properties(rbcshape_library PROPERTIES OUTPUT_NAME rbcshape EXPORT_NAME rbcshape VERSION ${PROJECT_VERSION}
                                                  SOVERSION ${PROJECT_VERSION_MAJOR})
# Whole archives, so that every public function is in the library and not only what one source
# references; the normal link of rbc_app after them brings the third-party libraries.
set(RBC_PARTS rbc_app rbc_config rbc_solver rbc_cgal rbc_core)
list(TRANSFORM RBC_PARTS REPLACE "(.+)" "$<TARGET_FILE:\\1>" OUTPUT_VARIABLE RBC_PART_FILES)
list(JOIN RBC_PART_FILES " " RBC_PART_FILES)
target_link_options(rbcshape_library PRIVATE "SHELL:-Wl,--whole-archive ${RBC_PART_FILES} -Wl,--no-whole-archive")
target_link_libraries(rbcshape_library PRIVATE rbc_app PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(rbcshape_library INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated> $<INSTALL_INTERFACE:include/rbcshape>)
add_library(rbcshape::rbcshape ALIAS rbcshape_library)

# The plotting scripts, where share_file() looks for them (util/share_dir.h): beside the binary's
# folder in the build tree as in an installed prefix.
foreach(f plot_shape.py plot_mode.py shapes_lib.py)
  configure_file(${CMAKE_SOURCE_DIR}/tools/figures/${f} ${CMAKE_BINARY_DIR}/share/rbcshape/${f} COPYONLY)
endforeach()

if(RBC_PYTHON)
  # Debian's interpreter (numpy, matplotlib), not whichever python3 comes first on PATH.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG)
  if(pybind11_FOUND AND Python3_FOUND)
    pybind11_add_module(rbcshape_python NO_EXTRAS python/module.cpp python/conversions.cpp)
    set_target_properties(rbcshape_python PROPERTIES OUTPUT_NAME rbcshape LIBRARY_OUTPUT_DIRECTORY
                                                                           ${CMAKE_BINARY_DIR}/python)
    target_link_libraries(rbcshape_python PRIVATE rbc_app rbc_warnings)
    set(RBC_HAVE_PYTHON ON PARENT_SCOPE)
    set(RBC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
  endif()
endif()

# Solvers: one problem (a Model on flat coordinates), several methods.
find_package(NLopt 2.7 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # 3.11: carries -DHAVE_CSTDDEF
add_library(rbc_solver STATIC solver/problem.cpp solver/monitor.cpp solver/preconditioner.cpp solver/block_assembly.cpp solver/target_staging.cpp solver/lbfgs.cpp
    solver/newton_cg.cpp solver/regularisation.cpp solver/kink_continuation.cpp solver/verlet.cpp solver/hessian_product.cpp solver/lobpcg.cpp solver/stability.cpp solver/sparse_factor.cpp solver/factor_pattern.cpp solver/triangular_solve.cpp solver/saddle_escape.cpp
            solver/nlopt_lbfgs.cpp solver/split_hinges.cpp solver/ipopt_solver.cpp solver/solve.cpp util/interrupt.cpp util/memory_bound.cpp)
target_link_libraries(rbc_solver PUBLIC rbc_core PRIVATE NLopt::nlopt PkgConfig::IPOPT rbc_warnings)
# CHOLMOD (SuiteSparse, Debian libsuitesparse-dev) for the supernodal factorisations; Eigen's own
# simplicial LDLᵀ without it. SuiteSparse 5 ships no CMake package: found by header and library.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)  # its allocator hooks (huge pages)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSECONFIG_LIBRARY)
  target_include_directories(rbc_solver PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(rbc_solver PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
  target_compile_definitions(rbc_solver PRIVATE RBC_HAVE_CHOLMOD)
  target_sources(rbc_solver PRIVATE solver/cholmod_allocator.cpp)
else()
  message(STATUS "rbcshape: no CHOLMOD (libsuitesparse-dev): sparse factorisations use Eigen's simplicial LDLT")
endif()

if(NOT RBC_HAVE_MPI)
  message(STATUS "rbcshape: no MPI (libopenmpi-dev): `sweep --mpi` will say so")
endif()
if(NOT RBC_HAVE_PYTHON)
  message(STATUS "rbcshape: no pybind11/Python headers (pybind11-dev, python3-dev): no Python module")
endif()
