/*
 * fastops.h - small-system kernels for CVODE: the N_Vector operations that
 * dominate a step at n ~ 15 (linear sums and combinations, weighted norms),
 * and a dense LU linear solver on a contiguous row-major copy.  Lumped
 * stand models are small; SUNDIALS' general serial kernels spend more on
 * dispatch than on arithmetic there (see README, Speed).  Both plug in
 * through SUNDIALS' public ops tables, so CVODE itself is unchanged.
 */
#ifndef FS_FASTOPS_H
#define FS_FASTOPS_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>

/* Replaces the hot operations of a serial vector (and of every clone made
 * from it afterwards, CVODE's internal vectors included) with plain
 * contiguous loops.  Call before CVodeInit. */
void fs_fastops_vector(N_Vector v);

/* A direct dense linear solver for an n x n SUNDenseMatrix: LU with
 * partial pivoting on a row-major copy.  NULL when out of memory. */
SUNLinearSolver fs_fastops_dense_solver(int n, SUNContext ctx);

#endif
