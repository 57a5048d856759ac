/*
 * cli_mpi.c - the CLI's MPI (cli_mpi.h): one rank unless an MPI launcher
 * started the process, and then the module fs-mpi.so (cli_mpi_impl.c)
 * does the MPI calls.
 */
#define _GNU_SOURCE /* RTLD_GLOBAL on every libc */
#include "cli_mpi.h"
#include "cli.h"
#include "module.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Started by mpirun (Open MPI) or by a PMI launcher such as Slurm's srun. */
static bool launched(void)
{
	static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK",
					   "PMI_RANK", "PMI_SIZE", NULL};
	for (int i = 0; vars[i]; i++)
		if (getenv(vars[i]))
			return true;
	return false;
}

int cli_mpi_init(cli_mpi *m, int *argc, char ***argv)
{
	*m = (cli_mpi){false, 0, 1, NULL};
	if (!launched())
		return 0;
	/* RTLD_GLOBAL: Open MPI's own plugins resolve libmpi's symbols */
	char why[1024];
	void *p = fs_module_symbol("fs-mpi.so", RTLD_NOW | RTLD_GLOBAL, "fs_mpi_ops",
				   why, sizeof why);
	if (!p) {
		fprintf(stderr, "flightstand: started by an MPI launcher, but %s; "
			"build with the meson feature mpi (libopenmpi-dev) or run "
			"without mpirun\n", why);
		return CLI_FAILURE;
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
