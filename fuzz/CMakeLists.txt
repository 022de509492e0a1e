# libFuzzer targets for the scene loaders (clang only). Enabled with -DPTCR_FUZZ=ON; not part of
# the default build or test suite. Run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PTCR_FUZZ=ON needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()
# Tested with clang 16 (Debian 12: apt-get install clang-16 libclang-rt-16-dev libomp-16-dev).
if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 16)
  message(WARNING "PTCR_FUZZ was tested with clang 16; found ${CMAKE_CXX_COMPILER_VERSION}")
endif()

# Instrument PTCR's own libraries (ptcr_engine, ptcr_renderer, everything linking ptcr_options)
# with ASan + UBSan and libFuzzer coverage; -fsanitize=fuzzer itself (which brings main()) is
# linked only into the fuzz executables below. Equivalent to -DPTCR_ASAN=ON -DPTCR_UBSAN=ON
# plus coverage; passing those options as well is harmless (duplicate flags).
set(PTCR_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(ptcr_options INTERFACE ${PTCR_FUZZ_SAN} -fsanitize=fuzzer-no-link)
target_link_options(ptcr_options INTERFACE -fsanitize=address,undefined)

foreach(name gltf obj native scn image)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ptcr_renderer ptcr_engine ptcr_options ptcr_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
