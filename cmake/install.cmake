# `cmake --install BUILD --prefix P`: the binary, the shared library with its headers and CMake
# package (find_package(rbcshape) → rbcshape::rbcshape), the Python module, and under
# P/share/rbcshape the plotting scripts (found relative to the binary: util/share_dir.h), the
# example configs and the meshes they name. The prefix is relocatable: copy it anywhere.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(RBC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rbcshape)
set(RBC_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/rbcshape)

install(TARGETS rbcshape RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS rbcshape_library EXPORT rbcshapeTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY src/ DESTINATION ${RBC_INCLUDE_DIR} FILES_MATCHING PATTERN "*.h" PATTERN "python" EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/generated/util/version.h DESTINATION ${RBC_INCLUDE_DIR}/util)
install(EXPORT rbcshapeTargets NAMESPACE rbcshape:: DESTINATION ${RBC_CMAKE_DIR})
configure_package_config_file(cmake/rbcshapeConfig.cmake.in ${CMAKE_BINARY_DIR}/rbcshapeConfig.cmake
                              INSTALL_DESTINATION ${RBC_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/rbcshapeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/rbcshapeConfig.cmake ${CMAKE_BINARY_DIR}/rbcshapeConfigVersion.cmake
        DESTINATION ${RBC_CMAKE_DIR})

install(FILES tools/figures/plot_shape.py tools/figures/plot_mode.py tools/figures/shapes_lib.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rbcshape)
install(DIRECTORY configs meshes DESTINATION ${CMAKE_INSTALL_DATADIR}/rbcshape)
if(TARGET rbcshape_mpi)  # where `sweep --mpi` looks: lib/rbcshape beside bin (app/mpi_link.h)
  install(TARGETS rbcshape_mpi LIBRARY DESTINATION lib/rbcshape)
endif()
if(TARGET rbcshape_python)
  # Where Debian's python3 looks under a prefix: PYTHONPATH=P/lib/python3/dist-packages.
  install(TARGETS rbcshape_python LIBRARY DESTINATION lib/python3/dist-packages)
endif()
