# libFuzzer harnesses (clang only; tools/fuzz configures a separate build with RBC_FUZZ=ON).
foreach(ext off ply obj)
  add_executable(fuzz_${ext} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_${ext} PRIVATE RBC_FUZZ_EXTENSION="${ext}")
  target_link_libraries(fuzz_${ext} PRIVATE rbc_core)
  target_link_options(fuzz_${ext} PRIVATE -fsanitize=fuzzer)
endforeach()
# The scene reader alone (not rbc_config, which also holds the CGAL translation unit).
add_executable(fuzz_toml fuzz_scene.cpp ${PROJECT_SOURCE_DIR}/src/config/scene.cpp)
target_link_libraries(fuzz_toml PRIVATE rbc_core tomlplusplus::tomlplusplus)
target_link_options(fuzz_toml PRIVATE -fsanitize=fuzzer)
# The study reader (sweeps), which validates every case with the scene reader.
add_executable(fuzz_study fuzz_scene.cpp ${PROJECT_SOURCE_DIR}/src/config/study.cpp ${PROJECT_SOURCE_DIR}/src/config/scene.cpp)
target_compile_definitions(fuzz_study PRIVATE RBC_FUZZ_STUDY)
target_link_libraries(fuzz_study PRIVATE rbc_core tomlplusplus::tomlplusplus)
target_link_options(fuzz_study PRIVATE -fsanitize=fuzzer)
