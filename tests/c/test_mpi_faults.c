/*
 * test_mpi_faults: faults of an MPI host, and the decomposition seen from C.
 *
 *   mpirun -np N test_mpi_faults SCENE.toml TMPDIR         (N >= 2; MPI_THREAD_FUNNELED)
 *   mpirun -np 1 test_mpi_faults --thread-level=plain SCENE.toml
 *   mpirun -np 1 test_mpi_faults --thread-level=single SCENE.toml
 *
 * SCENE.toml is scenes/dam_break.toml; TMPDIR a scratch directory of this test (created if
 * missing). The first form checks, on every rank:
 *   (a) MPI_COMM_NULL, or a handle that names no communicator, as comm gives HOULE_ERR_MPI;
 *   (b) NULL arguments with MPI running give HOULE_ERR_NULL_ARGUMENT (on every rank, or on
 *       the one rank that passed NULL, the others getting HOULE_ERR_MPI);
 *   (c) a scene file that exists on rank 0 only gives HOULE_ERR_MPI on rank 0 and
 *       HOULE_ERR_IO on the others; ranks with different scenes get HOULE_ERR_MPI; a
 *       malformed scene on the last rank gives HOULE_ERR_SCENE there, HOULE_ERR_MPI
 *       elsewhere;
 *   (d) slabs that do not tile the tank (a gap, an overlap, rank 0 above the tank's
 *       minimum, the last rank below its maximum, an empty slab, NaN) give
 *       HOULE_ERR_INVALID_ARGUMENT with the same message everywhere and leave the slabs as
 *       they were; the simulation then still steps, and a valid houle_set_slab works;
 *   (e) houle_create_mpi_from_toml works; the slabs of houle_get_slab tile the tank; the
 *       ids of all ranks are a permutation of 0 .. n-1; after a host-imposed uneven
 *       houle_set_slab (on 3 ranks and more, the last slab holds no fluid) every particle
 *       is in its rank's slab, and a few steps give dt, probe values (equal on every rank)
 *       and particles (by id) bitwise equal to a serial simulation's;
 *   (f) a host-driven wavemaker (tests/data/wave_channel_host.toml's kind, inline): a step
 *       without houle_set_wavemaker, and values that differ between ranks, give
 *       HOULE_ERR_INVALID_ARGUMENT on every rank with nothing changed; the same values on
 *       every rank step, and houle_get_wavemaker reads them back equal everywhere.
 * Every rank runs every case to the end; the ranks' results are summed with
 * MPI_Allreduce and the program fails if any rank failed. A case where the ranks would
 * go different ways (one rank has a handle, another not) aborts the job instead of
 * hanging.
 *
 * --thread-level=plain initialises MPI with MPI_Init, which gives MPI_THREAD_SINGLE with
 * Open MPI and MPICH; =single uses MPI_Init_thread(MPI_THREAD_SINGLE). houle_create_mpi*
 * must then give HOULE_ERR_MPI (the thread level is too low), and after MPI_Finalize
 * HOULE_ERR_MPI again (MPI is finalised). Exits 77 (skipped) if the MPI library gives a
 * higher thread level.
 */
#define _POSIX_C_SOURCE 200809L

#include "houle.h"
#include "read_file.h"

#include <mpi.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int rank = 0;
static int size = 1;
static int failures = 0;
static int checks = 0;

#define TRUE(cond)                                                                          \
    do {                                                                                    \
        ++checks;                                                                           \
        if (!(cond)) {                                                                      \
            fprintf(stderr, "FAIL rank %d line %d: %s\n", rank, __LINE__, #cond);           \
            ++failures;                                                                     \
        }                                                                                   \
    } while (0)

/* Checks that `got` is `want` and that the thread's last message contains `needle`. */
static void expect(houle_status got, houle_status want, const char *needle, const char *what,
                   int line)
{
    const char *msg = houle_last_error_message();
    ++checks;
    if (got != want) {
        fprintf(stderr, "FAIL rank %d line %d: %s returned %s, expected %s (last message: %s)\n",
                rank, line, what, houle_status_name(got), houle_status_name(want), msg);
        ++failures;
        return;
    }
    if (needle != NULL && strstr(msg, needle) == NULL) {
        fprintf(stderr, "FAIL rank %d line %d: %s: message \"%s\" does not mention \"%s\"\n",
                rank, line, what, msg, needle);
        ++failures;
        return;
    }
    if (rank == 0 || want != HOULE_OK) {
        printf("ok   rank %d  %-40.40s %-27s %s\n", rank, what, houle_status_name(got),
               want == HOULE_OK ? "" : msg);
    }
}

#define EXPECT(call, want, needle) expect((call), (want), (needle), #call, __LINE__)

/* Whether `ok` holds on every rank. */
static int everywhere(int ok)
{
    int all = 0;
    ok = ok != 0;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return all;
}

/* Aborts the job unless `ok` holds on every rank: going on would make the ranks take
 * different paths through collective calls, and hang. */
static void agree_or_abort(int ok, const char *what)
{
    if (!everywhere(ok)) {
        fprintf(stderr, "FAIL rank %d: %s does not hold on every rank (ok here: %d): aborting\n",
                rank, what, ok);
        MPI_Abort(MPI_COMM_WORLD, 3);
    }
}

/* Checks that `value` is the same on every rank (bitwise). */
static int same_on_all_ranks(const void *value, int bytes)
{
    char *root = (char *)malloc((size_t)bytes);
    int same;
    if (root == NULL) {
        return 0;
    }
    memcpy(root, value, (size_t)bytes);
    MPI_Bcast(root, bytes, MPI_BYTE, 0, MPI_COMM_WORLD);
    same = everywhere(memcmp(root, value, (size_t)bytes) == 0);
    free(root);
    return same;
}

/* The last message, the same on every rank. */
static int same_message_on_all_ranks(void)
{
    char msg[1024];
    memset(msg, 0, sizeof msg);
    strncpy(msg, houle_last_error_message(), sizeof msg - 1);
    return same_on_all_ranks(msg, (int)sizeof msg);
}

static int write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    int bad;
    if (f == NULL) {
        perror(path);
        return 1;
    }
    bad = fputs(text, f) < 0;
    bad |= fclose(f) != 0;
    return bad;
}

/* --thread-level=plain|single: too low a thread level, then MPI finalised. */
static int thread_level_test(const char *how, const char *scene_path)
{
    houle_sim *const sentinel = (houle_sim *)&failures; /* never dereferenced */
    houle_sim *sim = sentinel;
    char *text = read_file(scene_path);
    int provided = -1;
    int world;

    if (strcmp(how, "plain") == 0) {
        MPI_Init(NULL, NULL);
    } else if (strcmp(how, "single") == 0) {
        MPI_Init_thread(NULL, NULL, MPI_THREAD_SINGLE, &provided);
    } else {
        fprintf(stderr, "--thread-level=%s: expected plain or single\n", how);
        return 2;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Query_thread(&provided);
    printf("rank %d: %s gives thread level %d (MPI_THREAD_SINGLE = %d)\n", rank,
           strcmp(how, "plain") == 0 ? "MPI_Init" : "MPI_Init_thread(MPI_THREAD_SINGLE)",
           provided, MPI_THREAD_SINGLE);
    if (provided != MPI_THREAD_SINGLE) {
        printf("skipped: this MPI library gives more than MPI_THREAD_SINGLE\n");
        MPI_Finalize();
        free(text);
        return 77;
    }
    TRUE(text != NULL);
    world = (int)MPI_Comm_c2f(MPI_COMM_WORLD);
    EXPECT(houle_create_mpi(scene_path, world, &sim), HOULE_ERR_MPI, "MPI_THREAD_SINGLE");
    if (text != NULL) {
        EXPECT(houle_create_mpi_from_toml(text, world, &sim), HOULE_ERR_MPI,
               "MPI_THREAD_FUNNELED");
    }
    TRUE(sim == sentinel);
    MPI_Finalize();
    /* after MPI_Finalize */
    EXPECT(houle_create_mpi(scene_path, world, &sim), HOULE_ERR_MPI, "finalised");
    TRUE(sim == sentinel);
    free(text);
    printf("rank %d: %d passed, %d failed\n", rank, checks - failures, failures);
    return failures == 0 ? 0 : 1;
}

/* Slab edges: e[0] = tmin, e[size] = tmax, in between evenly spaced. */
static void even_edges(double tmin, double tmax, double *e)
{
    int r;
    e[0] = tmin;
    for (r = 1; r < size; ++r) {
        e[r] = tmin + (tmax - tmin) * (double)r / (double)size;
    }
    e[size] = tmax;
}

/* Runs houle_set_slab with this rank's (lo, hi) and expects HOULE_ERR_INVALID_ARGUMENT
 * with `needle` on every rank, the same message everywhere, and the slab unchanged. */
static void expect_bad_slabs(houle_sim *sim, double lo, double hi, const char *needle,
                             const char *what, int line)
{
    double before[2] = {-7, -7}, after[2] = {-8, -8};
    houle_status s;
    houle_get_slab(sim, &before[0], &before[1]);
    s = houle_set_slab(sim, lo, hi);
    expect(s, HOULE_ERR_INVALID_ARGUMENT, needle, what, line);
    ++checks;
    if (!same_message_on_all_ranks()) {
        fprintf(stderr, "FAIL rank %d line %d: %s: the message differs between ranks\n", rank,
                line, what);
        ++failures;
    }
    TRUE(houle_get_slab(sim, &after[0], &after[1]) == HOULE_OK);
    ++checks;
    if (memcmp(before, after, sizeof before) != 0) {
        fprintf(stderr, "FAIL rank %d line %d: %s: the slab changed from [%g, %g) to [%g, %g)\n",
                rank, line, what, before[0], before[1], after[0], after[1]);
        ++failures;
    }
}

/* Every particle of `sim` is in this rank's slab [lo, hi) (the outer slabs are open). */
static int particles_in_slab(const houle_sim *sim, double lo, double hi)
{
    int64_t n = 0, i, outside = 0;
    double *xy;
    if (houle_particle_count(sim, &n) != HOULE_OK) {
        return 0;
    }
    xy = (double *)malloc(sizeof(double) * (size_t)(2 * n + 1));
    if (xy == NULL || houle_get_positions(sim, xy, 2 * n) != HOULE_OK) {
        free(xy);
        return 0;
    }
    for (i = 0; i < n; ++i) {
        double x = xy[2 * i];
        outside += (rank > 0 && x < lo) || (rank < size - 1 && x >= hi);
    }
    free(xy);
    if (outside != 0) {
        fprintf(stderr, "rank %d: %ld of %ld particles outside the slab [%.17g, %.17g)\n", rank,
                (long)outside, (long)n, lo, hi);
    }
    return outside == 0;
}

/* This rank's particles of `sim` are bitwise those of the serial `ref` with the same ids. */
static int particles_match_serial(const houle_sim *sim, const houle_sim *ref)
{
    int64_t n = 0, nr = 0, i, differ = 0;
    int64_t *ids = NULL, *ref_ids = NULL, *index_of = NULL;
    double *xy = NULL, *uv = NULL, *rho = NULL, *rxy = NULL, *ruv = NULL, *rrho = NULL;
    int ok = 0;
    if (houle_particle_count(sim, &n) != HOULE_OK || houle_particle_count(ref, &nr) != HOULE_OK) {
        return 0;
    }
    ids = (int64_t *)malloc(sizeof(int64_t) * (size_t)(n + 1));
    xy = (double *)malloc(sizeof(double) * (size_t)(2 * n + 1));
    uv = (double *)malloc(sizeof(double) * (size_t)(2 * n + 1));
    rho = (double *)malloc(sizeof(double) * (size_t)(n + 1));
    ref_ids = (int64_t *)malloc(sizeof(int64_t) * (size_t)nr);
    index_of = (int64_t *)malloc(sizeof(int64_t) * (size_t)nr);
    rxy = (double *)malloc(sizeof(double) * (size_t)(2 * nr));
    ruv = (double *)malloc(sizeof(double) * (size_t)(2 * nr));
    rrho = (double *)malloc(sizeof(double) * (size_t)nr);
    if (!ids || !xy || !uv || !rho || !ref_ids || !index_of || !rxy || !ruv || !rrho) {
        goto out;
    }
    if (houle_get_ids(sim, ids, n) || houle_get_positions(sim, xy, 2 * n) ||
        houle_get_velocities(sim, uv, 2 * n) || houle_get_densities(sim, rho, n) ||
        houle_get_ids(ref, ref_ids, nr) || houle_get_positions(ref, rxy, 2 * nr) ||
        houle_get_velocities(ref, ruv, 2 * nr) || houle_get_densities(ref, rrho, nr)) {
        goto out;
    }
    for (i = 0; i < nr; ++i) {
        index_of[i] = -1;
    }
    for (i = 0; i < nr; ++i) {
        if (ref_ids[i] < 0 || ref_ids[i] >= nr) {
            goto out;
        }
        index_of[ref_ids[i]] = i;
    }
    for (i = 0; i < n; ++i) {
        int64_t j = ids[i] >= 0 && ids[i] < nr ? index_of[ids[i]] : -1;
        if (j < 0 || memcmp(&xy[2 * i], &rxy[2 * j], 2 * sizeof(double)) != 0 ||
            memcmp(&uv[2 * i], &ruv[2 * j], 2 * sizeof(double)) != 0 ||
            memcmp(&rho[i], &rrho[j], sizeof(double)) != 0) {
            if (differ == 0) {
                fprintf(stderr, "rank %d: particle id %ld differs from the serial run\n", rank,
                        (long)ids[i]);
            }
            ++differ;
        }
    }
    ok = differ == 0;
out:
    free(ids);
    free(xy);
    free(uv);
    free(rho);
    free(ref_ids);
    free(index_of);
    free(rxy);
    free(ruv);
    free(rrho);
    return ok;
}

int main(int argc, char **argv)
{
    houle_sim *const sentinel = (houle_sim *)&failures; /* never dereferenced */
    houle_sim *sim = sentinel, *serial = NULL, *sim2 = NULL, *ref = NULL;
    const char *scene_path, *tmpdir;
    char *text = NULL, *other = NULL;
    char path[4096], needle[128];
    double tmin = NAN, tmax = NAN, lo, hi, e[65], got[2], *all_slabs = NULL;
    double dt, dt_ref, *values = NULL, *ref_values = NULL;
    int64_t n_total = 0, n = 0, sum = 0, i;
    int32_t np = 0;
    int provided = -1, world, null_comm, r, k, total_failures = 0, total_checks = 0;

    if (argc == 3 && strncmp(argv[1], "--thread-level=", 15) == 0) {
        return thread_level_test(argv[1] + 15, argv[2]);
    }
    if (argc != 3) {
        fprintf(stderr, "usage: mpirun -np N %s SCENE.toml TMPDIR\n"
                        "       mpirun -np 1 %s --thread-level=plain|single SCENE.toml\n",
                argv[0], argv[0]);
        return 2;
    }
    scene_path = argv[1];
    tmpdir = argv[2];

    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    agree_or_abort(provided >= MPI_THREAD_FUNNELED, "MPI_THREAD_FUNNELED");
    agree_or_abort(size >= 2 && size <= 64, "2 <= ranks <= 64");
    world = (int)MPI_Comm_c2f(MPI_COMM_WORLD);
    null_comm = (int)MPI_Comm_c2f(MPI_COMM_NULL);
    text = read_file(scene_path);
    agree_or_abort(text != NULL, "the scene file can be read");

    /* the tank's extent along x, from the one slab of a serial simulation */
    EXPECT(houle_create(scene_path, &serial), HOULE_OK, NULL);
    agree_or_abort(serial != NULL, "a serial simulation");
    EXPECT(houle_get_slab(serial, &tmin, &tmax), HOULE_OK, NULL);
    EXPECT(houle_particle_count(serial, &n_total), HOULE_OK, NULL);
    TRUE(tmin == 0.0 && tmax == 3.2196 && n_total == 5000);
    houle_destroy(serial);
    serial = NULL;

    /* (a) MPI_COMM_NULL: HOULE_ERR_MPI on every rank, the handle untouched */
    EXPECT(houle_create_mpi(scene_path, null_comm, &sim), HOULE_ERR_MPI, "MPI_COMM_NULL");
    EXPECT(houle_create_mpi_from_toml(text, null_comm, &sim), HOULE_ERR_MPI, "MPI_COMM_NULL");
    /* a handle that names no communicator: an error, not an abort of the job */
    EXPECT(houle_create_mpi(scene_path, 12345, &sim), HOULE_ERR_MPI, "not a valid");
    EXPECT(houle_create_mpi(scene_path, -1, &sim), HOULE_ERR_MPI, "not a valid");
    TRUE(sim == sentinel);

    /* (b) NULL arguments with MPI running */
    EXPECT(houle_create_mpi(NULL, world, &sim), HOULE_ERR_NULL_ARGUMENT, "scene_path is NULL");
    EXPECT(houle_create_mpi(scene_path, world, NULL), HOULE_ERR_NULL_ARGUMENT, "out is NULL");
    EXPECT(houle_create_mpi_from_toml(NULL, world, &sim), HOULE_ERR_NULL_ARGUMENT,
           "scene_toml is NULL");
    EXPECT(houle_create_mpi_from_toml(text, world, NULL), HOULE_ERR_NULL_ARGUMENT,
           "out is NULL");
    /* NULL on rank 1 only: rank 1 says why, the others that rank 1 failed */
    EXPECT(houle_create_mpi(rank == 1 ? NULL : scene_path, world, &sim),
           rank == 1 ? HOULE_ERR_NULL_ARGUMENT : HOULE_ERR_MPI,
           rank == 1 ? "scene_path is NULL" : "on rank(s) 1 of");
    TRUE(sim == sentinel);

    /* (c) a scene file that exists on rank 0 only: each rank passes its own path, which
     * only rank 0 creates */
    if (rank == 0) {
        errno = 0;
        if (mkdir(tmpdir, 0777) != 0 && errno != EEXIST) {
            perror(tmpdir);
        }
    }
    MPI_Barrier(MPI_COMM_WORLD);
    snprintf(path, sizeof path, "%s/scene_rank%d.toml", tmpdir, rank);
    remove(path); /* a stale copy */
    if (rank == 0) {
        TRUE(write_file(path, text) == 0);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    EXPECT(houle_create_mpi(path, world, &sim), rank == 0 ? HOULE_ERR_MPI : HOULE_ERR_IO,
           rank == 0 ? "could not be read or is invalid on rank(s) 1" : path);
    TRUE(sim == sentinel);
    if (rank == 0) {
        remove(path);
    }
    /* different scenes (rank 1 changes end_time) */
    other = (char *)malloc(strlen(text) + 64);
    agree_or_abort(other != NULL, "malloc");
    snprintf(other, strlen(text) + 64, "%s%s", rank == 1 ? "# rank 1's copy\n" : "", text);
    EXPECT(houle_create_mpi_from_toml(other, world, &sim), HOULE_ERR_MPI,
           "the ranks read different scenes: rank(s) 1 differ");
    /* a malformed scene on the last rank */
    EXPECT(houle_create_mpi_from_toml(rank == size - 1 ? "dim = = 2" : text, world, &sim),
           rank == size - 1 ? HOULE_ERR_SCENE : HOULE_ERR_MPI,
           rank == size - 1 ? "TOML parse error" : "could not be read or is invalid on rank(s)");
    TRUE(sim == sentinel);
    free(other);

    /* (d) slabs that do not tile the tank, on a valid simulation */
    sim = NULL;
    EXPECT(houle_create_mpi(scene_path, world, &sim), HOULE_OK, NULL);
    agree_or_abort(sim != NULL, "houle_create_mpi succeeded");
    even_edges(tmin, tmax, e);
    lo = e[rank];
    hi = e[rank + 1];
    /* a gap between rank 0 and rank 1 */
    expect_bad_slabs(sim, rank == 1 ? lo + 0.1 : lo, hi, "rank 1 starts at", "gap", __LINE__);
    /* an overlap: rank 0 ends past rank 1's start */
    expect_bad_slabs(sim, lo, rank == 0 ? hi + 0.1 : hi, "but rank 0 ends at", "overlap",
                     __LINE__);
    /* rank 0 does not reach the tank's minimum */
    expect_bad_slabs(sim, rank == 0 ? tmin + 0.05 : lo, hi, "the first slab starts at 0.05 >",
                     "rank 0 above the minimum", __LINE__);
    /* the last rank does not reach the tank's maximum */
    expect_bad_slabs(sim, lo, rank == size - 1 ? tmax - 0.05 : hi, "the last slab ends at",
                     "last rank below the maximum", __LINE__);
    /* an empty slab on rank 1 */
    expect_bad_slabs(sim, lo, rank == 1 ? lo : hi, "rank 1 has x_lo", "empty slab", __LINE__);
    /* NaN on the last rank */
    snprintf(needle, sizeof needle, "rank %d gave NaN", size - 1);
    expect_bad_slabs(sim, lo, rank == size - 1 ? NAN : hi, needle, "NaN", __LINE__);
    /* still usable: a step, a valid (even) houle_set_slab, another step */
    EXPECT(houle_step(sim, &dt), HOULE_OK, NULL);
    EXPECT(houle_set_slab(sim, lo, hi), HOULE_OK, NULL);
    EXPECT(houle_get_slab(sim, &got[0], &got[1]), HOULE_OK, NULL);
    TRUE(got[0] == lo && got[1] == hi);
    TRUE(particles_in_slab(sim, lo, hi));
    EXPECT(houle_step(sim, &dt), HOULE_OK, NULL);
    EXPECT(houle_particle_count(sim, &n), HOULE_OK, NULL);
    MPI_Allreduce(&n, &sum, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    TRUE(sum == n_total);
    houle_destroy(sim);
    sim = NULL;

    /* (e) a valid houle_create_mpi_from_toml */
    EXPECT(houle_create_mpi_from_toml(text, world, &sim2), HOULE_OK, NULL);
    agree_or_abort(sim2 != NULL, "houle_create_mpi_from_toml succeeded");
    EXPECT(houle_get_slab(sim2, &got[0], &got[1]), HOULE_OK, NULL);
    all_slabs = (double *)malloc(sizeof(double) * 2 * (size_t)size);
    agree_or_abort(all_slabs != NULL, "malloc");
    MPI_Allgather(got, 2, MPI_DOUBLE, all_slabs, 2, MPI_DOUBLE, MPI_COMM_WORLD);
    TRUE(all_slabs[0] == tmin && all_slabs[2 * size - 1] == tmax);
    for (r = 0; r < size; ++r) {
        TRUE(all_slabs[2 * r] < all_slabs[2 * r + 1]);
        if (r > 0) {
            TRUE(all_slabs[2 * r] == all_slabs[2 * r - 1]);
        }
    }
    if (rank == 0) {
        for (r = 0; r < size; ++r) {
            printf("     houle's slab of rank %d: [%.17g, %.17g)\n", r, all_slabs[2 * r],
                   all_slabs[2 * r + 1]);
        }
    }
    TRUE(particles_in_slab(sim2, got[0], got[1]));
    EXPECT(houle_particle_count(sim2, &n), HOULE_OK, NULL);
    MPI_Allreduce(&n, &sum, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    TRUE(sum == n_total);
    {
        /* the ids of all ranks: a permutation of 0 .. n_total-1 */
        int count = (int)n, *counts = NULL, *displs = NULL;
        int64_t *ids = (int64_t *)malloc(sizeof(int64_t) * (size_t)(n + 1)), *all = NULL;
        char *seen = NULL;
        int ok = ids != NULL && houle_get_ids(sim2, ids, n) == HOULE_OK;
        if (rank == 0) {
            counts = (int *)malloc(sizeof(int) * (size_t)size);
            displs = (int *)malloc(sizeof(int) * (size_t)size);
            all = (int64_t *)malloc(sizeof(int64_t) * (size_t)n_total);
            seen = (char *)calloc((size_t)n_total, 1);
            ok = ok && counts && displs && all && seen;
        }
        agree_or_abort(ok, "houle_get_ids and malloc");
        MPI_Gather(&count, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
        if (rank == 0) {
            displs[0] = 0;
            for (r = 1; r < size; ++r) {
                displs[r] = displs[r - 1] + counts[r - 1];
            }
        }
        MPI_Gatherv(ids, count, MPI_INT64_T, all, counts, displs, MPI_INT64_T, 0,
                    MPI_COMM_WORLD);
        if (rank == 0) {
            int64_t distinct = 0;
            for (i = 0; i < n_total; ++i) {
                if (all[i] >= 0 && all[i] < n_total && !seen[all[i]]) {
                    seen[all[i]] = 1;
                    ++distinct;
                }
            }
            TRUE(distinct == n_total);
        }
        free(ids);
        free(counts);
        free(displs);
        free(all);
        free(seen);
    }

    /* a host-imposed uneven decomposition: rank 0 gets [tmin, 0.3); on 3 ranks and more
     * the last one [2.0, tmax), where there is no fluid */
    e[0] = tmin;
    e[1] = 0.3;
    for (r = 2; r < size; ++r) {
        e[r] = 0.3 + (2.0 - 0.3) * (double)(r - 1) / (double)(size - 2);
    }
    e[size] = tmax;
    lo = e[rank];
    hi = e[rank + 1];
    EXPECT(houle_set_slab(sim2, lo, hi), HOULE_OK, NULL);
    EXPECT(houle_get_slab(sim2, &got[0], &got[1]), HOULE_OK, NULL);
    TRUE(got[0] == lo && got[1] == hi);
    TRUE(particles_in_slab(sim2, lo, hi));
    EXPECT(houle_particle_count(sim2, &n), HOULE_OK, NULL);
    if (size >= 3 && rank == size - 1) {
        TRUE(n == 0);
    }
    MPI_Allreduce(&n, &sum, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    TRUE(sum == n_total);

    /* a few steps, next to a serial simulation of the same scene on every rank */
    EXPECT(houle_create_from_toml(text, &ref), HOULE_OK, NULL);
    agree_or_abort(ref != NULL, "a serial reference");
    for (k = 0; k < 5; ++k) {
        dt = -1.0;
        dt_ref = -2.0;
        EXPECT(houle_step(sim2, &dt), HOULE_OK, NULL);
        EXPECT(houle_step(ref, &dt_ref), HOULE_OK, NULL);
        TRUE(memcmp(&dt, &dt_ref, sizeof dt) == 0);
    }
    EXPECT(houle_advance(sim2, 0.005), HOULE_OK, NULL);
    EXPECT(houle_advance(ref, 0.005), HOULE_OK, NULL);
    EXPECT(houle_probe_count(sim2, &np), HOULE_OK, NULL);
    values = (double *)malloc(sizeof(double) * (size_t)np);
    ref_values = (double *)malloc(sizeof(double) * (size_t)np);
    agree_or_abort(np >= 3 && values != NULL && ref_values != NULL, "probes and malloc");
    EXPECT(houle_get_probe_values(sim2, values, np), HOULE_OK, NULL);
    EXPECT(houle_get_probe_values(ref, ref_values, np), HOULE_OK, NULL);
    TRUE(same_on_all_ranks(values, (int)(sizeof(double) * (size_t)np)));
    TRUE(memcmp(values, ref_values, sizeof(double) * (size_t)np) == 0);
    EXPECT(houle_probe_by_index(sim2, 1, &dt), HOULE_OK, NULL);
    TRUE(memcmp(&dt, &values[1], sizeof dt) == 0);
    /* the host's slabs stay (no rebalancing); particles match the serial run by id */
    EXPECT(houle_get_slab(sim2, &got[0], &got[1]), HOULE_OK, NULL);
    TRUE(got[0] == lo && got[1] == hi);
    TRUE(particles_match_serial(sim2, ref));
    EXPECT(houle_particle_count(sim2, &n), HOULE_OK, NULL);
    MPI_Allreduce(&n, &sum, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    TRUE(sum == n_total);

    houle_destroy(ref);
    houle_destroy(sim2); /* collective; before MPI_Finalize */
    sim2 = NULL;

    /* (f) the host-driven wavemaker under MPI */
    {
        static const char *channel =
            "dim = 2\nend_time = 1.0\n[fluid]\ngravity = [0.0, -9.81]\nreference_depth = 0.2\n"
            "[numerics]\ndx = 0.02\n[tank]\nmin = [-0.02, 0.0]\nmax = [2.0, 0.4]\n"
            "walls = [\"left\", \"right\", \"bottom\"]\n[[fluid_box]]\nmin = [0.0, 0.0]\n"
            "max = [2.0, 0.2]\n[wavemaker]\nmotion = \"host\"\n";
        double x = 0.0, u = 0.0, both[2], lo_hi[4];
        int64_t steps = -1;
        EXPECT(houle_create_mpi_from_toml(channel, world, &sim2), HOULE_OK, NULL);
        agree_or_abort(sim2 != NULL, "the host-driven channel was created");
        EXPECT(houle_step(sim2, &dt), HOULE_ERR_INVALID_ARGUMENT, "houle_set_wavemaker");
        EXPECT(houle_set_wavemaker(sim2, 0.001 * rank, 0.0), HOULE_ERR_INVALID_ARGUMENT,
               "different paddle values");
        EXPECT(houle_get_wavemaker(sim2, &x, &u), HOULE_OK, NULL);
        TRUE(x == 0.0 && u == 0.0);
        EXPECT(houle_set_wavemaker(sim2, 0.001, 0.01), HOULE_OK, NULL);
        EXPECT(houle_step(sim2, &dt), HOULE_OK, NULL);
        EXPECT(houle_step_count(sim2, &steps), HOULE_OK, NULL);
        TRUE(steps == 1);
        EXPECT(houle_get_wavemaker(sim2, &x, &u), HOULE_OK, NULL);
        both[0] = x;
        both[1] = -x;
        MPI_Allreduce(both, lo_hi, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        TRUE(lo_hi[0] == -lo_hi[1] && x == 0.001 + 0.01 * dt);
        houle_destroy(sim2);
    }
    free(values);
    free(ref_values);
    free(all_slabs);
    free(text);

    MPI_Allreduce(&failures, &total_failures, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&checks, &total_checks, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    if (rank == 0) {
        printf("%d ranks: %d passed, %d failed\n", size, total_checks - total_failures,
               total_failures);
    }
    MPI_Finalize();
    return total_failures == 0 ? 0 : 1;
}
