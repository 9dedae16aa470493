// SPDX-License-Identifier: GPL-2.0-or-later
// Workaround 2 of 3 for Debian's SUNDIALS (built at -O0; SIFT_CVODE_WORKAROUNDS): the dense
// matrix operations CVODE's linear-solver interface uses, and a dense LU linear solver, both
// compiled with Sift.
//
// Why: with SUNDIALS built without optimisation its dense LU and matrix operations were, with
// the vector operations (vector_ops.hpp), about 70 % of the run time (docs/performance.md).
// The solver is SUNLinSol_Dense's algorithm (SUNDlsMat_denseGETRF: partial pivoting, the same
// pivots and elimination order); the setup also forms the inverse from the factors, so that
// each of the many Newton solves per setup is one matrix-vector product. The matrix stays a
// SUNDIALS dense matrix (its content layout); only its ops table changes.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstddef>

namespace sift::sim::detail {

/// Points a SUNDIALS dense matrix's zero, copy, scale-add-identity and clone operations at
/// Sift's (clones get them too).
void use_fast_matrix_ops(SUNMatrix A);

/// A direct linear solver for n × n SUNDIALS dense matrices (CVodeSetLinearSolver with a
/// dense matrix); nullptr when SUNDIALS cannot allocate it. Freed by SUNLinSolFree.
[[nodiscard]] SUNLinearSolver make_dense_lu(SUNContext ctx, std::size_t n);

}  // namespace sift::sim::detail
