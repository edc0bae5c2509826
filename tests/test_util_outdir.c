/* test_util_outdir.c: atomic output folder, checked writes, mkdir -p, leftovers. */
#define _GNU_SOURCE /* mkdtemp, lstat, symlink, fork with -std=c11 */
#include "check.h"
#include "stv/outdir.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* Test paths are short; snprintf into fixed buffers is fine here. */
#pragma GCC diagnostic ignored "-Wformat-truncation"

static char scratch[STV_PATH_MAX]; /* a fresh folder per test under STV_TEST_OUT */

static void scratch_begin(void)
{
    snprintf(scratch, sizeof scratch, "%s/outdir-XXXXXX", STV_TEST_OUT);
    if (!mkdtemp(scratch)) {
        fprintf(stderr, "mkdtemp %s: %s\n", scratch, strerror(errno));
        exit(1);
    }
}

/* Removes scratch with rm -r: test code, not the code under test. */
static void scratch_end(void)
{
    char cmd[STV_PATH_MAX + 32];
    snprintf(cmd, sizeof cmd, "chmod -R u+rwx '%s'; rm -rf '%s'", scratch, scratch);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", scratch);
}

static void path_in(char *dst, const char *rel)
{
    snprintf(dst, STV_PATH_MAX, "%s/%s", scratch, rel);
}

static void put(const char *rel, const char *text)
{
    char p[STV_PATH_MAX];
    path_in(p, rel);
    stv_error e = {0};
    if (stv_write_file(p, text, strlen(text), &e) != 0) fprintf(stderr, "%s\n", e.msg);
}

static void put_dir(const char *rel)
{
    char p[STV_PATH_MAX];
    path_in(p, rel);
    mkdir(p, 0777);
}

/* Appends "name=contents;" for every entry under dir, sorted by readdir order
 * being unsorted, so names are collected in a sorted list first. */
static void snapshot_into(const char *dir, const char *prefix, char *out, size_t cap)
{
    DIR *d = opendir(dir);
    if (!d) return;
    char names[64][256];
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL && n < 64) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        if (strcmp(e->d_name, STV_OUTDIR_MARKER) == 0) continue; /* checked on its own */
        snprintf(names[n++], 256, "%s", e->d_name);
    }
    closedir(d);
    for (int i = 1; i < n; i++) /* insertion sort: a handful of names */
        for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
            char t[256];
            memcpy(t, names[j], 256);
            memcpy(names[j], names[j - 1], 256);
            memcpy(names[j - 1], t, 256);
        }
    for (int i = 0; i < n; i++) {
        char p[STV_PATH_MAX], rel[STV_PATH_MAX];
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        snprintf(rel, sizeof rel, "%s%s", prefix, names[i]);
        struct stat st;
        if (lstat(p, &st) != 0) continue;
        size_t len = strlen(out);
        if (S_ISDIR(st.st_mode)) {
            snprintf(out + len, cap - len, "%s/;", rel);
            char sub[STV_PATH_MAX];
            snprintf(sub, sizeof sub, "%s/", rel);
            snapshot_into(p, sub, out, cap);
        } else {
            char body[256] = "";
            FILE *f = fopen(p, "rb");
            if (f) {
                body[fread(body, 1, sizeof body - 1, f)] = '\0';
                fclose(f);
            }
            snprintf(out + len, cap - len, "%s=%s;", rel, body);
        }
    }
}

static void snapshot(const char *rel, char *out, size_t cap)
{
    char p[STV_PATH_MAX];
    path_in(p, rel);
    out[0] = '\0';
    snapshot_into(p, "", out, cap);
}

/* Hidden entries in scratch: temporary or backup folders left behind. */
static int leftovers(void)
{
    DIR *d = opendir(scratch);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' && strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            fprintf(stderr, "  left behind: %s\n", e->d_name);
            n++;
        }
    }
    if (d) closedir(d);
    return n;
}

static int exists(const char *rel)
{
    char p[STV_PATH_MAX];
    struct stat st;
    path_in(p, rel);
    return lstat(p, &st) == 0;
}

/* Writes rel inside the temporary folder. */
static int put_tmp(const stv_outdir *o, const char *rel, const char *text)
{
    char p[STV_PATH_MAX];
    stv_error e = {0};
    if (stv_outdir_path(o, rel, p, sizeof p, &e) != 0) return -1;
    return stv_write_file(p, text, strlen(text), &e);
}

static void commit_should_create_a_new_folder_with_figures_and_data(void)
{
    scratch_begin();
    char dir[STV_PATH_MAX], snap[4096];
    path_in(dir, "new/out"); /* the parent is missing too */
    stv_outdir o;
    stv_error e = {0};
    CHECK_MSG(stv_outdir_begin(&o, dir, &e) == 0, "%s", e.msg);
    CHECK(strstr(stv_outdir_tmp(&o), "/new/.out.tmp-") != NULL);
    CHECK(put_tmp(&o, "report.html", "<html>") == 0);
    CHECK_MSG(stv_outdir_commit(&o, &e) == 0, "%s", e.msg);
    CHECK(stv_outdir_tmp(&o)[0] == '\0');
    stv_outdir_abort(&o); /* cleanup path after a commit: a no-op */
    snapshot("new/out", snap, sizeof snap);
    CHECK_MSG(strcmp(snap, "data/;figures/;report.html=<html>;") == 0, "%s", snap);
    CHECK(leftovers() == 0);
    scratch_end();
}

static void commit_should_replace_an_existing_folder(void)
{
    scratch_begin();
    put_dir("out");
    put("out/" STV_OUTDIR_MARKER, "");
    put_dir("out/figures");
    put("out/stale.txt", "old");
    put("out/figures/fig01.png", "old png");
    char dir[STV_PATH_MAX], snap[4096];
    path_in(dir, "out/"); /* a trailing slash is the same folder */
    stv_outdir o;
    stv_error e = {0};
    CHECK_MSG(stv_outdir_begin(&o, dir, &e) == 0, "%s", e.msg);
    CHECK(put_tmp(&o, "report.html", "new") == 0);
    CHECK(put_tmp(&o, "figures/fig01.png", "new png") == 0);
    CHECK_MSG(stv_outdir_commit(&o, &e) == 0, "%s", e.msg);
    snapshot("out", snap, sizeof snap);
    CHECK_MSG(strcmp(snap, "data/;figures/;figures/fig01.png=new png;report.html=new;") == 0, "%s",
              snap);
    CHECK(leftovers() == 0);
    scratch_end();
}

static void abort_should_leave_the_old_folder_byte_for_byte(void)
{
    scratch_begin();
    put_dir("out");
    put("out/" STV_OUTDIR_MARKER, "");
    put_dir("out/data");
    put("out/report.html", "<p>previous</p>");
    put("out/data/fig01.csv", "f,amp\n1,2\n");
    char dir[STV_PATH_MAX], before[4096], after[4096];
    snapshot("out", before, sizeof before);
    path_in(dir, "out");
    stv_outdir o;
    stv_error e = {0};
    CHECK_MSG(stv_outdir_begin(&o, dir, &e) == 0, "%s", e.msg);
    CHECK(put_tmp(&o, "report.html", "half written") == 0);
    CHECK(put_tmp(&o, "data/fig01.csv", "partial") == 0);
    stv_outdir_abort(&o);
    stv_outdir_abort(&o); /* twice is harmless */
    snapshot("out", after, sizeof after);
    CHECK_MSG(strcmp(before, after) == 0, "before %s\nafter %s", before, after);
    CHECK(leftovers() == 0);
    scratch_end();
}

static void a_foreign_folder_should_be_refused_and_an_empty_one_taken(void)
{
    scratch_begin();
    put_dir("docs");
    put("docs/thesis.tex", "precious");
    put_dir("empty");
    char dir[STV_PATH_MAX], before[4096], after[4096], marker[STV_PATH_MAX];
    snapshot("docs", before, sizeof before);
    path_in(dir, "docs");
    stv_outdir o;
    stv_error e = {0};
    CHECK(stv_outdir_begin(&o, dir, &e) == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(e.msg, "not written by stv");
    snapshot("docs", after, sizeof after);
    CHECK(strcmp(before, after) == 0);
    path_in(dir, "empty");
    CHECK_MSG(stv_outdir_begin(&o, dir, &e) == 0, "%s", e.msg);
    CHECK(stv_outdir_commit(&o, &e) == 0);
    path_in(marker, "empty/" STV_OUTDIR_MARKER);
    CHECK(access(marker, F_OK) == 0); /* the next run may replace it */
    CHECK(leftovers() == 0);
    scratch_end();
}

static void a_regular_file_as_the_output_folder_should_be_refused_untouched(void)
{
    scratch_begin();
    put("report.txt", "keep me");
    char dir[STV_PATH_MAX], snap[4096];
    path_in(dir, "report.txt");
    stv_outdir o;
    stv_error e = {0};
    CHECK(stv_outdir_begin(&o, dir, &e) == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(e.msg, "report.txt: exists and is not a folder");
    CHECK(stv_outdir_tmp(&o)[0] == '\0');
    stv_outdir_abort(&o);
    snapshot("", snap, sizeof snap);
    CHECK_MSG(strcmp(snap, "report.txt=keep me;") == 0, "%s", snap);
    CHECK(leftovers() == 0);
    scratch_end();
}

static void an_unwritable_parent_should_be_a_clear_error(void)
{
    scratch_begin();
    char dir[STV_PATH_MAX];
    stv_outdir o;
    stv_error e = {0};
    if (geteuid() != 0) {
        put_dir("locked");
        path_in(dir, "locked");
        chmod(dir, 0555);
        path_in(dir, "locked/out");
        CHECK(stv_outdir_begin(&o, dir, &e) == STV_ERR_IO);
        CHECK_STR_CONTAINS(e.msg, "cannot create a temporary folder in");
        CHECK_STR_CONTAINS(e.msg, "Permission denied");
        path_in(dir, "locked");
        chmod(dir, 0755);
    } else {
        fprintf(stderr, "  running as root: chmod 555 does not stop root, "
                        "so the parent is made unusable by a regular file in the path\n");
    }
    /* a parent path running through a regular file fails for everyone, root too */
    put("file", "x");
    path_in(dir, "file/sub/out");
    e = (stv_error){0};
    CHECK(stv_outdir_begin(&o, dir, &e) != 0);
    CHECK_STR_CONTAINS(e.msg, "output folder");
    CHECK_STR_CONTAINS(e.msg, "file: exists and is not a folder");
    CHECK(leftovers() == 0);
    scratch_end();
}

static void a_full_disk_should_surface_the_file_name(void)
{
    stv_error e = {0};
    char big[70000];
    memset(big, 'x', sizeof big);
    CHECK(stv_write_file("/dev/full", "tiny", 4, &e) == STV_ERR_IO); /* fails at fclose */
    CHECK_STR_CONTAINS(e.msg, "/dev/full: write failed: No space left on device");
    e = (stv_error){0};
    CHECK(stv_write_file("/dev/full", big, sizeof big, &e) == STV_ERR_IO); /* at fwrite */
    CHECK_STR_CONTAINS(e.msg, "/dev/full: write failed: No space left on device");
}

static void a_full_disk_mid_report_should_keep_the_old_report(void)
{
    scratch_begin();
    put_dir("out");
    put("out/" STV_OUTDIR_MARKER, "");
    put("out/report.html", "previous");
    char dir[STV_PATH_MAX], fig[STV_PATH_MAX], before[4096], after[4096];
    snapshot("out", before, sizeof before);
    path_in(dir, "out");
    stv_outdir o;
    stv_error e = {0};
    CHECK_MSG(stv_outdir_begin(&o, dir, &e) == 0, "%s", e.msg);
    /* the figure lands on a full "disk": a symlink to /dev/full inside the temp folder */
    stv_outdir_path(&o, "figures/fig01.png", fig, sizeof fig, &e);
    CHECK(symlink("/dev/full", fig) == 0);
    CHECK(stv_write_file(fig, "PNG data", 8, &e) == STV_ERR_IO);
    CHECK_STR_CONTAINS(e.msg, "figures/fig01.png: write failed: No space left on device");
    stv_outdir_abort(&o);
    struct stat st;
    CHECK(stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode)); /* the link went, not its target */
    snapshot("out", after, sizeof after);
    CHECK_MSG(strcmp(before, after) == 0, "before %s\nafter %s", before, after);
    CHECK(leftovers() == 0);
    scratch_end();
}

static void a_failed_final_rename_should_put_the_old_folder_back(void)
{
    scratch_begin();
    put_dir("out");
    put("out/" STV_OUTDIR_MARKER, "");
    put("out/report.html", "previous");
    char dir[STV_PATH_MAX], before[4096], after[4096];
    snapshot("out", before, sizeof before);
    path_in(dir, "out");
    stv_outdir o;
    stv_error e = {0};
    CHECK_MSG(stv_outdir_begin(&o, dir, &e) == 0, "%s", e.msg);
    stv_outdir_remove_tmp_now(&o); /* the temp folder vanishes: the rename must fail */
    CHECK(stv_outdir_commit(&o, &e) == STV_ERR_IO);
    CHECK_STR_CONTAINS(e.msg, "cannot move");
    stv_outdir_abort(&o);
    snapshot("out", after, sizeof after);
    CHECK_MSG(strcmp(before, after) == 0, "before %s\nafter %s", before, after);
    CHECK(leftovers() == 0);
    scratch_end();
}

static void a_symlinked_output_folder_should_be_replaced_behind_the_link(void)
{
    scratch_begin();
    put_dir("real");
    put("real/" STV_OUTDIR_MARKER, "");
    put("real/old.txt", "old");
    char dir[STV_PATH_MAX], target[STV_PATH_MAX], snap[4096];
    path_in(dir, "link");
    path_in(target, "real");
    CHECK(symlink(target, dir) == 0);
    stv_outdir o;
    stv_error e = {0};
    CHECK_MSG(stv_outdir_begin(&o, dir, &e) == 0, "%s", e.msg);
    CHECK(put_tmp(&o, "report.html", "new") == 0);
    CHECK_MSG(stv_outdir_commit(&o, &e) == 0, "%s", e.msg);
    struct stat st;
    CHECK(lstat(dir, &st) == 0 && S_ISLNK(st.st_mode));
    snapshot("link", snap, sizeof snap);
    CHECK_MSG(strcmp(snap, "data/;figures/;report.html=new;") == 0, "%s", snap);
    CHECK(leftovers() == 0);
    scratch_end();
}

static void dot_and_empty_names_should_be_refused(void)
{
    stv_outdir o;
    stv_error e = {0};
    CHECK(stv_outdir_begin(&o, "", &e) == STV_ERR_INPUT);
    CHECK(stv_outdir_begin(&o, ".", &e) == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(e.msg, "not '.' or '..'");
    CHECK(stv_outdir_begin(&o, "a/..", &e) == STV_ERR_INPUT);
    CHECK(stv_outdir_commit(&o, &e) == STV_ERR_INPUT); /* nothing begun */
}

static void mkdir_p_should_create_missing_parents_and_accept_existing_ones(void)
{
    scratch_begin();
    char dir[STV_PATH_MAX];
    stv_error e = {0};
    path_in(dir, "a//b/c/");
    CHECK_MSG(stv_mkdir_p(dir, &e) == 0, "%s", e.msg);
    CHECK(exists("a/b/c"));
    CHECK(stv_mkdir_p(dir, &e) == 0);
    put("a/f", "x");
    path_in(dir, "a/f/g");
    CHECK(stv_mkdir_p(dir, &e) == STV_ERR_IO);
    CHECK_STR_CONTAINS(e.msg, "a/f: exists and is not a folder");
    scratch_end();
}

static void write_file_should_name_a_path_it_cannot_open(void)
{
    stv_error e = {0};
    CHECK(stv_write_file("/nonexistent-stv-dir/x.csv", "a", 1, &e) == STV_ERR_IO);
    CHECK_STR_CONTAINS(e.msg, "/nonexistent-stv-dir/x.csv: No such file or directory");
}

static void a_second_signal_should_remove_the_temp_folder_and_exit(void)
{
    scratch_begin();
    char dir[STV_PATH_MAX];
    path_in(dir, "out");
    pid_t pid = fork();
    if (pid == 0) { /* child: handlers installed here only */
        stv_outdir o;
        stv_error e = {0};
        if (stv_outdir_begin(&o, dir, &e) || stv_outdir_watch_signals(&o, &e)) _exit(2);
        put_tmp(&o, "figures/fig01.png", "partial");
        raise(SIGINT);
        if (stv_interrupted() != SIGINT) _exit(3); /* first: only a flag */
        if (stv_outdir_tmp(&o)[0] == '\0') _exit(4);
        raise(SIGINT); /* second: remove and _exit(130) */
        _exit(5);
    }
    int status = 0;
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
    CHECK_MSG(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGINT, "status %d", status);
    CHECK(!exists("out"));
    CHECK(leftovers() == 0);
    scratch_end();
}

int main(void)
{
    RUN(commit_should_create_a_new_folder_with_figures_and_data);
    RUN(commit_should_replace_an_existing_folder);
    RUN(abort_should_leave_the_old_folder_byte_for_byte);
    RUN(a_foreign_folder_should_be_refused_and_an_empty_one_taken);
    RUN(a_regular_file_as_the_output_folder_should_be_refused_untouched);
    RUN(an_unwritable_parent_should_be_a_clear_error);
    RUN(a_full_disk_should_surface_the_file_name);
    RUN(a_full_disk_mid_report_should_keep_the_old_report);
    RUN(a_failed_final_rename_should_put_the_old_folder_back);
    RUN(a_symlinked_output_folder_should_be_replaced_behind_the_link);
    RUN(dot_and_empty_names_should_be_refused);
    RUN(mkdir_p_should_create_missing_parents_and_accept_existing_ones);
    RUN(write_file_should_name_a_path_it_cannot_open);
    RUN(a_second_signal_should_remove_the_temp_folder_and_exit);
    return check_finish();
}
