target_sources(libstv PRIVATE error.c buf.c)
target_link_libraries(libstv PUBLIC PkgConfig::GSL)
