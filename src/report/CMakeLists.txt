# src/report: template engine (and, from others, HTML, results.json, CSV).
target_sources(libstv PRIVATE template.c template_value.c)
target_sources(libstv PRIVATE results_json.c json_print.c)
target_link_libraries(libstv PUBLIC PkgConfig::CJSON)
target_sources(libstv PRIVATE report.c render_figures.c drift.c drift_units.c junit.c)

# The HTML report (report_html*.c, report_tables*.c) and its template and
# stylesheet, compiled in at build time like templates/study.ini: the files in
# templates/ are the one source of truth, regenerated whenever they change.
target_sources(libstv PRIVATE report_html.c report_html_text.c report_tables.c
  report_tables_sweeps.c report_tables_ride.c report_tables_stability.c key_results.c
  compare.c compare_rows.c compare_html.c)
stv_embed(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.c
  SYMBOLS stv__report_html ${PROJECT_SOURCE_DIR}/templates/report.html
          stv__report_css ${PROJECT_SOURCE_DIR}/templates/report.css
          stv__report_body ${PROJECT_SOURCE_DIR}/templates/report_body.html
          stv__report_tables ${PROJECT_SOURCE_DIR}/templates/report_tables.html
          stv__report_figures ${PROJECT_SOURCE_DIR}/templates/report_figures.html
          stv__compare_html_tpl ${PROJECT_SOURCE_DIR}/templates/compare.html)
