# sources of the study module are added to libstv here

# The study file reader (config*.c) and its template, compiled in for `stv init`.
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/config.c)
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/config_keys.c)
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/config_parse.c)
target_link_libraries(libstv PUBLIC PkgConfig::INIH)

# templates/study.ini -> study_template.c (bytes as hex: no escaping to get wrong),
# regenerated at build time whenever the template changes: one source of truth.
set(STV_TEMPLATE_INI ${PROJECT_SOURCE_DIR}/templates/study.ini)
set(STV_TEMPLATE_C ${CMAKE_CURRENT_BINARY_DIR}/study_template.c)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embed_template.cmake @ONLY CONTENT [==[
file(READ "${IN}" hex HEX)
string(REGEX REPLACE "(..)" "0x\\1," hex "${hex}")
string(REPEAT "0x..," 16 row)
string(REGEX REPLACE "(${row})" "\\1\n    " hex "${hex}")
file(WRITE "${OUT}.tmp" "/* study_template.c: generated from templates/study.ini by src/study/CMakeLists.txt; do not edit. */
#include \"stv/config.h\"

static const char text[] = {
    ${hex}0x00};

const char *stv_config_template(void) { return text; }
")
file(RENAME "${OUT}.tmp" "${OUT}")
]==])
add_custom_command(OUTPUT ${STV_TEMPLATE_C}
  COMMAND ${CMAKE_COMMAND} -DIN=${STV_TEMPLATE_INI} -DOUT=${STV_TEMPLATE_C}
          -P ${CMAKE_CURRENT_BINARY_DIR}/embed_template.cmake
  DEPENDS ${STV_TEMPLATE_INI} ${CMAKE_CURRENT_BINARY_DIR}/embed_template.cmake
  COMMENT "Embedding templates/study.ini" VERBATIM)
add_custom_target(stv_study_template DEPENDS ${STV_TEMPLATE_C})
add_dependencies(libstv stv_study_template)
target_sources(libstv PRIVATE ${STV_TEMPLATE_C})

# The pipeline: stages run in order from a config into results.
target_sources(libstv PRIVATE study.c sweeps.c thesis_check.c)

# The 41 study figures: catalogue and builders (figures*.c).
target_sources(libstv PRIVATE figures.c figures_background.c figures_modal.c figures_frequency.c figures_absorber.c figures_sensitivity.c)
