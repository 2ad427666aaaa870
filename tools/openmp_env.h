#pragma once
/// @file openmp_env.h
/// Keeps CHOLMOD's OpenMP threads from oversubscribing the machine.
///
/// Debian's CHOLMOD 5.12 opens a few OpenMP regions of its supernodal
/// factorization with a hard-coded num_threads(4), whatever OMP_NUM_THREADS
/// or omp_set_num_threads() say; only OMP_THREAD_LIMIT caps them, and libgomp
/// reads it once, when it is loaded, before main(). The loops are memory-bound
/// copies; the parallel work is TBB's and the BLAS'. So the command line, when
/// the user has not set OMP_THREAD_LIMIT, sets it to 1 (and a passive wait
/// policy, so idle OpenMP threads do not spin) and re-executes itself once.
/// Not under valgrind (the new image would run outside it) and not when
/// LSMAP_NO_REEXEC is set; if exec fails, lsmap simply goes on.

namespace lsmap::cli {

/// Re-executes the program with OMP_THREAD_LIMIT=1 unless already set (see above).
void limit_openmp_threads(char** argv);

}  // namespace lsmap::cli
