# sources of the plot module are added to libstv here
target_sources(libstv PRIVATE figure_stub.c)
