/* gst-lspf: threads that share a batch of boxes
 *
 * A fixed set of POSIX threads woken for each job by a generation count
 * (a condition variable each way): no allocation per job, and a job's
 * parts are fixed by the thread count alone.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-workers.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

typedef struct
{
  LspfWorkers *pool;
  int part;
  LspfDspOps *ops;
  pthread_t thread;
} Worker;

struct _LspfWorkers
{
  pthread_mutex_t lock;
  pthread_cond_t start, done;
  unsigned long generation;     /* of the job now given */
  int pending;                  /* its parts not yet finished */
  int quit;
  LspfWorkFunc fn;
  void *job;
  int n_workers;                /* threads beside the caller */
  Worker *workers;
};

static void *
worker_main (void *data)
{
  Worker *me = data;
  LspfWorkers *w = me->pool;
  unsigned long seen = 0;

  for (;;) {
    LspfWorkFunc fn;
    void *job;

    pthread_mutex_lock (&w->lock);
    while (!w->quit && w->generation == seen)
      pthread_cond_wait (&w->start, &w->lock);
    if (w->quit) {
      pthread_mutex_unlock (&w->lock);
      return NULL;
    }
    seen = w->generation;
    fn = w->fn;
    job = w->job;
    pthread_mutex_unlock (&w->lock);

    fn (job, me->part, w->n_workers + 1, me->ops);

    pthread_mutex_lock (&w->lock);
    if (--w->pending == 0)
      pthread_cond_signal (&w->done);
    pthread_mutex_unlock (&w->lock);
  }
}

LspfWorkers *
lspf_workers_new (int n_threads, const LspfDspOps * like)
{
  LspfWorkers *w;
  int path = like ? lspf_dsp_path_from_name (like->name) : -1;
  int i;

  if (n_threads < 2 || (path != LSPF_DSP_PATH_NONE
          && path != LSPF_DSP_PATH_SIMD))
    return NULL;
  w = calloc (1, sizeof (*w));
  if (!w)
    return NULL;
  w->workers = calloc ((size_t) n_threads - 1, sizeof (Worker));
  if (!w->workers) {
    free (w);
    return NULL;
  }
  pthread_mutex_init (&w->lock, NULL);
  pthread_cond_init (&w->start, NULL);
  pthread_cond_init (&w->done, NULL);
  for (i = 0; i < n_threads - 1; i++) {
    Worker *k = &w->workers[i];
    LspfDspPath got;

    k->pool = w;
    k->part = i + 1;
    k->ops = lspf_dsp_new ((LspfDspPath) path, &got, NULL);
    /* a table of another kind would still count alike, but the point of
     * the thread is its speed: none at all is the honest answer */
    if (!k->ops || got != (LspfDspPath) path
        || pthread_create (&k->thread, NULL, worker_main, k) != 0) {
      lspf_dsp_free (k->ops);
      break;
    }
    w->n_workers++;
  }
  if (w->n_workers < n_threads - 1) {
    lspf_workers_free (w);
    return NULL;
  }
  return w;
}

void
lspf_workers_free (LspfWorkers * w)
{
  int i;

  if (!w)
    return;
  pthread_mutex_lock (&w->lock);
  w->quit = 1;
  pthread_cond_broadcast (&w->start);
  pthread_mutex_unlock (&w->lock);
  for (i = 0; i < w->n_workers; i++) {
    pthread_join (w->workers[i].thread, NULL);
    lspf_dsp_free (w->workers[i].ops);
  }
  pthread_cond_destroy (&w->done);
  pthread_cond_destroy (&w->start);
  pthread_mutex_destroy (&w->lock);
  free (w->workers);
  free (w);
}

int
lspf_workers_parts (const LspfWorkers * w)
{
  return w ? w->n_workers + 1 : 1;
}

void
lspf_workers_run (LspfWorkers * w, const LspfDspOps * own, LspfWorkFunc fn,
    void *job)
{
  if (!w) {
    fn (job, 0, 1, own);
    return;
  }
  pthread_mutex_lock (&w->lock);
  w->fn = fn;
  w->job = job;
  w->pending = w->n_workers;
  w->generation++;
  pthread_cond_broadcast (&w->start);
  pthread_mutex_unlock (&w->lock);

  fn (job, 0, w->n_workers + 1, own);

  pthread_mutex_lock (&w->lock);
  while (w->pending > 0)
    pthread_cond_wait (&w->done, &w->lock);
  pthread_mutex_unlock (&w->lock);
}
