/* cmd_compare.c: `stv compare BASE.ini PROPOSAL.ini -o DIR`: two vehicles side by side. */
#include <stdio.h>

#include "cli/commands.h"
#include "stv/compare.h"
#include "stv/outdir.h"
#include "stv/progress.h"

int stv_cmd_compare(int argc, char **argv)
{
    stv_cli_opts o;
    int rc = stv_cli_parse(argc, argv, &o);
    if (rc || o.help) return rc;
    if (o.noperands != 2 || !o.outdir) {
        fprintf(stderr, "stv compare: %s (try stv compare --help)\n",
                o.noperands != 2 ? "expected two study files, BASE.ini PROPOSAL.ini"
                                 : "no output folder: -o DIR");
        return STV_EXIT_USAGE;
    }
    /* Both files are read and checked before any work: bad input in either changes nothing. */
    stv_config cfg[2];
    for (int s = 0; s < 2; s++) {
        stv_cli_opts one = o;
        one.config = o.operands[s];
        if ((rc = stv_cli_config(&one, &cfg[s]))) return rc;
        if (o.optimize) cfg[s].optimize.in_report = 1;
    }
    if (o.formats) cfg[0].report.formats = o.formats; /* the figure files follow the base */
    stv_compare_options opt = {.outdir = o.outdir,
                               .jobs = o.jobs,
                               .width = o.width,
                               .height = o.height,
                               .no_titles = o.no_titles};
    stv_compare_stats st;
    stv_error err = {0};
    rc = stv_compare_run(&cfg[0], &cfg[1], &opt, &st, &err);
    stv_progress_end();
    if (rc) {
        fprintf(stderr, "stv compare: %s\n", err.msg);
        fprintf(stderr, "stv compare: %s left as it was\n", opt.outdir);
        if (stv_interrupted()) return 128 + stv_interrupted();
        return rc == STV_ERR_INPUT ? STV_EXIT_USAGE : STV_EXIT_FAIL;
    }
    if (st.old_left[0])
        fprintf(stderr,
                "stv compare: note: the previous folder could not be deleted; it is in %s "
                "(the next run removes it if it can)\n",
                st.old_left);
    if (!o.quiet)
        fprintf(stderr,
                "stv compare: %d study-file key%s differ%s, %d key result%s changed, %d figures, "
                "%s/compare.html (%.0f ms)\n",
                st.inputs, st.inputs == 1 ? "" : "s", st.inputs == 1 ? "s" : "", st.changed,
                st.changed == 1 ? "" : "s", st.figures, opt.outdir, st.total_ms);
    return 0;
}
