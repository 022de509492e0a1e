# Flags for PTCR's own targets only (linked PRIVATE), never for third-party code.
add_library(ptcr_warnings INTERFACE)
target_compile_options(ptcr_warnings INTERFACE
  -Wall -Wextra -Wshadow -Wdouble-promotion -Wnon-virtual-dtor)
# GCC 12's -Wrestrict reports false positives inside libstdc++'s std::string operator+
# (GCC bug 105329) once inlined at -O2/-O3; it finds nothing in our own code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  target_compile_options(ptcr_warnings INTERFACE -Wno-restrict)
endif()
if(PTCR_WERROR)
  target_compile_options(ptcr_warnings INTERFACE -Werror)
endif()

# Options shared by all our targets: determinism and optional tuning / sanitizers.
add_library(ptcr_options INTERFACE)
# No FMA contraction: results must not depend on what the compiler fuses.
target_compile_options(ptcr_options INTERFACE -ffp-contract=off)
if(PTCR_NATIVE)
  target_compile_options(ptcr_options INTERFACE -march=native)
endif()
if(PTCR_ASAN)
  target_compile_options(ptcr_options INTERFACE -fsanitize=address -fno-omit-frame-pointer)
  target_link_options(ptcr_options INTERFACE -fsanitize=address)
endif()
if(PTCR_UBSAN)
  target_compile_options(ptcr_options INTERFACE -fsanitize=undefined -fno-sanitize-recover=undefined)
  target_link_options(ptcr_options INTERFACE -fsanitize=undefined)
endif()
if(PTCR_TSAN)
  if(PTCR_ASAN)
    message(FATAL_ERROR "PTCR_TSAN and PTCR_ASAN cannot be combined")
  endif()
  target_compile_options(ptcr_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(ptcr_options INTERFACE -fsanitize=thread)
endif()
