# Benchmarks print figures; they are never part of the test suite.
add_executable(ptcr_session_bench session_bench.cpp)
target_link_libraries(ptcr_session_bench PRIVATE ptcr_renderer ptcr_warnings)
add_executable(ptcr_bvh_vs_brute bvh_vs_brute.cpp)
target_link_libraries(ptcr_bvh_vs_brute PRIVATE ptcr_renderer ptcr_warnings)
set_target_properties(ptcr_session_bench ptcr_bvh_vs_brute PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_executable(ptcr_load_bench load_bench.cpp)
target_link_libraries(ptcr_load_bench PRIVATE ptcr_renderer ptcr_warnings)
set_target_properties(ptcr_load_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
