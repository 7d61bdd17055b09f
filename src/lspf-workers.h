/* gst-lspf: threads that share a batch of boxes
 *
 * Private to the core.  Each thread has a kernel table of its own, of the
 * same implementation as the tracker's (tables are used by one thread at
 * a time); a batch is cut into contiguous parts, one per thread, the
 * calling thread doing the first.  Every box's counts and score are the
 * same whoever computes them, so the results do not depend on the number
 * of threads.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_WORKERS_H
#define LSPF_WORKERS_H

#include "lspf-dsp.h"

typedef struct _LspfWorkers LspfWorkers;

/* Part @part of @n_parts of a job, computed with @ops. */
typedef void (*LspfWorkFunc) (void *job, int part, int n_parts,
    const LspfDspOps * ops);

/* @n_threads - 1 threads beside the caller, each with a table like
 * @like's (by its name).  NULL when @n_threads < 2, when @like is not a
 * CPU path (OpenCL keeps one device queue), or when threads or memory are
 * short: the caller then works alone. */
LspfWorkers *lspf_workers_new (int n_threads, const LspfDspOps * like);

/* Stops and joins the threads; NULL is ignored. */
void lspf_workers_free (LspfWorkers * w);

/* Parts a job is cut into: the threads and the caller. */
int lspf_workers_parts (const LspfWorkers * w);

/* Runs @fn on every part of @job, part 0 in the calling thread with
 * @own, and returns when all are done. */
void lspf_workers_run (LspfWorkers * w, const LspfDspOps * own,
    LspfWorkFunc fn, void *job);

#endif /* LSPF_WORKERS_H */
