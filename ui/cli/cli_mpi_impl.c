/*
 * cli_mpi_impl.c - the MPI half of cli_mpi.h, built as the module
 * fs-mpi.so (module.h): cli_mpi.c loads it only when an MPI launcher
 * started the process, so that no other run maps Open MPI.  Block split,
 * pack, gather to rank 0 and unpack of mc and sweep results.
 */
#include "cli/cli_mpi.h"
#include "module/module.h"

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int init(int *argc, char ***argv, int *rank, int *size)
{
	if (MPI_Init(argc, argv) != MPI_SUCCESS)
		return -1;
	MPI_Comm_rank(MPI_COMM_WORLD, rank);
	MPI_Comm_size(MPI_COMM_WORLD, size);
	return 0;
}

static void finalize(void)
{
	MPI_Finalize();
}

static void bcast_int(int *v)
{
	MPI_Bcast(v, 1, MPI_INT, 0, MPI_COMM_WORLD);
}

/* This rank's rows packed as width values plus a status (1 done, 0 not
 * run, -1 failed), and the failed rows' messages, each NUL-terminated. */
static int pack(const cli_mpi *m, size_t n, int width, cli_mpi_get_fn get,
		void *ud, double **rows, int *n_rows, char **msgs, int *n_chars)
{
	size_t lo, hi, w = (size_t)width + 1, cap = 1, used = 0;
	cli_mpi_block(m, n, &lo, &hi);
	*rows = malloc(sizeof(double) * ((hi - lo) * w + 1));
	*msgs = malloc(cap);
	if (!*rows || !*msgs)
		return -1;
	for (size_t i = lo; i < hi; i++) {
		double *r = *rows + (i - lo) * w;
		cli_mpi_row st = get(ud, i, r);
		r[width] = st.error ? -1 : st.done ? 1 : 0;
		if (!st.error)
			continue;
		size_t l = strlen(st.error) + 1;
		if (used + l > cap) {
			while (used + l > cap)
				cap *= 2;
			char *p = realloc(*msgs, cap);
			if (!p)
				return -1;
			*msgs = p;
		}
		memcpy(*msgs + used, st.error, l);
		used += l;
	}
	*n_rows = (int)(hi - lo);
	*n_chars = (int)used;
	return 0;
}

static int unpack(const cli_mpi *m, size_t n, int width, const double *rows,
		  const char *msgs, cli_mpi_put_fn put, void *ud)
{
	size_t w = (size_t)width + 1;
	const double *r = rows;
	const char *msg = msgs;
	for (int k = 1; k < m->size; k++) {
		cli_mpi cm = *m;
		size_t lo, hi;
		cm.rank = k;
		cli_mpi_block(&cm, n, &lo, &hi);
		for (size_t i = lo; i < hi; i++, r += w) {
			int rc = 0;
			if (r[width] < 0) {
				rc = put(ud, i, r, msg);
				msg += strlen(msg) + 1;
			} else if (r[width] > 0) {
				rc = put(ud, i, r, NULL);
			}
			if (rc)
				return rc;
		}
	}
	return 0;
}

static int gather(const cli_mpi *m, size_t n, int width, cli_mpi_get_fn get,
		  cli_mpi_put_fn put, void *ud)
{
	double *rows = NULL, *all = NULL;
	char *msgs = NULL, *all_msgs = NULL;
	int n_rows = 0, n_chars = 0, rc = -1;
	int *counts = calloc((size_t)m->size * 4, sizeof(int));
	int *displs = counts + m->size, *ccounts = displs + m->size,
	    *cdispls = ccounts + m->size;
	int ok = counts && !pack(m, n, width, get, ud, &rows, &n_rows, &msgs, &n_chars);
	MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
	if (!ok)
		goto out;
	int mine = m->rank ? n_rows * (width + 1) : 0, my_chars = m->rank ? n_chars : 0;
	MPI_Gather(&mine, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
	MPI_Gather(&my_chars, 1, MPI_INT, ccounts, 1, MPI_INT, 0, MPI_COMM_WORLD);
	long total = 0, chars = 0;
	for (int k = 0; m->rank == 0 && k < m->size; k++) {
		displs[k] = (int)total;
		cdispls[k] = (int)chars;
		total += counts[k];
		chars += ccounts[k];
	}
	if (m->rank == 0) {
		all = malloc(sizeof(double) * (size_t)(total + 1));
		all_msgs = malloc((size_t)chars + 1);
	}
	ok = m->rank || (all && all_msgs);
	MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
	if (!ok)
		goto out;
	MPI_Gatherv(rows, mine, MPI_DOUBLE, all, counts, displs, MPI_DOUBLE, 0,
		    MPI_COMM_WORLD);
	MPI_Gatherv(msgs, my_chars, MPI_CHAR, all_msgs, ccounts, cdispls, MPI_CHAR,
		    0, MPI_COMM_WORLD);
	rc = m->rank == 0 ? unpack(m, n, width, all, all_msgs, put, ud) : 0;
out:
	if (rc)
		fprintf(stderr, "flightstand: MPI rank %d: cannot gather the results "
			"(out of memory)\n", m->rank);
	free(rows), free(msgs), free(all), free(all_msgs), free(counts);
	return rc;
}

/* The module's symbols: what cli_mpi.c checks, and its calls. */
extern const fs_module_tag fs_module_interface;
const fs_module_tag fs_module_interface = CLI_MPI_TAG;
extern const cli_mpi_ops fs_mpi_ops;
const cli_mpi_ops fs_mpi_ops = {init, finalize, bcast_int, gather};
