/* floqtrack — the command-line tool under mpirun (build feature mpi): the cases of a study over
 * the ranks, with dynamic scheduling. Rank 0 opens and checks the output folder, hands out the
 * case numbers one at a time (cases differ in cost by orders of magnitude), runs cases itself
 * and writes the summary; every rank stages and commits its own case folders into the shared
 * output folder and reports each finished case to rank 0 (its status, and for a failure the
 * message and swept values for cases.csv). Only the main thread of a rank calls MPI
 * (MPI_THREAD_FUNNELED): its worker threads get their case numbers through it (sched.c).
 *
 * Messages to rank 0: REQ (a case number, please), DONE (a case finished: text), BYE (this
 * rank is done). From rank 0: IDX (a case number, or -1: no more).
 */
#include <stdlib.h>
#include <string.h>

#include "batch/batch.h"

/* The library and the plain floqtrack are built with the stubs below and link no MPI (loading
 * libmpi and its dependencies cost a serial run about 2 ms of start-up); floqtrack-mpi
 * (src/cli/meson.build, built with the mpi feature) compiles this file with FT_BATCH_MPI,
 * and floqtrack hands itself over to it under a launcher (src/cli/main.c). */
#ifdef FT_BATCH_MPI
#include <mpi.h>

enum { TAG_REQ = 1, TAG_IDX, TAG_DONE, TAG_BYE };

static int active, byes, world, me;

int ft_batch_mpi_init(int *argc, char ***argv, int *rank, int *size)
{
    /* only under a launcher: a plain run starts no MPI (its singleton start costs time) */
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK"))
        return 0;
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return 0;
    active = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    world = *size;
    me = *rank;
    return *size > 1;
}

void ft__mpi_rank(int *rank, int *size)
{
    *rank = active ? me : 0;
    *size = active ? world : 1;
}

void ft_batch_mpi_finalize(int *rc)
{
    if (!active)
        return;
    if (world > 1) /* every rank exits with rank 0's status */
        *rc = ft__mpi_bcast_int(*rc);
    MPI_Finalize();
}

int ft__mpi_bcast_int(int v)
{
    if (active)
        MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return v;
}

/* A DONE message: "ci rc skipped plots n\nmessage\npath\tvalue\n..." (values escaped). */
static char *done_text(const ft__case_result *res, int *len)
{
    size_t cap = 256 + (res->message ? 2 * strlen(res->message) : 0);
    for (size_t k = 0; k < res->n_swept; k++)
        cap += 2 * (strlen(res->paths[k]) + strlen(res->values[k])) + 4;
    char *t = malloc(cap), *esc = malloc(cap);
    if (!t || !esc) {
        free(t);
        free(esc);
        return NULL;
    }
    size_t n = (size_t)snprintf(t, cap, "%zu %d %d %d %zu\n", res->ci, res->rc, res->skipped,
                                res->plots_failed, res->n_swept);
    ft__record_escape(esc, cap, res->message ? res->message : "");
    n += (size_t)snprintf(t + n, cap - n, "%s\n", esc);
    for (size_t k = 0; k < res->n_swept; k++) {
        ft__record_escape(esc, cap, res->paths[k]);
        n += (size_t)snprintf(t + n, cap - n, "%s\t", esc);
        ft__record_escape(esc, cap, res->values[k]);
        n += (size_t)snprintf(t + n, cap - n, "%s\n", esc);
    }
    free(esc);
    *len = (int)n;
    return t;
}


static void read_done(ft__batch *r, char *t)
{
    ft__case_result res;
    memset(&res, 0, sizeof res);
    size_t n = 0;
    if (sscanf(t, "%zu %d %d %d %zu", &res.ci, &res.rc, &res.skipped, &res.plots_failed, &n)
        != 5 || res.ci >= r->n_cases)
        return;
    char *line = strchr(t, '\n');
    char *msg = line ? line + 1 : NULL, *end = msg ? strchr(msg, '\n') : NULL;
    if (end) {
        *end = '\0';
        ft__record_unescape(msg);
        res.message = strdup(msg);
    }
    res.paths = calloc(n ? n : 1, sizeof *res.paths);
    res.values = calloc(n ? n : 1, sizeof *res.values);
    char *p = end ? end + 1 : NULL;
    for (size_t k = 0; p && res.paths && res.values && k < n; k++) {
        char *tab = strchr(p, '\t'), *nl = tab ? strchr(tab, '\n') : NULL;
        if (!nl)
            break;
        *tab = *nl = '\0';
        ft__record_unescape(p);
        ft__record_unescape(tab + 1);
        res.paths[k] = strdup(p);
        res.values[k] = strdup(tab + 1);
        res.n_swept = k + 1;
        p = nl + 1;
    }
    ft__note_remote(r, &res);
    ft__case_result_free(&res);
}

void ft__mpi_serve(ft__batch *r, size_t (*next)(ft__batch *r, void *u), void *u)
{
    for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag)
            return;
        int len = 0;
        MPI_Get_count(&st, MPI_CHAR, &len);
        char *buf = malloc((size_t)len + 1);
        if (!buf)
            return;
        MPI_Recv(buf, len, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        buf[len] = '\0';
        if (st.MPI_TAG == TAG_REQ) {
            const size_t ci = next(r, u);
            long v = ci == (size_t)-1 ? -1 : (long)ci;
            MPI_Send(&v, 1, MPI_LONG, st.MPI_SOURCE, TAG_IDX, MPI_COMM_WORLD);
        } else if (st.MPI_TAG == TAG_DONE) {
            read_done(r, buf);
        } else if (st.MPI_TAG == TAG_BYE) {
            byes++;
        }
        free(buf);
    }
}

int ft__mpi_all_done(const ft__batch *r)
{
    return byes >= r->n_ranks - 1;
}

long ft__mpi_request(ft__batch *r)
{
    (void)r;
    long v = -1;
    char c = 0;
    MPI_Send(&c, 1, MPI_CHAR, 0, TAG_REQ, MPI_COMM_WORLD);
    MPI_Recv(&v, 1, MPI_LONG, 0, TAG_IDX, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return v;
}

void ft__mpi_report(ft__batch *r, const ft__case_result *res)
{
    if (r->rank == 0 || r->n_ranks < 2)
        return;
    int len = 0;
    char *t = done_text(res, &len);
    if (t)
        MPI_Send(t, len, MPI_CHAR, 0, TAG_DONE, MPI_COMM_WORLD);
    free(t);
}

void ft__mpi_bye(ft__batch *r)
{
    char c = 0;
    if (r->n_ranks > 1)
        MPI_Send(&c, 1, MPI_CHAR, 0, TAG_BYE, MPI_COMM_WORLD);
}

#else /* no MPI: one process */

int ft_batch_mpi_init(int *argc, char ***argv, int *rank, int *size)
{
    (void)argc, (void)argv;
    *rank = 0;
    *size = 1;
    return 0;
}
void ft_batch_mpi_finalize(int *rc) { (void)rc; }
void ft__mpi_rank(int *rank, int *size)
{
    *rank = 0;
    *size = 1;
}
int ft__mpi_bcast_int(int v) { return v; }
void ft__mpi_serve(ft__batch *r, size_t (*next)(ft__batch *r, void *u), void *u)
{
    (void)r, (void)next, (void)u;
}
int ft__mpi_all_done(const ft__batch *r)
{
    (void)r;
    return 1;
}
long ft__mpi_request(ft__batch *r)
{
    (void)r;
    return -1;
}
void ft__mpi_report(ft__batch *r, const ft__case_result *res) { (void)r, (void)res; }
void ft__mpi_bye(ft__batch *r) { (void)r; }

#endif
