# libFuzzer targets for the input readers (QUAKERAIL_FUZZ=ON, clang only; see
# tools/fuzz.sh). Only the reader sources are built, instrumented for coverage,
# AddressSanitizer and UBSan, so a fuzzing build takes minutes, not the engine's.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "QUAKERAIL_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

set(QUAKERAIL_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
set(engine ${PROJECT_SOURCE_DIR}/engine)
add_library(quakerail_fuzz_readers STATIC
  ${engine}/common/units.cpp
  ${engine}/scene/document.cpp
  ${engine}/scene/schema.cpp
  ${engine}/contact/profile.cpp
  ${engine}/excitation/ground_motion.cpp
  ${engine}/excitation/response_spectrum.cpp
  ${engine}/geometry/triangle_mesh.cpp)
target_include_directories(quakerail_fuzz_readers PUBLIC ${engine})
target_compile_options(quakerail_fuzz_readers PUBLIC ${QUAKERAIL_FUZZ_SANITIZERS} -fsanitize=fuzzer-no-link)
target_link_libraries(quakerail_fuzz_readers PUBLIC Eigen3::Eigen tinyxml2::tinyxml2 assimp::assimp)

foreach(target units scene profile record mesh)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE quakerail_fuzz_readers)
  target_compile_definitions(fuzz_${target} PRIVATE QUAKERAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
