/* figure_stub.c: placeholder so libstv links while the plot module is built. */
#include "stv/figure.h"
#include "stv/render.h"
