target_sources(libstv PRIVATE error.c buf.c fmt_double.c fmt_num.c heap.c outdir.c progress.c sha256.c)
target_link_libraries(libstv PUBLIC PkgConfig::GSL)
