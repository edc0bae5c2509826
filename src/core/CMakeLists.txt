target_sources(libstv PRIVATE model.c freqresp.c modal.c timeresp.c sensitivity.c)
