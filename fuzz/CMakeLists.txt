# fuzz: libFuzzer targets (clang only), built when STV_FUZZ=ON. They link the
# normally built libstv, which in this tree is compiled with the fuzzer's
# coverage instrumentation and the sanitizers (see STV_FUZZ in the top
# CMakeLists.txt), so a new source file in libstv needs no edit here.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STV_FUZZ needs clang: -DCMAKE_C_COMPILER=clang-14")
endif()

# stv_add_fuzzer(name source): one fuzzer executable linked with libFuzzer's main.
function(stv_add_fuzzer name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE libstv)
endfunction()

stv_add_fuzzer(fuzz_template fuzz_template.c)
stv_add_fuzzer(fuzz_config fuzz_config.c)
