# src/report: template engine (and, from others, HTML, results.json, CSV).
target_sources(libstv PRIVATE template.c template_value.c)
