# src/report: template engine (and, from others, HTML, results.json, CSV).
target_sources(libstv PRIVATE template.c template_value.c)
target_sources(libstv PRIVATE results_json.c)
target_link_libraries(libstv PUBLIC PkgConfig::CJSON)
target_sources(libstv PRIVATE report.c drift.c)

# The HTML report (report_html*.c, report_tables*.c) and its template and
# stylesheet, compiled in at build time like templates/study.ini: the files in
# templates/ are the one source of truth, regenerated whenever they change.
target_sources(libstv PRIVATE report_html.c report_html_text.c report_tables.c
  report_tables_sweeps.c)
set(STV_REPORT_ASSETS_C ${CMAKE_CURRENT_BINARY_DIR}/report_assets.c)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embed_report.cmake @ONLY CONTENT [==[
# Bytes as hex (no escaping to get wrong), with their length (NULs allowed).
function(embed var file)
  file(READ "${file}" hex HEX)
  string(LENGTH "${hex}" n)
  math(EXPR n "${n} / 2")
  string(REGEX REPLACE "(..)" "0x\\1," hex "${hex}")
  string(REPEAT "0x..," 16 row)
  string(REGEX REPLACE "(${row})" "\\1\n    " hex "${hex}")
  set(body "${body}const char stv__report_${var}[] = {\n    ${hex}0x00};\nconst size_t stv__report_${var}_len = ${n};\n\n" PARENT_SCOPE)
endfunction()
set(body "")
embed(html "${HTML}")
embed(css "${CSS}")
file(WRITE "${OUT}.tmp" "/* report_assets.c: generated from templates/report.html and report.css by src/report/CMakeLists.txt; do not edit. */
#include <stddef.h>

${body}")
file(RENAME "${OUT}.tmp" "${OUT}")
]==])
add_custom_command(OUTPUT ${STV_REPORT_ASSETS_C}
  COMMAND ${CMAKE_COMMAND} -DHTML=${PROJECT_SOURCE_DIR}/templates/report.html
          -DCSS=${PROJECT_SOURCE_DIR}/templates/report.css -DOUT=${STV_REPORT_ASSETS_C}
          -P ${CMAKE_CURRENT_BINARY_DIR}/embed_report.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/templates/report.html ${PROJECT_SOURCE_DIR}/templates/report.css
          ${CMAKE_CURRENT_BINARY_DIR}/embed_report.cmake
  COMMENT "Embedding templates/report.html and report.css" VERBATIM)
add_custom_target(stv_report_assets DEPENDS ${STV_REPORT_ASSETS_C})
add_dependencies(libstv stv_report_assets)
target_sources(libstv PRIVATE ${STV_REPORT_ASSETS_C})
