# src/report: template engine (and, from others, HTML, results.json, CSV).
target_sources(libstv PRIVATE template.c template_value.c)
target_sources(libstv PRIVATE results_json.c)
target_link_libraries(libstv PUBLIC PkgConfig::CJSON)
target_sources(libstv PRIVATE report.c drift.c)
