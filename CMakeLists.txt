# stv: single-track vehicle study generator (numerics, figures, report).
cmake_minimum_required(VERSION 3.20)
project(stv VERSION 0.1.0 LANGUAGES C)

option(STV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STV_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(STV_GL_BACKEND "OSMESA" CACHE STRING "Off-screen GL context: OSMESA or EGL")
set_property(CACHE STV_GL_BACKEND PROPERTY STRINGS OSMESA EGL)
include(CTest)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-ft)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
if(STV_GL_BACKEND STREQUAL "EGL")
  pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  pkg_check_modules(GLLIB REQUIRED IMPORTED_TARGET gl)
else()
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()
find_package(Threads REQUIRED)

# Warnings and sanitizers are per target, through this interface library.
add_library(stv_flags INTERFACE)
target_compile_options(stv_flags INTERFACE -Wall -Wextra -Wshadow -Wstrict-prototypes
  -Wno-unused-parameter)
target_compile_definitions(stv_flags INTERFACE _DEFAULT_SOURCE
  STV_VERSION="${PROJECT_VERSION}")
if(STV_SANITIZE)
  target_compile_options(stv_flags INTERFACE -fsanitize=address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(stv_flags INTERFACE -fsanitize=address,undefined)
endif()
if(STV_FUZZ)
  # libstv itself carries the fuzzer's coverage instrumentation, so the
  # fuzzers (fuzz/) link it like any other program does.
  target_compile_options(stv_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
  target_link_options(stv_flags INTERFACE -fsanitize=address,undefined)
endif()

# libstv: one static library; each module adds its sources from its own folder.
add_library(libstv STATIC)
set_target_properties(libstv PROPERTIES OUTPUT_NAME stv)
target_include_directories(libstv PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(libstv PUBLIC stv_flags m Threads::Threads)
target_compile_definitions(libstv PUBLIC
  STV_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/templates")
include(cmake/StvEmbed.cmake)
add_subdirectory(src/util)
add_subdirectory(src/core)
add_subdirectory(src/study)
add_subdirectory(src/plot)
add_subdirectory(src/report)

add_executable(stv src/cli/main.c src/cli/options.c src/cli/help.c src/cli/cmd_analysis.c src/cli/cmd_report.c src/cli/cmd_optimize.c src/cli/cmd_compare.c)
target_include_directories(stv PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stv PRIVATE libstv)

# The man page and the shell completions are generated from the help text
# (src/cli/help.c), so they cannot disagree with `stv CMD --help`.
set(STV_GENERATED ${PROJECT_BINARY_DIR}/stv.1 ${PROJECT_BINARY_DIR}/stv.bash
  ${PROJECT_BINARY_DIR}/_stv)
add_custom_command(OUTPUT ${STV_GENERATED}
  COMMAND sh -c "\"$0\" help --man > stv.1" $<TARGET_FILE:stv>
  COMMAND sh -c "\"$0\" help --bash > stv.bash" $<TARGET_FILE:stv>
  COMMAND sh -c "\"$0\" help --zsh > _stv" $<TARGET_FILE:stv>
  DEPENDS stv WORKING_DIRECTORY ${PROJECT_BINARY_DIR} VERBATIM
  COMMENT "man page and shell completions from stv's help text")
add_custom_target(stv_docs ALL DEPENDS ${STV_GENERATED})

# cmake --install build --prefix PREFIX: the binary (templates compiled in,
# so it runs from any folder), the vehicles and templates for reference, the
# man page and the bash and zsh completions.
# templates/vehicles/*.ini end up in PREFIX/share/stv/templates/vehicles.
include(GNUInstallDirs)
install(TARGETS stv RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY templates DESTINATION ${CMAKE_INSTALL_DATADIR}/stv)
install(FILES ${PROJECT_BINARY_DIR}/stv.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_BINARY_DIR}/stv.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME stv)
install(FILES ${PROJECT_BINARY_DIR}/_stv DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/site-functions)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(STV_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(bench)

# `make report`: regenerate the thesis report into out/.
add_custom_target(report COMMAND stv report -o ${PROJECT_SOURCE_DIR}/out
  DEPENDS stv WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL)
