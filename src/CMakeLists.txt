# Core: mesh, geometry, energy. Eigen only.
add_library(rbc_core STATIC
  mesh/tri_mesh.cpp
  mesh/shapes.cpp
  geometry/geometry.cpp
  geometry/measures.cpp
  energy/barrier_integral.cpp
  energy/law.cpp
  energy/parameters.cpp
  energy/term.cpp
  energy/model.cpp
)
target_include_directories(rbc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rbc_core PUBLIC Eigen3::Eigen PRIVATE rbc_warnings)
