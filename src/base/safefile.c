/*
 * safefile.c - temp file + checked writes + fsync + rename (see safefile.h).
 */
#define _XOPEN_SOURCE 700 /* realpath, fchmod, fsync, mkstemp */
#include "base/safefile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct fs_safefile {
	FILE *fp;
	bool in_place;        /* a device or FIFO: written as it is        */
	mode_t mode;          /* permission bits for the result            */
	char path[PATH_MAX];  /* as given, for messages                    */
	char final[PATH_MAX]; /* the file replaced (symlinks resolved)     */
	char tmp[PATH_MAX];   /* the temp file, "" once renamed or removed */
};

static fs_status io_fail(fs_error *err, const char *path, int e)
{
	return fs_error_set(err, FS_ERR_IO, "%s: cannot write: %s", path,
			    strerror(e ? e : EIO));
}

/* The permission bits a newly created file gets (0666 & ~umask).  umask()
 * can only be read by setting it; it is set straight back. */
static mode_t new_file_mode(void)
{
	mode_t u = umask(077);
	umask(u);
	return 0666 & ~u;
}

static void split_dir(const char *path, char *dir, size_t n, const char **base)
{
	const char *slash = strrchr(path, '/');
	if (!slash) {
		snprintf(dir, n, ".");
		*base = path;
	} else if (slash == path) {
		snprintf(dir, n, "/");
		*base = slash + 1;
	} else {
		snprintf(dir, n, "%.*s", (int)(slash - path), path);
		*base = slash + 1;
	}
}

/* Resolves a symlink target into f->final and fills f->mode; *exists says
 * whether there is a file to replace. */
static fs_status resolve_target(fs_safefile *f, bool *exists, fs_error *err)
{
	struct stat st;
	snprintf(f->final, sizeof f->final, "%s", f->path);
	*exists = false;
	f->mode = new_file_mode();
	if (lstat(f->path, &st) != 0)
		return errno == ENOENT ? FS_OK : io_fail(err, f->path, errno);
	if (S_ISLNK(st.st_mode)) {
		char real[PATH_MAX];
		if (!realpath(f->path, real))
			/* a dangling link: write the file it names is not
			 * worth guessing; refuse */
			return io_fail(err, f->path, errno);
		snprintf(f->final, sizeof f->final, "%s", real);
		if (stat(f->final, &st) != 0)
			return io_fail(err, f->path, errno);
	}
	if (S_ISDIR(st.st_mode))
		return io_fail(err, f->path, EISDIR);
	*exists = true;
	f->in_place = !S_ISREG(st.st_mode);
	f->mode = st.st_mode & 07777;
	return FS_OK;
}

static fs_status open_temp(fs_safefile *f, fs_error *err)
{
	char dir[PATH_MAX];
	const char *base;
	split_dir(f->final, dir, sizeof dir, &base);
	int n = snprintf(f->tmp, sizeof f->tmp, "%s/.%s.XXXXXX", dir, base);
	if (n < 0 || (size_t)n >= sizeof f->tmp)
		return io_fail(err, f->path, ENAMETOOLONG);
	int fd = mkstemp(f->tmp); /* O_CREAT|O_EXCL: never follows a link */
	if (fd < 0) {
		int e = errno;
		f->tmp[0] = '\0';
		return io_fail(err, f->path, e);
	}
	f->fp = fdopen(fd, "w");
	if (!f->fp) {
		int e = errno;
		close(fd);
		unlink(f->tmp);
		f->tmp[0] = '\0';
		return io_fail(err, f->path, e);
	}
	return FS_OK;
}

/* Copies the current content of f->final into the temp stream. */
static fs_status copy_original(fs_safefile *f, fs_error *err)
{
	FILE *in = fopen(f->final, "rb");
	if (!in)
		return io_fail(err, f->path, errno);
	char buf[65536];
	size_t n;
	while ((n = fread(buf, 1, sizeof buf, in)) > 0)
		if (fwrite(buf, 1, n, f->fp) != n)
			break;
	bool bad = ferror(in) || ferror(f->fp);
	int e = errno;
	fclose(in);
	return bad ? io_fail(err, f->path, e) : FS_OK;
}

fs_status fs_safefile_open(const char *path, int flags, fs_safefile **out,
			   fs_error *err)
{
	*out = NULL;
	if (!path || !*path)
		return fs_error_set(err, FS_ERR_IO, "cannot write: empty file name");
	fs_safefile *f = calloc(1, sizeof *f);
	if (!f)
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
	if (strlen(path) >= sizeof f->path) {
		free(f);
		return io_fail(err, path, ENAMETOOLONG);
	}
	snprintf(f->path, sizeof f->path, "%s", path);
	bool exists;
	fs_status st = resolve_target(f, &exists, err);
	if (!st && f->in_place) {
		/* no O_CREAT: the device or FIFO exists; no O_TRUNC needed */
		int fd = open(f->final, O_WRONLY | O_NOCTTY);
		if (fd < 0 || !(f->fp = fdopen(fd, flags & FS_SAFEFILE_APPEND ? "a" : "w"))) {
			st = io_fail(err, f->path, errno);
			if (fd >= 0)
				close(fd);
		}
	} else if (!st) {
		st = open_temp(f, err);
		if (!st && exists && (flags & FS_SAFEFILE_APPEND))
			st = copy_original(f, err);
	}
	if (st) {
		fs_safefile_abort(&f);
		return st;
	}
	*out = f;
	return FS_OK;
}

FILE *fs_safefile_stream(fs_safefile *f)
{
	return f ? f->fp : NULL;
}

const char *fs_safefile_path(const fs_safefile *f)
{
	return f ? f->path : "";
}

static void sync_dir(const char *file)
{
	char dir[PATH_MAX];
	const char *base;
	split_dir(file, dir, sizeof dir, &base);
	int fd = open(dir, O_RDONLY | O_DIRECTORY);
	if (fd >= 0) {
		fsync(fd); /* best effort: not every file system syncs dirs */
		close(fd);
	}
}

fs_status fs_safefile_commit(fs_safefile **pf, fs_error *err)
{
	fs_safefile *f = *pf;
	if (!f)
		return fs_error_set(err, FS_ERR_IO, "cannot write: no file");
	int e = 0;
	bool ok = fflush(f->fp) == 0 && !ferror(f->fp);
	if (!ok)
		e = errno;
	if (ok && !f->in_place) {
		int fd = fileno(f->fp);
		if (fchmod(fd, f->mode) != 0 || fsync(fd) != 0)
			ok = false, e = errno;
	}
	int rc = fclose(f->fp);
	f->fp = NULL;
	if (ok && rc != 0)
		ok = false, e = errno;
	if (ok && !f->in_place) {
		if (rename(f->tmp, f->final) != 0)
			ok = false, e = errno;
		else {
			f->tmp[0] = '\0';
			sync_dir(f->final);
		}
	}
	fs_status st = ok ? FS_OK : io_fail(err, f->path, e);
	fs_safefile_abort(pf);
	return st;
}

void fs_safefile_abort(fs_safefile **pf)
{
	fs_safefile *f = pf ? *pf : NULL;
	if (!f)
		return;
	if (f->fp)
		fclose(f->fp);
	if (f->tmp[0])
		unlink(f->tmp);
	free(f);
	*pf = NULL;
}

fs_status fs_safefile_write(const char *path, const void *data, size_t n,
			    fs_error *err)
{
	fs_safefile *f;
	fs_status st = fs_safefile_open(path, FS_SAFEFILE_REPLACE, &f, err);
	if (st)
		return st;
	if (n && fwrite(data, 1, n, f->fp) != n) {
		int e = errno;
		fs_safefile_abort(&f);
		return io_fail(err, path, e);
	}
	return fs_safefile_commit(&f, err);
}

bool fs_file_same(const char *a, const char *b)
{
	struct stat sa, sb;
	if (!a || !b || stat(a, &sa) != 0 || stat(b, &sb) != 0)
		return false;
	return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int fs_fsync_checked(int fd)
{
	if (fsync(fd) == 0)
		return 0;
	int e = errno;
	struct stat st;
	if ((e == EINVAL || e == EROFS) && fstat(fd, &st) == 0 && !S_ISREG(st.st_mode))
		return 0;
	return e;
}
