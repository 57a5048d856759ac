/*
 * cli_mpi.c - the CLI's MPI (cli_mpi.h): one rank unless an MPI launcher
 * started the process, and then the module fs-mpi.so (cli_mpi_impl.c)
 * does the MPI calls.
 */
#define _GNU_SOURCE /* RTLD_GLOBAL on every libc */
#include "cli/cli_mpi.h"
#include "cli/cli.h"
#include "module/module.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Started by mpirun (Open MPI) or by a PMI launcher such as Slurm's
 * srun: whether, and the world's size when the launcher says it (0 when
 * it does not: PMIx alone gives the rank). */
static bool launched(long *size)
{
	static const char *const rank_vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK",
						"PMI_RANK", "PMI_SIZE", NULL};
	static const char *const size_vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE",
						"SLURM_NTASKS", NULL};
	bool any = false;
	for (int i = 0; rank_vars[i]; i++)
		any = any || getenv(rank_vars[i]);
	*size = 0;
	for (int i = 0; any && size_vars[i] && !*size; i++) {
		const char *v = getenv(size_vars[i]);
		*size = v ? strtol(v, NULL, 10) : 0;
	}
	return any;
}

int cli_mpi_init(cli_mpi *m, int *argc, char ***argv)
{
	*m = (cli_mpi){false, 0, 1, NULL};
	long size;
	if (!launched(&size))
		return 0;
	/* RTLD_GLOBAL: Open MPI's own plugins resolve libmpi's symbols */
	static const fs_module_tag want = CLI_MPI_TAG;
	char why[1024];
	void *p = fs_module_symbol("fs-mpi.so", RTLD_NOW | RTLD_GLOBAL, &want,
				   "fs_mpi_ops", why, sizeof why);
	if (!p && size > 1) {
		fprintf(stderr, "flightstand: started by an MPI launcher as one of %ld "
			"ranks, but %s; build with the meson feature mpi "
			"(libopenmpi-dev) or run without the launcher\n", size, why);
		return CLI_FAILURE;
	}
	if (!p) { /* one rank, or a size the launcher does not say: alone */
		fprintf(stderr, "flightstand: started by an MPI launcher, but %s; "
			"running as one process\n", why);
		return 0;
	}
	const cli_mpi_ops *ops = p;
	if (ops->init(argc, argv, &m->rank, &m->size)) {
		fprintf(stderr, "flightstand: MPI_Init failed\n");
		return CLI_FAILURE;
	}
	m->ops = ops;
	m->active = true;
	return 0;
}

void cli_mpi_finalize(cli_mpi *m)
{
	if (m->active)
		m->ops->finalize();
	m->active = false;
}

void cli_mpi_bcast_int(const cli_mpi *m, int *v)
{
	if (m->active && m->size > 1)
		m->ops->bcast_int(v);
}

int cli_mpi_gather(const cli_mpi *m, size_t n, int width, cli_mpi_get_fn get,
		   cli_mpi_put_fn put, void *ud)
{
	if (!m->active || m->size < 2)
		return 0;
	return m->ops->gather(m, n, width, get, put, ud);
}
