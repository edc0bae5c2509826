# sources of the study module are added to libstv here

# The study file reader (config*.c) and its template, compiled in for `stv init`.
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/config.c)
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/config_keys.c)
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/config_parse.c)
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/figure_select.c)
target_link_libraries(libstv PUBLIC PkgConfig::INIH)

# templates/study.ini (for `stv init`) and the reference vehicles of
# templates/vehicles/ compiled in: the files stay the one source of truth.
target_sources(libstv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/config_template.c)
stv_embed(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/study_template.c
  SYMBOLS stv__study_ini ${PROJECT_SOURCE_DIR}/templates/study.ini)
file(GLOB STV_VEHICLE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/templates/vehicles/*.ini)
list(SORT STV_VEHICLE_FILES)
set(STV_VEHICLE_SYMBOLS "")
set(i 0)
foreach(f ${STV_VEHICLE_FILES})
  list(APPEND STV_VEHICLE_SYMBOLS stv__vehicle_${i} ${f})
  math(EXPR i "${i} + 1")
endforeach()
stv_embed(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/reference_vehicles.c INDEX stv__vehicles
  SYMBOLS ${STV_VEHICLE_SYMBOLS})

# The pipeline: stages run in order from a config into results.
target_sources(libstv PRIVATE study.c sweeps.c thesis_check.c ride.c optimize_stage.c optimize_problem.c stability_stage.c)

# The 41 study figures: catalogue and builders (figures*.c).
target_sources(libstv PRIVATE figures.c figures_background.c figures_modal.c figures_frequency.c figures_absorber.c figures_sensitivity.c figures_ride.c figures_stability.c
  figures_compare.c)
