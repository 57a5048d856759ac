/*
 * safefile.h - the one way libflightstand and its front ends write a file
 * (docs/design.md §6.2: "every file the program writes goes through one safe-write
 * routine").
 *
 * fs_safefile_open makes a unique temporary file beside the target
 * (mkstemp in the target's directory: O_CREAT|O_EXCL, so a planted symlink
 * is never followed), the caller writes through a stdio stream, and
 * fs_safefile_commit checks every write (the stream's error flag, fflush),
 * fsyncs, gives the file the original's permission bits (or 0666 & ~umask
 * for a new file), closes (checked), renames it over the target and fsyncs
 * the directory.  On any failure the temporary file is removed, the target
 * is untouched, and the error is FS_ERR_IO with the target's path and the
 * system's reason.
 *
 * A target that is a symbolic link is resolved first, so the link stays and
 * the file it names is replaced.  A target that exists and is not a regular
 * file (a character device such as /dev/full or /dev/null, a FIFO) cannot be
 * replaced by a rename; it is opened for writing as it is, and every write,
 * the flush and the close are still checked.  A directory is refused.
 */
#ifndef FS_SAFEFILE_H
#define FS_SAFEFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "base/status.h"

typedef struct fs_safefile fs_safefile;

enum {
	FS_SAFEFILE_REPLACE = 0, /* the new content replaces the file's       */
	FS_SAFEFILE_APPEND = 1   /* the file's content is kept, then appended  */
};

/* Opens a safe write to path with flags FS_SAFEFILE_*.  *out owns the temp
 * file until commit or abort.  FS_ERR_IO naming path on failure. */
fs_status fs_safefile_open(const char *path, int flags, fs_safefile **out,
			   fs_error *err);

/* The stream to write to (owned by f; never fclose it). */
FILE *fs_safefile_stream(fs_safefile *f);

/* The target path as given to fs_safefile_open. */
const char *fs_safefile_path(const fs_safefile *f);

/* Checks, fsyncs and renames the temp file over the target, then frees *f
 * and sets it to NULL.  On failure nothing of the target changes and the
 * error is FS_ERR_IO "PATH: cannot write: REASON". */
fs_status fs_safefile_commit(fs_safefile **f, fs_error *err);

/* Removes the temp file and frees *f (NULL-safe); the target is untouched. */
void fs_safefile_abort(fs_safefile **f);

/* Writes n bytes of data to path in one safe write. */
fs_status fs_safefile_write(const char *path, const void *data, size_t n,
			    fs_error *err);

/* True when a and b both name an existing file and it is the same one (the
 * same device and inode, through any link): an output that would replace
 * or overwrite one of the command's inputs. */
bool fs_file_same(const char *a, const char *b);

/* fsync(fd) as the writes here treat it: FS_OK when it synced, and also
 * when fd is not a regular file and fsync says EINVAL or EROFS (a device
 * such as /dev/null, a FIFO or a socket has nothing to sync); else the
 * errno.  */
int fs_fsync_checked(int fd);

#endif
