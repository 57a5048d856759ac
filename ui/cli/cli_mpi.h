/*
 * cli_mpi.h - the CLI's use of MPI (issue 16): `mpirun -n N flightstand mc|sweep`
 * splits the samples or grid points into N contiguous blocks, one per rank,
 * gathers every block's rows on rank 0, and rank 0 alone writes the output,
 * the same bytes as a single-process run.  Built only with the meson
 * feature `mpi` (FS_HAVE_MPI); without it, or when the process was not
 * started by an MPI launcher (mpirun, srun), these are one-rank no-ops and
 * MPI is never initialised.
 */
#ifndef FS_CLI_MPI_H
#define FS_CLI_MPI_H

#include <stdbool.h>
#include <stddef.h>

typedef struct {
	bool active;  /* MPI initialised here                             */
	int rank, size;
} cli_mpi;

/* Initialises MPI when built with it and started by a launcher. */
void cli_mpi_init(cli_mpi *m, int *argc, char ***argv);
void cli_mpi_finalize(cli_mpi *m);

/* Rank m->rank's block lo .. hi-1 of n items. */
void cli_mpi_block(const cli_mpi *m, size_t n, size_t *lo, size_t *hi);

/* Row i of a result: width values, or an error message. */
typedef struct {
	bool done;
	const char *error;  /* NULL unless the item failed                  */
} cli_mpi_row;
typedef cli_mpi_row (*cli_mpi_get_fn)(void *ud, size_t i, double *values);
typedef int (*cli_mpi_put_fn)(void *ud, size_t i, const double *values,
			      const char *error);

/* Sends rows lo .. hi-1 (read with get) of every rank to rank 0, which
 * stores the other ranks' rows with put (its own are in place already).
 * Returns 0, or -1 when MPI failed (a message is printed). */
int cli_mpi_gather(const cli_mpi *m, size_t n, int width, cli_mpi_get_fn get,
		   cli_mpi_put_fn put, void *ud);

/* Rank 0's value of *v on every rank (the exit code). */
void cli_mpi_bcast_int(const cli_mpi *m, int *v);

#endif
