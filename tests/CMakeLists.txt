# One ctest per tests/test_*.c (a C executable linked to libstv) and per
# tests/test_*.sh (a shell script run with the paths below in its environment).
# New tests are picked up by the glob; nobody needs to edit this file.
file(GLOB STV_C_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
file(GLOB STV_SH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.sh)

# The LD_PRELOAD fault injector of the output-folder tests (no sanitizer:
# it is loaded into the sanitized stv, whose runtime must come first).
add_library(stv_shim_fs MODULE shim_fs.c)
target_link_libraries(stv_shim_fs PRIVATE ${CMAKE_DL_LIBS})

set(STV_TEST_ENV
  "STV=$<TARGET_FILE:stv>"
  "STV_SHIM_FS=$<TARGET_FILE:stv_shim_fs>"
  "STV_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "STV_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data"
  "STV_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out"
  "STV_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "LSAN_OPTIONS=print_suppressions=0")

# The PNG tests decode what stv wrote with zlib (libpng-dev brings it).
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
foreach(src ${STV_C_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE libstv PkgConfig::ZLIB)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    STV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    STV_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${STV_TEST_ENV}" TIMEOUT 300)
endforeach()

foreach(src ${STV_SH_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${src})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${STV_TEST_ENV}" TIMEOUT 300)
endforeach()
# The fuzz, valgrind and EGL tests run from trees of their own, built by a
# setup test each (a ctest fixture) so the timed tests time only the fuzzing,
# the memcheck and the render. Labelled: `ctest -LE 'fuzz|valgrind|egl'` is
# the quick run.
foreach(kind fuzz valgrind egl)
  add_test(NAME zz_build_${kind}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/zz_build_tree.sh ${kind})
  set_tests_properties(zz_build_${kind} PROPERTIES ENVIRONMENT "${STV_TEST_ENV}" TIMEOUT 900
    FIXTURES_SETUP ${kind}_tree LABELS ${kind})
  set_tests_properties(test_zz_${kind} PROPERTIES FIXTURES_REQUIRED ${kind}_tree LABELS ${kind})
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/out)
# The ulimit test needs a stv without sanitizers (they cannot start under ulimit -v): the
# valgrind tree's, so it runs with that fixture and label.
set_tests_properties(test_report_ulimit PROPERTIES FIXTURES_REQUIRED valgrind_tree LABELS valgrind)
# So does the huge-pages test: the hints it checks are glibc malloc's, not a sanitizer's.
set_tests_properties(test_report_hugepages PROPERTIES FIXTURES_REQUIRED valgrind_tree LABELS valgrind)
