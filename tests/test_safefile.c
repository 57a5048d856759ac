/*
 * test_safefile.c - the one safe write (src/base/safefile.h): the target is
 * replaced whole or not at all.  Write failures are real ones: /dev/full
 * (ENOSPC from the device, see null(4)/full(4)), a file-size limit
 * (RLIMIT_FSIZE makes write(2) fail with EFBIG, POSIX setrlimit), and a
 * directory that cannot be written to.
 */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "base/safefile.h"

static char dir[256];

static int setup(void **state)
{
	(void)state;
	snprintf(dir, sizeof dir, "%s/fs-safefile.XXXXXX",
		 getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
	return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
	(void)state;
	DIR *d = opendir(dir);
	struct dirent *e;
	char p[512];
	while (d && (e = readdir(d)))
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
			snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
			unlink(p);
		}
	if (d)
		closedir(d);
	return rmdir(dir);
}

static const char *in_dir(const char *name)
{
	static char p[512];
	snprintf(p, sizeof p, "%s/%s", dir, name);
	return p;
}

static void put(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");
	assert_non_null(fp);
	fputs(text, fp);
	assert_int_equal(fclose(fp), 0);
}

static char *get(const char *path)
{
	static char buf[4096];
	FILE *fp = fopen(path, "r");
	if (!fp)
		return NULL;
	size_t n = fread(buf, 1, sizeof buf - 1, fp);
	buf[n] = '\0';
	fclose(fp);
	return buf;
}

/* The directory holds exactly n entries (no temp file left behind). */
static void entries(int n)
{
	DIR *d = opendir(dir);
	int k = 0;
	struct dirent *e;
	while ((e = readdir(d)))
		k += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
	closedir(d);
	assert_int_equal(k, n);
}

static void new_file_gets_content_and_umask_mode(void **state)
{
	(void)state;
	mode_t u = umask(022);
	fs_error err;
	assert_int_equal(fs_safefile_write(in_dir("a.txt"), "hello\n", 6, &err), FS_OK);
	umask(u);
	assert_string_equal(get(in_dir("a.txt")), "hello\n");
	struct stat st;
	assert_int_equal(stat(in_dir("a.txt"), &st), 0);
	assert_int_equal(st.st_mode & 0777, 0644);
	entries(1);
}

static void replacing_keeps_the_original_mode(void **state)
{
	(void)state;
	put(in_dir("b.txt"), "old\n");
	assert_int_equal(chmod(in_dir("b.txt"), 0640), 0);
	fs_error err;
	assert_int_equal(fs_safefile_write(in_dir("b.txt"), "new\n", 4, &err), FS_OK);
	assert_string_equal(get(in_dir("b.txt")), "new\n");
	struct stat st;
	assert_int_equal(stat(in_dir("b.txt"), &st), 0);
	assert_int_equal(st.st_mode & 07777, 0640);
	entries(1);
}

static void dev_full_is_an_io_error_naming_it(void **state)
{
	(void)state;
	fs_error err;
	char big[100000];
	memset(big, 'x', sizeof big);
	assert_int_equal(fs_safefile_write("/dev/full", big, sizeof big, &err), FS_ERR_IO);
	assert_non_null(strstr(err.msg, "/dev/full: cannot write"));
	/* even one byte: the flush is checked */
	assert_int_equal(fs_safefile_write("/dev/full", "x", 1, &err), FS_ERR_IO);
	struct stat st;
	assert_int_equal(stat("/dev/full", &st), 0);
	assert_true(S_ISCHR(st.st_mode)); /* written in place, never renamed over */
}

static void a_failed_write_leaves_the_original_intact(void **state)
{
	(void)state;
	put(in_dir("c.txt"), "original\n");
	struct rlimit old, lim;
	getrlimit(RLIMIT_FSIZE, &old);
	lim = old;
	lim.rlim_cur = 4096;
	signal(SIGXFSZ, SIG_IGN); /* write(2) then fails with EFBIG */
	assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
	static char big[1 << 16];
	memset(big, 'y', sizeof big);
	fs_error err;
	fs_status s = fs_safefile_write(in_dir("c.txt"), big, sizeof big, &err);
	setrlimit(RLIMIT_FSIZE, &old);
	signal(SIGXFSZ, SIG_DFL);
	assert_int_equal(s, FS_ERR_IO);
	assert_non_null(strstr(err.msg, "c.txt: cannot write"));
	assert_string_equal(get(in_dir("c.txt")), "original\n");
	entries(1);
}

static void an_unwritable_directory_is_an_io_error(void **state)
{
	(void)state;
	fs_error err;
	/* a missing directory fails at mkstemp on any uid (root ignores modes) */
	assert_int_equal(fs_safefile_write(in_dir("no/such/d.txt"), "x", 1, &err), FS_ERR_IO);
	assert_non_null(strstr(err.msg, "no/such/d.txt: cannot write"));
	/* /proc/self is read-only to everyone, root too */
	assert_int_equal(fs_safefile_write("/proc/self/fs-test.json", "x", 1, &err), FS_ERR_IO);
	assert_non_null(strstr(err.msg, "/proc/self/fs-test.json: cannot write"));
}

static void a_directory_target_is_refused(void **state)
{
	(void)state;
	fs_error err;
	assert_int_equal(fs_safefile_write(dir, "x", 1, &err), FS_ERR_IO);
	assert_non_null(strstr(err.msg, "Is a directory"));
}

static void a_symlink_stays_and_its_file_is_replaced(void **state)
{
	(void)state;
	put(in_dir("real.txt"), "old\n");
	assert_int_equal(symlink("real.txt", in_dir("link.txt")), 0);
	fs_error err;
	assert_int_equal(fs_safefile_write(in_dir("link.txt"), "new\n", 4, &err), FS_OK);
	struct stat st;
	assert_int_equal(lstat(in_dir("link.txt"), &st), 0);
	assert_true(S_ISLNK(st.st_mode));
	assert_string_equal(get(in_dir("real.txt")), "new\n");
	entries(2);
}

static void append_keeps_what_was_there(void **state)
{
	(void)state;
	put(in_dir("log.txt"), "one\n");
	fs_safefile *f;
	fs_error err;
	assert_int_equal(fs_safefile_open(in_dir("log.txt"), FS_SAFEFILE_APPEND, &f, &err), FS_OK);
	fputs("two\n", fs_safefile_stream(f));
	assert_int_equal(fs_safefile_commit(&f, &err), FS_OK);
	assert_null(f);
	assert_string_equal(get(in_dir("log.txt")), "one\ntwo\n");
	/* an abort changes nothing and leaves no temp file */
	assert_int_equal(fs_safefile_open(in_dir("log.txt"), FS_SAFEFILE_REPLACE, &f, &err), FS_OK);
	fputs("three\n", fs_safefile_stream(f));
	fs_safefile_abort(&f);
	assert_string_equal(get(in_dir("log.txt")), "one\ntwo\n");
	entries(1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(new_file_gets_content_and_umask_mode, setup, teardown),
		cmocka_unit_test_setup_teardown(replacing_keeps_the_original_mode, setup, teardown),
		cmocka_unit_test_setup_teardown(dev_full_is_an_io_error_naming_it, setup, teardown),
		cmocka_unit_test_setup_teardown(a_failed_write_leaves_the_original_intact, setup, teardown),
		cmocka_unit_test_setup_teardown(an_unwritable_directory_is_an_io_error, setup, teardown),
		cmocka_unit_test_setup_teardown(a_directory_target_is_refused, setup, teardown),
		cmocka_unit_test_setup_teardown(a_symlink_stays_and_its_file_is_replaced, setup, teardown),
		cmocka_unit_test_setup_teardown(append_keeps_what_was_there, setup, teardown),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
