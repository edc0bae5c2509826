/* config_template.c: `stv init`'s text, templates/study.ini compiled in (cmake/StvEmbed.cmake). */
#include "stv/config.h"

extern const char stv__study_ini[];

const char *stv_config_template(void)
{
    return stv__study_ini;
}
