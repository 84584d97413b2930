# Core: mesh, geometry, energy. Eigen only.
add_library(rbc_core STATIC
  mesh/tri_mesh.cpp
  mesh/shapes.cpp
  mesh/mesh_io.cpp
  util/atomic_file.cpp
  util/units.cpp
  geometry/geometry.cpp
  geometry/totals.cpp
  geometry/hessians.cpp
  analysis/shape_measures.cpp
  analysis/shape_class.cpp
  analysis/stretch_measures.cpp
  energy/barrier_integral.cpp
  energy/law.cpp
  energy/parameters.cpp
  energy/registry.cpp
  energy/load_patches.cpp
  energy/model.cpp
  energy/gradient_check.cpp
)
target_include_directories(rbc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rbc_core PUBLIC Eigen3::Eigen PRIVATE rbc_warnings)
if(RBC_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(rbc_core PUBLIC OpenMP::OpenMP_CXX)
endif()

# The one CGAL translation unit, behind a plain-array header (compile cost and licence contained here).
add_library(rbc_cgal STATIC mesh/cgal_tools.cpp)
target_link_libraries(rbc_cgal PUBLIC rbc_core PRIVATE CGAL::CGAL rbc_warnings)

# Scenes: TOML configs and the meshes they name.
add_library(rbc_config STATIC config/scene.cpp config/scene_mesh.cpp config/study.cpp)
target_link_libraries(rbc_config PUBLIC rbc_core rbc_cgal PRIVATE tomlplusplus::tomlplusplus rbc_warnings)

# Subcommands (no CLI library here) and the executable (the only CLI11 user).
add_library(rbc_app STATIC app/coefficients.cpp app/energy_report.cpp app/check_gradient.cpp app/mesh_tool.cpp
            app/run.cpp app/sweep.cpp io/run_folder.cpp io/checkpoint_file.cpp io/results_csv.cpp
            app/classify.cpp)
target_compile_definitions(rbc_app PRIVATE RBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(rbc_app PUBLIC rbc_config rbc_solver PRIVATE nlohmann_json::nlohmann_json rbc_warnings)
add_executable(rbcshape cli/main.cpp)
target_link_libraries(rbcshape PRIVATE rbc_app CLI11::CLI11 rbc_warnings)

# Solvers: one problem (a Model on flat coordinates), several methods.
find_package(NLopt 2.7 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # 3.11: carries -DHAVE_CSTDDEF
add_library(rbc_solver STATIC solver/problem.cpp solver/monitor.cpp solver/preconditioner.cpp solver/target_staging.cpp solver/lbfgs.cpp solver/verlet.cpp
            solver/nlopt_lbfgs.cpp solver/ipopt_solver.cpp solver/solve.cpp util/interrupt.cpp)
target_link_libraries(rbc_solver PUBLIC rbc_core PRIVATE NLopt::nlopt PkgConfig::IPOPT rbc_warnings)
