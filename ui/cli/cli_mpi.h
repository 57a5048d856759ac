/*
 * cli_mpi.h - the CLI's use of MPI (docs/uncertainty.md): `mpirun -n N flightstand mc|sweep`
 * splits the samples or grid points into N contiguous blocks, one per rank,
 * gathers every block's rows on rank 0, and rank 0 alone writes the output,
 * the same bytes as a single-process run.  The MPI calls are in the
 * module fs-mpi.so (cli_mpi_impl.c, built with the meson feature `mpi`),
 * loaded only when an MPI launcher (mpirun, srun) started the process;
 * otherwise these are one-rank no-ops, and neither Open MPI nor the module
 * is ever mapped.
 */
#ifndef FS_CLI_MPI_H
#define FS_CLI_MPI_H

#include <stdbool.h>
#include <stddef.h>

typedef struct cli_mpi_ops cli_mpi_ops;

typedef struct {
	bool active;  /* MPI initialised here                             */
	int rank, size;
	const cli_mpi_ops *ops; /* the module's calls, when active        */
} cli_mpi;

/* Initialises MPI when started by a launcher.  Returns 0, or CLI_FAILURE
 * with a message on stderr when the launcher started more than one rank
 * but the module cannot be loaded (N copies of a one-rank run would each
 * do all the work), or MPI_Init fails.  One rank (or a size the launcher
 * does not give, as with PMIx alone) without the module runs alone, with
 * a warning. */
int cli_mpi_init(cli_mpi *m, int *argc, char ***argv);
void cli_mpi_finalize(cli_mpi *m);

/* Rank m->rank's block lo .. hi-1 of n items (inline: the module uses it). */
static inline void cli_mpi_block(const cli_mpi *m, size_t n, size_t *lo, size_t *hi)
{
	size_t size = (size_t)m->size, r = (size_t)m->rank;
	size_t base = n / size, extra = n % size;
	*lo = r * base + (r < extra ? r : extra);
	*hi = *lo + base + (r < extra ? 1 : 0);
}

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

/* The interface of fs-mpi.so (module.h's tag): its version, to be raised
 * when cli_mpi or cli_mpi_ops change. */
#define CLI_MPI_ABI 1
#define CLI_MPI_TAG {CLI_MPI_ABI, (unsigned)sizeof(cli_mpi), \
		     (unsigned)sizeof(struct cli_mpi_ops)}

/* What fs-mpi.so provides (its symbol fs_mpi_ops). */
struct cli_mpi_ops {
	int (*init)(int *argc, char ***argv, int *rank, int *size);
	void (*finalize)(void);
	void (*bcast_int)(int *v);
	int (*gather)(const cli_mpi *m, size_t n, int width, cli_mpi_get_fn get,
		      cli_mpi_put_fn put, void *ud);
};

#endif
