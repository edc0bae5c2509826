target_sources(libstv PRIVATE model.c freqresp.c clu.c small_solve.c modal.c gensymm.c timeresp.c sensitivity.c)
target_sources(libstv PRIVATE road.c iso2631.c optimize.c absorber.c absorber_minmax.c stability.c)
target_sources(libstv PRIVATE road_exact.c)
# Complex division without C99 Annex G rescaling: the poles and residues here
# are far from overflow, and the careful division was a fifth of an optimization.
# The property must be set in the directory of the target (libstv is made at
# the top): set here alone, it was silently ignored. GCC's flag only: clang
# before 18 has no such option (the fuzz tree is built with clang-14).
set_source_files_properties(road_exact.c DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES COMPILE_OPTIONS $<$<C_COMPILER_ID:GNU>:-fcx-limited-range>)
